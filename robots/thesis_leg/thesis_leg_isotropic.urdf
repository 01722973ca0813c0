<?xml version="1.0"?>
<!-- The thesis leg (Table 3.3), isotropic inertias of eq. 2.35: m L^2/12 about all three axes.
     Must stay identical to controllers/leg/thesis_leg.h (tests/leg/urdf_test.cc checks it).
     Frame of base = thesis frame 0 at the abduction joint. Every link frame sits at its joint and is
     parallel to base at q = 0; the link runs along its -z axis, centre of mass at half its length.
     At q = 0 the leg hangs straight down. joint1 turns about +x; joint2 and joint3 about -y, so that
     Px = L2 s2 + L3 s23, Py = s1 (L1 + L2 c2 + L3 c23), Pz = -c1 (L1 + L2 c2 + L3 c23) (eq. 2.16). -->
<robot name="thesis_leg_isotropic">
  <material name="link_grey"><color rgba="0.6 0.6 0.65 1"/></material>
  <material name="foot_dark"><color rgba="0.15 0.15 0.15 1"/></material>
  <!-- Fixed base: no inertial (mass 0 = static). -->
  <link name="base">
    <visual><geometry><box size="0.06 0.06 0.03"/></geometry><material name="link_grey"/></visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="1000" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="5.333333333333334e-05" ixy="0" ixz="0" iyy="5.333333333333334e-05" iyz="0" izz="5.333333333333334e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.08"/></geometry>
      <material name="link_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="1000" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001666666666666667" ixy="0" ixz="0" iyy="0.001666666666666667" iyz="0" izz="0.001666666666666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.2"/></geometry>
      <material name="link_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="1000" velocity="100"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001666666666666667" ixy="0" ixz="0" iyy="0.001666666666666667" iyz="0" izz="0.001666666666666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.2"/></geometry>
      <material name="link_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.2"/></geometry>
    </collision>
  </link>
  <!-- Foot point at the end of L3: massless (no inertial), merged into link3 by the fixed joint. -->
  <joint name="foot_joint" type="fixed">
    <parent link="link3"/>
    <child link="foot"/>
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
  </joint>
  <link name="foot">
    <visual><geometry><sphere radius="0.015"/></geometry><material name="foot_dark"/></visual>
    <collision><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
</robot>

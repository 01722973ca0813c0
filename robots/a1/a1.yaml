# The Unitree A1: robot description beside a1.urdf (scripts/make_a1_urdf.py
# writes it from Unitree's a1_description; see the script for every source).
# Leg order is FR, FL, RR, RL; joints per leg are abduction, hip pitch, knee.
# Joint names and angles are Unitree's: abduction about +x on every leg.
urdf: a1.urdf
base_link: trunk
legs:
  FR: {joints: [FR_hip_joint, FR_thigh_joint, FR_calf_joint], foot: FR_toe}
  FL: {joints: [FL_hip_joint, FL_thigh_joint, FL_calf_joint], foot: FL_toe}
  RR: {joints: [RR_hip_joint, RR_thigh_joint, RR_calf_joint], foot: RR_toe}
  RL: {joints: [RL_hip_joint, RL_thigh_joint, RL_calf_joint], foot: RL_toe}
# Standing pose, URDF joint angles per leg (abduction, hip, knee), rad: thigh
# 0.83 rad forward of vertical, calf 0.83 rad back, so the foot is under the
# hip-pitch joint and the base origin 2 * 0.2 m * cos(0.83) + 0.02 m (foot
# radius) = 0.290 m above the ground.
standing_pose_rad: [0.0, 0.83, -1.66]
# Joint limits applied by the simulator: Unitree's 33.5 N m and 21 rad/s on
# every joint (a1_description); position limits from the URDF.
torque_limit_Nm: [33.5, 33.5, 33.5]
velocity_limit_rps: [21.0, 21.0, 21.0]
position_limits_rad: []   # [] takes the URDF's limits; else lower, upper for abduction, hip, knee
foot_radius_m: 0.02       # a1_description's foot collision sphere
contact:
  friction: 1.0
  stiffness_N_per_m: 30000.0   # as the Laikago: 1 mm static sinkage per foot under the A1's 12.45 kg
  damping_Ns_per_m: 1000.0
  spinning_friction: 0.0       # as robots/laikago/laikago.yaml (docs/design/locomotion.md)
# Operating figures the robot model hands to the scenarios.
nominal:
  body_height_m: 0.29       # base origin above the ground while walking (the MPC's height command)
  drop_height_m: 0.290      # base origin above the ground at the start of a run: the toes 0.05 mm above it at the standing pose (0.32 dropped it 30 mm)
  stand_kp_Nm_per_rad: [150.0, 150.0, 150.0]   # joint PD of the stand scenario (stands at 0.284 m, std 5e-5 m)
  stand_kd_Nms_per_rad: [1.5, 1.5, 1.5]
# The joint motors, for `actuators.model: motor` (sim/actuator.h). Unitree's
# published A1 joint figures, the same on every joint: 33.5 N m and 21 rad/s
# (unitree_ros robots/a1_description/xacro/const.xacro, the torque and velocity
# limits above). A data sheet's two figures, read conservatively as the ends of the
# DC-motor line: stall torque 33.5 N m, no-load speed 21 rad/s, and the 33.5 N m
# peak as the current limit. Unitree publishes no gearbox friction: the Coulomb
# 0.2 N m and viscous 0.01 N m s/rad are Cheetah-Software's Mini Cheetah figures
# (robot/include/MiniCheetah.h: _jointDryFriction, _jointDamping), a robot of the A1's size.
motor:
  stall_torque_Nm: [33.5, 33.5, 33.5]
  no_load_speed_rps: [21.0, 21.0, 21.0]
  torque_limit_Nm: [33.5, 33.5, 33.5]
  coulomb_friction_Nm: [0.2, 0.2, 0.2]
  viscous_friction_Nms_per_rad: [0.01, 0.01, 0.01]

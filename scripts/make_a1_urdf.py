#!/usr/bin/env python3
"""Writes robots/a1/a1.urdf, the project's description of the Unitree A1.

Sources of the figures (each constant below names its own):
  [U]  Unitree's a1_description, robots/a1_description/urdf/a1.urdf in
       github.com/unitreerobotics/unitree_ros: link masses, centres of mass and
       inertia tensors of hip, thigh, calf and foot; the thigh and calf lengths
       (0.2 m), the foot sphere (radius 0.02 m); joint ranges, torque 33.5 N m and
       speed 21 rad/s; the trunk's centre of mass, inertia and collision box.
  [U0] The earlier release of the same a1_description (the one packaged as
       unitree_a1 in google-deepmind/mujoco_menagerie and as a1/a1.urdf in
       pybullet_data): trunk mass 4.713 kg, hip joints at (+-0.183, +-0.047, 0) m,
       thigh joint 0.08505 m outward of the hip joint. The later [U] moved the
       hips to 0.1805 / 0.0838 m and made the trunk 6.0 kg (13.7 kg in all); [U0]
       totals 12.45 kg, as Unitree's spec sheet (about 12 kg with battery) [S].
  [S]  Unitree A1 product page / spec sheet: weight about 12 kg.

Re-expressed the way the project describes robots (scripts/make_laikago_urdf.py):
body-aligned joint frames (the A1's already are), primitive collision shapes, a
toe sphere link on a fixed joint, limits and effort on every joint, the trunk as
the root link (Unitree's massless `base` and the imu link are left out). Joint
axes and angles are Unitree's: every abduction about +x, hip and knee about +y.
Legs are mirrored by the front and side signs, never written out per leg; the
per-leg inertias of [U] are exactly such mirror images.

Usage: scripts/make_a1_urdf.py [OUTPUT]   (default robots/a1/a1.urdf)
"""
import math
import pathlib
import sys

LEGS = [  # name, front sign (+1 front, -1 rear), side sign (+1 left, -1 right)
    ("FR", +1, -1),
    ("FL", +1, +1),
    ("RR", -1, -1),
    ("RL", -1, +1),
]
HIP_X = 0.183                # [U0] abduction joint, forward of the trunk origin, m
HIP_Y = 0.047                # [U0] abduction joint, lateral, m
THIGH_Y = 0.08505            # [U0] abduction -> hip pitch, outward, m
THIGH_LENGTH = 0.2           # [U] hip pitch -> knee, straight down at q = 0, m
CALF_LENGTH = 0.2            # [U] knee -> foot centre, straight down at q = 0, m
FOOT_RADIUS = 0.02           # [U] foot collision sphere, m

# Masses kg, COM m, inertia (ixx, ixy, ixz, iyy, iyz, izz) kg m^2 about the COM.
TRUNK = dict(mass=4.713,     # [U0]
             com=(0.0, 0.0041, -0.0005),  # [U]
             inertia=(0.0158533, -3.66e-05, -6.11e-05, 0.0377999, -2.75e-05, 0.0456542))  # [U]
# [U]'s front-right hip; other legs mirror x (rear) and y (left).
HIP = dict(mass=0.696, com=(-0.003311, -0.000635, 3.1e-05),
           inertia=(0.000469246, 9.409e-06, -3.42e-07, 0.00080749, 4.66e-07, 0.000552929))
# [U]'s right thigh (front and rear alike); left thighs mirror y.
THIGH = dict(mass=1.013, com=(-0.003237, 0.022327, -0.027326),
             inertia=(0.005529065, -4.825e-06, 0.000343869, 0.005139339, -2.2448e-05, 0.001367788))
# [U]'s calf, the same on every leg.
CALF = dict(mass=0.166, com=(0.006435, 0.0, -0.107388),
            inertia=(0.002997972, 0.0, -0.000141163, 0.003014022, 0.0, 3.2426e-05))
FOOT = dict(mass=0.06, inertia=9.6e-06)  # [U]

LIMITS = {  # rad [U]: abduction +-46 deg, hip [-60, 240] deg, knee [-154.5, -52.5] deg
    "abduction": (-0.802851455917, 0.802851455917),
    "hip": (-1.0471975512, 4.18879020479),
    "knee": (-2.69653369433, -0.916297857297),
}
EFFORT = 33.5                # [U] N m, every joint
VELOCITY = 21.0              # [U] rad/s, every joint

TRUNK_BOX = (0.267, 0.194, 0.114)  # [U] trunk collision box, m
HIP_RADIUS = 0.046                 # [U] hip collision cylinder along y, m
HIP_LENGTH = 0.04
THIGH_RADIUS = 0.015               # own choice: a cylinder about [U]'s 0.0245 x 0.034 m box
CALF_RADIUS = 0.008                # own choice: [U]'s calf box is 0.016 x 0.016 m


def f(v):
    return " ".join(f"{x:.12g}" for x in v)


def mirrored(body, fx, fy):
    """The body mirrored in x (fx = -1) and/or y (fy = -1): COM signs and products of inertia."""
    cx, cy, cz = body["com"]
    ixx, ixy, ixz, iyy, iyz, izz = body["inertia"]
    return dict(mass=body["mass"], com=(fx * cx, fy * cy, cz),
                inertia=(ixx, fx * fy * ixy, fx * ixz, iyy, fy * iyz, izz))


def inertial(body):
    ixx, ixy, ixz, iyy, iyz, izz = body["inertia"]
    return (f'    <inertial>\n      <origin xyz="{f(body["com"])}" rpy="0 0 0"/>\n'
            f'      <mass value="{body["mass"]}"/>\n'
            f'      <inertia ixx="{ixx}" ixy="{ixy}" ixz="{ixz}" iyy="{iyy}" iyz="{iyz}" izz="{izz}"/>\n'
            f'    </inertial>\n')


def shape(kind, xyz, rpy, geometry, material=None):
    mat = f'      <material name="{material}"/>\n' if material else ""
    return (f'    <{kind}>\n      <origin xyz="{f(xyz)}" rpy="{f(rpy)}"/>\n'
            f'      <geometry>{geometry}</geometry>\n{mat}    </{kind}>\n')


def both(xyz, rpy, geometry, material):
    return shape("visual", xyz, rpy, geometry, material) + shape("collision", xyz, rpy, geometry)


def joint(name, kind, parent, child, xyz, axis=None, limit=None):
    s = f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
    s += f'    <origin xyz="{f(xyz)}" rpy="0 0 0"/>\n'
    if axis:
        s += f'    <axis xyz="{f(axis)}"/>\n'
    if limit:
        s += f'    <limit lower="{limit[0]}" upper="{limit[1]}" effort="{EFFORT}" velocity="{VELOCITY}"/>\n'
        s += '    <dynamics damping="0" friction="0"/>\n'
    return s + "  </joint>\n"


def leg(name, front, side):
    hip, thigh, calf, toe = (f"{name}_{part}" for part in ("hip", "thigh", "calf", "toe"))
    # A URDF cylinder lies along its z axis; a roll of pi/2 lays the hip motor along y.
    along_y = (math.pi / 2, 0, 0)
    s = joint(f"{name}_hip_joint", "revolute", "trunk", hip, (front * HIP_X, side * HIP_Y, 0), (1, 0, 0),
              LIMITS["abduction"])
    s += (f'  <link name="{hip}">\n' + inertial(mirrored(HIP, front, -side))
          + both((0, 0, 0), along_y, f'<cylinder radius="{HIP_RADIUS}" length="{HIP_LENGTH}"/>', "dark")
          + "  </link>\n")
    s += joint(f"{name}_thigh_joint", "revolute", hip, thigh, (0, side * THIGH_Y, 0), (0, 1, 0), LIMITS["hip"])
    s += (f'  <link name="{thigh}">\n' + inertial(mirrored(THIGH, 1, -side))
          + both((0, 0, -THIGH_LENGTH / 2), (0, 0, 0),
                 f'<cylinder radius="{THIGH_RADIUS}" length="{THIGH_LENGTH}"/>', "body")
          + "  </link>\n")
    s += joint(f"{name}_calf_joint", "revolute", thigh, calf, (0, 0, -THIGH_LENGTH), (0, 1, 0), LIMITS["knee"])
    s += (f'  <link name="{calf}">\n' + inertial(CALF)
          + both((0, 0, -CALF_LENGTH / 2), (0, 0, 0),
                 f'<cylinder radius="{CALF_RADIUS}" length="{CALF_LENGTH}"/>', "dark")
          + "  </link>\n")
    s += joint(f"{name}_toe_joint", "fixed", calf, toe, (0, 0, -CALF_LENGTH))
    s += (f'  <link name="{toe}">\n'
          + inertial(dict(mass=FOOT["mass"], com=(0, 0, 0), inertia=(FOOT["inertia"], 0, 0, FOOT["inertia"], 0,
                                                                     FOOT["inertia"])))
          + both((0, 0, 0), (0, 0, 0), f'<sphere radius="{FOOT_RADIUS}"/>', "dark")
          + "  </link>\n")
    return s


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else
                       pathlib.Path(__file__).resolve().parent.parent / "robots/a1/a1.urdf")
    s = ('<?xml version="1.0"?>\n'
         '<!-- Generated by scripts/make_a1_urdf.py from Unitree\'s published figures; edit the script, not this file. -->\n'
         '<robot name="a1">\n'
         '  <material name="dark"><color rgba="0.15 0.15 0.17 1"/></material>\n'
         '  <material name="body"><color rgba="0.55 0.57 0.6 1"/></material>\n'
         '  <link name="trunk">\n'
         + inertial(TRUNK)
         + both((0, 0, 0), (0, 0, 0), f'<box size="{f(TRUNK_BOX)}"/>', "body")
         + "  </link>\n")
    for name, front, side in LEGS:
        s += leg(name, front, side)
    s += "</robot>\n"
    out.write_text(s)


if __name__ == "__main__":
    main()

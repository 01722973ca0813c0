#!/usr/bin/env python3
"""Writes robots/laikago/laikago.urdf, the project's own Laikago description.

The numbers are the published figures of the Laikago (shared/REFERENCE.md and the
PyBullet model's masses, centres of mass, inertias, joint origins and limits),
re-expressed in body-aligned joint frames: every joint frame is parallel to the
chassis frame at zero angles (x forward, y left, z up), so the joint angles equal
the PyBullet model's. Legs are mirrored by the side sign, never written out per leg.

Collision geometry is primitive (box, cylinders, spheres) so stepping is cheap.

Usage: scripts/make_laikago_urdf.py [OUTPUT]   (default robots/laikago/laikago.urdf)
"""
import math
import pathlib
import sys

LEGS = [  # name, front x of the abduction joint, side sign (+1 left, -1 right)
    ("FR", 0.199095, -1),
    ("FL", 0.199095, +1),
    ("RR", -0.238195, -1),
    ("RL", -0.238195, +1),
]
HIP_Y = 0.0817145            # lateral offset of the abduction joint, m
HIP_Z = -0.03                # vertical offset of the abduction joint, m
THIGH_Y = {-1: 0.053565, +1: 0.055855}  # abduction -> hip pitch, outward, m
KNEE = (-0.1422, 0.02069, -0.20833)     # hip pitch -> knee (y inward), m
TOE = (-0.022, 0.0, -0.25)              # knee -> toe centre, m
TOE_RADIUS = 0.03

CHASSIS = dict(mass=13.715, inertia=(0.22, 0.431, 0.565))
HIP_MOTOR = dict(mass=1.095, com_inward=0.02, inertia=(0.001, 0.002, 0.002))
UPPER_LEG = dict(mass=1.527, com=(-0.04, 0.0, -0.04), inertia=(0.011, 0.016, 0.007))
LOWER_LEG = dict(mass=0.241, com=(-0.02, 0.0, -0.16), inertia=(0.002, 0.002, 0.002))
TOE_LINK = dict(mass=0.1, inertia=2.5e-5)

LIMITS = {  # rad; effort N m and velocity rad/s as in the PyBullet model
    "abduction": (-0.873, 1.0472),
    "hip": (-1.3, 3.4),
    "knee": (-2.164, 0.0),
}
EFFORT = 100.0
VELOCITY = 100.0

CHASSIS_BOX = (0.56, 0.17, 0.12)
CHASSIS_BOX_ORIGIN = (-0.0125, 0.0, -0.015)
LIMB_RADIUS = 0.02
HIP_MOTOR_RADIUS = 0.045
HIP_MOTOR_LENGTH = 0.08


def f(v):
    return " ".join(f"{x:.6g}" for x in v)


def inertial(mass, com, diag):
    return (f'    <inertial>\n      <origin xyz="{f(com)}" rpy="0 0 0"/>\n'
            f'      <mass value="{mass}"/>\n'
            f'      <inertia ixx="{diag[0]}" ixy="0" ixz="0" iyy="{diag[1]}" iyz="0" izz="{diag[2]}"/>\n'
            f'    </inertial>\n')


def shape(kind, xyz, rpy, geometry, material=None):
    mat = f'      <material name="{material}"/>\n' if material else ""
    return (f'    <{kind}>\n      <origin xyz="{f(xyz)}" rpy="{f(rpy)}"/>\n'
            f'      <geometry>{geometry}</geometry>\n{mat}    </{kind}>\n')


def limb(vec, material):
    """Visual and collision cylinder from the link origin along vec."""
    length = math.sqrt(sum(x * x for x in vec))
    mid = tuple(x / 2 for x in vec)
    # A URDF cylinder lies along its z axis; roll about x then pitch about y aligns it.
    pitch = math.atan2(vec[0], vec[2])
    roll = -math.atan2(vec[1], math.hypot(vec[0], vec[2]))
    geometry = f'<cylinder radius="{LIMB_RADIUS}" length="{length:.6g}"/>'
    return (shape("visual", mid, (roll, pitch, 0), geometry, material)
            + shape("collision", mid, (roll, pitch, 0), geometry))


def joint(name, kind, parent, child, xyz, axis=None, limit=None):
    s = f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
    s += f'    <origin xyz="{f(xyz)}" rpy="0 0 0"/>\n'
    if axis:
        s += f'    <axis xyz="{f(axis)}"/>\n'
    if limit:
        s += f'    <limit lower="{limit[0]}" upper="{limit[1]}" effort="{EFFORT}" velocity="{VELOCITY}"/>\n'
        s += '    <dynamics damping="0" friction="0"/>\n'
    return s + "  </joint>\n"


def leg(name, hip_x, side):
    s = ""
    hip = f"{name}_hip_motor"
    upper = f"{name}_upper_leg"
    lower = f"{name}_lower_leg"
    toe = f"{name}_toe"
    # Abduction axis is +x on the left and -x on the right: positive abducts outward on both sides.
    s += joint(f"{name}_abduction", "revolute", "chassis", hip, (hip_x, side * HIP_Y, HIP_Z),
               (side, 0, 0), LIMITS["abduction"])
    motor_geometry = f'<cylinder radius="{HIP_MOTOR_RADIUS}" length="{HIP_MOTOR_LENGTH}"/>'
    s += (f'  <link name="{hip}">\n'
          + inertial(HIP_MOTOR["mass"], (0, -side * HIP_MOTOR["com_inward"], 0), HIP_MOTOR["inertia"])
          + shape("visual", (0, 0, 0), (0, math.pi / 2, 0), motor_geometry, "dark")
          + shape("collision", (0, 0, 0), (0, math.pi / 2, 0), motor_geometry)
          + "  </link>\n")
    s += joint(f"{name}_hip", "revolute", hip, upper, (0, side * THIGH_Y[side], 0), (0, 1, 0), LIMITS["hip"])
    knee = (KNEE[0], -side * KNEE[1], KNEE[2])
    s += (f'  <link name="{upper}">\n' + inertial(UPPER_LEG["mass"], UPPER_LEG["com"], UPPER_LEG["inertia"])
          + limb(knee, "light") + "  </link>\n")
    s += joint(f"{name}_knee", "revolute", upper, lower, knee, (0, 1, 0), LIMITS["knee"])
    s += (f'  <link name="{lower}">\n' + inertial(LOWER_LEG["mass"], LOWER_LEG["com"], LOWER_LEG["inertia"])
          + limb(TOE, "light") + "  </link>\n")
    s += joint(f"{name}_toe_joint", "fixed", lower, toe, TOE)
    sphere = f'<sphere radius="{TOE_RADIUS}"/>'
    s += (f'  <link name="{toe}">\n'
          + inertial(TOE_LINK["mass"], (0, 0, 0), (TOE_LINK["inertia"],) * 3)
          + shape("visual", (0, 0, 0), (0, 0, 0), sphere, "dark")
          + shape("collision", (0, 0, 0), (0, 0, 0), sphere)
          + "  </link>\n")
    return s


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else
                       pathlib.Path(__file__).resolve().parent.parent / "robots/laikago/laikago.urdf")
    box = f'<box size="{f(CHASSIS_BOX)}"/>'
    s = ('<?xml version="1.0"?>\n'
         '<!-- Generated by scripts/make_laikago_urdf.py; edit the script, not this file. -->\n'
         '<robot name="laikago">\n'
         '  <material name="light"><color rgba="0.85 0.85 0.82 1"/></material>\n'
         '  <material name="dark"><color rgba="0.15 0.15 0.17 1"/></material>\n'
         '  <material name="body"><color rgba="0.95 0.6 0.1 1"/></material>\n'
         '  <link name="chassis">\n'
         + inertial(CHASSIS["mass"], (0, 0, 0), CHASSIS["inertia"])
         + shape("visual", CHASSIS_BOX_ORIGIN, (0, 0, 0), box, "body")
         + shape("collision", CHASSIS_BOX_ORIGIN, (0, 0, 0), box)
         + "  </link>\n")
    for name, hip_x, side in LEGS:
        s += leg(name, hip_x, side)
    s += "</robot>\n"
    out.write_text(s)


if __name__ == "__main__":
    main()

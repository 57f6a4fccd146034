#!/usr/bin/env python3
"""Writes assets/pr2/pr2.urdf: a PR2 built from primitive shapes.

Kinematics, limits and masses are the published pr2_description figures (see the
table in the comments of the generated file); shapes marked [inferred] are
estimates. Run by hand after changing this file; the URDF is committed, so
neither the build nor the user needs Python.

Simplification: each gripper finger is one prismatic joint (0 to 0.045 m), so the
fingertip gap is the sum of the two finger joints, 0 to 0.09 m.
"""
import math
import sys

HALF_PI = math.pi / 2

out = []


def w(s=""):
    out.append(s)


def origin(xyz=(0, 0, 0), rpy=(0, 0, 0)):
    return '<origin xyz="%.10g %.10g %.10g" rpy="%.10g %.10g %.10g"/>' % (tuple(xyz) + tuple(rpy))


def geom(shape):
    kind = shape[0]
    if kind == "box":
        return '<box size="%g %g %g"/>' % shape[1]
    if kind == "cylinder":
        return '<cylinder radius="%g" length="%g"/>' % shape[1]
    if kind == "sphere":
        return '<sphere radius="%g"/>' % shape[1]
    raise ValueError(kind)


def inertia_of(shape, mass):
    kind, dims = shape
    if kind == "box":
        x, y, z = dims
        return (mass * (y * y + z * z) / 12, mass * (x * x + z * z) / 12, mass * (x * x + y * y) / 12)
    if kind == "cylinder":
        r, l = dims
        a = mass * (3 * r * r + l * l) / 12
        return (a, a, mass * r * r / 2)
    r = dims[0]
    a = 2 * mass * r * r / 5
    return (a, a, a)


def link(name, mass=None, shape=None, xyz=(0, 0, 0), rpy=(0, 0, 0), material=None, collide=True):
    w('  <link name="%s">' % name)
    if mass is not None:
        ixx, iyy, izz = inertia_of(shape, mass) if shape else (1e-4, 1e-4, 1e-4)
        # Inertia about the shape's own axes; rpy rotates them like the shape.
        w("    <inertial>")
        w("      " + origin(xyz, rpy))
        w('      <mass value="%g"/>' % mass)
        w('      <inertia ixx="%.6g" ixy="0" ixz="0" iyy="%.6g" iyz="0" izz="%.6g"/>' % (max(ixx, 1e-4), max(iyy, 1e-4), max(izz, 1e-4)))
        w("    </inertial>")
    if shape:
        w("    <visual>")
        w("      " + origin(xyz, rpy))
        w("      <geometry>%s</geometry>" % geom(shape))
        if material:
            w('      <material name="%s"/>' % material)
        w("    </visual>")
        if collide:
            w("    <collision>")
            w("      " + origin(xyz, rpy))
            w("      <geometry>%s</geometry>" % geom(shape))
            w("    </collision>")
    w("  </link>")


def joint(name, kind, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), axis=None, lower=None, upper=None,
          effort=None, velocity=None):
    w('  <joint name="%s" type="%s">' % (name, kind))
    w('    <parent link="%s"/>' % parent)
    w('    <child link="%s"/>' % child)
    w("    " + origin(xyz, rpy))
    if axis:
        w('    <axis xyz="%g %g %g"/>' % axis)
    if kind in ("revolute", "prismatic"):
        w('    <limit lower="%g" upper="%g" effort="%g" velocity="%g"/>' % (lower, upper, effort, velocity))
    elif kind == "continuous":
        w('    <limit effort="%g" velocity="%g"/>' % (effort, velocity))
    if kind != "fixed":
        w('    <dynamics damping="%g" friction="0"/>' % (10.0 if kind == "prismatic" and "torso" in name else 0.5))
    w("  </joint>")


def arm(side):
    s = side[0]
    y = -0.188 if side == "right" else 0.188
    pan = (-2.2854, 0.7146) if side == "right" else (-0.7146, 2.2854)
    roll = (-3.9, 0.8) if side == "right" else (-0.8, 3.9)
    p = s + "_"
    joint(p + "shoulder_pan_joint", "revolute", "torso_lift_link", p + "shoulder_pan_link", (0, y, 0), axis=(0, 0, 1),
          lower=pan[0], upper=pan[1], effort=30, velocity=2.088)
    link(p + "shoulder_pan_link", 25.8, ("cylinder", (0.09, 0.30)), (0, 0, -0.08), material="white")
    joint(p + "shoulder_lift_joint", "revolute", p + "shoulder_pan_link", p + "shoulder_lift_link", (0.1, 0, 0),
          axis=(0, 1, 0), lower=-0.5236, upper=1.3963, effort=30, velocity=2.082)
    link(p + "shoulder_lift_link", 2.75, ("sphere", (0.07,)), material="grey")
    joint(p + "upper_arm_roll_joint", "revolute", p + "shoulder_lift_link", p + "upper_arm_roll_link", axis=(1, 0, 0),
          lower=roll[0], upper=roll[1], effort=30, velocity=3.27)
    # [inferred] roll links carry a small share of the arm mass so every moving body has inertia.
    link(p + "upper_arm_roll_link", 0.1, ("sphere", (0.02,)), collide=False)
    joint(p + "upper_arm_joint", "fixed", p + "upper_arm_roll_link", p + "upper_arm_link")
    link(p + "upper_arm_link", 6.0, ("cylinder", (0.06, 0.30)), (0.2, 0, 0), (0, HALF_PI, 0), material="white")
    joint(p + "elbow_flex_joint", "revolute", p + "upper_arm_link", p + "elbow_flex_link", (0.4, 0, 0), axis=(0, 1, 0),
          lower=-2.3213, upper=0, effort=30, velocity=3.3)
    link(p + "elbow_flex_link", 1.9, ("sphere", (0.055,)), material="grey")
    joint(p + "forearm_roll_joint", "continuous", p + "elbow_flex_link", p + "forearm_roll_link", axis=(1, 0, 0),
          effort=30, velocity=3.6)
    link(p + "forearm_roll_link", 0.1, ("sphere", (0.02,)), collide=False)
    joint(p + "forearm_joint", "fixed", p + "forearm_roll_link", p + "forearm_link")
    link(p + "forearm_link", 2.6, ("cylinder", (0.05, 0.22)), (0.16, 0, 0), (0, HALF_PI, 0), material="white")
    joint(p + "wrist_flex_joint", "revolute", p + "forearm_link", p + "wrist_flex_link", (0.321, 0, 0), axis=(0, 1, 0),
          lower=-2.18, upper=0, effort=10, velocity=3.078)
    link(p + "wrist_flex_link", 0.61, ("sphere", (0.04,)), material="grey")
    joint(p + "wrist_roll_joint", "continuous", p + "wrist_flex_link", p + "wrist_roll_link", axis=(1, 0, 0),
          effort=10, velocity=3.6)
    link(p + "wrist_roll_link", 0.1, ("sphere", (0.02,)), collide=False)
    joint(p + "gripper_palm_joint", "fixed", p + "wrist_roll_link", p + "gripper_palm_link")
    link(p + "gripper_palm_link", 0.58, ("box", (0.10, 0.08, 0.05)), (0.05, 0, 0), material="dark")
    joint(p + "gripper_tool_joint", "fixed", p + "gripper_palm_link", p + "gripper_tool_frame", (0.18, 0, 0))
    link(p + "gripper_tool_frame")
    # Fingers: a pad 0.1 m long from the pivot region to just past the tool frame; its inner face
    # sits at the joint value, so the gap is l_finger + r_finger.
    for finger, sign in (("l", 1), ("r", -1)):
        joint(p + "gripper_%s_finger_joint" % finger, "prismatic", p + "gripper_palm_link",
              p + "gripper_%s_finger_link" % finger, (0.14, 0, 0), axis=(0, sign, 0), lower=0, upper=0.045,
              effort=1000, velocity=0.1)
        link(p + "gripper_%s_finger_link" % finger, 0.21, ("box", (0.10, 0.01, 0.02)), (0, sign * 0.005, 0),
             material="dark")


w('<?xml version="1.0"?>')
w("<!-- Written by tools/gen_pr2_urdf.py from the published pr2_description figures; do not edit by hand. -->")
w("<!-- Units: metres, radians, kg; effort N*m (revolute) or N (prismatic). Velocities include the 0.6 scale. -->")
w('<robot name="pr2">')
for name, rgba in (("white", "0.9 0.9 0.9 1"), ("grey", "0.45 0.45 0.5 1"), ("dark", "0.15 0.15 0.17 1"),
                   ("base", "0.25 0.25 0.3 1"), ("kinect", "0.05 0.05 0.05 1")):
    w('  <material name="%s"><color rgba="%s"/></material>' % (name, rgba))
link("base_footprint")
joint("base_footprint_joint", "fixed", "base_footprint", "base_link", (0, 0, 0.051))
# [inferred] base box 0.65 x 0.65 x 0.26 with its top 0.281 m above the floor.
link("base_link", 116.0, ("box", (0.65, 0.65, 0.26)), (0, 0, 0.1), material="base")
joint("torso_lift_joint", "prismatic", "base_link", "torso_lift_link", (-0.05, 0, 0.739675), axis=(0, 0, 1),
      lower=0, upper=0.33, effort=10000, velocity=0.013)
# [inferred] torso column 0.36 x 0.42, up to z = +0.38, centred near x = -0.08.
link("torso_lift_link", 36.2, ("box", (0.36, 0.42, 0.88)), (-0.08, 0, -0.06), material="white")
arm("right")
arm("left")
joint("head_pan_joint", "revolute", "torso_lift_link", "head_pan_link", (-0.01707, 0, 0.38145), axis=(0, 0, 1),
      lower=-3.007, upper=3.007, effort=2.645, velocity=6)
link("head_pan_link", 6.3, ("box", (0.188, 0.219, 0.137)), (0, 0, 0.0685), material="grey")
joint("head_tilt_joint", "revolute", "head_pan_link", "head_tilt_link", (0.068, 0, 0), axis=(0, 1, 0),
      lower=-0.471238, upper=1.39626, effort=18, velocity=5)
link("head_tilt_link", 4.5, ("box", (0.064, 0.253, 0.181)), material="white")
joint("head_plate_frame_joint", "fixed", "head_tilt_link", "head_plate_frame", (0.0232, 0, 0.0645))
link("head_plate_frame")
joint("head_mount_joint", "fixed", "head_plate_frame", "head_mount_link", (-0.138, 0, 0.091))
link("head_mount_link")
joint("head_mount_kinect_ir_joint", "fixed", "head_mount_link", "head_mount_kinect_ir_link", (-0.032267, 0.0125, 0.136453))
# The Kinect body sits behind the lenses so the camera never renders its own housing.
link("head_mount_kinect_ir_link", 0.2, ("box", (0.06, 0.28, 0.04)), (-0.04, -0.015, 0), material="kinect", collide=False)
joint("head_mount_kinect_ir_optical_frame_joint", "fixed", "head_mount_kinect_ir_link",
      "head_mount_kinect_ir_optical_frame", rpy=(-HALF_PI, 0, -HALF_PI))
link("head_mount_kinect_ir_optical_frame")
joint("head_mount_kinect_rgb_joint", "fixed", "head_mount_kinect_ir_link", "head_mount_kinect_rgb_link", (0, -0.03, 0))
link("head_mount_kinect_rgb_link")
joint("head_mount_kinect_rgb_optical_frame_joint", "fixed", "head_mount_kinect_rgb_link",
      "head_mount_kinect_rgb_optical_frame", rpy=(-HALF_PI, 0, -HALF_PI))
link("head_mount_kinect_rgb_optical_frame")
w("</robot>")

path = sys.argv[1] if len(sys.argv) > 1 else "assets/pr2/pr2.urdf"
with open(path, "w") as f:
    f.write("\n".join(out) + "\n")

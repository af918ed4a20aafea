#!/usr/bin/env python3
"""Writes robot_model/data/nao_v5.urdf from the published NAO V5 (H25) figures.

The figures (link lengths, joint limits, masses, centres of mass, inertias about the centre
of mass) are those collected in docs/robot_model.md (from Aldebaran's documentation and the
ros-naoqi description). Right-side links mirror the left: y of the CoM and the products of
inertia ixy, iyz change sign. Run it from the project root; the output is checked in, so the
project never needs Python at build or run time:

    python3 robot_model/tools/make_nao_urdf.py > robot_model/data/nao_v5.urdf
"""
import math

FOOT_HEIGHT = 0.04519  # ankle axis -> sole (Aldebaran docs, B-Human); ros-naoqi has 0.04511
# The left foot's toe (ankle frame, m; the right foot mirrors y): the centre of the circle
# fitted to B-Human's soleShape points ahead of x = 55 mm, the front of the toe nose 2-14 mm
# above the sole and of the toe cap 14-20 mm above it (docs/research/nao_v5_foot.md).
FOOT_TOE_CENTRE = (0.0584, 0.0025)
FOOT_NOSE_FRONT = 0.10205
FOOT_CAP_FRONT = 0.0984
S = math.sqrt(0.5)

# Actuator types: (torque limit N m, velocity limit rad/s) at the joint: the motor's stall
# torque times the gear ratio and its no-load speed divided by it (no gear losses). Motor
# figures (no-load rpm, stall mNm) from Aldebaran's NAO V5 motor page
# (doc.aldebaran.com/2-1/family/robots/motors_robot.html): type 1 22NT82213P 8300 rpm / 68 mNm
# (legs), type 3 16GT83210E 10700 rpm / 14.3 mNm (head, shoulders, elbows), type 2 17N88208E
# 8400 rpm / 9.4 mNm (wrists, hands); gear ratios from the same page and ros-naoqi's
# naoV50_generated_urdf/naoTransmission.xacro. The robot sidecar repeats them with their sources;
# the loader checks that both files agree.
MOTORS = {  # motor type: (no-load speed rpm, stall torque mNm)
    "22NT82213P": (8300.0, 68.0),
    "16GT83210E": (10700.0, 14.3),
    "17N88208E": (8400.0, 9.4),
}


def joint_figures(motor, gear):
    rpm, stall_mNm = MOTORS[motor]
    return (stall_mNm * 1e-3 * gear, rpm * 2.0 * math.pi / 60.0 / gear)


ACT = {
    "leg_201": joint_figures("22NT82213P", 201.3),   # HipYawPitch, HipRoll, AnkleRoll
    "leg_131": joint_figures("22NT82213P", 130.85),  # HipPitch, KneePitch, AnklePitch
    "arm_150": joint_figures("16GT83210E", 150.27),  # HeadYaw, ShoulderPitch, ElbowYaw
    "arm_173": joint_figures("16GT83210E", 173.22),  # HeadPitch, ShoulderRoll, ElbowRoll
    "wrist_51": joint_figures("17N88208E", 50.61),   # WristYaw
    "hand": (0.1, 2.0),  # hand open/close: a fraction 0..1 modelled as an angle (no V5 figure)
}

# name: (mass, (com), (ixx, iyy, izz, ixy, ixz, iyz)) -- left side / centre
INERTIAL = {
    "torso": (1.04956, (-0.00413, 0, 0.04342), (3.08361e-3, 2.8835e-3, 1.5924e-3, 1.43116e-5, -3.30211e-5, -2.70793e-5)),
    "Neck": (0.07842, (-1e-5, 0, -0.02742), (1.60324e-5, 1.70394e-5, 5.53372e-6, 1.57e-9, 3.16e-9, -5.295e-8)),
    "Head": (0.60533, (-0.00112, 0, 0.05258), (9.57766e-4, 8.16836e-4, 9.84976e-4, 8.78814e-6, 5.33702e-6, -2.99579e-5)),
    "Shoulder": (0.09304, (-0.00165, -0.02663, 0.00014), (1.83025e-5, 1.39005e-5, 2.01862e-5, 2.06011e-6, 1.9e-9, -3.66592e-7)),
    "Bicep": (0.15777, (0.02455, 0.00563, 0.0033), (8.7181e-5, 2.74712e-4, 2.41812e-4, -2.53381e-5, -1.4213e-5, 4.71439e-7)),
    "Elbow": (0.06483, (-0.02744, 0, -0.00014), (5.59588e-6, 2.66179e-5, 2.76294e-5, 4.2e-9, 2.92241e-7, -1.8e-9)),
    "ForeArm": (0.07761, (0.02556, 0.00281, 0.00076), (2.46746e-5, 3.83837e-5, 3.59708e-5, 3.23152e-6, 1.58221e-6, 1.39194e-7)),
    "Wrist": (0.18533, (0.03434, -0.00088, 0.00308), (6.86477e-5, 1.35756e-4, 1.33228e-4, 1.15465e-7, -2.87254e-6, 2.67539e-6)),
    "Pelvis": (0.06981, (-0.00781, -0.01114, 0.02661), (2.3407e-5, 4.76355e-5, 4.97021e-5, 1.07922e-6, -1.76003e-6, 2.76058e-6)),
    "Hip": (0.14053, (-0.01549, 0.00029, -0.00515), (2.38445e-5, 6.08246e-5, 5.43691e-5, -6.53605e-7, 7.12893e-6, -2.14072e-7)),
    "Thigh": (0.38968, (0.00138, 0.00221, -0.05373), (5.09844e-4, 4.65358e-4, 3.01098e-4, 2.11296e-6, 5.64129e-5, -7.91029e-6)),
    "Tibia": (0.30142, (0.00453, 0.00225, -0.04936), (4.46171e-4, 3.88084e-4, 1.85516e-4, 3.70584e-6, -3.09008e-5, 6.01953e-6)),
    "AnklePitch": (0.13416, (0.00045, 0.00029, 0.00685), (3.22034e-5, 6.7943e-5, 5.48269e-5, -8.8e-9, 4.27549e-6, 2.84849e-7)),
    "Foot": (0.17184, (0.02542, 0.0033, -0.03239), (8.72911e-5, 3.53024e-4, 4.12846e-4, 8.71925e-6, -2.10563e-6, 3.73459e-7)),
}
# The gripper (moved by the Hand joint) is modelled as 1 g taken from the wrist+hand link,
# with its centre of mass on the Hand axis, so the hand angle does not move the CoM.
GRIPPER_MASS = 0.001
HAND_POINT = (0.05775, 0.0, 0.01231)


def fmt(v):
    return " ".join("%.9g" % x for x in v)


def mirror_inertial(name, side):
    m, c, i = INERTIAL[name]
    if side == "R":
        c = (c[0], -c[1], c[2])
        i = (i[0], i[1], i[2], -i[3], i[4], -i[5])
    return m, c, i


def inertial_xml(m, c, i):
    return ('    <inertial>\n      <origin xyz="%s" rpy="0 0 0"/>\n      <mass value="%.9g"/>\n'
            '      <inertia ixx="%.9g" iyy="%.9g" izz="%.9g" ixy="%.9g" ixz="%.9g" iyz="%.9g"/>\n'
            '    </inertial>\n') % (fmt(c), m, i[0], i[1], i[2], i[3], i[4], i[5])


def collision_xml(shapes):
    out = ""
    for shape in shapes:
        kind, xyz, rpy, dims = shape[:4]
        name = ' name="%s"' % shape[4] if len(shape) > 4 else ""
        if kind == "box":
            geom = '<box size="%s"/>' % fmt(dims)
        elif kind == "sphere":
            geom = '<sphere radius="%.9g"/>' % dims[0]
        else:
            geom = '<cylinder radius="%.9g" length="%.9g"/>' % (dims[0], dims[1])
        out += ('    <collision%s>\n      <origin xyz="%s" rpy="%s"/>\n      <geometry>%s</geometry>\n'
                '    </collision>\n') % (name, fmt(xyz), fmt(rpy), geom)
    return out


links, joints = [], []


def link(name, inertial, shapes=()):
    xml = '  <link name="%s">\n' % name
    if inertial is not None:
        xml += inertial_xml(*inertial)
    xml += collision_xml(shapes)
    xml += "  </link>\n"
    links.append(xml)


def joint(name, parent, child, xyz, axis, lower, upper, act, mimic=None):
    effort, velocity = ACT[act]
    xml = ('  <joint name="%s" type="revolute">\n    <parent link="%s"/>\n    <child link="%s"/>\n'
           '    <origin xyz="%s" rpy="0 0 0"/>\n    <axis xyz="%s"/>\n'
           '    <limit lower="%.9g" upper="%.9g" effort="%.9g" velocity="%.9g"/>\n') % (
        name, parent, child, fmt(xyz), fmt(axis), lower, upper, effort, velocity)
    if mimic:
        xml += '    <mimic joint="%s" multiplier="1" offset="0"/>\n' % mimic
    xml += "  </joint>\n"
    joints.append(xml)


def fixed(name, parent, child, xyz):
    joints.append(('  <joint name="%s" type="fixed">\n    <parent link="%s"/>\n    <child link="%s"/>\n'
                   '    <origin xyz="%s" rpy="0 0 0"/>\n  </joint>\n') % (name, parent, child, fmt(xyz)))


Y90 = (0, math.pi / 2, 0)  # turns a URDF cylinder (along z) to lie along x

link("torso", INERTIAL["torso"], [("box", (-0.01, 0, 0.04), (0, 0, 0), (0.08, 0.13, 0.17))])
joint("HeadYaw", "torso", "Neck", (0, 0, 0.1265), (0, 0, 1), -2.08567, 2.08567, "arm_150")
link("Neck", INERTIAL["Neck"])
joint("HeadPitch", "Neck", "Head", (0, 0, 0), (0, 1, 0), -0.671952, 0.514872, "arm_173")
link("Head", INERTIAL["Head"], [("sphere", (0, 0, 0.055), (0, 0, 0), (0.06,))])

for side, sy in (("L", 1), ("R", -1)):
    lo = lambda l, r: l if side == "L" else r
    s = side
    joint(s + "ShoulderPitch", "torso", s + "Shoulder", (0, sy * 0.098, 0.100), (0, 1, 0), -2.08567, 2.08567, "arm_150")
    link(s + "Shoulder", mirror_inertial("Shoulder", s))
    joint(s + "ShoulderRoll", s + "Shoulder", s + "Bicep", (0, 0, 0), (0, 0, 1),
          lo(-0.314159, -1.32645), lo(1.32645, 0.314159), "arm_173")
    link(s + "Bicep", mirror_inertial("Bicep", s), [("cylinder", (0.05, 0, 0), Y90, (0.028, 0.09))])
    joint(s + "ElbowYaw", s + "Bicep", s + "Elbow", (0.105, sy * 0.015, 0), (1, 0, 0), -2.08567, 2.08567, "arm_150")
    link(s + "Elbow", mirror_inertial("Elbow", s))
    joint(s + "ElbowRoll", s + "Elbow", s + "ForeArm", (0, 0, 0), (0, 0, 1),
          lo(-1.54462, 0.0349066), lo(-0.0349066, 1.54462), "arm_173")
    link(s + "ForeArm", mirror_inertial("ForeArm", s), [("cylinder", (0.03, 0, 0), Y90, (0.025, 0.05))])
    joint(s + "WristYaw", s + "ForeArm", s + "Wrist", (0.05595, 0, 0), (1, 0, 0), -1.82387, 1.82387, "wrist_51")
    m, c, i = mirror_inertial("Wrist", s)
    hand = (HAND_POINT[0], sy * HAND_POINT[1], HAND_POINT[2])
    m_w = m - GRIPPER_MASS
    c_w = tuple((m * c[k] - GRIPPER_MASS * hand[k]) / m_w for k in range(3))
    link(s + "Wrist", (m_w, c_w, i), [("cylinder", (0.04, 0, 0.005), Y90, (0.025, 0.07))])
    joint(s + "Hand", s + "Wrist", s + "Gripper", hand, (1, 0, 0), 0.0, 1.0, "hand")
    link(s + "Gripper", (GRIPPER_MASS, (0, 0, 0), (1e-7, 1e-7, 1e-7, 0, 0, 0)))

for side, sy in (("L", 1), ("R", -1)):
    lo = lambda l, r: l if side == "L" else r
    s = side
    joint(s + "HipYawPitch", "torso", s + "Pelvis", (0, sy * 0.050, -0.085), (0, S, -sy * S),
          -1.14529, 0.740718, "leg_201", mimic=None if s == "L" else "LHipYawPitch")
    link(s + "Pelvis", mirror_inertial("Pelvis", s))
    joint(s + "HipRoll", s + "Pelvis", s + "Hip", (0, 0, 0), (1, 0, 0),
          lo(-0.379435, -0.79046), lo(0.79046, 0.379435), "leg_201")
    link(s + "Hip", mirror_inertial("Hip", s))
    joint(s + "HipPitch", s + "Hip", s + "Thigh", (0, 0, 0), (0, 1, 0), -1.53589, 0.48398, "leg_131")
    link(s + "Thigh", mirror_inertial("Thigh", s), [("cylinder", (0, 0, -0.05), (0, 0, 0), (0.035, 0.07))])
    joint(s + "KneePitch", s + "Thigh", s + "Tibia", (0, 0, -0.100), (0, 1, 0), -0.0923279, 2.11255, "leg_131")
    link(s + "Tibia", mirror_inertial("Tibia", s), [("cylinder", (0, 0, -0.05), (0, 0, 0), (0.03, 0.07))])
    joint(s + "AnklePitch", s + "Tibia", s + "AnklePitchLink", (0, 0, -0.1029), (0, 1, 0),
          lo(-1.18944, -1.1863), lo(0.922581, 0.932006), "leg_131")
    link(s + "AnklePitchLink", mirror_inertial("AnklePitch", s))
    joint(s + "AnkleRoll", s + "AnklePitchLink", s + "Foot", (0, 0, 0), (1, 0, 0),
          lo(-0.397761, -0.768992), lo(0.768992, 0.397761), "leg_201")
    # The foot (docs/research/nao_v5_foot.md, docs/robot_model.md "Foot"). The ball meets
    # B-Human's 2025 soleShape outline: a box behind a vertical toe disc fitted to the
    # outline's 9 points ahead of x = 55 mm (centre (58.4, 2.5) mm, r 42.8 mm, every point within
    # 2.0 mm); the toe nose, which reaches 102 mm from 2 to 14 mm above the sole (V6 mesh), is
    # the disc's lower part with its front at 102.05 mm, the toe cap above it to 20 mm has its
    # front at 98.4 mm (the mesh: 98.1-98.7 mm). The floor meets one sole box from the back
    # edge to 97.3 mm (full width; its front corners lie outside the rounded toe): Bullet's
    # friction on a sole of several shapes let the support foot spin about the vertical
    # (torso yaw 7-13 deg at the ball contact against 1-2 deg with one box).
    c = FOOT_TOE_CENTRE
    link(s + "Foot", mirror_inertial("Foot", s),
         [("box", (0.0973 - (0.0973 + 0.05072) / 2, sy * (0.05002 - 0.03877) / 2, -FOOT_HEIGHT + 0.010), (0, 0, 0),
           (0.0973 + 0.05072, 0.08879, 0.020), "sole_floor"),
          ("box", ((c[0] - 0.05072) / 2, sy * (0.05002 - 0.03877) / 2, -FOOT_HEIGHT + 0.010), (0, 0, 0),
           (c[0] + 0.05072, 0.08879, 0.020), "sole_rear_ball"),
          ("cylinder", (c[0], sy * c[1], -FOOT_HEIGHT + 0.007), (0, 0, 0), (FOOT_NOSE_FRONT - c[0], 0.014), "toe_nose_ball"),
          ("cylinder", (c[0], sy * c[1], -FOOT_HEIGHT + 0.017), (0, 0, 0), (FOOT_CAP_FRONT - c[0], 0.006), "toe_cap_ball")])
    fixed(s + "SoleFrame", s + "Foot", s + "Sole", (0, 0, -FOOT_HEIGHT))
    link(s + "Sole", None)

print('<?xml version="1.0"?>')
print("<!-- NAO V5 (H25), written by robot_model/tools/make_nao_urdf.py: do not edit by hand. -->")
print('<robot name="nao_v5">')
print("".join(links), end="")
print("".join(joints), end="")
print("</robot>")

#!/usr/bin/python3
"""Generate the MJCF model of the iCub upper body from the iKin DH tables.

Usage:  /usr/bin/python3 tools/gen_icub_model.py [--output PATH] [--check]

Writes robots/icub/icub_upper_body.xml (relative to the repository root). With --check
nothing is written; the exit status says whether the committed file is up to date.

Frames: every body frame is F_{i-1} * Rz(q_i), with the hinge along its z axis at its
origin, so the MuJoCo joint angle is the DH q (theta = q + offset) and zero means what
it means in iKin. A child sits at Rz(offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i) in its
parent; the first body also carries H0. World = iKin root frame (z up, x backwards).
Figures come from the shared iCub facts sheet (arm version 2).
"""

import argparse
import os
import sys

import numpy as np

DEG = np.pi / 180.0

H0 = np.array([[0.0, -1.0, 0.0, 0.0],
               [0.0, 0.0, -1.0, 0.0],
               [1.0, 0.0, 0.0, 0.0],
               [0.0, 0.0, 0.0, 1.0]])

# (a [m], d [m], alpha [deg], offset [deg]) per link, arm version 2.
TORSO_DH = [
    (0.032, 0.0, 90.0, 0.0),       # torso_pitch
    (0.0, -0.0055, 90.0, -90.0),   # torso_roll
]
RIGHT_DH = [
    (-0.0233647, -0.1433, 90.0, -105.0),  # torso_yaw (right-arm chain)
    (0.0, -0.10774, 90.0, -90.0),         # shoulder_pitch
    (0.0, 0.0, -90.0, -90.0),             # shoulder_roll
    (-0.015, -0.15228, -90.0, -105.0),    # shoulder_yaw
    (0.015, 0.0, 90.0, 0.0),              # elbow
    (0.0, -0.1413, 90.0, -90.0),          # wrist_prosup
    (0.0, 0.0, 90.0, 90.0),               # wrist_pitch
    (0.0625, 0.02598, 0.0, 180.0),        # wrist_yaw
]
LEFT_DH = [
    (0.0233647, -0.1433, -90.0, 105.0),
    (0.0, 0.10774, -90.0, 90.0),
    (0.0, 0.0, 90.0, -90.0),
    (0.015, 0.15228, -90.0, 75.0),
    (-0.015, 0.0, 90.0, 0.0),
    (0.0, 0.1413, 90.0, -90.0),
    (0.0, 0.0, 90.0, 90.0),
    (0.0625, -0.02598, 0.0, 0.0),
]

ARM_JOINTS = ["shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow",
              "wrist_prosup", "wrist_pitch", "wrist_yaw"]

# Real-robot (CAD) limits [deg]; drive figures for a geared, cable-driven joint:
# damping [N m s/rad], frictionloss [N m], armature [kg m^2], torque limit [N m].
JOINT_PROPS = {
    "torso_pitch":    dict(range=(-20.0, 70.0), damping=2.0, friction=0.3, armature=0.05, torque=40.0),
    "torso_roll":     dict(range=(-30.0, 30.0), damping=2.0, friction=0.3, armature=0.05, torque=40.0),
    "torso_yaw":      dict(range=(-50.0, 50.0), damping=2.0, friction=0.3, armature=0.04, torque=40.0),
    "shoulder_pitch": dict(range=(-95.5, 10.0), damping=1.0, friction=0.2, armature=0.03, torque=20.0),
    "shoulder_roll":  dict(range=(0.0, 160.8), damping=1.0, friction=0.2, armature=0.03, torque=20.0),
    "shoulder_yaw":   dict(range=(-37.0, 80.0), damping=1.0, friction=0.2, armature=0.02, torque=20.0),
    "elbow":          dict(range=(15.0, 106.0), damping=0.8, friction=0.15, armature=0.015, torque=10.0),
    "wrist_prosup":   dict(range=(-60.0, 60.0), damping=0.5, friction=0.05, armature=0.005, torque=2.0),
    "wrist_pitch":    dict(range=(-80.0, 25.0), damping=0.5, friction=0.05, armature=0.005, torque=2.0),
    "wrist_yaw":      dict(range=(-20.0, 25.0), damping=0.5, friction=0.05, armature=0.005, torque=2.0),
}

# Collision bits. A geom's contype is its own bit, conaffinity the bits it collides with.
BIT_TORSO, BIT_RIGHT, BIT_LEFT, BIT_ENV = 1, 2, 4, 8
AFFINITY = {
    BIT_TORSO: BIT_RIGHT | BIT_LEFT | BIT_ENV,
    BIT_RIGHT: BIT_TORSO | BIT_LEFT | BIT_ENV,
    BIT_LEFT: BIT_TORSO | BIT_RIGHT | BIT_ENV,
}

RGBA = {
    BIT_TORSO: "0.75 0.75 0.78 1",
    BIT_RIGHT: "0.85 0.45 0.35 1",
    BIT_LEFT: "0.35 0.55 0.85 1",
}

# Masses [kg] from the facts sheet (iCub simulator figures). The torso links are not
# listed one by one there (0.2 .. 0.9 each); the head is not listed at all.
MASS = dict(shoulder_1=0.483, shoulder_2=0.208, upper_arm=1.158, elbow=0.051,
            forearm=0.488, wrist=0.02, palm=0.191, chest_box=1.84,
            torso_pitch=0.6, torso_roll=0.4, torso_yaw=0.9, head=1.5)


def dh(a, d, alpha_deg, theta_deg):
    """Standard DH A = Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    ct, st = np.cos(theta_deg * DEG), np.sin(theta_deg * DEG)
    ca, sa = np.cos(alpha_deg * DEG), np.sin(alpha_deg * DEG)
    return np.array([[ct, -st * ca, st * sa, a * ct],
                     [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def quat(r):
    """Unit quaternion (w, x, y, z) of a rotation matrix, w >= 0."""
    t = np.trace(r)
    if t > 0.0:
        s = 2.0 * np.sqrt(1.0 + t)
        q = [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * np.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = [(r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s]
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * np.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = [(r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = [(r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return -q if q[0] < 0.0 else q


def num(x):
    """Fixed short form; enough digits that the FK matches the DH chain to ~1e-10."""
    s = "%.10f" % x
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def vec(v):
    return " ".join(num(x) for x in v)


def pose_attrs(t):
    """pos/quat attributes of a homogeneous transform (quat left out if identity)."""
    out = 'pos="%s"' % vec(t[:3, 3])
    q = quat(t[:3, :3])
    if not np.allclose(q, [1.0, 0.0, 0.0, 0.0], atol=1e-12):
        out += ' quat="%s"' % vec(q)
    return out


def collision_attrs(bit):
    return 'contype="%d" conaffinity="%d" rgba="%s"' % (bit, AFFINITY[bit], RGBA[bit])


class Writer:
    def __init__(self):
        self.lines = []
        self.depth = 0

    def line(self, text):
        self.lines.append("  " * self.depth + text)

    def open(self, text):
        self.line(text)
        self.depth += 1

    def close(self, tag):
        self.depth -= 1
        self.line("</%s>" % tag)


def joint_line(w, name, key):
    p = JOINT_PROPS[key]
    w.line('<joint name="%s" type="hinge" axis="0 0 1" pos="0 0 0" limited="true" '
           'range="%s %s" damping="%s" frictionloss="%s" armature="%s"/>'
           % (name, num(p["range"][0]), num(p["range"][1]), num(p["damping"]),
              num(p["friction"]), num(p["armature"])))


def child_pose(link):
    """Fixed pose of the next body in the frame of the body that carries joint `link`."""
    a, d, alpha, offset = link
    return dh(a, d, alpha, offset)


def point_in(link):
    """Origin of the next DH frame, in the frame of the body that carries `link`."""
    return child_pose(link)[:3, 3]


def capsule(w, name, p0, p1, radius, mass, bit):
    w.line('<geom name="%s" type="capsule" fromto="%s %s" size="%s" mass="%s" %s/>'
           % (name, vec(p0), vec(p1), num(radius), num(mass), collision_attrs(bit)))


def write_arm(w, side, table):
    """The seven arm bodies, nested, starting in the torso_yaw body's frame."""
    p = side + "_"
    bit = BIT_RIGHT if side == "r" else BIT_LEFT
    yaw_link, sp, sr, sy, el, ps, wp, wy = table

    # Shoulder 1: disc on the shoulder-pitch axis, just outside the chest, inboard of
    # shoulder 2. The pitch axis is body z; the shoulder centre lies at z = d(sp).
    w.open('<body name="%sshoulder_1" %s>' % (p, pose_attrs(child_pose(yaw_link))))
    joint_line(w, p + "shoulder_pitch", "shoulder_pitch")
    s = np.sign(sp[1])
    z_mid = s * (abs(sp[1]) - 0.030 - 0.0055)
    w.line('<geom name="%sshoulder_1_geom" type="cylinder" pos="0 0 %s" size="0.031 0.0055" '
           'mass="%s" %s/>' % (p, num(z_mid), num(MASS["shoulder_1"]), collision_attrs(bit)))

    # Shoulder 2: along the shoulder-roll axis through the shoulder centre.
    w.open('<body name="%sshoulder_2" %s>' % (p, pose_attrs(child_pose(sp))))
    joint_line(w, p + "shoulder_roll", "shoulder_roll")
    capsule(w, p + "shoulder_2_geom", [0, 0, -0.0295], [0, 0, 0.0295], 0.030,
            MASS["shoulder_2"], bit)

    # Upper arm: from the shoulder centre to the elbow axis.
    w.open('<body name="%supper_arm" %s>' % (p, pose_attrs(child_pose(sr))))
    joint_line(w, p + "shoulder_yaw", "shoulder_yaw")
    capsule(w, p + "upper_arm_geom", [0, 0, 0], point_in(sy), 0.026, MASS["upper_arm"], bit)

    w.open('<body name="%selbow" %s>' % (p, pose_attrs(child_pose(sy))))
    joint_line(w, p + "elbow", "elbow")
    w.line('<geom name="%selbow_geom" type="sphere" pos="0 0 0" size="0.010" mass="%s" %s/>'
           % (p, num(MASS["elbow"]), collision_attrs(bit)))

    # Forearm: along the pronation axis, elbow to wrist.
    w.open('<body name="%sforearm" %s>' % (p, pose_attrs(child_pose(el))))
    joint_line(w, p + "wrist_prosup", "wrist_prosup")
    capsule(w, p + "forearm_geom", [0, 0, 0], point_in(ps), 0.020, MASS["forearm"], bit)

    # The wrist-pitch link has no shape of its own, but MuJoCo refuses a moving body
    # without mass: a small mass for the wrist mechanism (not in the facts sheet).
    w.open('<body name="%swrist" %s>' % (p, pose_attrs(child_pose(ps))))
    joint_line(w, p + "wrist_pitch", "wrist_pitch")
    w.line('<inertial pos="0 0 0" mass="%s" diaginertia="3e-06 3e-06 3e-06"/>'
           % num(MASS["wrist"]))

    w.open('<body name="%shand" %s>' % (p, pose_attrs(child_pose(wp))))
    joint_line(w, p + "wrist_yaw", "wrist_yaw")
    h = child_pose(wy)  # end-effector frame of the DH chain in this body
    # Palm: 0.065 long along hand x (wrist to fingers), 0.069 wide, 0.022 thick along the
    # palm normal z; it fills the space between the wrist axis and the end-effector.
    a9, d9 = wy[0], wy[1]
    palm_in_h = np.eye(4)
    palm_in_h[:3, 3] = [0.040 - a9, 0.0, -d9 / 2.0]
    w.line('<geom name="%spalm_geom" type="box" size="0.0325 0.0345 0.011" %s mass="%s" %s/>'
           % (p, pose_attrs(h @ palm_in_h), num(MASS["palm"]), collision_attrs(bit)))
    w.line('<site name="%shand_dh" %s size="0.005" rgba="1 1 0 1"/>' % (p, pose_attrs(h)))
    for tag in ["body"] * 7:
        w.close(tag)


def torso_geoms(w, to_yaw_body):
    """Chest, head and yaw-link shapes, given in world coordinates at q = 0."""
    bit = BIT_TORSO
    yaw_x = -0.0055  # the torso-yaw axis in world x at q = 0

    def box(name, center, half, mass):
        t = np.eye(4)
        t[:3, 3] = center
        w.line('<geom name="%s" type="box" size="%s" %s mass="%s" %s/>'
               % (name, vec(half), pose_attrs(to_yaw_body @ t), num(mass), collision_attrs(bit)))

    def world_point(p):
        return (to_yaw_body @ np.append(p, 1.0))[:3]

    capsule(w, "torso_yaw_geom", world_point([yaw_x, 0, 0.032]), world_point([yaw_x, 0, 0.06]),
            0.040, MASS["torso_yaw"], bit)
    # Two boxes of depth 0.109 (x). Their half-width (0.060 / 0.050) keeps 2 cm between the
    # chest and an upper arm hanging at the side (inner surface at |y| = 0.084).
    box("chest_upper", [yaw_x, 0.0, 0.150], [0.0545, 0.060, 0.055], MASS["chest_box"])
    box("chest_lower", [yaw_x, 0.0, 0.0725], [0.0545, 0.050, 0.0225], MASS["chest_box"])
    w.line('<geom name="head" type="sphere" pos="%s" size="0.09" mass="%s" %s/>'
           % (vec(world_point([yaw_x, 0.0, 0.300])), num(MASS["head"]), collision_attrs(bit)))


def generate():
    w = Writer()
    w.line("<!-- Generated by tools/gen_icub_model.py; do not edit by hand. -->")
    w.line("<!-- iCub upper body (torso, arms v2, rigid head) from the iKin DH tables.")
    w.line("     World frame = iKin root frame: z up, x backwards (the robot faces -x), right")
    w.line("     shoulder at y = +0.11. Hinge angle (qpos, radians) = DH q; file angles in degrees.")
    w.line("     Collision bits: torso/chest/head 1, right arm 2, left arm 4, environment 8. -->")
    w.open('<mujoco model="icub_upper_body">')
    w.line('<compiler angle="degree" inertiafromgeom="true"/>')
    # 5 ms: the servos stay stable with the armature below, and a 4000-transition
    # experiment needs millions of steps; 2 ms would make it 2.5 times slower.
    w.line('<option timestep="0.005"/>')
    w.open("<worldbody>")

    # Torso links 0-1 are shared by both arms, as is the torso-yaw axis.
    w.open('<body name="torso_pitch_link" %s>' % pose_attrs(H0))
    joint_line(w, "torso_pitch", "torso_pitch")
    # Hip piece along the pitch axis (body z).
    capsule(w, "torso_pitch_geom", [0, 0, -0.030], [0, 0, 0.030], 0.031, MASS["torso_pitch"],
            BIT_TORSO)
    w.open('<body name="torso_roll_link" %s>' % pose_attrs(child_pose(TORSO_DH[0])))
    joint_line(w, "torso_roll", "torso_roll")
    capsule(w, "torso_roll_geom", [0, 0, -0.030], [0, 0, 0.030], 0.034, MASS["torso_roll"],
            BIT_TORSO)
    yaw_pose = child_pose(TORSO_DH[1])
    w.open('<body name="torso_yaw_link" %s>' % pose_attrs(yaw_pose))
    joint_line(w, "torso_yaw", "torso_yaw")
    world_to_yaw = np.linalg.inv(H0 @ child_pose(TORSO_DH[0]) @ yaw_pose)
    torso_geoms(w, world_to_yaw)
    write_arm(w, "r", RIGHT_DH)
    write_arm(w, "l", LEFT_DH)
    w.close("body")
    w.close("body")
    w.close("body")
    w.close("worldbody")

    # Shoulder 1 is attached by its own joint to the torso-yaw body (MuJoCo drops that
    # parent-child pair by itself); shoulder 2 sits against the chest by construction.
    w.open("<contact>")
    for s in ("r", "l"):
        w.line('<exclude body1="torso_yaw_link" body2="%s_shoulder_1"/>' % s)
        w.line('<exclude body1="torso_yaw_link" body2="%s_shoulder_2"/>' % s)
    w.close("contact")

    # The simulated hardware computes the servo torques and writes them into ctrl.
    w.open("<actuator>")
    names = ["torso_pitch", "torso_roll", "torso_yaw"]
    names += ["r_" + j for j in ARM_JOINTS] + ["l_" + j for j in ARM_JOINTS]
    for n in names:
        t = JOINT_PROPS[n[2:] if n[:2] in ("r_", "l_") else n]["torque"]
        w.line('<motor name="%s" joint="%s" gear="1" ctrllimited="true" ctrlrange="%s %s"/>'
               % (n, n, num(-t), num(t)))
    w.close("actuator")

    # A pose inside every joint range (qpos = 0 puts the elbows below their 15 deg limit).
    home = []
    for n in names:
        lo, hi = JOINT_PROPS[n[2:] if n[:2] in ("r_", "l_") else n]["range"]
        home.append(min(max(0.0, lo), hi) * DEG)
    w.open("<keyframe>")
    w.line('<key name="home" qpos="%s"/>' % vec(home))
    w.close("keyframe")
    w.close("mujoco")
    return "\n".join(w.lines) + "\n"


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default=os.path.join(root, "robots", "icub",
                                                         "icub_upper_body.xml"))
    parser.add_argument("--check", action="store_true",
                        help="exit 1 if the file differs from what would be generated")
    args = parser.parse_args()
    text = generate()
    if args.check:
        try:
            with open(args.output) as f:
                same = f.read() == text
        except FileNotFoundError:
            same = False
        print("%s is %s" % (args.output, "up to date" if same else "out of date"))
        return 0 if same else 1
    os.makedirs(os.path.dirname(args.output), exist_ok=True)
    with open(args.output, "w") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

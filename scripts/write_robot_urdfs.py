#!/usr/bin/env python3
"""Writes the project's own URDFs for three more arms:

    robots/so101/so101.urdf    TheRobotStudio SO-ARM101 (5 DoF + gripper)
    robots/ur5/ur5.urdf        Universal Robots UR5 (6 DoF)
    robots/panda/panda.urdf    Franka Emika Panda (7 DoF + 2 fingers)

Why: the reference descriptions (under the shared reference folder, never copied into the repo)
carry detailed STL meshes. Our URDFs keep the reference tree, link/joint names, link frames and
joint axes, write the joint origins from each arm's published kinematic parameters (stated below
with their source), copy the inertials from the reference, and replace every link's collision
meshes with the union of two boxes enclosing all of the link's mesh vertices (0.5 mm margin, the
link cut in two by a plane normal to a link-frame axis, the axis and the position (on a 0.1 mm grid)
being those that minimise the total box volume; boxes axis-aligned in the link frame), the same boxes
repeated as <visual>. This is the style of robots/open_manipulator_x/open_manipulator_x.urdf, with one
difference: each half's box also encloses the section of the mesh by the cutting plane, so the two
boxes cover every triangle, not only every vertex (a triangle crossing the cut can otherwise leave
the boxes through the gap between them; the OMX file has such gaps, up to 25 mm on link3).

Every run checks what it wrote (and exits non-zero on any failure):
  1. containment: every reference mesh vertex, transformed into the link frame, lies inside one of
     its link's boxes with the full margin, and every triangle lies inside the union of the two
     (exact clipping test); per link it prints triangles, mesh volume (|signed tetrahedron sum| per
     mesh file, summed; overlapping shells within a file count twice), the summed volume of the two
     boxes (as tests/robot_geometry.rs) and their ratio;
  2. FK: our URDF against the reference URDF, 10,000 random configurations within the limits
     (random.Random(0)), every link frame: max position and rotation difference <= 1e-9;
  3. the written file parses as XML and every joint's parent/child link exists.

Run (standard library only):  python3 scripts/write_robot_urdfs.py
The reference folder is ../shared/reference beside the repository, or $IKNET_BENCH_REFERENCE (the
`reference` folder itself). Output is deterministic: the same bytes every run.
"""
import bisect
import re
import math
import os
import random
import struct
import sys
import xml.etree.ElementTree as ET
from decimal import Decimal

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MARGIN = 0.0005  # m, on every side of every box
UNIT = 100000  # boxes are written in units of 1e-5 m (5 decimals), rounded outward
FK_SAMPLES = 10000
FK_TOL = 1e-9


def reference_dir():
    ref = os.environ.get("IKNET_BENCH_REFERENCE") or os.path.join(REPO, "..", "shared", "reference")
    ref = os.path.normpath(ref)
    if not os.path.isdir(os.path.join(ref, "robots")):
        sys.exit(f"reference folder not found: {ref} (set IKNET_BENCH_REFERENCE to the `reference` folder)")
    return ref


# ----------------------------------------------------------------------------------------------
# Number formatting
# ----------------------------------------------------------------------------------------------
def dec(x):
    """A Decimal length written plainly: Decimal('0.09300') -> '0.093', zero -> '0'."""
    if x == 0:
        return "0"
    return format(x.normalize(), "f")


def ang(x):
    """An angle (float radians) to 17 significant digits, zero as '0'."""
    return "0" if x == 0 else "%.17g" % x


HALF_PI = math.pi / 2


def joint(name, kind, parent, child, xyz, rpy, axis=None, limit=None, mimic=None):
    """One joint of our URDF; xyz/rpy/axis are 3-tuples of strings, limit a dict of strings."""
    return dict(name=name, type=kind, parent=parent, child=child, xyz=xyz, rpy=rpy,
                axis=axis, limit=limit, mimic=mimic)


def lim(lower, upper, effort, velocity):
    return dict(lower=lower, upper=upper, effort=effort, velocity=velocity)


# ----------------------------------------------------------------------------------------------
# Published kinematics
# ----------------------------------------------------------------------------------------------
def ur5_joints():
    """UR5: Universal Robots' published DH parameters for the UR5 ("Parameters for calculations of
    kinematics and dynamics", universal-robots.com) and the ur_description offsets, arranged exactly
    as ros-industrial universal_robot (kinetic-devel) ur_description/urdf/ur5.urdf.xacro arranges
    them: z-up shoulder, shoulder/elbow/wrist_1 axes along y, link lengths along z."""
    d1 = Decimal("0.089159")
    a2 = Decimal("-0.425")
    a3 = Decimal("-0.39225")
    d4 = Decimal("0.10915")
    d5 = Decimal("0.09465")
    d6 = Decimal("0.0823")
    shoulder_offset = Decimal("0.13585")  # ur_description, measured from model
    elbow_offset = Decimal("-0.1197")  # ur_description (signed as in the joint origin)
    wrist_1_length = d4 - elbow_offset - shoulder_offset  # = 0.093 (ur_description's comment)
    z = "0"
    big = lim("-6.28318530718", "6.28318530718", "150.0", "3.15")  # ±2π as in ur_description
    small = lim("-6.28318530718", "6.28318530718", "28.0", "3.2")
    return [
        joint("world_joint", "fixed", "world", "base_link", (z, z, z), (z, z, z)),
        joint("shoulder_pan_joint", "revolute", "base_link", "shoulder_link",
              (z, z, dec(d1)), (z, z, z), ("0", "0", "1"), big),
        joint("shoulder_lift_joint", "revolute", "shoulder_link", "upper_arm_link",
              (z, dec(shoulder_offset), z), (z, ang(HALF_PI), z), ("0", "1", "0"), big),
        joint("elbow_joint", "revolute", "upper_arm_link", "forearm_link",
              (z, dec(elbow_offset), dec(-a2)), (z, z, z), ("0", "1", "0"),
              lim("-3.14159265359", "3.14159265359", "150.0", "3.15")),  # ±π
        joint("wrist_1_joint", "revolute", "forearm_link", "wrist_1_link",
              (z, z, dec(-a3)), (z, ang(HALF_PI), z), ("0", "1", "0"), small),
        joint("wrist_2_joint", "revolute", "wrist_1_link", "wrist_2_link",
              (z, dec(wrist_1_length), z), (z, z, z), ("0", "0", "1"), small),
        joint("wrist_3_joint", "revolute", "wrist_2_link", "wrist_3_link",
              (z, z, dec(d5)), (z, z, z), ("0", "1", "0"), small),
        joint("ee_fixed_joint", "fixed", "wrist_3_link", "ee_link",
              (z, dec(d6), z), (z, z, ang(HALF_PI))),
        joint("wrist_3_link-tool0_fixed_joint", "fixed", "wrist_3_link", "tool0",
              (z, dec(d6), z), (ang(-HALF_PI), z, z)),
        # ROS base_link -> UR controller 'Base' frame: half a turn about z.
        joint("base_link-base_fixed_joint", "fixed", "base_link", "base",
              (z, z, z), (z, z, ang(-math.pi))),
    ]


def panda_joints():
    """Panda: Franka's published (modified, Craig) DH parameters (Franka Control Interface
    documentation, "Robot and interface specifications"): per joint T = RotX(alpha) TransX(a)
    RotZ(theta) TransZ(d), i.e. a URDF origin xyz = (a, -d sin alpha, d cos alpha), rpy = (alpha, 0, 0).
    Limits, torques and speeds: Franka's datasheet (the same values as the reference URDF). The hand
    (franka_description hand.xacro): -π/4 about z on the flange, TCP 0.1034 along the hand's z,
    fingers prismatic at 0.0584 along the hand's z, 0..0.04 m each (80 mm stroke)."""
    # (a, d, alpha in quarter turns) for joints 1..7 and the flange.
    dh = [
        ("0", "0.333", 0),
        ("0", "0", -1),
        ("0", "0.316", 1),
        ("0.0825", "0", 1),
        ("-0.0825", "0.384", -1),
        ("0", "0", 1),
        ("0.088", "0", 1),
        ("0", "0.107", 0),  # flange
    ]
    limits = [
        lim("-2.8973", "2.8973", "87.0", "2.175"),
        lim("-1.7628", "1.7628", "87.0", "2.175"),
        lim("-2.8973", "2.8973", "87.0", "2.175"),
        lim("-3.0718", "-0.0698", "87.0", "2.175"),
        lim("-2.8973", "2.8973", "12.0", "2.61"),
        lim("-0.0175", "3.7525", "12.0", "2.61"),
        lim("-2.8973", "2.8973", "12.0", "2.61"),
    ]
    sin_q = {0: 0, 1: 1, -1: -1}
    cos_q = {0: 1, 1: 0, -1: 0}
    out = []
    for i, (a, d, q) in enumerate(dh):
        a, d = Decimal(a), Decimal(d)
        xyz = (dec(a), dec(-d * sin_q[q]), dec(d * cos_q[q]))
        rpy = (ang(q * HALF_PI), "0", "0")
        if i < 7:
            out.append(joint(f"panda_joint{i + 1}", "revolute", f"panda_link{i}", f"panda_link{i + 1}",
                             xyz, rpy, ("0", "0", "1"), limits[i]))
        else:
            out.append(joint("panda_joint8", "fixed", "panda_link7", "panda_link8", xyz, rpy))
    z = "0"
    finger = lim("0.0", "0.04", "100", "0.2")
    out += [
        joint("panda_hand_joint", "fixed", "panda_link8", "panda_hand", (z, z, z), (z, z, ang(-math.pi / 4))),
        joint("panda_hand_tcp_joint", "fixed", "panda_hand", "panda_hand_tcp", (z, z, "0.1034"), (z, z, z)),
        joint("panda_finger_joint1", "prismatic", "panda_hand", "panda_leftfinger",
              (z, z, "0.0584"), (z, z, z), ("0", "1", "0"), finger),
        joint("panda_finger_joint2", "prismatic", "panda_hand", "panda_rightfinger",
              (z, z, "0.0584"), (z, z, z), ("0", "-1", "0"), finger, mimic="panda_finger_joint1"),
    ]
    return out


def so101_joints():
    """SO-101: the published kinematics is TheRobotStudio's URDF itself (github.com/TheRobotStudio/
    SO-ARM100, Simulation/SO101/so101_new_calib.urdf, an onshape-to-robot export; the "new calib"
    joint limits include its 5-degree calibration offset). Origins, axes and limits are copied
    verbatim (1.5708, 3.14159 and all), so FK agrees with the reference exactly."""
    z3 = ("0", "0", "1")
    return [
        joint("shoulder_pan", "revolute", "base_link", "shoulder_link",
              ("0.0388353", "-8.97657e-09", "0.0624"), ("3.14159", "4.18253e-17", "-3.14159"), z3,
              lim("-1.91986", "1.91986", "10", "10")),
        joint("shoulder_lift", "revolute", "shoulder_link", "upper_arm_link",
              ("-0.0303992", "-0.0182778", "-0.0542"), ("-1.5708", "-1.5708", "0"), z3,
              lim("-1.74533", "1.74533", "10", "10")),
        joint("elbow_flex", "revolute", "upper_arm_link", "lower_arm_link",
              ("-0.11257", "-0.028", "1.73763e-16"), ("-3.63608e-16", "8.74301e-16", "1.5708"), z3,
              lim("-1.69", "1.69", "10", "10")),
        joint("wrist_flex", "revolute", "lower_arm_link", "wrist_link",
              ("-0.1349", "0.0052", "3.62355e-17"), ("4.02456e-15", "8.67362e-16", "-1.5708"), z3,
              lim("-1.65806", "1.65806", "10", "10")),
        joint("wrist_roll", "revolute", "wrist_link", "gripper_link",
              ("5.55112e-17", "-0.0611", "0.0181"), ("1.5708", "0.0486795", "3.14159"), z3,
              lim("-2.74385", "2.84121", "10", "10")),
        joint("gripper_frame_joint", "fixed", "gripper_link", "gripper_frame_link",
              ("-0.0079", "-0.000218121", "-0.0981274"), ("0", "3.14159", "0")),
        joint("gripper", "revolute", "gripper_link", "moving_jaw_so101_v1_link",
              ("0.0202", "0.0188", "-0.0234"), ("1.5708", "-5.24284e-08", "-1.41553e-15"), z3,
              lim("-0.174533", "1.74533", "10", "10")),
    ]


ROBOTS = [
    dict(
        name="so101",
        ref="robots/so101/so101.urdf",
        out="robots/so101/so101.urdf",
        root="base_link",
        joints=so101_joints,
        tool="gripper_frame_link",
        material=("printed", "1.0 0.82 0.12 1.0"),
        header=(
            "SO-ARM101 (TheRobotStudio) for iknet-bench. Kinematics: joint origins, axes and limits copied\n"
            "     verbatim from TheRobotStudio's published URDF (github.com/TheRobotStudio/SO-ARM100,\n"
            "     Simulation/SO101/so101_new_calib.urdf, an Onshape export; the reference copy is\n"
            "     robots/so101/so101.urdf of the shared reference, from example-robot-data 6.0.0), so FK equals\n"
            "     the reference's. Inertials: copied from that URDF. Collision geometry: per link, the union of\n"
            "     two boxes enclosing every triangle of all of the link's reference STL parts, each placed by its own\n"
            "     collision origin (0.5 mm margin; the link cut by the plane normal to a link-frame axis, on a 0.1 mm\n"
            "     grid, that minimises the total volume; each box also encloses the mesh section by that plane).\n"
            "     Transmissions dropped. Written by scripts/write_robot_urdfs.py, which also checks containment\n"
            "     and FK against the reference."
        ),
    ),
    dict(
        name="ur5",
        ref="robots/ur5/ur5_robot.urdf",
        out="robots/ur5/ur5.urdf",
        root="world",
        joints=ur5_joints,
        tool="tool0",
        material=("grey", "0.7 0.7 0.7 1.0"),
        header=(
            "Universal Robots UR5 for iknet-bench. Kinematics: UR's published DH for the UR5 (d1 0.089159,\n"
            "     a2 -0.425, a3 -0.39225, d4 0.10915, d5 0.09465, d6 0.0823) with the ur_description offsets\n"
            "     (shoulder_offset 0.13585, elbow_offset -0.1197, wrist_1_length = d4 - elbow_offset -\n"
            "     shoulder_offset = 0.093), arranged as ros-industrial universal_robot (kinetic-devel)\n"
            "     ur_description's ur5_robot.urdf (same tree, names, frames and axes; pi/2 to 17 digits).\n"
            "     Limits, efforts and velocities: as that URDF. Inertials: copied from it (the shared reference's\n"
            "     robots/ur5/ur5_robot.urdf, from example-robot-data 6.0.0). Collision geometry: per link, the\n"
            "     union of two boxes enclosing every triangle of the reference collision STL (0.5 mm margin; the link\n"
            "     cut by the plane normal to a link-frame axis, on a 0.1 mm grid, that minimises the total volume;\n"
            "     each box also encloses the mesh section by that plane); ee_link's reference 1 cm collision cube (inside\n"
            "     wrist_3's mesh) is dropped. Dynamics, transmissions, gazebo tags dropped. Written by\n"
            "     scripts/write_robot_urdfs.py, which also checks containment and FK against the reference."
        ),
    ),
    dict(
        name="panda",
        ref="robots/panda/panda.urdf",
        out="robots/panda/panda.urdf",
        root="panda_link0",
        joints=panda_joints,
        tool="panda_hand_tcp",
        material=("white", "0.9 0.9 0.9 1.0"),
        header=(
            "Franka Emika Panda for iknet-bench. Kinematics: Franka's published (modified) DH (d1 0.333,\n"
            "     d3 0.316, a4 0.0825, a5 -0.0825, d5 0.384, a7 0.088, flange d 0.107; alphas +-pi/2 to 17\n"
            "     digits), the hand at -pi/4 about z on the flange, TCP 0.1034 along the hand's z, prismatic\n"
            "     fingers at 0.0584 (franka_description hand.xacro; the second finger mimics the first).\n"
            "     Limits, efforts, velocities: Franka's datasheet (= the reference URDF). Same tree, names, frames\n"
            "     and axes as franka_ros franka_description's panda.urdf (the shared reference's\n"
            "     robots/panda/panda.urdf, from example-robot-data 6.0.0); inertials copied from it. Collision\n"
            "     geometry: per link, the union of two boxes enclosing every triangle of the reference collision STL;\n"
            "     for the fingers, of finger.stl (placed as the reference visual) and the reference's four finger\n"
            "     collision boxes (0.5 mm margin; the link cut by the plane normal to a link-frame axis, on a 0.1 mm\n"
            "     grid, that minimises the total volume; each box also encloses the mesh section by that plane).\n"
            "     safety_controller and dynamics dropped. Written by scripts/write_robot_urdfs.py, which also\n"
            "     checks containment and FK against the reference."
        ),
        # Links whose reference collision is primitive boxes: boxed from their visual mesh and those
        # boxes (as closed meshes).
        visual_mesh_links={"panda_leftfinger", "panda_rightfinger"},
    ),
]


# ----------------------------------------------------------------------------------------------
# Rigid transforms: (R as 3 rows of 3, t as 3-tuple)
# ----------------------------------------------------------------------------------------------
def rpy_matrix(r, p, y):
    """URDF convention: R = Rz(y) Ry(p) Rx(r)."""
    cr, sr = math.cos(r), math.sin(r)
    cp, sp = math.cos(p), math.sin(p)
    cy, sy = math.cos(y), math.sin(y)
    return (
        (cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
        (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
        (-sp, cp * sr, cp * cr),
    )


def axis_angle(axis, q):
    x, y, z = axis
    n = math.sqrt(x * x + y * y + z * z)
    x, y, z = x / n, y / n, z / n
    c, s = math.cos(q), math.sin(q)
    C = 1 - c
    return (
        (c + x * x * C, x * y * C - z * s, x * z * C + y * s),
        (y * x * C + z * s, c + y * y * C, y * z * C - x * s),
        (z * x * C - y * s, z * y * C + x * s, c + z * z * C),
    )


def matmul(A, B):
    return tuple(tuple(A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j] for j in range(3))
                 for i in range(3))


def matvec(A, v):
    return (A[0][0] * v[0] + A[0][1] * v[1] + A[0][2] * v[2],
            A[1][0] * v[0] + A[1][1] * v[1] + A[1][2] * v[2],
            A[2][0] * v[0] + A[2][1] * v[1] + A[2][2] * v[2])


def compose(T1, T2):
    (R1, t1), (R2, t2) = T1, T2
    u = matvec(R1, t2)
    return matmul(R1, R2), (t1[0] + u[0], t1[1] + u[1], t1[2] + u[2])


IDENTITY = (((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)), (0.0, 0.0, 0.0))


def floats(text, default):
    return tuple(float(v) for v in text.split()) if text is not None else default


def origin_of(el):
    """The transform of an element's <origin> child (identity when absent)."""
    o = el.find("origin") if el is not None else None
    if o is None:
        return IDENTITY
    xyz = floats(o.get("xyz"), (0.0, 0.0, 0.0))
    rpy = floats(o.get("rpy"), (0.0, 0.0, 0.0))
    return rpy_matrix(*rpy), xyz


# ----------------------------------------------------------------------------------------------
# STL meshes
# ----------------------------------------------------------------------------------------------
_STL_CACHE = {}


def read_stl(path):
    """Binary STL -> list of triangles, each a 9-tuple of floats (v0, v1, v2)."""
    if path not in _STL_CACHE:
        with open(path, "rb") as f:
            data = f.read()
        n = struct.unpack_from("<I", data, 80)[0]
        if len(data) != 84 + 50 * n:
            sys.exit(f"{path}: not a binary STL ({len(data)} bytes for {n} triangles)")
        _STL_CACHE[path] = [rec[3:12] for rec in struct.iter_unpack("<12fH", data[84:])]
    return _STL_CACHE[path]


def signed_volume(tris, scale):
    s = 0.0
    for x0, y0, z0, x1, y1, z1, x2, y2, z2 in tris:
        s += x0 * (y1 * z2 - z1 * y2) - y0 * (x1 * z2 - z1 * x2) + z0 * (x1 * y2 - y1 * x2)
    return s / 6.0 * scale[0] * scale[1] * scale[2]


def box_triangles(size):
    """A box primitive as a closed 12-triangle mesh (9-tuples), centred at the origin."""
    hx, hy, hz = (v / 2 for v in size)
    c = [(x, y, z) for x in (-hx, hx) for y in (-hy, hy) for z in (-hz, hz)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    return [c[a] + c[b] + c[d] for f in faces for a, b, d in ((f[0], f[1], f[2]), (f[0], f[2], f[3]))]


def link_sources(ref_link, ref_dir, visual_mesh):
    """What a link's boxes must enclose: a list of meshes (label, transform, scale, triangles,
    counted). The reference collision meshes; for visual_mesh links (whose reference collision is
    primitive boxes) the visual mesh plus those boxes as closed meshes (counted=False: left out of
    the triangle count and mesh volume)."""
    sources = []
    elements = list(ref_link.findall("collision"))
    if visual_mesh:
        elements += list(ref_link.findall("visual"))
    for el in elements:
        g = el.find("geometry")
        T = origin_of(el)
        mesh, box = g.find("mesh"), g.find("box")
        if mesh is not None:
            fname = mesh.get("filename")
            scale = floats(mesh.get("scale"), (1.0, 1.0, 1.0))
            tris = read_stl(os.path.join(ref_dir, fname))
            sources.append((os.path.basename(fname), T, scale, tris, True))
        elif box is not None and visual_mesh and el.tag == "collision":
            sources.append(("box", T, (1.0, 1.0, 1.0), box_triangles(floats(box.get("size"), None)), False))
    return sources


def apply(T, v):
    R, t = T
    u = matvec(R, v)
    return (u[0] + t[0], u[1] + t[1], u[2] + t[2])


def link_cloud(sources):
    """The link's distinct vertices and distinct edges, scaled and transformed into the link frame."""
    points, edges = set(), set()
    for _, T, (sx, sy, sz), tris, _ in sources:
        raw = set()
        for tri in tris:
            raw.update((tri[0:3], tri[3:6], tri[6:9]))
        moved = {v: apply(T, (v[0] * sx, v[1] * sy, v[2] * sz)) for v in raw}
        points.update(moved.values())
        for tri in tris:
            a, b, c = moved[tri[0:3]], moved[tri[3:6]], moved[tri[6:9]]
            for e in ((a, b), (b, c), (c, a)):
                edges.add(e if e[0] <= e[1] else (e[1], e[0]))
    return sorted(points), sorted(edges)


# ----------------------------------------------------------------------------------------------
# Two boxes per link
# ----------------------------------------------------------------------------------------------
CUT_STEP = 10  # candidate cut planes every 10 units of 1e-5 m = 0.1 mm


def padded_volume(lo, hi):
    return ((hi[0] - lo[0] + 2 * MARGIN) * (hi[1] - lo[1] + 2 * MARGIN) * (hi[2] - lo[2] + 2 * MARGIN))


def merge(a, b):
    if b is None:
        return a
    return [min(a[0][k], b[0][k]) for k in range(3)], [max(a[1][k], b[1][k]) for k in range(3)]


def running_bounds(order):
    out = []
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    for p in order:
        for k in range(3):
            if p[k] < lo[k]:
                lo[k] = p[k]
            if p[k] > hi[k]:
                hi[k] = p[k]
        out.append((lo[:], hi[:]))
    return out


def best_split(points, edges):
    """(axis, cut, bounds_a, bounds_b): the plane normal to a link-frame axis, on a 0.1 mm grid, that
    cuts the link in two with the least total volume of the two margin-padded boxes. Each part's box
    encloses the vertices on its side AND the section of the surface by the plane (where the crossing
    edges meet it), so the two boxes cover every triangle, not only every vertex: a triangle's part
    on one side is the convex hull of its vertices there and its edges' crossing points."""
    best = None
    for axis in range(3):
        order = sorted(points, key=lambda p: (p[axis], p))
        cs = [p[axis] for p in order]
        pre = running_bounds(order)
        suf = running_bounds(order[::-1])[::-1]
        spans = sorted(((min(a[axis], b[axis]), max(a[axis], b[axis]), a, b) for a, b in edges),
                       key=lambda s: (s[0], s[1], s[2], s[3]))
        active, nxt = [], 0
        first = math.floor(cs[0] * UNIT / CUT_STEP) + 1
        last = math.ceil(cs[-1] * UNIT / CUT_STEP) - 1
        for j in range(first, last + 1):
            c = j * CUT_STEP / UNIT
            if not (cs[0] < c < cs[-1]):
                continue
            while nxt < len(spans) and spans[nxt][0] <= c:
                active.append(spans[nxt])
                nxt += 1
            active = [s for s in active if s[1] >= c]
            section = None
            if active:
                lo, hi = [math.inf] * 3, [-math.inf] * 3
                for _, _, a, b in active:
                    d = b[axis] - a[axis]
                    pts = (a, b) if d == 0 else ((lambda t: tuple(a[k] + t * (b[k] - a[k]) for k in range(3)))((c - a[axis]) / d),)
                    for p in pts:
                        for k in range(3):
                            if p[k] < lo[k]:
                                lo[k] = p[k]
                            if p[k] > hi[k]:
                                hi[k] = p[k]
                lo[axis] = min(lo[axis], c)
                hi[axis] = max(hi[axis], c)
                section = (lo, hi)
            box_a = merge(pre[bisect.bisect_right(cs, c) - 1], section)
            box_b = merge(suf[bisect.bisect_left(cs, c)], section)
            v = padded_volume(*box_a) + padded_volume(*box_b)
            if best is None or v < best[0]:
                best = (v, axis, j, box_a, box_b)
    if best is None:
        sys.exit("a link's vertex cloud cannot be cut in two")
    _, axis, j, box_a, box_b = best
    return axis, j * CUT_STEP, box_a, box_b


def outward_box(lo, hi):
    """Integer box (centre, size) in units of 1e-5 m enclosing [lo, hi] with the margin, rounded
    outward; the size is made even so the centre is a whole unit too."""
    centre, size = [], []
    for k in range(3):
        a = math.floor((lo[k] - MARGIN) * UNIT)
        b = math.ceil((hi[k] + MARGIN) * UNIT)
        if (b - a) % 2:
            b += 1
        centre.append((a + b) // 2)
        size.append(b - a)
    return centre, size


def fmt5(u):
    """An integer count of 1e-5 m written with 5 decimals, exactly."""
    sign = "-" if u < 0 else ""
    u = abs(u)
    return f"{sign}{u // UNIT}.{u % UNIT:05d}"


# ----------------------------------------------------------------------------------------------
# Writing
# ----------------------------------------------------------------------------------------------
def inertial_xml(ref_link):
    el = ref_link.find("inertial")
    if el is None:
        return []
    norm = lambda s, d: " ".join(s.split()) if s is not None else d
    o = el.find("origin")
    xyz = norm(o.get("xyz") if o is not None else None, "0 0 0")
    rpy = norm(o.get("rpy") if o is not None else None, "0 0 0")
    mass = el.find("mass").get("value")
    i = el.find("inertia")
    inertia = " ".join(f'{k}="{i.get(k)}"' for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))
    return [
        "    <inertial>",
        f'      <origin xyz="{xyz}" rpy="{rpy}"/>',
        f'      <mass value="{mass}"/>',
        f"      <inertia {inertia}/>",
        "    </inertial>",
    ]


def joint_xml(j):
    lines = [f'  <joint name="{j["name"]}" type="{j["type"]}">',
             f'    <parent link="{j["parent"]}"/>',
             f'    <child link="{j["child"]}"/>',
             f'    <origin xyz="{" ".join(j["xyz"])}" rpy="{" ".join(j["rpy"])}"/>']
    if j["axis"] is not None:
        lines.append(f'    <axis xyz="{" ".join(j["axis"])}"/>')
    if j["limit"] is not None:
        l = j["limit"]
        lines.append(f'    <limit effort="{l["effort"]}" velocity="{l["velocity"]}" '
                     f'lower="{l["lower"]}" upper="{l["upper"]}"/>')
    if j["mimic"] is not None:
        lines.append(f'    <mimic joint="{j["mimic"]}"/>')
    lines.append("  </joint>")
    return lines


def build(robot, ref_dir):
    """Returns (urdf text, per-link geometry used by the checks)."""
    ref_path = os.path.join(ref_dir, robot["ref"])
    ref_root = ET.parse(ref_path).getroot()
    ref_links = {l.get("name"): l for l in ref_root.findall("link")}
    joints = robot["joints"]()
    children = {}
    for j in joints:
        children.setdefault(j["parent"], []).append(j)
    mat = robot["material"][0]
    lines = ['<?xml version="1.0"?>', f"<!-- {robot['header']} -->", f'<robot name="{robot["name"]}">',
             f'  <material name="{mat}"><color rgba="{robot["material"][1]}"/></material>']
    geometry = {}

    def emit_link(name):
        ref_link = ref_links.get(name)
        if ref_link is None:
            sys.exit(f"{robot['name']}: link {name} is not in the reference URDF")
        sources = link_sources(ref_link, os.path.dirname(ref_path),
                               name in robot.get("visual_mesh_links", ()))
        body = []
        if sources:
            points, edges = link_cloud(sources)
            axis, cut, a, b = best_split(points, edges)
            boxes = [outward_box(*a), outward_box(*b)]
            geometry[name] = sources
            files = sorted({s[0] for s in sources if s[4]})
            parts = [f"{len(sources)} reference meshes" if len(sources) > 1 and not any(s[0] == "box" for s in sources)
                     else f"reference mesh{'es' if len(files) > 1 else ''}"]
            what = f"{parts[0]} {', '.join(files)}"
            n_box = sum(1 for s in sources if s[0] == "box")
            if n_box:
                what += f" and the {n_box} reference collision boxes"
            comment = f"  <!-- encloses {what}; cut along {'xyz'[axis]} at {fmt5(cut)} -->"
            for tag in ("visual", "collision"):
                for c, s in boxes:
                    geo = (f'<origin xyz="{" ".join(fmt5(u) for u in c)}" rpy="0 0 0"/>'
                           f'<geometry><box size="{" ".join(fmt5(u) for u in s)}"/></geometry>')
                    if tag == "visual":
                        body.append(f'    <visual>{geo}<material name="{mat}"/></visual>')
                    else:
                        body.append(f"    <collision>{geo}</collision>")
        else:
            comment = ""
        body += inertial_xml(ref_link)
        if body:
            lines.append(f'  <link name="{name}">{comment}')
            lines.extend(body)
            lines.append("  </link>")
        else:
            lines.append(f'  <link name="{name}"/>')
        for j in children.get(name, []):
            lines.extend(joint_xml(j))
            emit_link(j["child"])

    emit_link(robot["root"])
    lines.append("</robot>")
    return "\n".join(lines) + "\n", geometry


# ----------------------------------------------------------------------------------------------
# The OpenManipulator-X: its file is hand-written; only its boxes are rewritten here
# ----------------------------------------------------------------------------------------------
OMX = {"name": "omx", "out": "robots/open_manipulator_x/open_manipulator_x.urdf",
       "ref": "open_manipulator_x/open_manipulator_x.urdf"}
OMX_OLD_HEADER = ("two boxes enclosing every vertex of the reference STL mesh (0.5 mm margin, cut along the axis that\n"
                  "     minimises total volume); tests/robot_geometry.rs checks containment and reports volume ratios.")
OMX_NEW_HEADER = ("two boxes enclosing every triangle of the reference STL mesh (0.5 mm margin, cut along the axis that\n"
                  "     minimises total volume, each box also enclosing the mesh section by the cut), written by\n"
                  "     scripts/write_robot_urdfs.py; tests/robot_geometry.rs checks containment and reports volume ratios.")
BOX_LINE = re.compile(r'^(\s*<(visual|collision)><origin xyz=")([^"]*)(" rpy="0 0 0"/><geometry><box size=")([^"]*)("/>.*)$')


def rebox_omx(ref_dir):
    """Rewrites the boxes of the project's OpenManipulator-X URDF in place (every other byte kept)
    with the triangle-covering boxes of `build`, from the ROBOTIS collision meshes. Returns the
    per-link geometry for the checks."""
    ref_path = os.path.join(ref_dir, OMX["ref"])
    ref_links = {l.get("name"): l for l in ET.parse(ref_path).getroot().findall("link")}
    out = os.path.join(REPO, OMX["out"])
    with open(out, encoding="utf-8") as f:
        text = f.read()
    if OMX_OLD_HEADER in text:
        text = text.replace(OMX_OLD_HEADER, OMX_NEW_HEADER)
    elif OMX_NEW_HEADER not in text:
        sys.exit(f"{out}: header comment not recognised")
    geometry, lines, boxes, used = {}, [], None, {}
    for line in text.split("\n"):
        m = re.match(r'\s*<link name="([^"]+)">', line)
        if m:
            name = m.group(1)
            sources = link_sources(ref_links[name], os.path.dirname(ref_path), False) if name in ref_links else []
            boxes = None
            if sources:
                points, edges = link_cloud(sources)
                _, _, a, b = best_split(points, edges)
                boxes = [outward_box(*a), outward_box(*b)]
                geometry[name] = sources
                used = {"visual": 0, "collision": 0}
        b = BOX_LINE.match(line)
        if b and boxes is not None:
            k = used[b.group(2)]
            used[b.group(2)] += 1
            c, sz = boxes[k]
            line = (b.group(1) + " ".join(fmt5(u) for u in c) + b.group(4)
                    + " ".join(fmt5(u) for u in sz) + b.group(6))
        lines.append(line)
    with open(out, "w", encoding="utf-8", newline="\n") as f:
        f.write("\n".join(lines))
    return out, geometry


# ----------------------------------------------------------------------------------------------
# Checks
# ----------------------------------------------------------------------------------------------
class Urdf:
    """A URDF tree parsed from scratch for FK."""

    def __init__(self, path):
        root = ET.parse(path).getroot()
        self.links = [l.get("name") for l in root.findall("link")]
        self.joints = {}
        for j in root.findall("joint"):
            axis = j.find("axis")
            limit = j.find("limit")
            mimic = j.find("mimic")
            self.joints[j.get("name")] = dict(
                type=j.get("type"),
                parent=j.find("parent").get("link"),
                child=j.find("child").get("link"),
                origin=origin_of(j),
                axis=floats(axis.get("xyz") if axis is not None else None, (1.0, 0.0, 0.0)),
                lower=float(limit.get("lower", 0)) if limit is not None else None,
                upper=float(limit.get("upper", 0)) if limit is not None else None,
                effort=float(limit.get("effort")) if limit is not None else None,
                velocity=float(limit.get("velocity")) if limit is not None else None,
                mimic=(mimic.get("joint"), float(mimic.get("multiplier", 1)), float(mimic.get("offset", 0)))
                if mimic is not None else None,
            )
        child_links = {j["child"] for j in self.joints.values()}
        roots = [l for l in self.links if l not in child_links]
        if len(roots) != 1:
            raise ValueError(f"{path}: {len(roots)} root links")
        self.root = roots[0]
        self.order = []  # joints in tree order
        stack = [self.root]
        while stack:
            link = stack.pop()
            for name, j in self.joints.items():
                if j["parent"] == link:
                    self.order.append(name)
                    stack.append(j["child"])
        for name in self.joints:
            if self.joints[name]["type"] not in ("fixed", "revolute", "continuous", "prismatic"):
                raise ValueError(f"{path}: joint {name}: unsupported type")

    def actuated(self):
        return [n for n in self.order if self.joints[n]["type"] != "fixed" and self.joints[n]["mimic"] is None]

    def fk(self, q):
        """Link name -> transform in the root frame for joint values q (dict by joint name)."""
        frames = {self.root: IDENTITY}
        for name in self.order:
            j = self.joints[name]
            T = compose(frames[j["parent"]], j["origin"])
            if j["type"] != "fixed":
                if j["mimic"] is not None:
                    src, mult, off = j["mimic"]
                    v = mult * q[src] + off
                else:
                    v = q[name]
                if j["type"] == "prismatic":
                    a = j["axis"]
                    n = math.sqrt(a[0] ** 2 + a[1] ** 2 + a[2] ** 2)
                    T = compose(T, (IDENTITY[0], (a[0] / n * v, a[1] / n * v, a[2] / n * v)))
                else:
                    T = compose(T, (axis_angle(j["axis"], v), (0.0, 0.0, 0.0)))
            frames[j["child"]] = T
        return frames


def rotation_angle(Ra, Rb):
    """Angle of Ra^T Rb, accurate near zero (atan2 of the skew part against the trace)."""
    M = tuple(tuple(sum(Ra[k][i] * Rb[k][j] for k in range(3)) for j in range(3)) for i in range(3))
    sx, sy, sz = M[2][1] - M[1][2], M[0][2] - M[2][0], M[1][0] - M[0][1]
    return math.atan2(0.5 * math.sqrt(sx * sx + sy * sy + sz * sz), 0.5 * (M[0][0] + M[1][1] + M[2][2] - 1))


def check_structure(path):
    """Check 3: parses as XML; every joint's parent and child link exists; names unique; one root."""
    errors = []
    root = ET.parse(path).getroot()
    links = [l.get("name") for l in root.findall("link")]
    if len(set(links)) != len(links):
        errors.append("duplicate link names")
    names = [j.get("name") for j in root.findall("joint")]
    if len(set(names)) != len(names):
        errors.append("duplicate joint names")
    for j in root.findall("joint"):
        for tag in ("parent", "child"):
            l = j.find(tag).get("link")
            if l not in links:
                errors.append(f"joint {j.get('name')}: {tag} link {l} does not exist")
    children = [j.find("child").get("link") for j in root.findall("joint")]
    if len(set(children)) != len(children):
        errors.append("a link has two parent joints")
    if len([l for l in links if l not in children]) != 1:
        errors.append("not exactly one root link")
    return errors, len(links), len(names)


def clip(poly, axis, value, keep_below):
    """The part of a convex polygon (list of points) with coordinate axis <= value (or >= value)."""
    inside = (lambda p: p[axis] <= value) if keep_below else (lambda p: p[axis] >= value)
    out = []
    for i, p in enumerate(poly):
        q = poly[(i + 1) % len(poly)]
        if inside(p):
            out.append(p)
        if inside(p) != inside(q):
            t = (value - p[axis]) / (q[axis] - p[axis])
            out.append(tuple(value if k == axis else p[k] + t * (q[k] - p[k]) for k in range(3)))
    return out


def in_box(p, box, tol):
    lo, hi = box
    return (lo[0] + tol <= p[0] <= hi[0] - tol and lo[1] + tol <= p[1] <= hi[1] - tol
            and lo[2] + tol <= p[2] <= hi[2] - tol)


def triangle_covered(tri, a, b, eps=1e-12):
    """Exactly (up to eps): is the triangle inside the union of boxes a and b? The triangle minus a is
    the union of its parts outside each of a's six faces; each part is convex (a clipped triangle),
    so it lies in b iff its vertices do."""
    if all(in_box(p, a, -eps) for p in tri):
        return True
    for k in range(3):
        for value, below in ((a[0][k], True), (a[1][k], False)):
            part = clip(list(tri), k, value, below)
            if len(part) >= 3 and not all(in_box(p, b, -eps) for p in part):
                return False
    return True


def check_containment(path, geometry):
    """Check 1, on the boxes as written in the file: every vertex of every reference mesh, moved into
    the link frame, lies inside one of its link's boxes with the full 0.5 mm margin; and every
    triangle lies inside the union of the two boxes (so the surface, hence the solid, is enclosed,
    not only its vertices). Returns (errors, table rows)."""
    errors, rows = [], []
    root = ET.parse(path).getroot()
    for link in root.findall("link"):
        name = link.get("name")
        boxes = []
        for c in link.findall("collision"):
            o = c.find("origin")
            if o.get("rpy") not in ("0 0 0", None):
                errors.append(f"{name}: collision box not axis-aligned")
            ctr = floats(o.get("xyz"), None)
            size = floats(c.find("geometry/box").get("size"), None)
            boxes.append(([ctr[k] - size[k] / 2 for k in range(3)], [ctr[k] + size[k] / 2 for k in range(3)]))
        if name not in geometry:
            if boxes:
                errors.append(f"{name}: boxes but no reference mesh")
            continue
        if len(boxes) != 2:
            errors.append(f"{name}: {len(boxes)} collision boxes, expected 2")
            continue
        visuals = [(v.find("origin").get("xyz"), v.find("geometry/box").get("size")) for v in link.findall("visual")]
        collisions = [(c.find("origin").get("xyz"), c.find("geometry/box").get("size")) for c in link.findall("collision")]
        if visuals != collisions:
            errors.append(f"{name}: visual boxes differ from collision boxes")
        A, B = boxes
        tol = MARGIN - 1e-9
        outside = uncovered = triangles = 0
        mesh_volume = 0.0
        for _, T, (sx, sy, sz), tris, counted in geometry[name]:
            if counted:
                triangles += len(tris)
                mesh_volume += abs(signed_volume(tris, (sx, sy, sz)))
            for tri in tris:
                pts = tuple(apply(T, (tri[k] * sx, tri[k + 1] * sy, tri[k + 2] * sz)) for k in (0, 3, 6))
                for p in pts:
                    if not (in_box(p, A, tol) or in_box(p, B, tol)):
                        outside += 1
                if not triangle_covered(pts, A, B):
                    uncovered += 1
        if outside:
            errors.append(f"{name}: {outside} vertices outside its boxes (with the {MARGIN * 1e3} mm margin)")
        if uncovered:
            errors.append(f"{name}: {uncovered} triangles not inside the union of its boxes")
        vol = lambda bx: (bx[1][0] - bx[0][0]) * (bx[1][1] - bx[0][1]) * (bx[1][2] - bx[0][2])
        box_volume = vol(A) + vol(B)
        rows.append((name, triangles, mesh_volume, box_volume, mesh_volume / box_volume))
    return errors, rows


def check_fk(ours_path, ref_path, tool):
    """Check 2: same tree, names, types, axes and limits; FK agreement over random configurations."""
    errors = []
    ours, ref = Urdf(ours_path), Urdf(ref_path)
    if sorted(ours.links) != sorted(ref.links):
        errors.append(f"link sets differ: {sorted(set(ours.links) ^ set(ref.links))}")
    if sorted(ours.joints) != sorted(ref.joints):
        errors.append(f"joint sets differ: {sorted(set(ours.joints) ^ set(ref.joints))}")
        return errors, None
    for name, r in ref.joints.items():
        o = ours.joints[name]
        for key in ("type", "parent", "child", "mimic"):
            if o[key] != r[key]:
                errors.append(f"joint {name}: {key} {o[key]} != reference {r[key]}")
        if r["type"] != "fixed":
            if max(abs(a - b) for a, b in zip(o["axis"], r["axis"])) > 0:
                errors.append(f"joint {name}: axis {o['axis']} != reference {r['axis']}")
            for key in ("lower", "upper", "effort", "velocity"):
                if o[key] is None or abs(o[key] - r[key]) > 1e-12:
                    errors.append(f"joint {name}: limit {key} {o[key]} != reference {r[key]}")
    rng = random.Random(0)
    actuated = ref.actuated()
    dp = dr = 0.0
    dp_tool = dr_tool = 0.0
    for _ in range(FK_SAMPLES):
        q = {}
        for name in actuated:
            j = ref.joints[name]
            lo, hi = (-math.pi, math.pi) if j["type"] == "continuous" else (j["lower"], j["upper"])
            q[name] = rng.uniform(lo, hi)
        fo, fr = ours.fk(q), ref.fk(q)
        for link, (Rr, tr) in fr.items():
            Ro, to = fo[link]
            p = math.sqrt(sum((to[k] - tr[k]) ** 2 for k in range(3)))
            r = rotation_angle(Ro, Rr)
            dp, dr = max(dp, p), max(dr, r)
            if link == tool:
                dp_tool, dr_tool = max(dp_tool, p), max(dr_tool, r)
    if not (dp <= FK_TOL and dr <= FK_TOL):
        errors.append(f"FK differs: {dp:.3e} m, {dr:.3e} rad")
    return errors, (len(actuated), dp, dr, dp_tool, dr_tool)


def main():
    ref_dir = reference_dir()
    failures = []
    for robot in ROBOTS:
        text, geometry = build(robot, ref_dir)
        out = os.path.join(REPO, robot["out"])
        os.makedirs(os.path.dirname(out), exist_ok=True)
        with open(out, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        print(f"== {robot['name']}: wrote {robot['out']} ({len(text)} bytes)")

        errors, n_links, n_joints = check_structure(out)
        print(f"  structure: {n_links} links, {n_joints} joints, parses as XML, every parent/child link exists"
              if not errors else f"  structure: FAILED")
        failures += [f"{robot['name']}: {e}" for e in errors]

        errors, rows = check_containment(out, geometry)
        print(f"  {'link':<26} {'triangles':>9} {'mesh m^3':>10} {'boxes m^3':>10} {'ratio':>6}")
        for name, tris, mv, bv, ratio in rows:
            flag = "  (< 0.2: two boxes fill this link badly)" if ratio < 0.2 else ""
            print(f"  {name:<26} {tris:>9} {mv:>10.3e} {bv:>10.3e} {ratio:>6.3f}{flag}")
        print("  containment: every vertex inside one of its link's boxes with the 0.5 mm margin, every triangle inside their union"
              if not errors else "  containment: FAILED")
        failures += [f"{robot['name']}: {e}" for e in errors]

        errors, stats = check_fk(out, os.path.join(ref_dir, robot["ref"]), robot["tool"])
        if stats is not None:
            n, dp, dr, dpt, drt = stats
            print(f"  FK vs reference, {FK_SAMPLES} random configurations of {n} joints, every link: "
                  f"max {dp:.3e} m, {dr:.3e} rad ({robot['tool']}: {dpt:.3e} m, {drt:.3e} rad)")
        print("  FK/structure vs reference: OK" if not errors else "  FK/structure vs reference: FAILED")
        failures += [f"{robot['name']}: {e}" for e in errors]

    out, geometry = rebox_omx(ref_dir)
    print(f"== omx: rewrote the boxes of {OMX['out']}")
    errors, rows = check_containment(out, geometry)
    for name, tris, mv, bv, ratio in rows:
        print(f"  {name:<26} {tris:>9} {mv:>10.3e} {bv:>10.3e} {ratio:>6.3f}")
    print("  containment: every vertex inside one of its link's boxes with the 0.5 mm margin, every triangle inside their union"
          if not errors else "  containment: FAILED")
    failures += [f"omx: {e}" for e in errors]

    if failures:
        print("\nFAILED:")
        for f in failures:
            print(f"  {f}")
        sys.exit(1)
    print("\nall checks passed")


if __name__ == "__main__":
    main()

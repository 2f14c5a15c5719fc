#!/usr/bin/env python3
"""Generate robots/humanoid.urdf, our 18-DoF humanoid modelled on the MIT Humanoid.

Usage:  python3 robots/make_humanoid.py > robots/humanoid.urdf

Pure Python 3 standard library. Output is deterministic (byte-for-byte
reproducible). Mass totals are printed to stderr as a check.

Sources of the numbers (see robots/README.md):
  * joints, limits           : shared/spec/paper-system.md section 1.1
  * masses, CoMs, collisions : section 1.3
  * armature (I_rotor * N^2) : section 1.4
  * inertia tensors          : ours, from solid primitives (table PRIMITIVES)
All units SI (m, kg, rad, s, N*m).
"""

import sys

# --------------------------------------------------------------------------
# Formatting helpers
# --------------------------------------------------------------------------


def fmt(v):
    """Compact, round-trippable-enough float formatting ('%.10g'), no '-0'."""
    v = float(v)
    if v == 0.0:
        v = 0.0  # turns -0.0 into 0.0
    return "%.10g" % v


def vec(xs):
    return " ".join(fmt(x) for x in xs)


# --------------------------------------------------------------------------
# Link data (section 1.3). CoM given for the RIGHT side; the left side flips
# the sign of y. The table's '+-' means right takes the upper sign.
# --------------------------------------------------------------------------

BASE_MASS = 8.52
BASE_COM = (0.009896, 0.004771, 0.100522)

# link suffix: (mass [kg], CoM of right-side link in link frame [m])
SIDE_LINKS = {
    "hip_yaw":    (0.84563,  (-0.064842,   0.000036,  -0.06309)),
    "hip_abad":   (1.20868,  (0.067232,    0.013018,   0.0001831)),
    "upper_leg":  (2.64093,  (0.0132054,  -0.0269864, -0.096021)),
    "lower_leg":  (0.35435,  (0.00528,    -0.0014762, -0.13201)),
    "foot":       (0.280951, (0.022623,    0.0,       -0.012826)),
    "shoulder":   (0.788506, (0.009265,   -0.052623,  -0.0001249)),
    "shoulder_2": (0.80125,  (0.0006041,  -0.0001221, -0.082361)),
    "upper_arm":  (0.905588, (0.0001703,   0.016797,  -0.060)),
    "lower_arm":  (0.34839,  (-0.0059578, -0.000111,  -0.0426735)),
    "hand":       (0.01,     (0.0,         0.0,       -0.27)),
}

# --------------------------------------------------------------------------
# Inertia primitives. Each link's rotational inertia is that of a uniform
# solid primitive of the link's mass, centred at the link CoM, with its axes
# aligned with the link frame (=> products of inertia are zero, and the
# tensor is identical on both sides, so mirroring is trivial).
#   ("box", (sx, sy, sz))            full edge lengths along link x, y, z
#   ("cyl", axis, radius, length)    solid cylinder, axis in {"x","y","z"}
# --------------------------------------------------------------------------

PRIMITIVES = {
    # torso: the 0.15 x 0.3 x 0.35 collision box of section 1.3
    "base":       ("box", (0.15, 0.30, 0.35)),
    # hip-yaw link carries the hip-abad actuator (rotor axis ~ x):
    # motor-sized cylinder, d 0.09 m, 0.08 m long
    "hip_yaw":    ("cyl", "x", 0.045, 0.08),
    # hip-abad link carries the hip-pitch actuator (rotor axis y):
    # cylinder d 0.10 m, 0.08 m long
    "hip_abad":   ("cyl", "y", 0.05, 0.08),
    # thigh: cylinder along z over the hip-pitch -> knee length 0.267 m;
    # radius 0.045 (a bit fatter than the r 0.035 collision, as it houses
    # the knee actuator)
    "upper_leg":  ("cyl", "z", 0.045, 0.267),
    # shank: collision radius 0.035 over the knee -> ankle length 0.2785 m
    "lower_leg":  ("cyl", "z", 0.035, 0.2785),
    # foot: thin box, heel-toe span 0.15 m (x in [-0.045, 0.105]),
    # 0.05 m wide, 0.03 m tall
    "foot":       ("box", (0.15, 0.05, 0.03)),
    # shoulder (pitch -> abad link) carries the abad actuator (axis x):
    # cylinder d 0.09 m, 0.06 m long
    "shoulder":   ("cyl", "x", 0.045, 0.06),
    # shoulder_2 (abad -> yaw link): cylinder along z, r 0.04, over the
    # 0.1025 m abad -> yaw offset
    "shoulder_2": ("cyl", "z", 0.04, 0.1025),
    # upper arm: the r 0.05, 0.15 m long collision cylinder (axis z)
    "upper_arm":  ("cyl", "z", 0.05, 0.15),
    # forearm: collision radius 0.025 over the elbow -> hand length 0.27 m
    "lower_arm":  ("cyl", "z", 0.025, 0.27),
    # hand: the r 0.025, 0.015 m long collision disc, axis along y
    "hand":       ("cyl", "y", 0.025, 0.015),
}


def principal_inertia(mass, prim):
    """(Ixx, Iyy, Izz) about the centroid of a uniform solid primitive."""
    if prim[0] == "box":
        sx, sy, sz = prim[1]
        return (mass * (sy * sy + sz * sz) / 12.0,
                mass * (sx * sx + sz * sz) / 12.0,
                mass * (sx * sx + sy * sy) / 12.0)
    if prim[0] == "cyl":
        _, axis, r, length = prim
        i_axial = mass * r * r / 2.0
        i_perp = mass * (3.0 * r * r + length * length) / 12.0
        return tuple(i_axial if a == axis else i_perp for a in "xyz")
    raise ValueError(prim)


def check_inertia(name, ixyz):
    ixx, iyy, izz = ixyz
    # diagonal tensor: positive definite iff all moments > 0
    assert ixx > 0 and iyy > 0 and izz > 0, (name, ixyz)
    # triangle inequality (physical realisability)
    tol = 1e-15
    assert ixx + iyy >= izz - tol, (name, ixyz)
    assert iyy + izz >= ixx - tol, (name, ixyz)
    assert izz + ixx >= iyy - tol, (name, ixyz)


# --------------------------------------------------------------------------
# Collision geometry (section 1.3), in link frame; same on both sides
# (all y offsets are either 0 or explicitly "same sign both sides").
#   (("box", (sx,sy,sz)) | ("cyl", radius, length), xyz, rpy)
# --------------------------------------------------------------------------

COLLISIONS = {
    "base":      (("box", (0.15, 0.3, 0.35)), (0.023, 0.0, 0.08), (0.0, 0.0, 0.0)),
    "upper_leg": (("cyl", 0.035, 0.18), (0.0, 0.0, -0.16), (0.0, 0.0, 0.0)),
    "lower_leg": (("cyl", 0.035, 0.16), (0.0, 0.0, -0.15), (0.0, 0.0, 0.0)),
    "foot":      (("cyl", 0.01, 0.15), (0.03, 0.0, -0.03), (0.0, 1.57079, 0.0)),
    "upper_arm": (("cyl", 0.05, 0.15), (0.0, -0.01, -0.035), (0.0, 0.0, 0.0)),
    "lower_arm": (("cyl", 0.025, 0.15), (-0.01, 0.0, -0.15), (0.0, 0.0, 0.0)),
    "hand":      (("cyl", 0.025, 0.015), (0.0, 0.0, 0.0), (1.57079, 0.0, 0.0)),
}

# --------------------------------------------------------------------------
# Armature = I_rotor * N^2 (section 1.4), per joint group
# --------------------------------------------------------------------------

ARMATURE = {
    "hip_yaw": 0.00606276,         # 1.6841e-4 * 6^2
    "hip_abad": 0.00606276,        # 1.6841e-4 * 6^2
    "hip_pitch": 0.0199728,        # 5.548e-4  * 6^2
    "knee": 0.0798912,             # 5.548e-4  * 12^2
    "ankle": 0.02425104,           # 1.6841e-4 * 12^2
    "shoulder_pitch": 0.00606276,  # 1.6841e-4 * 6^2
    "shoulder_abad": 0.00606276,   # 1.6841e-4 * 6^2
    "shoulder_yaw": 0.00606276,    # 1.6841e-4 * 6^2
    "elbow": 0.01364121,           # 1.6841e-4 * 9^2
}

# --------------------------------------------------------------------------
# Joints (section 1.1), right side. Left side: y of origin flipped, same axes,
# rpy and limits, except shoulder_abad whose limit is mirrored.
#   (number, group, parent, child, axis, xyz, rpy, (lower, upper), vel, effort)
# --------------------------------------------------------------------------

AX = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1)}

LEG = [
    ("hip_yaw", "base", "hip_yaw", "z",
     (-0.00565, -0.082, -0.05735), (0.0, -0.174533, 0.0), (-1.0, 1.0), 48, 34),
    ("hip_abad", "hip_yaw", "hip_abad", "x",
     (-0.06435, 0.0, -0.07499), (0.0, 0.436332, 0.0), (-1.2, 1.2), 48, 34),
    ("hip_pitch", "hip_abad", "upper_leg", "y",
     (0.071, 0.0018375, 0.0), (0.0, -0.261799, 0.0), (-1.5, 1.5), 40, 72),
    ("knee", "upper_leg", "lower_leg", "y",
     (0.0, 0.0, -0.267), (0.0, 0.0, 0.0), (0.0, 2.2), 20, 144),
    ("ankle", "lower_leg", "foot", "y",
     (0.0, 0.0, -0.2785), (0.0, 0.0, 0.0), (-0.8, 0.8), 24, 68),
]

ARM = [
    ("shoulder_pitch", "base", "shoulder", "y",
     (0.01346, -0.17608, 0.24657), (0.0, 0.0, 0.0), (-3.14, 3.14), 50, 34),
    ("shoulder_abad", "shoulder", "shoulder_2", "x",
     (0.0, -0.0575, 0.0), (0.0, 0.0, 0.0), (-3.14, 0.1), 50, 34),
    ("shoulder_yaw", "shoulder_2", "upper_arm", "z",
     (0.0, 0.0, -0.1025), (0.0, 0.0, 0.0), (-3.14, 3.14), 50, 34),
    ("elbow", "upper_arm", "lower_arm", "y",
     (0.0, 0.0, -0.1455), (0.0, 0.0, 0.0), (-2.3, 1.7), 50, 55),
]

HAND_OFFSET = (0.0, 0.0, -0.27)       # lower_arm -> hand (fixed)
TOE_OFFSET = (0.105, 0.0, -0.04)      # foot -> toe contact frame (fixed)
HEEL_OFFSET = (-0.045, 0.0, -0.04)    # foot -> heel contact frame (fixed)

# (side, chain, first joint number)
CHAINS = [("right", "leg", 1), ("left", "leg", 6),
          ("right", "arm", 11), ("left", "arm", 15)]

# --------------------------------------------------------------------------
# Emission
# --------------------------------------------------------------------------

out = []
total_mass = [0.0]
arm_mass = [0.0]


def emit(s=""):
    out.append(s)


def mirror_y(xyz, side):
    return (xyz[0], -xyz[1], xyz[2]) if side == "left" else xyz


def geometry_xml(geom):
    if geom[0] == "box":
        return '<box size="%s"/>' % vec(geom[1])
    return '<cylinder radius="%s" length="%s"/>' % (fmt(geom[1]), fmt(geom[2]))


def link(name, kind, mass, com, is_arm=False):
    ixyz = principal_inertia(mass, PRIMITIVES[kind])
    check_inertia(name, ixyz)
    total_mass[0] += mass
    if is_arm:
        arm_mass[0] += mass
    emit('  <link name="%s">' % name)
    emit('    <inertial>')
    emit('      <origin xyz="%s" rpy="0 0 0"/>' % vec(com))
    emit('      <mass value="%s"/>' % fmt(mass))
    emit('      <inertia ixx="%s" ixy="0" ixz="0" iyy="%s" iyz="0" izz="%s"/>'
         % (fmt(ixyz[0]), fmt(ixyz[1]), fmt(ixyz[2])))
    emit('    </inertial>')
    if kind in COLLISIONS:
        geom, xyz, rpy = COLLISIONS[kind]
        emit('    <collision>')
        emit('      <origin xyz="%s" rpy="%s"/>' % (vec(xyz), vec(rpy)))
        emit('      <geometry>')
        emit('        %s' % geometry_xml(geom))
        emit('      </geometry>')
        emit('    </collision>')
    emit('  </link>')


def massless_link(name):
    emit('  <link name="%s"/>' % name)


def fixed_joint(name, parent, child, xyz):
    emit('  <joint name="%s" type="fixed">' % name)
    emit('    <parent link="%s"/>' % parent)
    emit('    <child link="%s"/>' % child)
    emit('    <origin xyz="%s" rpy="0 0 0"/>' % vec(xyz))
    emit('  </joint>')


def revolute_joint(name, parent, child, axis, xyz, rpy, lim, vel, eff, arm):
    emit('  <joint name="%s" type="revolute">' % name)
    emit('    <parent link="%s"/>' % parent)
    emit('    <child link="%s"/>' % child)
    emit('    <origin xyz="%s" rpy="%s"/>' % (vec(xyz), vec(rpy)))
    emit('    <axis xyz="%s"/>' % vec(AX[axis]))
    emit('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>'
         % (fmt(lim[0]), fmt(lim[1]), fmt(eff), fmt(vel)))
    emit('    <dynamics damping="0" friction="0" armature="%s"/>' % fmt(arm))
    emit('  </joint>')


def side_link(side, kind, is_arm):
    mass, com = SIDE_LINKS[kind]
    link("%s_%s" % (side, kind), kind, mass, mirror_y(com, side), is_arm)


def chain(side, which, first):
    joints = LEG if which == "leg" else ARM
    is_arm = which == "arm"
    emit('  <!-- ===== %s %s ===== -->' % (side, which))
    for i, (group, parent, child, axis, xyz, rpy, lim, vel, eff) in \
            enumerate(joints):
        num = first + i
        jname = "a%02d_%s_%s" % (num, side, group)
        pname = parent if parent == "base" else "%s_%s" % (side, parent)
        cname = "%s_%s" % (side, child)
        if side == "left" and group == "shoulder_abad":
            lim = (-lim[1], -lim[0])  # [-3.14, 0.1] -> [-0.1, 3.14]
        revolute_joint(jname, pname, cname, axis, mirror_y(xyz, side), rpy,
                       lim, vel, eff, ARMATURE[group])
        side_link(side, child, is_arm)
    if which == "leg":
        foot = "%s_foot" % side
        fixed_joint("%s_toe_joint" % side, foot, "%s_toe" % side, TOE_OFFSET)
        massless_link("%s_toe" % side)
        fixed_joint("%s_heel_joint" % side, foot, "%s_heel" % side,
                    HEEL_OFFSET)
        massless_link("%s_heel" % side)
    else:
        fixed_joint("%s_hand_joint" % side, "%s_lower_arm" % side,
                    "%s_hand" % side, HAND_OFFSET)
        side_link(side, "hand", True)


emit('<?xml version="1.0"?>')
emit('<!--')
emit('  humanoid.urdf - GENERATED by robots/make_humanoid.py; do not edit by')
emit('  hand (regenerate: python3 robots/make_humanoid.py > robots/humanoid.urdf).')
emit('  18-DoF humanoid modelled on the MIT Humanoid of the RA-L 2025 paper')
emit('  (kinematics, limits, masses, CoMs, collisions as in its')
emit('  humanoid_full_sf.urdf; inertia tensors are our own solid-primitive')
emit('  approximations, see robots/README.md).')
emit('  Units SI: m, kg, kg*m^2, rad, rad/s, N*m.')
emit('  <dynamics armature="..."/> is our extension (rotor inertia * gear^2),')
emit('  read by our loader; standard URDF parsers ignore it.')
emit('-->')
emit('<robot name="humanoid">')
link("base", "base", BASE_MASS, BASE_COM)
for side, which, first in CHAINS:
    chain(side, which, first)
emit('</robot>')

EXPECTED_TOTAL = 24.88855
EXPECTED_ARMS = 5.707468
sys.stderr.write("total mass = %.9g kg (expected %.9g)\n"
                 % (total_mass[0], EXPECTED_TOTAL))
sys.stderr.write("arm mass   = %.9g kg (expected %.9g)\n"
                 % (arm_mass[0], EXPECTED_ARMS))
assert abs(total_mass[0] - EXPECTED_TOTAL) < 1e-9, total_mass[0]
assert abs(arm_mass[0] - EXPECTED_ARMS) < 1e-9, arm_mass[0]

sys.stdout.write("\n".join(out) + "\n")

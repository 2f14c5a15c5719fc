"""The humanoid as a MuJoCo model, built from robots/humanoid.urdf so both simulators use the same robot.

MuJoCo's URDF importer reads the kinematics, masses and inertias; this module adds what the URDF import leaves
out: a free joint on the base (a `world` link with a floating joint), the armature from our `<dynamics armature>`
extension, the four foot contact points (toe/heel of docs/paper.md §1.3) as small spheres whose lowest point is the contact
point, a ground plane, and the options (dt 5 ms, elliptic friction cone). By default only the foot spheres collide
with the ground and the joints are unlimited (the model of the resting-height and slip checks).

`build(..., collision_shapes=True, joint_limits=True)` adds the rest of humanoid-sim's constraint model
(trainer/sim/src/collision.rs, physics_step.rs): the URDF collision shapes with the simulator's approximation (a
cylinder of radius r and length 2h becomes a capsule of radius r and half-length max(h − r, 0), i.e. the same overall
length; the hand discs become spheres of radius 0.025 m; the torso box is exact), colliding with each other on
different bodies except parent/child bodies (MuJoCo's default parent filter on the fused bodies, which are the
generated model's bodies) and with the ground, except the foot capsules, which touch the ground only through the
toe/heel spheres; and the URDF joint ranges as MuJoCo limits. Both use the stiff `STIFF_SOLREF` / `STIFF_SOLIMP`
(our limits and self-contacts are hard constraints; MuJoCo's are always soft).

Conventions differ from ours (see generated/src/lib.rs): MuJoCo's qpos has the quaternion (w, x, y, z) and its
free-joint qvel has the linear velocity in the world frame (angular in the body frame); ours is [v_lin (base
frame), ω (base frame)]. `to_mujoco_state` / the mapping helpers convert.
"""

import os
import tempfile
import xml.etree.ElementTree as ET

import mujoco
import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
URDF = os.path.join(ROOT, "robots", "humanoid.urdf")

JOINT_NAMES = [
    "a01_right_hip_yaw", "a02_right_hip_abad", "a03_right_hip_pitch", "a04_right_knee", "a05_right_ankle",
    "a06_left_hip_yaw", "a07_left_hip_abad", "a08_left_hip_pitch", "a09_left_knee", "a10_left_ankle",
    "a11_right_shoulder_pitch", "a12_right_shoulder_abad", "a13_right_shoulder_yaw", "a14_right_elbow",
    "a15_left_shoulder_pitch", "a16_left_shoulder_abad", "a17_left_shoulder_yaw", "a18_left_elbow",
]
# Contact points in the foot frames (docs/paper.md §1.3), in our order: right heel, right toe, left heel, left toe.
CONTACT_POINTS = [
    ("right_foot", (-0.045, 0.0, -0.04)),
    ("right_foot", (0.105, 0.0, -0.04)),
    ("left_foot", (-0.045, 0.0, -0.04)),
    ("left_foot", (0.105, 0.0, -0.04)),
]
SPHERE_RADIUS = 0.005
# Stiff MuJoCo constraints for the collision shapes and joint limits (build(collision_shapes/joint_limits=True)):
# time constant 10 ms = 2·dt (the smallest MuJoCo accepts: it raises smaller ones to 2·dt), critical damping, and
# impedance 0.99 at every depth (MuJoCo's default 0.9–0.95 lets a constraint give way 10 times as much under the
# same load). At rest a constraint then yields by r = (1 − d)/(d·k)·a0 with k = 1/(d·τ)² and a0 the unconstrained
# acceleration: 1 % of a0·τ², e.g. about 2 mrad for the elbow pressed by 30 N·m.
STIFF_SOLREF = (0.01, 1.0)
STIFF_SOLIMP = (0.99, 0.99, 0.001, 0.5, 2.0)
# Collision bits with collision_shapes=True: bit 0 = the ground, bit 1 = the robot's shapes. The floor (type 1,
# affinity 0) meets the toe/heel spheres (0, 1) and the non-foot shapes (2, 3); the foot capsules (2, 2) meet only
# other shapes; the spheres meet only the floor.
FOOT_BODIES = ("right_foot", "left_foot")


def _urdf_with_free_base():
    """The URDF text with a `world` link and a floating joint to `base`, plus the armature per joint."""
    tree = ET.parse(URDF)
    robot = tree.getroot()
    armature = {}
    for joint in robot.findall("joint"):
        dynamics = joint.find("dynamics")
        if dynamics is not None and "armature" in dynamics.attrib:
            armature[joint.attrib["name"]] = float(dynamics.attrib["armature"])
            del dynamics.attrib["armature"]
    world = ET.Element("link", {"name": "world"})
    root_joint = ET.Element("joint", {"name": "root", "type": "floating"})
    ET.SubElement(root_joint, "parent", {"link": "world"})
    ET.SubElement(root_joint, "child", {"link": "base"})
    robot.insert(0, root_joint)
    robot.insert(0, world)
    # Keep fixed-joint children (hands, toe/heel frames) fused into their parents, as the generated model does.
    mujoco_ext = ET.Element("mujoco")
    ET.SubElement(mujoco_ext, "compiler", {"fusestatic": "true", "discardvisual": "true", "balanceinertia": "false"})
    robot.insert(0, mujoco_ext)
    return ET.tostring(robot, encoding="unicode"), armature


def build(timestep=0.005, actuators=None, contacts=True, collision_shapes=False, joint_limits=False,
          solref=STIFF_SOLREF, solimp=STIFF_SOLIMP):
    """Compiles the model. `actuators`: None, or (kp, kd, effort) arrays of 18 in our joint order to add position
    servos (MuJoCo's `position` actuators, force-limited). `collision_shapes` (needs `contacts`): the URDF collision
    shapes as capsules/spheres/box for self-contact and body–ground contact; `joint_limits`: the URDF joint ranges as
    limits; both with `solref`/`solimp`. Returns (model, info) where info holds the index maps and `shape_geoms`
    (geom ids of the collision shapes)."""
    if collision_shapes and not contacts:
        raise ValueError("collision_shapes needs contacts (the ground)")
    text, armature = _urdf_with_free_base()
    with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as f:
        f.write(text)
        path = f.name
    try:
        spec = mujoco.MjSpec.from_file(path)
    finally:
        os.unlink(path)
    spec.option.timestep = timestep
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    urdf_geoms = list(spec.geoms)
    for geom in spec.geoms:
        geom.contype = 0
        geom.conaffinity = 0
    for joint in spec.joints:
        if joint.name in armature:
            joint.armature = armature[joint.name]
        joint.limited = mujoco.mjtLimited.mjLIMITED_FALSE
        if joint_limits and joint.name in JOINT_NAMES:
            joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE  # range: the URDF's, from the importer
            joint.solref_limit = list(solref)
            joint.solimp_limit = list(solimp)
    if contacts:
        floor = spec.worldbody.add_geom()
        floor.name = "floor"
        floor.type = mujoco.mjtGeom.mjGEOM_PLANE
        floor.size = [0, 0, 1]
        floor.contype = 1
        floor.conaffinity = 1
        floor.condim = 3
        for k, (body_name, p) in enumerate(CONTACT_POINTS):
            body = spec.body(body_name)
            sphere = body.add_geom()
            sphere.name = f"contact_{k}"
            sphere.type = mujoco.mjtGeom.mjGEOM_SPHERE
            sphere.size = [SPHERE_RADIUS, 0, 0]
            sphere.pos = [p[0], p[1], p[2] + SPHERE_RADIUS]
            sphere.contype = 1
            sphere.conaffinity = 1
            sphere.condim = 3
            sphere.mass = 0
            sphere.density = 0
            site = body.add_site()
            site.name = f"contact_point_{k}"
            site.pos = list(p)
            if collision_shapes:
                sphere.contype = 0
    shape_names = []
    if collision_shapes:
        floor.conaffinity = 0
        for k, geom in enumerate(urdf_geoms):
            body_name = geom.parent.name
            geom.name = f"shape_{k}_{body_name}"
            shape_names.append(geom.name)
            if geom.type == mujoco.mjtGeom.mjGEOM_CYLINDER:
                radius, half = geom.size[0], geom.size[1]
                if half > radius:
                    geom.type = mujoco.mjtGeom.mjGEOM_CAPSULE
                    geom.size = [radius, half - radius, 0.0]
                else:
                    geom.type = mujoco.mjtGeom.mjGEOM_SPHERE
                    geom.size = [radius, 0.0, 0.0]
            elif geom.type != mujoco.mjtGeom.mjGEOM_BOX:
                raise RuntimeError(f"collision shape of {body_name}: unexpected geom type {geom.type}")
            geom.contype = 2
            geom.conaffinity = 2 if body_name in FOOT_BODIES else 3
            geom.condim = 3
            geom.solref = list(solref)
            geom.solimp = list(solimp)
            # The URDF collision geoms carry no mass (the inertias come from <inertial>).
            geom.mass = 0
            geom.density = 0
    if actuators is not None:
        kp, kd, effort = actuators
        for k, name in enumerate(JOINT_NAMES):
            act = spec.add_actuator()
            act.name = f"servo_{name}"
            act.target = name
            act.trntype = mujoco.mjtTrn.mjTRN_JOINT
            act.set_to_position(kp=float(kp[k]), kv=float(kd[k]))
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.forcerange = [-float(effort[k]), float(effort[k])]
    model = spec.compile()
    info = {
        "joint_qpos": np.array([model.joint(n).qposadr[0] for n in JOINT_NAMES]),
        "joint_dof": np.array([model.joint(n).dofadr[0] for n in JOINT_NAMES]),
        "base_body": model.body("base").id,
        "contact_sites": [model.site(f"contact_point_{k}").id for k in range(4)] if contacts else [],
        "shape_geoms": [model.geom(n).id for n in shape_names],
    }
    if model.joint("root").type != mujoco.mjtJoint.mjJNT_FREE or model.joint("root").dofadr[0] != 0:
        raise RuntimeError("the base did not become a free joint at dof 0")
    return model, info


def rotation(quat_xyzw):
    """Rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = quat_xyzw
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def velocity_map(q, info, nv):
    """T with v_mujoco = T·v_ours (rows in MuJoCo's dof order, columns in ours): blockdiag(R, I, I) plus the
    joint permutation."""
    T = np.zeros((nv, 24))
    T[0:3, 0:3] = rotation(q[3:7])
    T[3:6, 3:6] = np.eye(3)
    for k, dof in enumerate(info["joint_dof"]):
        T[dof, 6 + k] = 1.0
    return T


def to_mujoco_state(q, v, info, model):
    """(qpos, qvel) in MuJoCo's conventions for our (q, v)."""
    qpos = np.zeros(model.nq)
    qpos[0:3] = q[0:3]
    qpos[3:7] = [q[6], q[3], q[4], q[5]]
    for k, adr in enumerate(info["joint_qpos"]):
        qpos[adr] = q[7 + k]
    qvel = velocity_map(q, info, model.nv) @ v
    return qpos, qvel


def from_mujoco_state(qpos, qvel, info):
    """Our (q, v) for MuJoCo's (qpos, qvel)."""
    q = np.zeros(25)
    q[0:3] = qpos[0:3]
    q[3:7] = [qpos[4], qpos[5], qpos[6], qpos[3]]
    q[7:] = qpos[info["joint_qpos"]]
    R = rotation(q[3:7])
    v = np.zeros(24)
    v[0:3] = R.T @ qvel[0:3]
    v[3:6] = qvel[3:6]
    v[6:] = qvel[info["joint_dof"]]
    return q, v

#!/usr/bin/env python3
"""Cross-check our Rust rigid-body reference implementation against Pinocchio.

Run from the repository root:

    .venv/bin/python tests/pinocchio/crosscheck.py                 # everything
    .venv/bin/python tests/pinocchio/crosscheck.py --robots solo12,double_pendulum
    .venv/bin/python tests/pinocchio/crosscheck.py --pinocchio-only # no cargo

What is compared
----------------
For every robot (each one gets a free-flyer root on both sides) we draw
random states (q, v, a, tau), hand them to `cargo xtask eval` in one JSON
file, and compute the same quantities with Pinocchio:

    quantity                       ours (JSON key)                 Pinocchio
    A_G   centroidal map           centroidal_map                  ccrba -> data.Ag
    dA_G  its time derivative      centroidal_map_time_variation   dccrba -> data.dAg
    h_G   centroidal momentum      centroidal_momentum             computeCentroidalMomentum
    com   centre of mass           center_of_mass                  centerOfMass
    M     joint-space inertia      mass_matrix                     crba (upper triangle, symmetrised)
    rnea  inverse dynamics         rnea                            rnea
    aba   forward dynamics         aba                             aba

plus, once per robot, the model itself (`cargo xtask model`): joint names and
order, joint kinds, q/v indices, limits, frames, total mass.

Error metric
------------
For one quantity and one state, with X_ours and X_pin flattened to vectors,

    err = max_i |X_ours_i - X_pin_i| / max( max_i |X_pin_i|, 1e-300 )

i.e. the infinity-norm error relative to the infinity norm of Pinocchio's
value (norm-wise, not element-wise: small entries of a big matrix are judged
against the matrix's scale).  A value that is not finite, or has the wrong
shape, counts as err = inf.  The table reports, per robot and armature case,
the worst err over all states, and the script exits with status 1 if any
entry exceeds the threshold (--threshold, default 1e-12), or if anything
else goes wrong (model mismatch, eval failure, missing robot).

Conventions (ours = Pinocchio's except for continuous joints)
-------------------------------------------------------------
q = [base position (3, world), base quaternion (x, y, z, w), joints],
v = [base linear velocity (base frame), base angular velocity (base frame),
joint rates], nv = 6 + n, gravity (0, 0, -9.81), h_G = [linear; angular]
about the CoM with world-aligned axes.  A URDF `continuous` joint is ONE
angle theta in our q, but two numbers (cos theta, sin theta) in Pinocchio's
q (JointModelRevoluteUnbounded*: nq = 2, nv = 1); `to_pin_q` converts.

Armature
--------
Ours: armature adds to the diagonal of M (joint dofs only), armature * a to
RNEA, and to the articulated inertia in ABA; A_G, dA_G, h_G are unaffected.
Pinocchio's URDF parser ignores our `<dynamics armature="...">` extension, so
`model.armature` is set by hand.  Pinocchio 4.1 already includes
`model.armature` in crba, rnea and aba (`probe_pinocchio_armature` checks this
at start-up and compensates, loudly, if a different Pinocchio does not).
Cases run per robot:
    on      armature from the URDF (as reported by `cargo xtask model`,
            cross-checked against our own XML read of the URDF)
    off     zero armature (only when the URDF carries a non-zero one,
            otherwise it would repeat `on`)
    values  a random positive armature given on both sides
            (`cargo xtask eval --armature-values a1,a2,...`, one value per
            joint dof in our joint order)
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import math
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

REPO = Path(__file__).resolve().parents[2]
GRAVITY = np.array([0.0, 0.0, -9.81])

# --------------------------------------------------------------------------
# Robots
# --------------------------------------------------------------------------


def erd_path(rel: str) -> Path:
    """Path of a URDF shipped by the `example-robot-data` wheel (which has no
    Python loaders since 4.4; the files live in its cmeel prefix)."""
    dist = importlib.metadata.distribution("example-robot-data")
    root = Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data/robots")))
    return root / rel


# name -> (function returning the URDF path, one-line description).
# Only URDFs our loader accepts: it refuses inertias violating the triangle
# inequality (pr2, anymal, go1, hyq, b1 carry such dummy links) and a movable
# joint whose subtree is massless. A link with mass 0 and a zero inertia tensor
# is accepted as a massless frame link (panda, talos, ur5 use that idiom).
ROBOTS = {
    "humanoid": (lambda: REPO / "robots" / "humanoid.urdf",
                 "our humanoid: 18 revolute, carries armature"),
    "solo12": (lambda: erd_path("solo_description/robots/solo12.urdf"),
               "quadruped: 12 revolute"),
    "baxter": (lambda: erd_path("baxter_description/urdf/baxter.urdf"),
               "two arms: 15 revolute + 4 prismatic (2 <mimic>), 38 fixed joints"),
    "g1": (lambda: erd_path("g1_description/urdf/g1_29dof_rev_1_0.urdf"),
           "humanoid: 29 revolute, 10 fixed joints"),
    "double_pendulum": (
        lambda: erd_path("double_pendulum_description/urdf/double_pendulum_continuous.urdf"),
        "2 continuous joints (the only ones in example-robot-data our loader accepts)"),
    "panda": (lambda: erd_path("panda_description/urdf/panda.urdf"),
              "arm: 7 revolute + 2 prismatic fingers, massless frame links (mass 0)"),
    "talos": (lambda: erd_path("talos_data/robots/talos_reduced.urdf"),
              "humanoid: 32 revolute, many fixed joints, fixed joints with zero axes"),
    "ur5": (lambda: erd_path("ur_description/urdf/ur5_robot.urdf"), "arm: 6 revolute"),
    "alexander": (lambda: erd_path("alexander_description/urdf/alexander_v1.lowerBodyOnly.urdf"),
                  "humanoid (Boardwalk Robotics' Alexander, lower body): 13 revolute, full inertia tensors"),
    # Not in the default set, selectable with --robots:
    "human": (lambda: erd_path("human_description/robots/human.urdf"),
              "human model: 36 revolute, 13 of them with unaligned axes"),
    "finger_edu": (lambda: erd_path("finger_edu_description/robots/finger_edu.urdf"),
                   "3 revolute, one unaligned axis"),
    "g1_hands": (lambda: erd_path("g1_description/urdf/g1_29dof_with_hand_rev_1_0.urdf"),
                 "g1 with hands: 43 revolute, light fingers"),
    "z1": (lambda: erd_path("z1_description/urdf/z1.urdf"), "arm: 7 revolute"),
}
DEFAULT_ROBOTS = ["humanoid", "solo12", "baxter", "g1", "double_pendulum", "panda", "talos", "ur5", "alexander"]

# (JSON key of `cargo xtask eval`, short column header)
QUANTITIES = [
    ("centroidal_map", "A_G"),
    ("centroidal_map_time_variation", "dA_G"),
    ("centroidal_momentum", "h_G"),
    ("center_of_mass", "com"),
    ("mass_matrix", "M"),
    ("rnea", "rnea"),
    ("aba", "aba"),
]


class CheckError(Exception):
    """Something other than a numerical mismatch went wrong for a robot."""


# --------------------------------------------------------------------------
# Our side: `cargo xtask ...`
# --------------------------------------------------------------------------


def xtask(*args: str):
    """Run `cargo xtask ARGS` from the repo root and parse its JSON stdout."""
    cmd = ["cargo", "xtask", *args]
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
    if proc.returncode != 0:
        # The tail of stderr: cargo replays compiler warnings before our error.
        tail = "\n".join(proc.stderr.strip().splitlines()[-15:])
        raise CheckError(f"`{' '.join(cmd)}` failed (exit {proc.returncode}):\n{tail}")
    try:
        return json.loads(proc.stdout)
    except json.JSONDecodeError as e:
        raise CheckError(f"`{' '.join(cmd)}` did not print JSON ({e}); "
                         f"stdout starts with {proc.stdout[:200]!r}") from e


# --------------------------------------------------------------------------
# Pinocchio side
# --------------------------------------------------------------------------


def load_pin_model(urdf: Path) -> pin.Model:
    # mimic=False (the default): <mimic> tags are ignored, mimic joints are
    # ordinary independent joints.  Links without <inertial> are massless.
    model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    model.gravity = pin.Motion(GRAVITY, np.zeros(3))
    return model


def pin_kind(jmodel) -> str:
    """Our joint kind for a Pinocchio joint model."""
    name = jmodel.shortname()
    if jmodel.nq == 2 and jmodel.nv == 1:  # JointModelRevoluteUnbounded*
        return "continuous"
    if jmodel.nq == 1 and name.startswith("JointModelP"):  # PX/PY/PZ/PrismaticUnaligned
        return "prismatic"
    if jmodel.nq == 1 and name.startswith("JointModelR"):  # RX/RY/RZ/RevoluteUnaligned
        return "revolute"
    raise CheckError(f"unsupported Pinocchio joint {name}")


def to_pin_q(model: pin.Model, q: np.ndarray) -> np.ndarray:
    """Our q -> Pinocchio's q.  Identical except that each continuous joint's
    single angle theta becomes (cos theta, sin theta)."""
    qp = np.empty(model.nq)
    qp[:7] = q[:7]  # free flyer: position, quaternion (x, y, z, w)
    k = 7           # read position in our q (our joints are 1 coordinate each)
    for j in range(2, model.njoints):
        jm = model.joints[j]
        if jm.nq == 2 and jm.nv == 1:
            qp[jm.idx_q], qp[jm.idx_q + 1] = math.cos(q[k]), math.sin(q[k])
        else:
            qp[jm.idx_q] = q[k]
        k += 1
    assert k == len(q)
    return qp


def set_armature(model: pin.Model, joint_armature: np.ndarray) -> None:
    """model.armature has one entry per dof; the 6 base dofs get zero."""
    model.armature = np.concatenate([np.zeros(6), joint_armature])


def symmetric_crba(model, data, q) -> np.ndarray:
    M = pin.crba(model, data, q)  # fills the upper triangle only
    return np.triu(M) + np.triu(M, 1).T


@dataclass
class PinArmature:
    """Whether this Pinocchio includes model.armature in crba / rnea / aba."""
    crba: bool = True
    rnea: bool = True
    aba: bool = True


def probe_pinocchio_armature() -> PinArmature:
    """Find out, on a small robot, whether Pinocchio's crba, rnea and aba
    include model.armature (our convention: M += diag(armature), tau +=
    armature * a, ABA consistent with that M).  Pinocchio 4.1 includes it in
    all three; anything else is reported and compensated for in `reference`."""
    # (Loaded with Pinocchio only: any small robot with a continuous joint does.)
    model = load_pin_model(erd_path("kinova_description/robots/kinova.urdf"))
    rng = np.random.default_rng(0)
    q = pin.neutral(model)
    q[7:] += 0.3  # off the neutral pose (continuous coords become non-unit:
    q = pin.normalize(model, q)  # normalise them back)
    v, a = rng.standard_normal(model.nv), rng.standard_normal(model.nv)
    arm = np.concatenate([np.zeros(6), rng.uniform(0.5, 1.0, model.nv - 6)])

    def run(armature):
        model.armature = armature
        d = model.createData()
        return symmetric_crba(model, d, q), pin.rnea(model, d, q, v, a).copy()

    M0, tau0 = run(np.zeros(model.nv))
    M1, tau1 = run(arm)
    found = PinArmature()
    found.crba = np.allclose(M1 - M0, np.diag(arm), rtol=0, atol=1e-10)
    found.rnea = np.allclose(tau1 - tau0, arm * a, rtol=0, atol=1e-10)
    # With armature, ABA must invert tau = (M0 + diag(arm)) a + nle:
    nle = tau0 - M0 @ a
    model.armature = arm
    ddq = pin.aba(model, model.createData(), q, v, (M0 + np.diag(arm)) @ a + nle)
    found.aba = np.allclose(ddq, a, rtol=0, atol=1e-8)
    model.armature = np.zeros(model.nv)
    return found


def reference(model: pin.Model, parm: PinArmature, q, v, a, tau) -> dict:
    """All compared quantities from Pinocchio for one state (Pinocchio's q).
    model.armature must already hold the armature of the case."""
    d = model.createData()  # fresh Data per state: no stale intermediate values
    out = {}
    pin.ccrba(model, d, q, v)
    out["centroidal_map"] = d.Ag.copy()
    # dccrba computes the true d/dt A_G from scratch.  (Not
    # computeCentroidalMapTimeVariation: on a fresh Data it is wrong.)
    pin.dccrba(model, d, q, v)
    out["centroidal_map_time_variation"] = d.dAg.copy()
    h = pin.computeCentroidalMomentum(model, d, q, v)  # about the CoM
    out["centroidal_momentum"] = np.concatenate([h.linear, h.angular])
    out["center_of_mass"] = pin.centerOfMass(model, d, q).copy()
    M = symmetric_crba(model, d, q)
    arm = model.armature.copy()
    if not parm.crba:  # not the case in Pinocchio 4.1
        M += np.diag(arm)
    out["mass_matrix"] = M
    tau_id = pin.rnea(model, d, q, v, a).copy()
    if not parm.rnea:  # not the case in Pinocchio 4.1: add armature * a ourselves
        tau_id += arm * a
    out["rnea"] = tau_id
    if parm.aba:  # Pinocchio 4.1
        out["aba"] = pin.aba(model, d, q, v, tau).copy()
    else:  # fall back to a dense solve with the armature-augmented M
        nle = pin.nonLinearEffects(model, d, q, v)
        out["aba"] = np.linalg.solve(M, tau - nle)
    return out


# --------------------------------------------------------------------------
# Model check (`cargo xtask model` vs Pinocchio)
# --------------------------------------------------------------------------


def urdf_armature(urdf: Path) -> dict[str, float]:
    """Our URDF extension <dynamics armature="..."> read straight from the XML
    (an independent check of what `cargo xtask model` reports)."""
    out = {}
    for joint in ET.parse(urdf).getroot().findall("joint"):  # not <transmission>'s
        dyn = joint.find("dynamics")
        if dyn is not None and "armature" in dyn.attrib:
            out[joint.attrib["name"]] = float(dyn.attrib["armature"])
    return out


def pin_limit(x: float) -> float | None:
    """Pinocchio stores 'no limit' as +-max double."""
    return None if not np.isfinite(x) or abs(x) >= 1e300 else float(x)


def check_model(ours: dict, model: pin.Model, urdf: Path) -> list[str]:
    """Compare `cargo xtask model` with Pinocchio.  Raises CheckError if the
    joint names/order differ (nothing else can be compared then); returns a
    list of other problems (each one fails the robot)."""
    joints = ours["joints"]
    our_names = [j["name"] for j in joints]
    pin_names = list(model.names)[2:]  # 0: universe, 1: root_joint (free flyer)
    if our_names != pin_names:
        n = max(len(our_names), len(pin_names))
        pad = lambda names: names + ["<none>"] * (n - len(names))
        lines = [f"  {i:3d}  ours {o:<40} pinocchio {p}"
                 for i, (o, p) in enumerate(zip(pad(our_names), pad(pin_names))) if o != p]
        raise CheckError("JOINT ORDER MISMATCH: our joints[*].name != Pinocchio's "
                         "model.names[2:] (expected depth-first, siblings by joint name)\n"
                         + "\n".join(lines))

    problems = []
    n_cont = sum(pin_kind(model.joints[j]) == "continuous" for j in range(2, model.njoints))
    if ours["nq"] != model.nq - n_cont:
        problems.append(f"nq = {ours['nq']}, expected {model.nq - n_cont} "
                        f"(Pinocchio nq {model.nq} minus {n_cont} continuous joints)")
    if ours["nv"] != model.nv:
        problems.append(f"nv = {ours['nv']}, expected {model.nv}")

    xml_arm = urdf_armature(urdf)
    for k, (jo, j) in enumerate(zip(joints, range(2, model.njoints))):
        jm, name = model.joints[j], jo["name"]
        kind = pin_kind(jm)
        if jo["kind"] != kind:
            problems.append(f"{name}: kind {jo['kind']!r}, Pinocchio says {kind!r}")
        # Indices into the full q / v (base included), like Pinocchio's.
        if jo["idx_q"] != 7 + k:
            problems.append(f"{name}: idx_q = {jo['idx_q']}, expected {7 + k}")
        if jo["idx_v"] != jm.idx_v:
            problems.append(f"{name}: idx_v = {jo['idx_v']}, expected {jm.idx_v}")
        if jo["armature"] != xml_arm.get(name, 0.0):
            problems.append(f"{name}: armature = {jo['armature']}, URDF says "
                            f"{xml_arm.get(name, 0.0)}")
        expected = {
            "velocity": pin_limit(model.velocityLimit[jm.idx_v]),
            "effort": pin_limit(model.effortLimit[jm.idx_v]),
        }
        if kind != "continuous":  # Pinocchio's limits on (cos, sin) mean nothing here
            expected["lower"] = pin_limit(model.lowerPositionLimit[jm.idx_q])
            expected["upper"] = pin_limit(model.upperPositionLimit[jm.idx_q])
        for key, want in expected.items():
            got = jo[key]
            if (got is None) != (want is None) or (
                    want is not None and abs(got - want) > 1e-12 * max(1.0, abs(want))):
                problems.append(f"{name}: {key} = {got}, Pinocchio says {want}")

    # Our frames are the URDF links: each must be a BODY frame in Pinocchio
    # and ride on the same joint as the (moving) body we attach it to.  If we
    # also report a "translation" (not in the contract: the frame's origin in
    # its body's frame), it must equal Pinocchio's frame placement relative
    # to that joint (a moving body's frame is its joint's frame).
    BODY = pin.FrameType.BODY
    for f in ours["frames"]:
        name, body = f["name"], f["body"]
        if not model.existFrame(name, BODY) or not model.existFrame(body, BODY):
            problems.append(f"frame {name!r} (body {body!r}): not a link in Pinocchio")
            continue
        pf = model.frames[model.getFrameId(name, BODY)]
        jb = model.frames[model.getFrameId(body, BODY)].parentJoint
        if pf.parentJoint != jb:
            problems.append(f"frame {name!r} is on body {body!r} (joint {model.names[jb]!r}), "
                            f"Pinocchio puts it on joint {model.names[pf.parentJoint]!r}")
        elif "translation" in f:
            t = pf.placement.translation
            if np.max(np.abs(np.asarray(f["translation"], dtype=float) - t)) > 1e-12 * max(
                    1.0, np.max(np.abs(t))):
                problems.append(f"frame {name!r}: translation {f['translation']}, "
                                f"Pinocchio says {t.tolist()}")
    return problems


# --------------------------------------------------------------------------
# States
# --------------------------------------------------------------------------


def robot_rng(seed: int, robot: str) -> np.random.Generator:
    """One generator per (seed, robot): a robot gets the same states whatever
    other robots are selected."""
    return np.random.default_rng([seed, zlib.crc32(robot.encode())])


def sample_states(model: pin.Model, n: int, rng) -> dict:
    """n random states in OUR layout (one angle per continuous joint)."""
    njq = model.njoints - 2  # our q has one coordinate per joint
    lo, hi = np.full(njq, -np.pi), np.full(njq, np.pi)
    for k, j in enumerate(range(2, model.njoints)):
        jm = model.joints[j]
        if pin_kind(jm) == "continuous":
            continue  # [-pi, pi]
        l, u = pin_limit(model.lowerPositionLimit[jm.idx_q]), pin_limit(
            model.upperPositionLimit[jm.idx_q])
        if l is not None and u is not None:
            lo[k], hi[k] = l, u
    nv = model.nv
    quat = rng.standard_normal((n, 4))
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)  # uniform on S^3
    q = np.hstack([rng.uniform(-1.0, 1.0, (n, 3)), quat, rng.uniform(lo, hi, (n, njq))])
    return {
        "q": q,
        "v": rng.standard_normal((n, nv)),
        "a": rng.standard_normal((n, nv)),
        "tau": 10.0 * rng.standard_normal((n, nv)),
    }


def random_armature(model: pin.Model, rng) -> np.ndarray:
    """Positive armature per joint dof, of the size of the joint's own
    diagonal inertia at the neutral pose (so that neither dominates)."""
    model.armature = np.zeros(model.nv)
    Mdiag = np.diag(symmetric_crba(model, model.createData(), pin.neutral(model)))[6:]
    return rng.uniform(0.5, 2.0, model.nv - 6) * Mdiag


# --------------------------------------------------------------------------
# Comparison
# --------------------------------------------------------------------------


def rel_err(ours, ref: np.ndarray) -> float:
    """max|ours - ref| / max(max|ref|, 1e-300); inf for bad shape / non-finite."""
    try:
        x = np.asarray(ours, dtype=float)
    except (TypeError, ValueError):
        return math.inf
    if x.shape != ref.shape or not np.all(np.isfinite(x)):
        return math.inf
    return float(np.max(np.abs(x - ref), initial=0.0) / max(np.max(np.abs(ref), initial=0.0), 1e-300))


@dataclass
class Row:
    """Worst error per quantity for one robot and armature case."""
    label: str
    worst: dict = field(default_factory=dict)  # key -> (err, state index)
    error: str | None = None  # set when the case could not be evaluated

    def add(self, key: str, err: float, state: int) -> None:
        if key not in self.worst or not err <= self.worst[key][0]:
            self.worst[key] = (err, state)


def eval_case(urdf: Path, states_file: Path, case: str, arm_values, n: int,
              keep: Path | None, tag: str) -> list:
    args = ["eval", str(urdf), "--states", str(states_file)]
    if case == "values":
        args += ["--armature-values", ",".join(repr(float(x)) for x in arm_values)]
    else:
        args += ["--armature", case]
    out = xtask(*args)
    if keep is not None:
        (keep / f"{tag}.{case}.ours.json").write_text(json.dumps(out))
    if not isinstance(out, list) or len(out) != n:
        raise CheckError(f"eval printed {type(out).__name__} of length "
                         f"{len(out) if hasattr(out, '__len__') else '?'}, expected {n} states")
    return out


def check_robot(robot: str, args, parm: PinArmature) -> list[Row]:
    urdf = ROBOTS[robot][0]()
    if not urdf.exists():
        raise CheckError(f"{urdf} not found")
    model = load_pin_model(urdf)
    rng = robot_rng(args.seed, robot)
    states = sample_states(model, args.states, rng)
    rand_arm = random_armature(model, rng)
    pin_q = [to_pin_q(model, q) for q in states["q"]]

    rows = []
    if args.pinocchio_only:
        rows.append(pinocchio_self_check(robot, model, parm, states, pin_q, rand_arm))
        return rows

    ours_model = xtask("model", str(urdf))
    try:
        problems = check_model(ours_model, model, urdf)  # raises on joint-order mismatch
        urdf_arm = np.array([j["armature"] for j in ours_model["joints"]], dtype=float)
        total_mass = ours_model["total_mass"]
    except (KeyError, TypeError, ValueError) as e:
        raise CheckError(f"`cargo xtask model` JSON does not follow the contract: "
                         f"{type(e).__name__}: {e}") from e
    mrow = Row(f"{robot} [model]")
    mrow.add("total_mass", rel_err(total_mass, np.array(pin.computeTotalMass(model))), -1)
    if problems:
        mrow.error = f"{len(problems)} model problem(s):\n    " + "\n    ".join(problems)
    rows.append(mrow)

    cases = [("on", urdf_arm)]
    if np.any(urdf_arm != 0):
        cases.append(("off", np.zeros_like(urdf_arm)))
    cases.append(("values", rand_arm))

    with tempfile.TemporaryDirectory() as tmp:
        states_file = Path(tmp) / f"{robot}.states.json"
        states_file.write_text(json.dumps({k: x.tolist() for k, x in states.items()}))
        if args.keep is not None:
            (args.keep / f"{robot}.states.json").write_text(states_file.read_text())
            (args.keep / f"{robot}.armature-values.json").write_text(json.dumps(rand_arm.tolist()))
        for case, arm in cases:
            row = Row(f"{robot} [{case}]")
            rows.append(row)
            try:
                ours = eval_case(urdf, states_file, case, arm, args.states, args.keep, robot)
            except CheckError as e:
                row.error = str(e)
                continue
            set_armature(model, arm)
            for i in range(args.states):
                ref = reference(model, parm, pin_q[i], states["v"][i], states["a"][i],
                                states["tau"][i])
                for key, _ in QUANTITIES:
                    row.add(key, rel_err(ours[i].get(key) if isinstance(ours[i], dict)
                                         else None, ref[key]), i)
    return rows


# --------------------------------------------------------------------------
# --pinocchio-only: the Pinocchio side checked against itself
# --------------------------------------------------------------------------


def pinocchio_self_check(robot, model, parm, states, pin_q, rand_arm) -> Row:
    """Identities the reference must satisfy (random armature set), reported
    in the column of the quantity they test, with the same metric:
        A_G    A_G v == h_G
        dA_G   == central finite difference of A_G along v
        h_G    h_G.linear == total mass * (finite difference of the CoM along v)
        M      M a + nle == rnea(q, v, a)
        aba    aba(q, v, rnea(q, v, a)) == a
    The finite-difference columns (step 1e-6) are only good to ~1e-8."""
    row = Row(f"{robot} [pin self]")
    set_armature(model, rand_arm)
    mass = pin.computeTotalMass(model)
    eps = 1e-6
    for i, (q, v, a, tau) in enumerate(zip(pin_q, states["v"], states["a"], states["tau"])):
        ref = reference(model, parm, q, v, a, tau)
        qp, qm = pin.integrate(model, q, eps * v), pin.integrate(model, q, -eps * v)
        Ag = lambda qq: reference(model, parm, qq, v, a, tau)["centroidal_map"]
        com = lambda qq: pin.centerOfMass(model, model.createData(), qq).copy()
        row.add("centroidal_map", rel_err(ref["centroidal_map"] @ v,
                                          ref["centroidal_momentum"]), i)
        row.add("centroidal_map_time_variation",
                rel_err((Ag(qp) - Ag(qm)) / (2 * eps), ref["centroidal_map_time_variation"]), i)
        row.add("centroidal_momentum", rel_err((com(qp) - com(qm)) / (2 * eps) * mass,
                                               ref["centroidal_momentum"][:3]), i)
        d = model.createData()
        nle = pin.nonLinearEffects(model, d, q, v)
        row.add("mass_matrix", rel_err(ref["mass_matrix"] @ a + nle, ref["rnea"]), i)
        row.add("aba", rel_err(pin.aba(model, d, q, v, ref["rnea"]), a), i)
    return row


# --------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------


def print_table(rows: list[Row], threshold: float) -> tuple[int, int]:
    """Prints the table; returns (passed, failed) over its cells and row errors."""
    keys = [("total_mass", "mass")] + QUANTITIES
    width = max(len(r.label) for r in rows)
    print(f"\n{'':<{width}}  " + "  ".join(f"{h:>10}" for _, h in keys))
    passed = failed = 0
    for r in rows:
        cells = []
        for key, _ in keys:
            if key not in r.worst:
                cells.append(f"{'-':>10}")
                continue
            err, _ = r.worst[key]
            bad = not err <= threshold
            passed += not bad
            failed += bad
            cells.append(f"{err:9.2e}" + ("*" if bad else " "))
        failed += r.error is not None
        print(f"{r.label:<{width}}  " + "  ".join(cells) + ("  ERROR" if r.error else ""))
    print(f"\nworst relative error (inf-norm, over all states); * = above {threshold:.0e}")
    for r in rows:
        for key, (err, i) in r.worst.items():
            if not err <= threshold and i >= 0:
                print(f"  {r.label} {key}: {err:.3e} at state {i}")
        if r.error:
            print(f"  {r.label}: {r.error}")
    return passed, failed


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="robots (* = default):\n" + "\n".join(
                                    f"  {'*' if k in DEFAULT_ROBOTS else ' '} {k:<16} {v[1]}"
                                    for k, v in ROBOTS.items()))
    p.add_argument("--robots", default=",".join(DEFAULT_ROBOTS),
                   help="comma-separated (default: %(default)s)")
    p.add_argument("--states", type=int, default=200, help="states per robot (default: 200)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    p.add_argument("--threshold", type=float, default=1e-12,
                   help="max allowed relative error (default: 1e-12)")
    p.add_argument("--keep", type=Path, default=None, metavar="DIR",
                   help="also write states, armature and our outputs to DIR")
    p.add_argument("--pinocchio-only", action="store_true",
                   help="no cargo: check Pinocchio against its own identities "
                        "(finite differences included; use e.g. --threshold 1e-6)")
    p.add_argument("--print-urdf", metavar="NAME",
                   help="print the path of robot NAME's URDF and exit (benches/compare/run.sh uses it)")
    args = p.parse_args()
    if args.print_urdf is not None:
        if args.print_urdf not in ROBOTS:
            p.error(f"unknown robot {args.print_urdf!r}; known: {list(ROBOTS)}")
        print(ROBOTS[args.print_urdf][0]())
        return 0
    robots = [r.strip() for r in args.robots.split(",") if r.strip()]
    unknown = [r for r in robots if r not in ROBOTS]
    if unknown:
        p.error(f"unknown robot(s) {unknown}; known: {list(ROBOTS)}")
    if args.keep is not None:
        args.keep.mkdir(parents=True, exist_ok=True)

    print(f"Pinocchio {pin.__version__}, {args.states} states per robot, seed {args.seed}")
    parm = probe_pinocchio_armature()
    print(f"Pinocchio includes model.armature in: crba {parm.crba}, rnea {parm.rnea}, "
          f"aba {parm.aba}")
    if not (parm.crba and parm.rnea and parm.aba):
        print("  -> the missing ones are compensated on the Pinocchio side (see `reference`)")

    if not args.pinocchio_only:
        # Build once up front (same profile as the `cargo xtask` alias), so
        # that a broken build is reported once, and compile time is not
        # charged to the first robot.
        print("building xtask (cargo build --release --package xtask) ...", flush=True)
        build = subprocess.run(["cargo", "build", "--quiet", "--release", "--package", "xtask"],
                               cwd=REPO, capture_output=True, text=True)
        if build.returncode != 0:
            print(f"cargo build failed (exit {build.returncode}):\n{build.stderr.strip()}\nFAIL")
            return 1

    rows = []
    for robot in robots:
        print(f"- {robot}: {ROBOTS[robot][0]()}", flush=True)
        try:
            rows += check_robot(robot, args, parm)
        except CheckError as e:
            rows.append(Row(f"{robot}", error=str(e)))
    passed, failed = print_table(rows, args.threshold)
    print("PASS" if failed == 0 else "FAIL")
    # One line in the form test-result readers understand: one check per table cell.
    print(f"crosscheck: {passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

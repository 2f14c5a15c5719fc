"""Cross-check of humanoid-sim against MuJoCo on the same model (built from robots/humanoid.urdf by model.py).

1. No contact: at the random states printed by `cargo run --release -p humanoid-sim --example mujoco_reference`
   (with a base mass offset in two of three), the mass matrix, the bias (Coriolis + gravity) and the accelerations
   M⁻¹(τ − b) agree to 1e-9 after the change of velocity coordinates (MuJoCo's free-joint linear velocity is in the
   world frame: v_mj = T·v, so M = Tᵀ·M_mj·T, b = Tᵀ·(b_mj + M_mj·Ṫ·v), v̇ = T⁻¹·(qacc − Ṫ·v)).
2. Contact: the scenarios printed by `--example scenario_report` run again in MuJoCo (dt 5 ms, Euler, elliptic
   cone, default soft contact), with the same PD law (knee–ankle coupling, clipping) and joint friction applied as
   generalized forces: resting height within 5 mm, slip onset under a ramped horizontal force within 10 %.
3. Collision shapes and joint limits (model.build(collision_shapes=True, joint_limits=True), stiff solref/solimp):
   the shape pairs MuJoCo lets collide are ours; the two `pressed_arm` scenarios of `humanoid_sim::scenarios` on the
   stiff standing robot: the elbow driven 0.5 rad past its lower limit (angle within 0.01 rad, limit torque within
   5 %) and the right forearm folded onto the torso (final arm angles within 0.05 rad, torso contact force within
   15 %); with a third file, the signed distances of our collision detection against mj_geomDistance to 1 µm.
   Tolerances: see README.md.

Usage: crosscheck.py REFERENCE_FILE SCENARIO_FILE [COLLISION_FILE]. With COLLISION_FILE (`--example
collision_reference`), also our collision detection at random configurations against mj_geomDistance. Prints one line per check and 'N passed, N failed'; exit code 1
on a failure.
"""

import sys

import mujoco
import numpy as np

import model as humanoid

TOTAL_MASS = 24.88855
IMPRATIO = float(__import__('os').environ.get('IMPRATIO', '10'))
# Paper gains and limits (trainer/sim/src/config.rs), our joint order.
LEG = ([30.0] * 5, [1.0] * 5, [34.0, 34.0, 72.0, 144.0, 68.0], [0.0, 0.0, 0.0, 0.2, 0.1])
ARM = ([60.0] * 4, [2.0] * 4, [34.0, 34.0, 34.0, 55.0], [0.0, 0.0, 0.0, 0.1])
STIFFNESS = np.array(LEG[0] * 2 + ARM[0] * 2)
DAMPING = np.array(LEG[1] * 2 + ARM[1] * 2)
EFFORT = np.array(LEG[2] * 2 + ARM[2] * 2)
FRICTION = np.array(LEG[3] * 2 + ARM[3] * 2)
VELOCITY_LIMIT = np.array([48.0, 48.0, 40.0, 20.0, 24.0] * 2 + [50.0] * 8)
DEFAULT_POSE = np.array([0.0, -0.1, -0.724757, 1.412282, -0.68752, 0.0, 0.1, -0.724757, 1.412282, -0.68752,
                         0.0, -0.1, 0.0, -0.1, 0.0, 0.1, 0.0, -0.1])
# Stiff legs of humanoid_sim::scenarios::stiff_standing_config.
STIFF_STIFFNESS = STIFFNESS.copy()
STIFF_STIFFNESS[:10] *= 10.0
STIFF_DAMPING = DAMPING.copy()
STIFF_DAMPING[:10] *= 5.0

results = []


def check(name, ok, detail):
    results.append(ok)
    print(f"{'PASS' if ok else 'FAIL'} {name}: {detail}")


def no_contact(reference_file):
    model, info = humanoid.build(contacts=False)
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    data = mujoco.MjData(model)
    base = info["base_body"]
    nominal_mass = model.body_mass[base]
    rows = np.loadtxt(reference_file, ndmin=2)
    worst = {"M": 0.0, "b": 0.0, "a": 0.0}
    for row in rows:
        dm, q, v, tau = row[0], row[1:26], row[26:50], row[50:74]
        M = row[74:650].reshape(24, 24)
        b = row[650:674]
        a = row[674:698]
        model.body_mass[base] = nominal_mass + dm
        qpos, qvel = humanoid.to_mujoco_state(q, v, info, model)
        data.qpos[:] = qpos
        data.qvel[:] = qvel
        T = humanoid.velocity_map(q, info, model.nv)
        # Generalized forces: power τ·v = τ_mj·v_mj for all v ⇒ τ = Tᵀ·τ_mj ⇒ τ_mj = T·τ (T orthogonal here).
        data.qfrc_applied[:] = T @ tau
        mujoco.mj_forward(model, data)
        M_mj = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, M_mj)
        R = humanoid.rotation(q[3:7])
        Tdot_v = np.zeros(model.nv)
        Tdot_v[0:3] = R @ np.cross(v[3:6], v[0:3])
        M_ours = T.T @ M_mj @ T
        b_ours = T.T @ (data.qfrc_bias + M_mj @ Tdot_v)
        a_ours = np.linalg.solve(T, data.qacc - Tdot_v)
        scale = lambda x: max(1.0, np.abs(x).max())
        worst["M"] = max(worst["M"], np.abs(M_ours - M).max() / scale(M))
        worst["b"] = max(worst["b"], np.abs(b_ours - b).max() / scale(b))
        worst["a"] = max(worst["a"], np.abs(a_ours - a).max() / scale(a))
    model.body_mass[base] = nominal_mass
    for key, label in (("M", "mass matrix"), ("b", "bias (Coriolis + gravity)"), ("a", "accelerations")):
        check(f"no contact, {label}", worst[key] < 1e-9,
              f"largest error {worst[key]:.2e} (relative to max(1, |x|max)) over {len(rows)} states")


class PdRobot:
    """MuJoCo model of the same robot with our actuation applied as generalized forces each 5 ms step."""

    def __init__(self, stiffness, damping, mu, targets=None, shapes=False, **build_options):
        """`targets`: PD targets (18, our order; default: the default pose). `shapes`: the model with the collision
        shapes and the joint limits (`build_options` go to model.build, e.g. solref/solimp)."""
        self.model, self.info = humanoid.build(timestep=0.005, collision_shapes=shapes, joint_limits=shapes,
                                               **build_options)
        self.targets = DEFAULT_POSE.copy() if targets is None else np.asarray(targets, dtype=float)
        # MuJoCo's friction is a soft constraint that creeps below the Coulomb limit; impratio 10 (MuJoCo's advice
        # for elliptic cones) stiffens it towards hard Coulomb friction.
        self.model.opt.impratio = IMPRATIO
        for g in range(self.model.ngeom):
            self.model.geom_friction[g] = [mu, 0.0, 0.0]
        self.data = mujoco.MjData(self.model)
        self.kp, self.kd = stiffness, damping

    def place_on_ground(self):
        q = np.zeros(25)
        q[6] = 1.0
        q[7:] = DEFAULT_POSE
        qpos, qvel = humanoid.to_mujoco_state(q, np.zeros(24), self.info, self.model)
        self.data.qpos[:] = qpos
        self.data.qvel[:] = 0.0
        mujoco.mj_kinematics(self.model, self.data)
        lowest = min(self.data.site_xpos[s][2] for s in self.info["contact_sites"])
        self.data.qpos[2] -= lowest
        mujoco.mj_forward(self.model, self.data)

    def torques(self):
        """PD with the knee–ankle motor-space coupling, clipped, plus tanh joint friction (humanoid_sim::actuation)."""
        q = self.data.qpos[self.info["joint_qpos"]]
        qd = self.data.qvel[self.info["joint_dof"]]
        target = self.targets
        tau = self.kp * (target - q) - self.kd * qd
        for knee, ankle in ((3, 4), (8, 9)):
            kk, ka, dk, da = self.kp[knee], self.kp[ankle], self.kd[knee], self.kd[ankle]
            mk = (kk + ka) * (target[knee] - q[knee]) - (dk + da) * qd[knee]
            ma = ka * (target[knee] + target[ankle] - q[knee] - q[ankle]) - da * (qd[knee] + qd[ankle])
            tau[knee], tau[ankle] = mk + ma, ma
        tau = np.clip(tau, -EFFORT, EFFORT)
        return tau - FRICTION * np.tanh(qd / 0.1)

    def step(self, base_force_world=None):
        self.data.qfrc_applied[:] = 0.0
        self.data.qfrc_applied[self.info["joint_dof"]] = self.torques()
        self.data.xfrc_applied[:] = 0.0
        if base_force_world is not None:
            self.data.xfrc_applied[self.info["base_body"], 0:3] = base_force_world
        mujoco.mj_step(self.model, self.data)
        dofs = self.info["joint_dof"]
        self.data.qvel[dofs] = np.clip(self.data.qvel[dofs], -VELOCITY_LIMIT, VELOCITY_LIMIT)

    def contact_x(self):
        return np.mean([self.data.site_xpos[s][0] for s in self.info["contact_sites"]])


def read_scenarios(scenario_file):
    """`name value` lines; values that are not numbers are kept as strings."""
    ours = {}
    for line in open(scenario_file):
        name, value = line.split()
        try:
            ours[name] = float(value)
        except ValueError:
            ours[name] = value
    return ours


def contact(scenario_file):
    ours = read_scenarios(scenario_file)
    robot = PdRobot(STIFF_STIFFNESS, STIFF_DAMPING, 0.8)
    robot.place_on_ground()
    for _ in range(2000):
        robot.step()
    height = robot.data.qpos[2]
    check("contact, resting height (stiff legs, 10 s)", abs(height - ours["rest_height"]) < 0.005,
          f"humanoid-sim {ours['rest_height']:.4f} m, MuJoCo {height:.4f} m (tolerance 5 mm; MuJoCo's soft contact "
          f"penetrates {-(min(robot.data.site_xpos[s][2] for s in robot.info['contact_sites'])):.4f} m)")

    mu = 0.05
    robot = PdRobot(STIFF_STIFFNESS, STIFF_DAMPING, mu)
    robot.place_on_ground()
    for _ in range(200):
        robot.step()
    start = robot.contact_x()
    force, onset = 0.0, float("nan")
    while force < 100.0:
        force += 2.0 * 0.02  # ramp 2 N/s, force updated per 20 ms as in the Rust scenario
        for _ in range(4):
            robot.step(base_force_world=[force, 0.0, 0.0])
        if robot.contact_x() - start > 0.005:
            onset = force
            break
    theirs, coulomb = ours["slip_onset_mu0.05"], mu * TOTAL_MASS * 9.81
    check("contact, slip onset under a 2 N/s ramp (μ = 0.05)", abs(onset - theirs) < 0.1 * theirs,
          f"humanoid-sim {theirs:.2f} N, MuJoCo {onset:.2f} N (tolerance 10 %; μ·m·g = {coulomb:.2f} N)")

    robot = PdRobot(STIFFNESS, DAMPING, 0.8)
    robot.place_on_ground()
    fall = float("nan")
    for step in range(1000):
        robot.step()
        if robot.data.qpos[2] < 0.35:
            fall = (step + 1) * 0.005
            break
    print(f"INFO paper gains, zero action: humanoid-sim falls (illegal contact) at {ours['paper_gains_fall_time']:.2f} s; "
          f"MuJoCo's base drops below 0.35 m at {fall:.2f} s")


# humanoid_sim::scenarios::ARM_ON_TORSO_TARGETS / ELBOW_PAST_LIMIT_TARGETS (right shoulder pitch, abad, yaw, elbow)
# and the duration of scenario_report's pressed-arm runs.
ARM_ON_TORSO_TARGETS = [0.0, 0.1, 1.57, -1.5]
ELBOW_PAST_LIMIT_TARGETS = [0.0, -0.1, 0.0, -2.8]
PRESSED_ARM_SECONDS = 2.0
RIGHT_ARM = slice(10, 14)  # right shoulder pitch .. right elbow in our joint order
ELBOW = 13


def shape_link(model, geom):
    """The URDF link of a collision-shape geom (model.py names them shape_<k>_<link>)."""
    return model.geom(geom).name.split("_", 2)[2]


def mujoco_pairs():
    """The shape pairs and the shapes on the ground that MuJoCo's filters let through, found by MuJoCo itself: every
    shape gets a 10 m margin, so each pair that passes the filters (contype/conaffinity, same body, parent/child)
    gives a contact in mj_collision (with the mid-phase, which bounds bodies without the margin, turned off)."""
    model, info = humanoid.build(collision_shapes=True, joint_limits=True)
    for g in info["shape_geoms"]:
        model.geom_margin[g] = 10.0
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_MIDPHASE
    data = mujoco.MjData(model)
    q = np.zeros(25)
    q[2], q[6] = 1.0, 1.0
    q[7:] = DEFAULT_POSE
    data.qpos[:], data.qvel[:] = humanoid.to_mujoco_state(q, np.zeros(24), info, model)
    mujoco.mj_forward(model, data)
    shapes, floor = set(info["shape_geoms"]), model.geom("floor").id
    pairs, ground = set(), set()
    for c in data.contact[:data.ncon]:
        g1, g2 = int(c.geom1), int(c.geom2)
        if g1 in shapes and g2 in shapes:
            pairs.add(frozenset((shape_link(model, g1), shape_link(model, g2))))
        elif floor in (g1, g2) and (g1 in shapes or g2 in shapes):
            ground.add(shape_link(model, g2 if g1 == floor else g1))
    return pairs, ground


def collision_geometry(collision_file, margin=0.05):
    """Our collision detection (`--example collision_reference`: random configurations, every contact closer than
    `margin`) against mj_geomDistance on the same geom pairs: the signed distances (self and ground), the normals and
    points of the separated self-contacts; and no MuJoCo pair or ground shape closer than margin/2 missing from ours
    (unless our list was full)."""
    model, info = humanoid.build(collision_shapes=True, joint_limits=True)
    data = mujoco.MjData(model)
    geom_of = {shape_link(model, g): g for g in info["shape_geoms"]}
    floor = model.geom("floor").id
    cases = []
    for line in open(collision_file):
        t = line.split()
        if t[0] == "q":
            cases.append({"q": np.array([float(x) for x in t[1:]]), "contacts": [], "full": False})
        elif t[0] == "full":
            cases[-1]["full"] = True
        else:
            values = [float(x) for x in t[3:]]
            cases[-1]["contacts"].append((t[1], t[2], values[0], np.array(values[1:4]), np.array(values[4:7])))
    pairs, _ = mujoco_pairs()
    pairs = [tuple(sorted(p)) for p in pairs]
    fromto = np.zeros(6)
    worst = {"gap": 0.0, "normal": 0.0, "point": 0.0}
    counts = {"self": 0, "ground": 0}
    missing = []
    for case in cases:
        data.qpos[:], data.qvel[:] = humanoid.to_mujoco_state(case["q"], np.zeros(24), info, model)
        mujoco.mj_kinematics(model, data)
        ground, found = {}, set()
        for a, b, gap, normal, point in case["contacts"]:
            if b == "ground":
                ground[a] = min(ground.get(a, np.inf), gap)  # one contact per capsule end / box corner: the lowest
                continue
            found.add(tuple(sorted((a, b))))
            counts["self"] += 1
            distance = mujoco.mj_geomDistance(model, data, geom_of[a], geom_of[b], 1.0, fromto)
            worst["gap"] = max(worst["gap"], abs(distance - gap))
            if gap > 1e-3:  # fromto: from the surface of geom a to that of geom b
                n = fromto[0:3] - fromto[3:6]
                worst["normal"] = max(worst["normal"], np.linalg.norm(n / np.linalg.norm(n) - normal))
                worst["point"] = max(worst["point"], np.linalg.norm(0.5 * (fromto[0:3] + fromto[3:6]) - point))
        for a, gap in ground.items():
            counts["ground"] += 1
            distance = mujoco.mj_geomDistance(model, data, geom_of[a], floor, 1.0, fromto)
            worst["gap"] = max(worst["gap"], abs(distance - gap))
        if case["full"]:
            continue
        for a, b in pairs:
            if (a, b) not in found and mujoco.mj_geomDistance(model, data, geom_of[a], geom_of[b], 1.0, fromto) < margin / 2:
                missing.append(f"{a} & {b}")
        for a, g in geom_of.items():
            if a not in ("right_foot", "left_foot") and a not in ground and \
                    mujoco.mj_geomDistance(model, data, g, floor, 1.0, fromto) < margin / 2:
                missing.append(f"{a} & ground")
    # 1 µm: our capsule–box distance comes from a golden-section search along the capsule's segment (0.618^30 of
    # its length in the worst case, below 0.1 µm here); the rest is exact in both.
    check("shapes, signed distances against mj_geomDistance", worst["gap"] < 1e-6 and not missing,
          f"{counts['self']} self and {counts['ground']} ground contacts at {len(cases)} random configurations: "
          f"largest distance error {worst['gap']:.1e} m (tolerance 1e-6), separated pairs' normal "
          f"{worst['normal']:.1e}, point {worst['point']:.1e} m; missed by humanoid-sim: {missing or 'none'}")
    # The search's position error (< 0.1 µm) over a gap of at least 1 mm bounds the normal's error by 1e-4.
    check("shapes, contact normals and points", worst["normal"] < 1e-4 and worst["point"] < 1e-6,
          f"largest normal difference {worst['normal']:.1e} (tolerance 1e-4), point {worst['point']:.1e} m "
          f"(tolerance 1 µm)")


def pressed_arm(arm_targets, seconds=PRESSED_ARM_SECONDS, **build_options):
    """MuJoCo's run of humanoid_sim::scenarios::pressed_arm on the stiff standing robot with the collision shapes and
    joint limits: the right arm's targets set to `arm_targets`. Returns (right-arm angles, elbow limit torque [N·m],
    net contact force on the torso [N, world], number of pushing self-contacts), all at the last step."""
    targets = DEFAULT_POSE.copy()
    targets[RIGHT_ARM] = arm_targets
    robot = PdRobot(STIFF_STIFFNESS, STIFF_DAMPING, 0.8, targets=targets, shapes=True, **build_options)
    robot.place_on_ground()
    for _ in range(round(seconds / 0.005)):
        robot.step()
    m, d = robot.model, robot.data
    elbow_joint = m.joint(humanoid.JOINT_NAMES[ELBOW]).id
    lower, upper = m.jnt_range[elbow_joint]
    elbow_q = d.qpos[m.jnt_qposadr[elbow_joint]]
    limit_torque = 0.0
    for r in range(d.nefc):
        if d.efc_type[r] == mujoco.mjtConstraint.mjCNSTR_LIMIT_JOINT and d.efc_id[r] == elbow_joint:
            # The limit row pushes the joint away from the nearer end of its range (+ at the lower limit).
            limit_torque += d.efc_force[r] if elbow_q - lower < upper - elbow_q else -d.efc_force[r]
    base_geoms = {g for g in robot.info["shape_geoms"] if m.geom_bodyid[g] == robot.info["base_body"]}
    shapes = set(robot.info["shape_geoms"])
    torso_force, self_contacts = np.zeros(3), 0
    f6 = np.zeros(6)
    for i, c in enumerate(d.contact[:d.ncon]):
        mujoco.mj_contactForce(m, d, i, f6)
        # In the contact frame (rows of c.frame: normal from geom1 to geom2, tangents); the force on geom2.
        force_on_2 = c.frame.reshape(3, 3).T @ f6[:3]
        if c.geom1 in shapes and c.geom2 in shapes and f6[0] > 0.0:
            self_contacts += 1
        if c.geom2 in base_geoms:
            torso_force += force_on_2
        if c.geom1 in base_geoms:
            torso_force -= force_on_2
    return d.qpos[robot.info["joint_qpos"]][RIGHT_ARM].copy(), limit_torque, np.linalg.norm(torso_force), self_contacts


def shapes_and_limits(scenario_file):
    ours = read_scenarios(scenario_file)
    pairs, ground = mujoco_pairs()
    our_pairs = {frozenset(p.split(":")) for p in ours["collision_pairs"].split(",")}
    only_ours = sorted(" & ".join(sorted(p)) for p in our_pairs - pairs)
    only_mujoco = sorted(" & ".join(sorted(p)) for p in pairs - our_pairs)
    check("shapes, colliding pairs", not only_ours and not only_mujoco,
          f"humanoid-sim {len(our_pairs)}, MuJoCo {len(pairs)}; only humanoid-sim: {only_ours or 'none'}; "
          f"only MuJoCo: {only_mujoco or 'none'}")
    links = {link for p in our_pairs for link in p}
    expected_ground = links - {"right_foot", "left_foot"}
    check("shapes, ground contact", ground == expected_ground,
          f"MuJoCo: {len(ground)} shapes touch the ground (all but the two foot capsules: "
          f"{'yes' if ground == expected_ground else sorted(ground ^ expected_ground)})")

    arm, torque, _, _ = pressed_arm(ELBOW_PAST_LIMIT_TARGETS)
    theirs_q, theirs_torque = ours["elbow_limit_angle"], ours["elbow_limit_torque"]
    check("limits, elbow held at its lower limit (target 0.5 rad past it)", abs(arm[3] - theirs_q) < 0.01,
          f"humanoid-sim {theirs_q:.5f} rad, MuJoCo {arm[3]:.5f} rad (limit -2.3, tolerance 0.01 rad)")
    check("limits, elbow limit torque", abs(torque - theirs_torque) < 0.05 * abs(theirs_torque),
          f"humanoid-sim {theirs_torque:.3f} N·m, MuJoCo {torque:.3f} N·m (tolerance 5 %)")

    arm, _, force, contacts = pressed_arm(ARM_ON_TORSO_TARGETS)
    theirs_arm = np.array([ours[f"arm_on_torso_q{k}"] for k in range(4)])
    error = np.abs(arm - theirs_arm).max()
    check("self-contact, right forearm folded onto the torso: arm angles", error < 0.05,
          f"humanoid-sim {np.round(theirs_arm, 4).tolist()}, MuJoCo {np.round(arm, 4).tolist()} rad "
          f"(largest difference {error:.4f}, tolerance 0.05 rad)")
    theirs_force = ours["arm_on_torso_force"]
    check("self-contact, contact force on the torso", abs(force - theirs_force) < 0.15 * theirs_force,
          f"humanoid-sim {theirs_force:.2f} N ({ours['arm_on_torso_self_contacts']:.0f} self-contact(s)), MuJoCo "
          f"{force:.2f} N ({contacts} self-contact(s)) (tolerance 15 %)")
    # Sensitivity: MuJoCo's default (softer) solref/solimp for the shapes and limits.
    arm_d, torque_d, _, _ = pressed_arm(ELBOW_PAST_LIMIT_TARGETS, solref=(0.02, 1.0), solimp=(0.9, 0.95, 0.001, 0.5, 2.0))
    arm_t, _, force_t, _ = pressed_arm(ARM_ON_TORSO_TARGETS, solref=(0.02, 1.0), solimp=(0.9, 0.95, 0.001, 0.5, 2.0))
    print(f"INFO MuJoCo with its default solref (0.02, 1) / solimp (0.9, 0.95): elbow {arm_d[3]:.4f} rad, limit "
          f"torque {torque_d:.2f} N·m; arm on torso {np.round(arm_t, 4).tolist()} rad, torso force {force_t:.2f} N")


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    no_contact(sys.argv[1])
    contact(sys.argv[2])
    shapes_and_limits(sys.argv[2])
    if len(sys.argv) == 4:
        collision_geometry(sys.argv[3])
    passed = sum(results)
    print(f"{passed} passed, {len(results) - passed} failed")
    sys.exit(0 if passed == len(results) else 1)

"""Cross-check of humanoid-sim against MuJoCo on the same model (built from robots/humanoid.urdf by model.py).

1. No contact: at the random states printed by `cargo run --release -p humanoid-sim --example mujoco_reference`
   (with a base mass offset in two of three), the mass matrix, the bias (Coriolis + gravity) and the accelerations
   M⁻¹(τ − b) agree to 1e-9 after the change of velocity coordinates (MuJoCo's free-joint linear velocity is in the
   world frame: v_mj = T·v, so M = Tᵀ·M_mj·T, b = Tᵀ·(b_mj + M_mj·Ṫ·v), v̇ = T⁻¹·(qacc − Ṫ·v)).
2. Contact: the scenarios printed by `--example scenario_report` run again in MuJoCo (dt 5 ms, Euler, elliptic
   cone, default soft contact), with the same PD law (knee–ankle coupling, clipping) and joint friction applied as
   generalized forces: resting height within 5 mm, slip onset under a ramped horizontal force within 10 %.

Usage: crosscheck.py REFERENCE_FILE SCENARIO_FILE. Prints one line per check and 'N passed, N failed'; exit code 1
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

    def __init__(self, stiffness, damping, mu):
        self.model, self.info = humanoid.build(timestep=0.005)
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
        tau = self.kp * (DEFAULT_POSE - q) - self.kd * qd
        for knee, ankle in ((3, 4), (8, 9)):
            kk, ka, dk, da = self.kp[knee], self.kp[ankle], self.kd[knee], self.kd[ankle]
            mk = (kk + ka) * (DEFAULT_POSE[knee] - q[knee]) - (dk + da) * qd[knee]
            ma = ka * (DEFAULT_POSE[knee] + DEFAULT_POSE[ankle] - q[knee] - q[ankle]) - da * (qd[knee] + qd[ankle])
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


def contact(scenario_file):
    ours = {}
    for line in open(scenario_file):
        name, value = line.split()
        ours[name] = float(value)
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


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    no_contact(sys.argv[1])
    contact(sys.argv[2])
    passed = sum(results)
    print(f"{passed} passed, {len(results) - passed} failed")
    sys.exit(0 if passed == len(results) else 1)

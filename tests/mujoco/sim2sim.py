"""Sim-to-sim: an exported policy (the ONNX actors of `trainer export`, with their JSON sidecars) walking in MuJoCo,
judged by the same metrics as `trainer eval`, so that every claim can be checked in a simulator we did not write.

Everything the policy sees is rebuilt from MuJoCo's state and the sidecars alone (no code of the trainer): the
observation terms in the sidecar's layout, the joint orders by name, the PD gains, default pose, action scale,
knee–ankle coupling, effort limits and policy period. MuJoCo computes the centroidal quantities itself: the CAM
(and each limb group's share of it, by the same column split as the trainer: the momentum of the base's, the leg
joints' and the arm joints' velocities alone) from `subtree_angmom` of the root, the reference CAM from the same
with the commanded base velocity. The model is tests/mujoco/model.py's (contact at the toe and heel spheres, ground
μ = 0.8, elliptic cone, impratio 10); joint friction and the velocity clip as in crosscheck.py.

A robot falls when its base drops below 0.3 m or tilts past 60°; it is then put back standing (counted as a fall).
Fixed-arm policies (no arm actor) have the arms locked at 0 by MuJoCo joint-limit constraints on the range [0, 0]
(the trainer welds them).
Policies whose actors observe all 18 joints in an order the sidecar does not give (CTCE) are refused.

Usage: sim2sim.py POLICY_DIR [--envs N] [--seconds S] [--command VX,VY,WZ] [--seed K] [--json FILE] [--check-walks]
POLICY_DIR is a folder with leg_actor.onnx/.json (and arm_actor.onnx/.json), or a folder holding `onnx/`.
"""

import argparse
import json
import math
import os
import sys

import mujoco
import numpy as np
import onnxruntime as ort

import model as humanoid
from crosscheck import FRICTION, IMPRATIO, VELOCITY_LIMIT

FALL_HEIGHT = 0.3
FALL_TILT_COS = 0.5  # projected gravity z above −0.5: tilted past 60°


def joint_index(name):
    """Pinocchio index of a joint named aNN_...: NN − 1."""
    return int(name[1:3]) - 1


class Actor:
    def __init__(self, onnx_path):
        with open(onnx_path[:-5] + ".json") as f:
            side = json.load(f)
        self.meta = side["metadata"]
        self.session = ort.InferenceSession(onnx_path, providers=["CPUExecutionProvider"])
        self.input, self.output = side["input"], side["output"]
        self.obs_dim, self.action_dim = side["obs_dim"], side["action_dim"]
        self.joints = [joint_index(n) for n in self.meta["joint_order"]]
        self.layout = self.meta["observation_layout"]
        self.default = np.array(self.meta["default_joint_pos"])
        self.kp, self.kd = np.array(self.meta["stiffness"]), np.array(self.meta["damping"])
        self.effort = np.array(self.meta["extra"]["effort_limit"])
        self.scale = self.meta["extra"]["action_scale"]
        self.period = self.meta["extra"]["gait_step_period_steps"]
        self.dt = self.meta["policy_dt"]

    def act(self, obs):
        return self.session.run([self.output], {self.input: obs.astype(np.float32)})[0]


def load_actors(folder):
    if os.path.isdir(os.path.join(folder, "onnx")):
        folder = os.path.join(folder, "onnx")
    actors = {}
    for name in ("leg_actor", "arm_actor", "actor"):
        path = os.path.join(folder, name + ".onnx")
        if os.path.isfile(path):
            actors[name] = Actor(path)
    if not actors:
        sys.exit(f"{folder}: no leg_actor.onnx / arm_actor.onnx / actor.onnx (run `trainer export` first)")
    return actors


class Robot:
    """One MuJoCo robot with our actuation, stepped at the PD rate."""

    def __init__(self, actors, mu, rng):
        self.model, self.info = humanoid.build(timestep=0.005)
        self.model.opt.impratio = IMPRATIO
        for g in range(self.model.ngeom):
            self.model.geom_friction[g] = [mu, 0.0, 0.0]
        self.data = mujoco.MjData(self.model)
        self.scratch = mujoco.MjData(self.model)
        self.rng = rng
        # Gains, effort limits and targets per joint (Pinocchio order) from the actors' sidecars.
        self.kp, self.kd, self.effort = np.zeros(18), np.zeros(18), np.full(18, np.inf)
        self.default = np.zeros(18)
        self.driven = np.zeros(18, dtype=bool)
        for a in actors.values():
            for k, j in enumerate(a.joints):
                self.kp[j], self.kd[j], self.effort[j], self.default[j] = a.kp[k], a.kd[k], a.effort[k], a.default[k]
                self.driven[j] = True
        if not self.driven.all():
            # Fixed arms: the trainer welds the undriven joints at 0. Here they are locked by MuJoCo's own joint-limit
            # constraint on the range [0, 0] (stiff and implicit, so stable at 5 ms, which a stiff explicit PD is not).
            for k in np.flatnonzero(~self.driven):
                j = self.model.joint(humanoid.JOINT_NAMES[k]).id
                self.model.jnt_limited[j] = 1
                self.model.jnt_range[j] = [0.0, 0.0]
                self.model.jnt_solref[j] = humanoid.STIFF_SOLREF
                self.model.jnt_solimp[j] = humanoid.STIFF_SOLIMP
        self.coupling = all(a.meta["extra"].get("knee_ankle_coupling", False) for a in actors.values() if any(j in (3, 8) for j in a.joints))
        self.last = {name: np.zeros(a.action_dim) for name, a in actors.items()}
        self.targets = self.default.copy()
        self.reset()

    def reset(self):
        q = np.zeros(25)
        q[6] = 1.0
        q[7:] = self.default + self.rng.uniform(-0.1, 0.1, 18) * self.driven
        v = np.zeros(24)
        v[6:] = self.rng.uniform(-0.1, 0.1, 18) * self.driven
        qpos, qvel = humanoid.to_mujoco_state(q, v, self.info, self.model)
        self.data.qpos[:], self.data.qvel[:] = qpos, qvel
        mujoco.mj_kinematics(self.model, self.data)
        lowest = min(self.data.site_xpos[s][2] for s in self.info["contact_sites"])
        self.data.qpos[2] -= lowest
        mujoco.mj_forward(self.model, self.data)
        self.episode_step = 0
        for k in self.last:
            self.last[k][:] = 0.0
        self.targets = self.default.copy()

    def state(self):
        return humanoid.from_mujoco_state(self.data.qpos, self.data.qvel, self.info)

    def torques(self):
        q = self.data.qpos[self.info["joint_qpos"]]
        qd = self.data.qvel[self.info["joint_dof"]]
        t = self.targets
        tau = self.kp * (t - q) - self.kd * qd
        if self.coupling:
            for knee, ankle in ((3, 4), (8, 9)):
                kk, ka, dk, da = self.kp[knee], self.kp[ankle], self.kd[knee], self.kd[ankle]
                mk = (kk + ka) * (t[knee] - q[knee]) - (dk + da) * qd[knee]
                ma = ka * (t[knee] + t[ankle] - q[knee] - q[ankle]) - da * (qd[knee] + qd[ankle])
                tau[knee], tau[ankle] = mk + ma, ma
        tau = np.clip(tau, -self.effort, self.effort)
        return tau - FRICTION * np.tanh(qd / 0.1)

    def physics_step(self):
        self.data.qfrc_applied[:] = 0.0
        self.data.qfrc_applied[self.info["joint_dof"]] = self.torques()
        mujoco.mj_step(self.model, self.data)
        dofs = self.info["joint_dof"]
        self.data.qvel[dofs] = np.clip(self.data.qvel[dofs], -VELOCITY_LIMIT, VELOCITY_LIMIT)

    def cam(self, q, v):
        """World angular momentum about the whole-body CoM for our (q, v), computed by MuJoCo."""
        qpos, qvel = humanoid.to_mujoco_state(q, v, self.info, self.model)
        self.scratch.qpos[:], self.scratch.qvel[:] = qpos, qvel
        mujoco.mj_forward(self.model, self.scratch)
        mujoco.mj_subtreeVel(self.model, self.scratch)
        return self.scratch.subtree_angmom[self.info["base_body"]].copy()

    def base_com_velocity(self, q):
        """Velocity of the base body's centre of mass in the base frame."""
        res = np.zeros(6)
        mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_BODY, self.info["base_body"], res, 0)
        return humanoid.rotation(q[3:7]).T @ res[3:6]


def masked(v, lo, hi):
    out = np.zeros_like(v)
    out[lo:hi] = v[lo:hi]
    return out


def observe(robot, actor, q, v, command, cam_mixed, cam_ref_mixed, base_vel):
    R = humanoid.rotation(q[3:7])
    phi = (robot.episode_step % (2 * actor.period)) / (2 * actor.period)
    obs = np.zeros(actor.obs_dim)
    for term in actor.layout:
        name, s, n = term["name"], term["start"], term["len"]
        if name == "base_height":
            x = [q[2]]
        elif name == "base_lin_vel":
            x = base_vel
        elif name == "base_heading":
            x = [math.atan2(R[1, 0], R[0, 0])]
        elif name == "base_ang_vel":
            x = v[3:6]
        elif name == "projected_gravity":
            x = R.T @ np.array([0.0, 0.0, -1.0])
        elif name == "velocity_commands":
            x = command
        elif name == "phase_sin_cos":
            x = [math.sin(2 * math.pi * phi), math.cos(2 * math.pi * phi)]
        elif name == "CAM":
            x = cam_mixed
        elif name == "CAM_des":
            x = cam_ref_mixed
        elif name.endswith("joint_pos") or name.endswith("joint_vel"):
            order = actor_joint_order(robot, n, name)
            src = q[7:] if name.endswith("joint_pos") else v[6:]
            x = [src[j] for j in order]
        elif name.startswith("last_") and name.endswith("action"):
            x = last_action(robot, n, name)
        else:
            sys.exit(f"observation term {name}: unknown to sim2sim.py")
        if len(x) != n:
            sys.exit(f"observation term {name}: {len(x)} values, the sidecar says {n}")
        obs[s:s + n] = x
    return obs


ORDERS = {}


def actor_joint_order(robot, n, name):
    if n in ORDERS:
        return ORDERS[n]
    sys.exit(f"observation term {name} covers {n} joints in an order no actor's sidecar gives (CTCE is not supported)")


def last_action(robot, n, name):
    for agent, a in robot.last.items():
        if len(a) == n:
            return a
    sys.exit(f"observation term {name}: no actor with {n} actions")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("policy")
    p.add_argument("--envs", type=int, default=8)
    p.add_argument("--seconds", type=float, default=20.0)
    p.add_argument("--command", default="0.5,0,0")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json")
    p.add_argument("--check-walks", action="store_true",
                   help="exit 1 unless no robot fell and the commanded speed was reached to at least 70 %%")
    args = p.parse_args()
    command = np.array([float(x) for x in args.command.split(",")])
    if command.shape != (3,):
        sys.exit("--command: expected VX,VY,WZ")
    actors = load_actors(args.policy)
    for a in actors.values():
        ORDERS[len(a.joints)] = a.joints
    dt = next(iter(actors.values())).dt
    decimation = int(round(dt / 0.005))
    rng = np.random.default_rng(args.seed)
    robots = [Robot(actors, 0.8, np.random.default_rng(rng.integers(1 << 63))) for _ in range(args.envs)]
    steps = int(round(args.seconds / dt))
    leg_cols, arm_cols = (6, 16), (16, 24)
    sums = [dict(speed_err=0.0, along=0.0, commanded=0.0, n=0, legs=[], arms=[], sh=[], hip=[], falls=0) for _ in robots]
    for k in range(steps):
        views = []
        for r in robots:
            q, v = r.state()
            k_world = r.cam(q, v)
            R = humanoid.rotation(q[3:7])
            mixed = lambda kw: np.array([*(R.T @ kw)[:2], kw[2]])
            v_ref = np.zeros(24)
            v_ref[0:2], v_ref[5] = command[0:2], command[2]
            views.append((q, v, mixed(k_world), mixed(r.cam(q, v_ref)), r.base_com_velocity(q)))
        for name, a in actors.items():
            obs = np.stack([observe(r, a, q, v, command, c, cr, bv) for r, (q, v, c, cr, bv) in zip(robots, views)])
            act = a.act(obs)
            for r, x in zip(robots, act):
                r.last[name] = x.astype(np.float64)
                for kk, j in enumerate(a.joints):
                    r.targets[j] = a.default[kk] + a.scale * x[kk]
        for r, s in zip(robots, sums):
            for _ in range(decimation):
                r.physics_step()
            r.episode_step += 1
            q, v = r.state()
            R = humanoid.rotation(q[3:7])
            if q[2] < FALL_HEIGHT or (R.T @ np.array([0.0, 0.0, -1.0]))[2] > -FALL_TILT_COS:
                s["falls"] += 1
                r.reset()
                continue
            bv = r.base_com_velocity(q)
            s["speed_err"] += math.hypot(command[0] - bv[0], command[1] - bv[1])
            s["along"] += command[0] * bv[0] + command[1] * bv[1]
            s["commanded"] += command[0] ** 2 + command[1] ** 2
            s["n"] += 1
            s["legs"].append(r.cam(q, masked(v, *leg_cols))[2])
            s["arms"].append(r.cam(q, masked(v, *arm_cols))[2])
            s["sh"].append(q[7 + 10] - q[7 + 14])
            s["hip"].append(q[7 + 2] - q[7 + 7])
    per = []
    for s in sums:
        legs, arms = np.array(s["legs"]), np.array(s["arms"])
        ok = len(legs) > 2 and np.std(legs) > 0
        per.append(dict(
            speed_error=s["speed_err"] / max(s["n"], 1),
            commanded_speed_fraction=s["along"] / s["commanded"] if s["commanded"] > 0 else float("nan"),
            cam_cancellation=1 - np.std(legs + arms) / np.std(legs) if ok else float("nan"),
            cam_slope=np.cov(arms, legs, bias=True)[0, 1] / np.var(legs) if ok else float("nan"),
            shoulder_swing_r_minus_l=math.sqrt(2) * float(np.std(s["sh"])) if s["sh"] else float("nan"),
            swing_correlation=float(np.corrcoef(s["sh"], s["hip"])[0, 1]) if len(s["sh"]) > 2 and np.std(s["sh"]) > 0 else float("nan"),
            falls=s["falls"],
        ))
    out = {"policy": os.path.abspath(args.policy), "envs": args.envs, "seconds": args.seconds, "command": command.tolist(),
           "simulator": f"MuJoCo {mujoco.__version__}", "per_robot": per}
    print(f"sim2sim in MuJoCo {mujoco.__version__}: {args.envs} robots × {args.seconds} s at {command.tolist()}")
    summary = {}
    for key in ("speed_error", "commanded_speed_fraction", "cam_cancellation", "cam_slope", "shoulder_swing_r_minus_l", "swing_correlation"):
        x = np.array([r[key] for r in per], dtype=float)
        x = x[np.isfinite(x)]
        summary[key] = {"mean": float(x.mean()) if len(x) else float("nan"), "std": float(x.std()) if len(x) else float("nan")}
        print(f"  {key:<28} {summary[key]['mean']:.3f} ± {summary[key]['std']:.3f} (mean ± std over robots)")
    falls = sum(r["falls"] for r in per)
    summary["falls"] = falls
    print(f"  {'falls':<28} {falls}")
    out["summary"] = summary
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)
    if args.check_walks:
        reached = summary["commanded_speed_fraction"]["mean"]
        ok = falls == 0 and reached >= 0.7
        print(f"{'PASS' if ok else 'FAIL'} the policy walks in MuJoCo: {falls} falls, commanded speed reached {100 * reached:.1f} % (needs 0 and >= 70 %)")
        if not ok:
            sys.exit(1)


if __name__ == "__main__":
    main()

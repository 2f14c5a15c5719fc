"""MuJoCo side of the simulator benchmark: env-steps/s of the same humanoid (model.py) with MuJoCo's default
options except dt 5 ms and the implicitfast integrator (so the servos' damping is implicit): default pyramidal
friction cone and Newton solver, the four foot spheres against the plane,
position servos with the paper's gains (kp, kd) and effort limits (no knee–ankle coupling: MuJoCo's `position`
actuators are per joint), 4 physics steps per env-step (50 Hz policy), random targets U(±0.3) rad around the
default pose redrawn every env-step. Runs `mujoco.rollout` with N threads over all environments at once.

Usage: bench_mujoco.py [num_envs] [env_steps] [threads]  (defaults 4096 50 2). Prints one line: wall-clock
env-steps/s (the benchmark figure, on an idle machine) and env-steps per CPU-second of the process (all threads,
Python's share included; less sensitive to other load).
"""

import sys
import time

import mujoco
import numpy as np
from mujoco import rollout

import model as humanoid
from crosscheck import DAMPING, DEFAULT_POSE, EFFORT, STIFFNESS


def main():
    num_envs = int(sys.argv[1]) if len(sys.argv) > 1 else 4096
    env_steps = int(sys.argv[2]) if len(sys.argv) > 2 else 50
    threads = int(sys.argv[3]) if len(sys.argv) > 3 else 2
    decimation = 4
    model, info = humanoid.build(timestep=0.005, actuators=(STIFFNESS, DAMPING, EFFORT))
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    model.opt.cone = mujoco.mjtCone.mjCONE_PYRAMIDAL  # MuJoCo's default (model.build picks elliptic)
    data = mujoco.MjData(model)
    q = np.zeros(25)
    q[2] = 0.65
    q[6] = 1.0
    q[7:] = DEFAULT_POSE
    qpos, qvel = humanoid.to_mujoco_state(q, np.zeros(24), info, model)
    data.qpos[:] = qpos
    data.qvel[:] = qvel
    size = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    state = np.zeros(size)
    mujoco.mj_getState(model, data, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    initial = np.tile(state, (num_envs, 1))
    rng = np.random.default_rng(0)
    datas = [mujoco.MjData(model) for _ in range(threads)]
    # One rollout call per env-step (4 physics steps), carrying the state over, so that only 4 states per
    # environment are recorded at a time; the targets (actuator order = our joint order) are redrawn every call.
    elapsed = 0.0
    cpu_start = time.process_time()
    with rollout.Rollout(nthread=threads) as runner:
        current = initial
        for step in range(env_steps + 2):
            targets = DEFAULT_POSE + rng.uniform(-0.3, 0.3, size=(num_envs, 1, 18))
            control = np.repeat(targets, decimation, axis=1)
            start = time.perf_counter()
            state_out, _ = runner.rollout(model, datas, current, control, nstep=decimation)
            if step >= 2:  # the first two calls warm up
                elapsed += time.perf_counter() - start
            current = state_out[:, -1, :]
    cpu = time.process_time() - cpu_start
    if not np.all(np.isfinite(state_out)):
        print("warning: non-finite MuJoCo states", file=sys.stderr)
    physics = num_envs * env_steps * decimation / elapsed
    print(f"mujoco {mujoco.__version__}: {num_envs} envs x {env_steps} env-steps on {threads} threads: "
          f"{physics / decimation:.0f} env-steps/s ({physics:.0f} physics steps/s, "
          f"{num_envs * (env_steps + 2) / cpu:.0f} env-steps per CPU-second)")


if __name__ == "__main__":
    main()

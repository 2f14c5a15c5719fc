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
    models = [model] * num_envs  # skip_checks wants one model per rollout
    # Rollout calls of up to 25 env-steps (100 physics steps), the state carried over from one call to the next;
    # the targets (actuator order = our joint order) are drawn per env-step outside the timed part. One warm-up call.
    chunk = min(env_steps, 25)
    state_out = np.zeros((num_envs, chunk * decimation, size))
    elapsed, cpu, done = 0.0, 0.0, 0
    with rollout.Rollout(nthread=threads) as runner:
        current = initial
        warm = True
        while done < env_steps:
            steps = chunk
            targets = DEFAULT_POSE + rng.uniform(-0.3, 0.3, size=(num_envs, steps, 18))
            control = np.ascontiguousarray(np.repeat(targets, decimation, axis=1))
            start, cpu_start = time.perf_counter(), time.process_time()
            runner.rollout(models, datas, current, control, nstep=steps * decimation, state=state_out, skip_checks=True)
            if not warm:
                elapsed += time.perf_counter() - start
                cpu += time.process_time() - cpu_start
                done += steps
            warm = False
            current = np.ascontiguousarray(state_out[:, -1, :])
    if not np.all(np.isfinite(state_out)):
        print("warning: non-finite MuJoCo states", file=sys.stderr)
    physics = num_envs * done * decimation / elapsed
    print(f"mujoco {mujoco.__version__}: {num_envs} envs x {env_steps} env-steps on {threads} threads: "
          f"{physics / decimation:.0f} env-steps/s ({physics:.0f} physics steps/s, "
          f"{num_envs * done / cpu:.0f} env-steps per CPU-second)")


if __name__ == "__main__":
    main()

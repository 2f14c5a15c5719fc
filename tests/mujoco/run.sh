#!/usr/bin/env bash
# MuJoCo cross-check and benchmark of humanoid-sim, from a fresh machine: makes the venv .venv (ignored by git) if
# needed, installs the pinned Python packages (mujoco, numpy), builds the simulator's examples and runs
#   run.sh crosscheck            the cross-check (no contact: M, bias, accelerations to 1e-9; contact: resting
#                                height, slip onset; collision shapes and joint limits: pairs, distances,
#                                elbow at its limit, forearm on the torso), exit code 1 on a failure;
#   run.sh sim2sim POLICY [...]  an exported policy (ONNX actors + sidecars, `trainer export`) walking in MuJoCo,
#                                judged by `trainer eval`'s metrics (options: see tests/mujoco/sim2sim.py);
#   run.sh bench [N] [STEPS]     env-steps/s of humanoid-sim and of MuJoCo for N environments (default 4096) on
#                                2 threads, and the ratio.
# Set CARGO_TARGET_DIR to build elsewhere (default: the workspace's target/).
set -euo pipefail
cd "$(dirname "$0")/../.."
if ! .venv/bin/python -c "import mujoco, numpy" 2>/dev/null; then
    python3 -m venv .venv
    .venv/bin/pip install --quiet --disable-pip-version-check -r tests/mujoco/requirements.txt
fi
target="${CARGO_TARGET_DIR:-target}"
mode="${1:-crosscheck}"
case "$mode" in
crosscheck)
    cargo build --quiet --release -p humanoid-sim --example mujoco_reference --example scenario_report \
        --example collision_reference
    work="$(mktemp -d)"
    trap 'rm -rf "$work"' EXIT
    "$target/release/examples/mujoco_reference" 50 1 > "$work/reference.txt"
    "$target/release/examples/scenario_report" > "$work/scenarios.txt"
    "$target/release/examples/collision_reference" 200 1 0.05 > "$work/collision.txt"
    (cd tests/mujoco && ../../.venv/bin/python crosscheck.py "$work/reference.txt" "$work/scenarios.txt" \
        "$work/collision.txt")
    ;;
sim2sim)
    shift
    if ! .venv/bin/python -c "import onnxruntime" 2>/dev/null; then
        .venv/bin/pip install --quiet --disable-pip-version-check -r tests/onnx/requirements.txt
    fi
    .venv/bin/python tests/mujoco/sim2sim.py "$@"
    ;;
bench)
    envs="${2:-4096}"
    steps="${3:-100}"
    cargo build --quiet --release -p humanoid-sim --example throughput
    ours="$("$target/release/examples/throughput" "$envs" "$steps" 2)"
    echo "$ours"
    theirs="$(cd tests/mujoco && ../../.venv/bin/python bench_mujoco.py "$envs" "$(( steps < 50 ? steps : 50 ))" 2)"
    echo "$theirs"
    a="$(echo "$ours" | sed -E 's/.*: ([0-9]+) env-steps\/s.*/\1/')"
    b="$(echo "$theirs" | sed -E 's/.*: ([0-9]+) env-steps\/s.*/\1/')"
    python3 -c "print(f'ratio humanoid-sim / MuJoCo: {$a / $b:.2f}x (goal >= 4x)')"
    ;;
*)
    echo "usage: $0 [crosscheck | sim2sim POLICY_DIR [options] | bench [num_envs] [policy_steps]]" >&2
    exit 2
    ;;
esac

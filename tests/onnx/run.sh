#!/usr/bin/env bash
# The ONNX round-trip check, from a fresh machine: makes the venv .venv (ignored by git) if needed,
# installs the pinned Python packages, writes exported actors + inputs + our outputs with the Rust example,
# then compares onnxruntime's outputs to ours (tests/onnx/roundtrip.py).
set -euo pipefail
cd "$(dirname "$0")/../.."
if ! .venv/bin/python -c "import onnxruntime, onnx, numpy" 2>/dev/null; then
    [ -x .venv/bin/python ] || python3 -m venv .venv
    .venv/bin/pip install --quiet --disable-pip-version-check -r tests/onnx/requirements.txt
fi
out="${1:-target/onnx-roundtrip}"
cargo run --release --locked -p multi-agent-ppo --example onnx_roundtrip_data -- "$out"
exec .venv/bin/python tests/onnx/roundtrip.py "$out"

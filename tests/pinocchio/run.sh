#!/usr/bin/env bash
# The Pinocchio cross-check, from a fresh machine: makes the venv .venv (ignored by git) if needed,
# installs the pinned Python packages, runs tests/pinocchio/crosscheck.py with the given arguments.
set -euo pipefail
cd "$(dirname "$0")/../.."
if ! .venv/bin/python -c "import pinocchio, example_robot_data, numpy" 2>/dev/null; then
    python3 -m venv .venv
    .venv/bin/pip install --quiet --disable-pip-version-check -r tests/pinocchio/requirements.txt
fi
exec .venv/bin/python tests/pinocchio/crosscheck.py "$@"

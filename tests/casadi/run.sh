#!/usr/bin/env bash
# The CasADi cross-check, from a fresh machine: makes the venv .venv (ignored by git) with the
# Pinocchio requirements if it does not exist, installs casadi into it if missing, then runs
# tests/casadi/crosscheck.py with the given arguments (e.g. --c-out DIR, --graphs DIR).
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
    .venv/bin/pip install --quiet --disable-pip-version-check -r tests/pinocchio/requirements.txt
fi
if ! .venv/bin/python -c "import casadi" 2>/dev/null; then
    .venv/bin/pip install --quiet --disable-pip-version-check -r tests/casadi/requirements.txt
fi
exec .venv/bin/python tests/casadi/crosscheck.py "$@"

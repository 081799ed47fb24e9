#!/usr/bin/env bash
# The whole test suite, Rust and Python alike: the README's test command and what CI runs.
#
#   ./test.sh
#
# 1. ./setup.sh (MuJoCo's C library, idempotent);
# 2. every Rust test of the workspace in the release profile (one build, one target/), then
#    the workspace's binaries and libraries (rig, the FMU library);
# 3. the Python-side tests (pytest) in the project's own virtual environment .venv
#    (git-ignored), made by scripts/venv.sh from requirements-test.txt.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
./setup.sh
cargo test --release --workspace
# The artefacts the Python-side tests drive: the rig binary and the FMU library (a cdylib,
# which `cargo test` does not link).
cargo build --release --workspace
# Python tests live in python/tests/ (the package) and tests/python/ (the rig driven from
# outside: FMU, lock-step clients, the report in a browser).
py_dirs=()
for d in python/tests tests/python; do
  if compgen -G "$d/test_*.py" >/dev/null; then py_dirs+=("$d"); fi
done
if [ ${#py_dirs[@]} -gt 0 ]; then
  py=$(scripts/venv.sh)
  "$py" -m pytest -q "${py_dirs[@]}"
fi

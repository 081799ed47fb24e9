#!/usr/bin/env bash
# The whole test suite, Rust and Python alike, and the documentation site: the README's test
# command and what CI runs.
#
#   ./test.sh
#
# 1. ./setup.sh (MuJoCo's C library, idempotent);
# 2. every Rust test of the workspace in the release profile (one build, one target/), then
#    the workspace's binaries and libraries (rig, the FMU library: a cdylib, which `cargo test`
#    does not link);
# 3. the Python package gyro_rig (python/) built and installed with its notebook extra, as
#    `pip install "./python[notebook]"` installs it, into the project's own virtual
#    environment .venv (git-ignored, made by scripts/venv.sh from requirements-test.txt, at
#    constraints.txt's versions); the wheel a package index takes (scripts/wheel.sh:
#    manylinux_2_28, checked by auditwheel);
# 4. the documentation site (scripts/site.sh): the Rust API reference with warnings as
#    errors, the pages and the Python API reference with every internal link checked;
# 5. the Python-side tests (pytest) in .venv, the wheel and the site in a browser among them.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
./setup.sh
cargo test --release --workspace
cargo build --release --workspace
py=$(scripts/venv.sh)
# The gyro_rig package, built by maturin into the same target/ as the step above (only its
# own crate and PyO3 compile) and installed into .venv as `pip install "./python[notebook]"`
# installs it; its tests import the installed copy, not the checkout's.
PATH="$(dirname "$py"):$PATH" "$py" -m pip install --quiet --no-build-isolation -c constraints.txt "./python[notebook]"
scripts/wheel.sh >/dev/null
scripts/site.sh
# Python tests live in python/tests/ (the package) and tests/python/ (the rig driven from
# outside: FMU, lock-step clients, the report and the documentation site in a browser).
py_dirs=()
for d in python/tests tests/python; do
  if compgen -G "$d/test_*.py" >/dev/null; then py_dirs+=("$d"); fi
done
if [ ${#py_dirs[@]} -gt 0 ]; then
  "$py" -m pytest -q "${py_dirs[@]}"
fi

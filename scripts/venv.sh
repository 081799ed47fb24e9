#!/usr/bin/env bash
# Makes (or refreshes) the project's Python virtual environment .venv (git-ignored) with the
# packages the Python-side tests need, pinned in requirements-test.txt. Idempotent: pip skips
# what is installed. Prints the venv's python to stdout.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
py=$(command -v python3 || command -v python || true)
[ -n "$py" ] || { echo "scripts/venv.sh: python3 is needed" >&2; exit 1; }
[ -x .venv/bin/python ] || "$py" -m venv .venv
stamp=.venv/.requirements-$(cksum < requirements-test.txt | cut -d' ' -f1)
if [ ! -f "$stamp" ]; then
  .venv/bin/python -m pip install --quiet --upgrade pip >&2
  .venv/bin/python -m pip install --quiet -r requirements-test.txt >&2
  touch "$stamp"
fi
echo "$(pwd)/.venv/bin/python"

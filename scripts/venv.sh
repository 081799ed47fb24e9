#!/usr/bin/env bash
# Makes (or refreshes) the project's Python virtual environment .venv (git-ignored) with the
# packages the Python-side tests and the builds need, listed in requirements-test.txt at the
# versions constraints.txt pins. Idempotent: pip skips what is installed. Prints the venv's
# python to stdout.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
py=$(command -v python3 || command -v python || true)
[ -n "$py" ] || { echo "scripts/venv.sh: python3 is needed" >&2; exit 1; }
[ -x .venv/bin/python ] || "$py" -m venv .venv
stamp=.venv/.requirements-$(cat requirements-test.txt constraints.txt | cksum | cut -d' ' -f1)
if [ ! -f "$stamp" ]; then
  .venv/bin/python -m pip install --quiet --upgrade pip >&2
  .venv/bin/python -m pip install --quiet -r requirements-test.txt -c constraints.txt >&2
  touch "$stamp"
fi
echo "$(pwd)/.venv/bin/python"

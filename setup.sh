#!/usr/bin/env bash
# One-time, idempotent set-up for gyro-rig: fetches MuJoCo 3.17.0's C library from the
# official `mujoco==3.17.0` wheel on PyPI, verifies the wheel by SHA-256, and unpacks the
# shared library and headers into third_party/mujoco/ (git-ignored). Cargo finds it through
# .cargo/config.toml (MUJOCO_DYNAMIC_LINK_DIR) and build.rs (rpath), so afterwards plain
# `cargo build --release` / `cargo test --release` need no environment variables.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
dest="$here/third_party/mujoco"
version=3.17.0
wheel=mujoco-3.17.0-cp311-cp311-manylinux_2_27_x86_64.manylinux_2_28_x86_64.whl
sha256=d66928d86a2d1b601bbaa4dc11db50214d17d5301bb8afd84721313b67ff0874

if [ -f "$dest/lib/libmujoco.so.$version" ] && [ -f "$dest/.verified-$sha256" ]; then
  exit 0 # already done
fi

py=$(command -v python3 || command -v python || true)
[ -n "$py" ] || { echo "setup.sh: python3 with pip is needed to fetch the MuJoCo wheel" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "setup.sh: fetching $wheel from PyPI" >&2
"$py" -m pip download --quiet --no-deps --only-binary=:all: \
  --platform manylinux_2_28_x86_64 --python-version 3.11 --implementation cp --abi cp311 \
  "mujoco==$version" -d "$tmp"
[ -f "$tmp/$wheel" ] || { echo "setup.sh: expected $wheel, got: $(ls "$tmp")" >&2; exit 1; }
got=$(sha256sum "$tmp/$wheel" | cut -d' ' -f1)
if [ "$got" != "$sha256" ]; then
  echo "setup.sh: SHA-256 mismatch for $wheel: expected $sha256, got $got" >&2
  exit 1
fi
"$py" - "$tmp/$wheel" "$tmp/x" <<'PY'
import sys, zipfile
with zipfile.ZipFile(sys.argv[1]) as z:
    for n in z.namelist():
        if n == "mujoco/libmujoco.so.3.17.0" or n.startswith("mujoco/include/"):
            z.extract(n, sys.argv[2])
PY
rm -rf "$dest"
mkdir -p "$dest/lib"
mv "$tmp/x/mujoco/include" "$dest/include"
mv "$tmp/x/mujoco/libmujoco.so.$version" "$dest/lib/"
ln -s "libmujoco.so.$version" "$dest/lib/libmujoco.so"
touch "$dest/.verified-$sha256"
echo "setup.sh: MuJoCo $version installed in $dest" >&2

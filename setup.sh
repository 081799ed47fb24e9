#!/usr/bin/env bash
# One-time, idempotent set-up for gyro-rig: fetches MuJoCo 3.17.0's C library from the
# official `mujoco==3.17.0` wheel on PyPI for this platform, verifies the wheel by SHA-256,
# and unpacks the shared library and headers into third_party/mujoco/ (git-ignored). Cargo
# finds it through .cargo/config.toml (MUJOCO_DYNAMIC_LINK_DIR) and build.rs (rpath), so
# afterwards plain `cargo build --release` / `cargo test --release` need no environment
# variables.
#
# Supported platforms (one wheel each, pinned by SHA-256 below):
#   Linux x86_64, Linux aarch64, macOS arm64 (Apple silicon).
# Anything else stops with an error that says so.
#
#   ./setup.sh                          set up for this machine
#   ./setup.sh --print-wheel OS ARCH    print the wheel, its SHA-256 and the library it holds
#                                       for `uname -s` = OS and `uname -m` = ARCH, download
#                                       nothing (exit 1 for an unsupported platform)
#   ./setup.sh --for OS ARCH            unpack that platform's library instead of this
#                                       machine's (for cross-compiling)
#
# Written for bash 3.2 (macOS's /bin/bash) and later.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
dest="$here/third_party/mujoco"
version=3.17.0

# select_wheel OS ARCH: sets wheel, sha256, platform (pip's --platform tag), lib (the shared
# library inside the wheel, under mujoco/) and lib_dest (its place under lib/: the linker
# records the library's install name, which on macOS is
# @rpath/mujoco.framework/Versions/A/libmujoco.3.17.0.dylib, so the file must sit at that
# path below an rpath entry); returns 1 for an unsupported platform.
select_wheel() {
  case "$1/$2" in
    Linux/x86_64)
      platform=manylinux_2_28_x86_64
      wheel=mujoco-3.17.0-cp311-cp311-manylinux_2_27_x86_64.manylinux_2_28_x86_64.whl
      sha256=d66928d86a2d1b601bbaa4dc11db50214d17d5301bb8afd84721313b67ff0874
      lib=libmujoco.so.3.17.0
      lib_dest=libmujoco.so.3.17.0
      link_name=libmujoco.so
      ;;
    Linux/aarch64)
      platform=manylinux_2_28_aarch64
      wheel=mujoco-3.17.0-cp311-cp311-manylinux_2_27_aarch64.manylinux_2_28_aarch64.whl
      sha256=91a70ed9979c383ff1f5c03f25cc2e1280a8254c1a8e558d5dd7f4184f01efc9
      lib=libmujoco.so.3.17.0
      lib_dest=libmujoco.so.3.17.0
      link_name=libmujoco.so
      ;;
    Darwin/arm64)
      platform=macosx_11_0_arm64
      wheel=mujoco-3.17.0-cp311-cp311-macosx_11_0_arm64.whl
      sha256=6c324addca24a24a7b0beff2ec49300e9d4481fd8ccd611514ba7ea8e4a5e870
      lib=libmujoco.3.17.0.dylib
      lib_dest=mujoco.framework/Versions/A/libmujoco.3.17.0.dylib
      link_name=libmujoco.dylib
      ;;
    *)
      return 1
      ;;
  esac
}

unsupported() {
  echo "setup.sh: unsupported platform: $1 $2 (uname -s, uname -m)." >&2
  echo "setup.sh: MuJoCo $version is set up for Linux x86_64, Linux aarch64 and macOS arm64 only." >&2
  echo "setup.sh: elsewhere, build MuJoCo $version yourself and point MUJOCO_DYNAMIC_LINK_DIR at its lib/." >&2
  exit 1
}

if [ "${1:-}" = "--print-wheel" ]; then
  [ $# -eq 3 ] || { echo "usage: setup.sh --print-wheel OS ARCH   (e.g. \$(uname -s) \$(uname -m))" >&2; exit 2; }
  select_wheel "$2" "$3" || unsupported "$2" "$3"
  echo "wheel $wheel"
  echo "sha256 $sha256"
  echo "platform $platform"
  echo "library mujoco/$lib -> third_party/mujoco/lib/$lib_dest"
  exit 0
elif [ "${1:-}" = "--for" ] && [ $# -eq 3 ]; then
  os=$2
  arch=$3
elif [ $# -gt 0 ]; then
  echo "usage: setup.sh [--print-wheel OS ARCH | --for OS ARCH]" >&2
  exit 2
else
  os=$(uname -s)
  arch=$(uname -m)
fi

select_wheel "$os" "$arch" || unsupported "$os" "$arch"

if [ -f "$dest/lib/$lib_dest" ] && [ -f "$dest/.verified-$sha256" ]; then
  exit 0 # already done
fi

py=$(command -v python3 || command -v python || true)
[ -n "$py" ] || { echo "setup.sh: python3 with pip is needed to fetch the MuJoCo wheel" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "setup.sh: fetching $wheel from PyPI ($os $arch)" >&2
"$py" -m pip download --quiet --no-deps --only-binary=:all: \
  --platform "$platform" --python-version 3.11 --implementation cp --abi cp311 \
  "mujoco==$version" -d "$tmp"
[ -f "$tmp/$wheel" ] || { echo "setup.sh: expected $wheel, got: $(ls "$tmp")" >&2; exit 1; }
# hashlib rather than sha256sum: macOS has only shasum.
got=$("$py" -c 'import hashlib, sys; print(hashlib.sha256(open(sys.argv[1], "rb").read()).hexdigest())' "$tmp/$wheel")
if [ "$got" != "$sha256" ]; then
  echo "setup.sh: SHA-256 mismatch for $wheel: expected $sha256, got $got" >&2
  exit 1
fi
"$py" - "$tmp/$wheel" "$tmp/x" "mujoco/$lib" <<'PY'
import sys, zipfile
with zipfile.ZipFile(sys.argv[1]) as z:
    names = z.namelist()
    if sys.argv[3] not in names:
        sys.exit(f"setup.sh: {sys.argv[3]} not in the wheel")
    for n in names:
        if n == sys.argv[3] or n.startswith("mujoco/include/"):
            z.extract(n, sys.argv[2])
PY
rm -rf "$dest"
mkdir -p "$dest/lib/$(dirname "$lib_dest")"
mv "$tmp/x/mujoco/include" "$dest/include"
mv "$tmp/x/mujoco/$lib" "$dest/lib/$lib_dest"
ln -s "$lib_dest" "$dest/lib/$link_name"
touch "$dest/.verified-$sha256"
echo "setup.sh: MuJoCo $version installed in $dest" >&2

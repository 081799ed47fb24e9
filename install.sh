#!/usr/bin/env bash
# Installs `rig` so that it runs without this checkout:
#
#   ./install.sh PREFIX             e.g. ./install.sh ~/.local   (then ~/.local/bin on PATH)
#   ./install.sh --no-build PREFIX  install target/release/rig as it is (under $CARGO_TARGET_DIR
#                                   if that is set)
#
# puts PREFIX/bin/rig and the MuJoCo library in PREFIX/lib. The binary's first run-time
# search path is <its directory>/../lib (see build.rs), so PREFIX/bin/rig loads
# PREFIX/lib's MuJoCo; the built-in model and scenarios are compiled into the binary.
# Builds the release binary first if needed (./setup.sh must have run).
#
# Written for bash 3.2 (macOS's /bin/bash) and later.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=1
if [ "${1:-}" = "--no-build" ]; then
  build=0
  shift
fi
if [ $# -ne 1 ] || [ -z "$1" ] || [ "${1#-}" != "$1" ]; then
  echo "usage: install.sh [--no-build] PREFIX   (installs PREFIX/bin/rig and PREFIX/lib/<MuJoCo library>)" >&2
  exit 2
fi
mkdir -p "$1"
prefix=$(cd "$1" && pwd)
src="$here/third_party/mujoco/lib"
case "$(uname -s)" in
  # The name the binary asks for: the library's install name (macOS) or soname (Linux).
  Darwin) lib=mujoco.framework/Versions/A/libmujoco.3.17.0.dylib ;;
  *) lib=libmujoco.so.3.17.0 ;;
esac
[ -f "$src/$lib" ] || { echo "install.sh: $src/$lib missing: run ./setup.sh first" >&2; exit 1; }
if [ "$build" = 1 ]; then
  (cd "$here" && cargo build --release --bin rig)
fi
binary="${CARGO_TARGET_DIR:-$here/target}/release/rig"
[ -x "$binary" ] || { echo "install.sh: $binary missing: run cargo build --release" >&2; exit 1; }
mkdir -p "$prefix/bin" "$prefix/lib/$(dirname "$lib")"
# Copy to a temporary name, then rename: a running `rig` is not overwritten in place.
cp "$binary" "$prefix/bin/.rig.tmp" && mv -f "$prefix/bin/.rig.tmp" "$prefix/bin/rig"
cp "$src/$lib" "$prefix/lib/$lib.tmp" && mv -f "$prefix/lib/$lib.tmp" "$prefix/lib/$lib"
echo "install.sh: installed $prefix/bin/rig (MuJoCo in $prefix/lib)" >&2
case ":$PATH:" in
  *":$prefix/bin:"*) ;;
  *) echo "install.sh: add $prefix/bin to PATH, e.g. export PATH=\"$prefix/bin:\$PATH\"" >&2 ;;
esac

#!/usr/bin/env bash
# The gyro_rig wheel a package index takes, into target/dist/ (its path printed on stdout):
#
#   scripts/wheel.sh
#
# On Linux, manylinux_2_28 as MuJoCo's own wheels are: maturin builds the extension in the
# release profile (the rig's library and the other dependencies are the workspace build's, so
# only the extension's own crate is compiled again) and links it with scripts/zig-cc, zig's
# linker against glibc 2.28's symbol versions; the wheel carries the MuJoCo library beside the
# module (python/build.rs). maturin tags it (--compatibility manylinux_2_28); PyPA's auditwheel
# then checks the tag from the wheel's contents: every versioned symbol the module and MuJoCo
# take from the system within the manylinux_2_28 policy, and no library outside the wheel but
# the policy's (exit 1 otherwise). python/tests/test_wheel.py installs it in a fresh virtual
# environment and runs it. Linked by the machine's own linker instead, the module takes
# glibc 2.34-2.35 symbols (pthread_*, hypot) and auditwheel finds manylinux_2_35 at best.
#
# On macOS: maturin's default wheel (macosx tag), not checked here.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
./setup.sh
py=$(scripts/venv.sh)
bin=$(dirname "$py")
out=target/dist
mkdir -p "$out"
rm -f "$out"/gyro_rig-*.whl
case "$(uname -s)" in
  Linux)
    tag=manylinux_2_28_$(uname -m)
    PATH="$bin:$PATH" maturin build --quiet --release -m python/Cargo.toml -i "$py" -o "$out" \
      --compatibility manylinux_2_28 --auditwheel skip -- -C "linker=$PWD/scripts/zig-cc" >&2
    wheel=$(ls "$out"/gyro_rig-*-"$tag".whl)
    "$bin/auditwheel" show --json "$wheel" | "$py" -c '
import json, sys
tag, d = sys.argv[1], json.load(sys.stdin)
got, outside = d["overall_tag"], sorted(d["external_libs"])
problems = []
if got != tag:
    problems.append(f"auditwheel: the wheel is {got}, not {tag}")
if outside:
    problems.append(f"auditwheel: libraries outside the wheel and the policy: {outside}")
if problems:
    sys.exit("scripts/wheel.sh: " + "; ".join(problems))
' "$tag"
    ;;
  Darwin)
    PATH="$bin:$PATH" maturin build --quiet --release -m python/Cargo.toml -i "$py" -o "$out" >&2
    wheel=$(ls "$out"/gyro_rig-*.whl)
    ;;
  *)
    echo "scripts/wheel.sh: $(uname -s): no wheel for this platform (Linux and macOS only)" >&2
    exit 1
    ;;
esac
echo "scripts/wheel.sh: $wheel" >&2
echo "$(pwd)/$wheel"

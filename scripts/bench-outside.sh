#!/usr/bin/env bash
# Benchmarks of the outside-controller paths (README, Speed), each against a baseline measured
# in the same run:
#   1. lock-step over loopback with the Python client: control periods per second, against the
#      rig's own law's steps per second (`rig run`, same scenario);
#   2. `rig serve --realtime` at 300 Hz (every step of the paper's 1/300-s timestep) for
#      REALTIME_S seconds (default 60): overruns and lateness p50/p99/max;
#   3. the FMU's cost per fmi2DoStep from a native caller against the rig's step
#      (fmu/examples/step_cost.rs).
# FIFO=1 runs the rig and the client under SCHED_FIFO (chrt -f 10; root): on a machine whose
# cores other work keeps busy, that stands in for "an otherwise idle core".
#
#   scripts/bench-outside.sh            # after cargo build --release --workspace
#   REALTIME_S=10 FIFO=1 scripts/bench-outside.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
rig=target/release/rig
realtime_s=${REALTIME_S:-60}
pre=()
[ "${FIFO:-0}" = 1 ] && pre=(chrt -f 10)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
field() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {}, {'d': d}))" "$@"; }

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"
"${pre[@]}" "$rig" run --mode positional --set sim.duration_s=60 --no-record --no-plots --json --out "$out/run" > "$out/run.json"
echo "1. rig run (built-in law):       $(field "$out/run.json" "round(d['steps'] / d['wall_time_s'])") steps/s (wall, set-up included)"
"${pre[@]}" "$rig" serve --mode positional --set sim.duration_s=60 --listen 127.0.0.1:0 --no-record --no-plots --json --out "$out/serve" > /dev/null 2> "$out/serve.err" &
until grep -q "listening on" "$out/serve.err" 2>/dev/null; do sleep 0.05; done
addr=$(sed -n 's/^rig serve: listening on \([^ ]*\).*/\1/p' "$out/serve.err")
"${pre[@]}" python3 examples/lockstep_positional.py "$addr" --quiet > /dev/null
wait
s="$out/serve/paper-positional-phase0.json"
echo "   rig serve + Python client:    $(field "$s" "round(d['controller']['periods_per_s'])") control periods/s over the exchange; lateness ms $(field "$s" "d['controller']['lateness_ms']")"

"$rig" serve --mode positional --set "sim.duration_s=$realtime_s" --set sim.settle_s=0 --listen 127.0.0.1:0 --realtime --no-record --no-plots --json --out "$out/rt" > /dev/null 2> "$out/rt.err" &
until grep -q "listening on" "$out/rt.err" 2>/dev/null; do sleep 0.05; done
addr=$(sed -n 's/^rig serve: listening on \([^ ]*\).*/\1/p' "$out/rt.err")
fifo=(); [ "${FIFO:-0}" = 1 ] && fifo=(--fifo)
python3 examples/lockstep_positional.py "$addr" --quiet "${fifo[@]}" > /dev/null
wait
r="$out/rt/paper-positional-phase0.json"
echo "2. --realtime 300 Hz, ${realtime_s} s:     $(field "$r" "d['controller']['control_periods']") periods, $(field "$r" "d['controller']['overruns']") overruns, lateness ms $(field "$r" "d['controller']['lateness_ms']"), rig $(field "$r" "d['controller']['scheduling']")"

"$rig" fmu --mode positional --out "$out/positional.fmu" > /dev/null
echo "3. FMU:"
"${pre[@]}" target/release/examples/step_cost "$out/positional.fmu" 3 | sed 's/^/   /'

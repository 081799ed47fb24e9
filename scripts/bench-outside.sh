#!/usr/bin/env bash
# Benchmarks of the outside-controller paths (docs/speed.md), each against a baseline measured
# in the same run:
#   1. lock-step over loopback with the Python client: control periods per second, against the
#      rig's own law's steps per second (`rig run`, same scenario);
#   2. `rig serve --realtime --start wait` at 300 Hz (every step of the paper's 1/300-s
#      timestep) for REALTIME_S seconds (default 60), the Python client with --realtime:
#      overruns and lateness p50/p99/max, with where the time went (the pacing sleep's wake-up,
#      the round trip, the rig's own step), the load average at the start and the time the
#      hypervisor stole during the run, so that a measurement on a loaded machine is recognisable;
#   3. the FMU's cost per fmi2DoStep from a native caller against the rig's step
#      (fmu/examples/step_cost.rs).
# FIFO=1 runs part 1 under SCHED_FIFO too (chrt -f 10; root). Part 2 always asks for it (the rig
# and the client each say what they got).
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

load0=$(cut -d' ' -f1-3 /proc/loadavg)
"$rig" serve --mode positional --set "sim.duration_s=$realtime_s" --set sim.settle_s=0 --listen 127.0.0.1:0 --realtime --start wait --no-record --no-plots --json --out "$out/rt" > /dev/null 2> "$out/rt.err" &
until grep -q "listening on" "$out/rt.err" 2>/dev/null; do sleep 0.05; done
addr=$(sed -n 's/^rig serve: listening on \([^ ]*\).*/\1/p' "$out/rt.err")
python3 examples/lockstep_positional.py "$addr" --realtime > /dev/null 2> "$out/client.err"
wait
r="$out/rt/paper-positional-phase0.json"
python3 - "$r" "$realtime_s" "$load0" "$out/client.err" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
c = d["controller"]
ms = lambda k: "p50 {p50:.3f}  p99 {p99:.3f}  max {max:.3f} ms".format(**c[k])
m, th = c["machine"], c["thread"]
print(f"2. --realtime 300 Hz, {sys.argv[2]} s:     {c['answers']} answers of {c['control_periods']} periods, "
      f"overruns {c['overruns']} (goal 0), lateness {ms('lateness_ms')} (goal p99 < 1 ms)")
print(f"   load average at start {sys.argv[3]}; hypervisor steal during the run {m['steal_s']:.2f} s (all cores)")
print(f"   pacing wake-up {ms('send_late_ms')}; round trip {ms('round_trip_ms')}; rig's own step {ms('rig_work_ms')}")
print(f"   rig behind the wall clock {c['rig_behind_wall_clock']}; overrun samples {c['overrun_samples']}")
print(f"   rig: {c['scheduling']}, memory {c['memory']}; its thread {th['minor_page_faults']}/{th['major_page_faults']} "
      f"minor/major page faults, {th['involuntary_context_switches']} involuntary context switches, "
      f"{th['run_queue_wait_ms']} ms waiting on the run queue")
for line in open(sys.argv[4]):
    if "real-time" in line or "refused" in line or "not locked" in line or "page faults" in line:
        print("   client: " + line.strip().removeprefix("lockstep: "))
PY

"$rig" fmu --mode positional --out "$out/positional.fmu" > /dev/null
echo "3. FMU:"
"${pre[@]}" target/release/examples/step_cost "$out/positional.fmu" 3 | sed 's/^/   /'

#!/usr/bin/env bash
# The Slurm recipe of docs/sweeps.md, run for real on a single-node cluster started just for it.
#
# 1. Installs Debian's slurm-wlm and munge with apt-get when they are missing (needs root).
# 2. In a temporary directory: a munge key and munged on a private socket; a slurm.conf for this
#    host alone (proctrack/linuxproc, task/none, no accounting, no cgroups) on private ports;
#    slurmctld and slurmd in the foreground of background jobs.
# 3. Submits that page's job array (`sbatch --array`, each task `rig sweep --shard I/N` into
#    its own directory), waits for it, and runs `rig sweep merge` on the shard directories.
# 4. Runs the same sweep locally in one process and compares:
#    - the merged sweep.csv with the local one byte for byte in every column except
#      wall_time_s (the only field that depends on the machine's load);
#    - the merged rows with the shards' own rows byte for byte, wall time included (the merge
#      copies values, it must not re-round them).
# 5. The same for a test programme: a 2-task array of `rig programme run --shard I/2`, merged,
#    against a local run (results.json equal but for `timing`, the plots byte for byte).
# 6. Tears everything down (daemons stopped by their process ids, the directory removed) and
#    exits non-zero on any mismatch or failure.
#
# Environment: RIG (a rig binary to use instead of installing target/release/rig, which is
# built when missing, with ./install.sh into the temporary directory),
# SLURM_TEST_PORT (slurmctld's port, slurmd uses the next one; default 16817),
# SLURM_TEST_KEEP=1 keeps the temporary directory for inspection.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
repo=$(pwd)
say() { echo "slurm-test: $*" >&2; }
fail() { say "FAIL: $*"; exit 1; }

# ---- 1. packages -------------------------------------------------------------------------
PATH=$PATH:/usr/sbin:/sbin
need=()
for bin in sbatch squeue slurmctld slurmd; do command -v "$bin" >/dev/null || need+=(slurm-wlm); done
for bin in munged mungekey; do command -v "$bin" >/dev/null || [ -x "/usr/sbin/$bin" ] || need+=(munge); done
if [ ${#need[@]} -gt 0 ]; then
    [ "$(id -u)" = 0 ] || fail "slurm-wlm and munge are not installed and this is not root (apt-get needs root)"
    say "installing slurm-wlm munge (apt-get)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
fi

rig=${RIG:-$repo/target/release/rig}
if [ ! -x "$rig" ]; then
    say "building $rig (cargo build --release)"
    cargo build --release --bin rig
fi
rig=$(cd "$(dirname "$rig")" && pwd)/$(basename "$rig")

# ---- 2. a single-node cluster in a temporary directory -------------------------------------
tmp=$(mktemp -d /tmp/gyro-rig-slurm.XXXXXX)
chmod 0755 "$tmp"
pids=()
cleanup() {
    local rc=$?
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
    for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
    if [ "${SLURM_TEST_KEEP:-0}" = 1 ]; then say "kept $tmp"; else rm -rf "$tmp"; fi
    [ $rc = 0 ] && say "PASS" || say "exit $rc"
    exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

node=$(hostname -s)
cpus=$(nproc)
port=${SLURM_TEST_PORT:-16817}
user=$(id -un)
mkdir -p "$tmp"/{munge,state,spool,log,work,prefix/bin}
# rig on PATH for the jobs as docs/sweeps.md says: installed into a prefix (./install.sh), or, when
# RIG names another binary (a test double), that binary linked into the prefix.
if [ -n "${RIG:-}" ]; then
    ln -s "$rig" "$tmp/prefix/bin/rig"
else
    ./install.sh --no-build "$tmp/prefix" >"$tmp/log/install.log" 2>&1 || { cat "$tmp/log/install.log" >&2; fail "install.sh failed"; }
fi
chmod 0711 "$tmp/munge"

mungekey --create --keyfile="$tmp/munge/munge.key" --force
chmod 0600 "$tmp/munge/munge.key"
# --force: the key and socket live under /tmp, which munged would otherwise reject.
munged --force --socket="$tmp/munge/munge.sock" --key-file="$tmp/munge/munge.key" \
    --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/seed" \
    --foreground >"$tmp/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$tmp/munge/munge.sock" ] && break; sleep 0.1; done
[ -S "$tmp/munge/munge.sock" ] || fail "munged did not start: $(cat "$tmp/log/munged.log" 2>/dev/null)"

cat >"$tmp/slurm.conf" <<EOF
ClusterName=gyro-rig-test
SlurmctldHost=$node
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.sock
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
NodeName=$node CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$tmp/slurm.conf

slurmctld -D -i >"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N "$node" >"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)
up=0
for _ in $(seq 100); do
    if sinfo -h -N -o '%t' 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then up=1; break; fi
    sleep 0.2
done
if [ $up != 1 ]; then
    tail -n 20 "$tmp"/log/* >&2 || true
    fail "the single-node cluster did not come up (node state: $(sinfo -h -N -o '%t' 2>&1))"
fi
say "cluster up: node $node, $cpus CPUs, slurmctld on port $port"

# ---- 3. docs/sweeps.md's job array ----------------------------------------------------------
# A tiny sweep: 6 points of 20 simulated seconds on 3 shards.
scenario=$repo/scenarios/paper-positional-phase0.toml
sweep_args=(--scenario "$scenario" --set sim.duration_s=20 --set sim.settle_s=5
    --param motion.roll_phase_deg --values 0:300:60)
shards=3
cd "$tmp/work"
cat >sweep-array.sh <<EOF
#!/bin/bash
#SBATCH --array=1-$shards
#SBATCH --cpus-per-task=1
#SBATCH --output=$tmp/log/task-%A_%a.out
export PATH="$tmp/prefix/bin:\$PATH"          # ./install.sh $tmp/prefix
rig sweep ${sweep_args[*]} \\
  --jobs "\$SLURM_CPUS_PER_TASK" --shard "\$SLURM_ARRAY_TASK_ID/\$SLURM_ARRAY_TASK_COUNT" --out "sweep/shard-\$SLURM_ARRAY_TASK_ID"
EOF
job=$(timeout 300 sbatch --parsable --wait sweep-array.sh) || {
    tail -n 20 "$tmp"/log/* >&2 || true
    fail "the job array failed (sbatch --wait: job ${job:-?})"
}
say "job array $job done"
for i in $(seq "$shards"); do
    [ -f "sweep/shard-$i/sweep.json" ] || { cat "$tmp"/log/task-* >&2 || true; fail "shard $i wrote no sweep.json"; }
done
"$rig" sweep merge sweep/shard-* --out sweep/all >/dev/null

# ---- 4. against a local sweep ---------------------------------------------------------------
"$rig" sweep "${sweep_args[@]}" --jobs 1 --out local >/dev/null
header=$(head -n 1 local/sweep.csv)
[ "${header##*,}" = wall_time_s ] || fail "sweep.csv's last column is ${header##*,}, not wall_time_s"
without_wall() { sed 's/,[^,]*$//' "$1"; }
if ! diff <(without_wall local/sweep.csv) <(without_wall sweep/all/sweep.csv) >&2; then
    fail "merged sweep.csv differs from the local sweep's (above)"
fi
if ! diff <(tail -q -n +2 sweep/shard-*/sweep.csv | sort -t, -k1,1n) <(tail -n +2 sweep/all/sweep.csv) >&2; then
    fail "merged rows differ from the shards' rows (above)"
fi
rows=$(($(wc -l <sweep/all/sweep.csv) - 1))
[ "$rows" = 6 ] || fail "merged sweep has $rows rows, expected 6"
grep -q '"statistics"' sweep/all/sweep.json || fail "merged sweep.json has no statistics"
say "merged sweep.csv ($rows rows from $shards array tasks) equals the local sweep"

# ---- 5. a test programme on a 2-task array ---------------------------------------------------
# The same recipe for `rig programme`: a 2-task array, each `rig programme run --shard I/2`, then
# `rig programme merge`, against a local one-process run: results.json equal in everything but
# `timing` (the only machine-dependent part), the plots byte for byte.
cat >programme.toml <<'EOF'
name = "slurm-check"
[[test]]
name = "phases"
scenario = "paper-positional-phase0"
set = { "sim.duration_s" = 20.0, "sim.settle_s" = 5.0 }
sweep = { "motion.roll_phase_deg" = [0.0, 90.0, 180.0] }
[[test.criterion]]
field = "drift_deg_per_h"
comparison = "abs<="
limit = 4.0
unit = "deg/10min"
[[test]]
name = "seeds"
scenario = "paper-positional-phase90"
set = { "sim.duration_s" = 20.0, "sim.settle_s" = 5.0, "sensor.noise_deg_rms" = 0.01 }
monte_carlo = { "sensor.seed" = [1, 2] }
[[test.criterion]]
field = "drift_deg_per_h"
within_percent = 50.0
EOF
cat >programme-array.sh <<EOF
#!/bin/bash
#SBATCH --array=1-2
#SBATCH --cpus-per-task=1
#SBATCH --output=$tmp/log/programme-%A_%a.out
export PATH="$tmp/prefix/bin:\$PATH"
rig programme run programme.toml --jobs "\$SLURM_CPUS_PER_TASK" \\
  --shard "\$SLURM_ARRAY_TASK_ID/\$SLURM_ARRAY_TASK_COUNT" --out "programme/shard-\$SLURM_ARRAY_TASK_ID"
EOF
job=$(timeout 300 sbatch --parsable --wait programme-array.sh) || {
    tail -n 20 "$tmp"/log/* >&2 || true
    fail "the programme's job array failed (sbatch --wait: job ${job:-?})"
}
say "programme job array $job done"
"$rig" programme merge programme/shard-1 programme/shard-2 --out programme/all >/dev/null ||
    fail "rig programme merge failed"
"$rig" programme run programme.toml --jobs 1 --out programme/local >/dev/null || fail "local programme run failed"
python3 - programme/local/results.json programme/all/results.json <<'EOF' || fail "merged programme results differ from the local run's (above)"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for r in (a, b):
    r.pop("timing")
if a != b:
    for k in a:
        if a[k] != b.get(k):
            print(f"results.json differs at {k}:\n  local  {json.dumps(a[k])[:400]}\n  merged {json.dumps(b.get(k))[:400]}", file=sys.stderr)
    sys.exit(1)
EOF
for f in programme/local/plots/*.png; do
    cmp -s "$f" "programme/all/plots/$(basename "$f")" || fail "plot $(basename "$f") differs between the merge and the local run"
done
grep -q '"verdict": "pass"' programme/all/results.json || fail "merged programme verdict is not pass"
say "merged programme (2 array tasks) equals the local run (results.json but timing, plots byte for byte)"

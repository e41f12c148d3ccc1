#!/usr/bin/env bash
# The quick DAG through the SLURM profile (workflow/profiles/slurm) on a real single-node SLURM started here,
# and its tables compared byte for byte with a local `snakemake -c2` run of the same DAG.
#
# The cluster: slurmctld and slurmd as root, one partition holding this machine's cores and memory, munge for
# authentication, no accounting database (so `sacct` reports nothing: the profile polls with squeue). slurm-wlm
# and munge are installed with apt-get when missing. Everything is stopped and removed on exit, whatever
# happens (daemons by their pid files, our /etc/slurm/slurm.conf, the work folder).
#
# Skipped, with one line saying why, where SLURM cannot be had: not root, no apt-get, the install fails, or
# a SLURM of the machine's own is configured (/etc/slurm/slurm.conf that this script did not write).
#   bash .ci/slurm_test.sh            (from anywhere; CI calls it from .ci/run)
# Environment: SLURM_TEST_TARGETS (default all: the whole quick DAG; `table1` is a 3-job smoke run),
# SLURM_TEST_TIMEOUT_S (each run's limit, default 1800), SLURM_TEST_KEEP=1 keeps the work folder.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$PWD
TIMEOUT_S=${SLURM_TEST_TIMEOUT_S:-1800}
read -r -a TARGETS <<<"${SLURM_TEST_TARGETS:-all}"
OVERRIDES='overrides=["experiment=quick","rate.latency_mode=fixed"]'
CONF=/etc/slurm/slurm.conf
MARK="# written by obstacle_phase .ci/slurm_test.sh"

say() { echo "slurm test: $*"; }
skip() { say "SKIPPED: $*"; exit 0; }

[ "$(id -u)" = 0 ] || skip "needs root (it starts slurmctld and slurmd)"
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
    command -v apt-get >/dev/null || skip "slurm-wlm and munge are not installed and there is no apt-get"
    say "installing slurm-wlm and munge (apt-get)"
    if ! { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge; } \
        >/tmp/obstacle-phase-slurm-apt.log 2>&1; then
        tail -5 /tmp/obstacle-phase-slurm-apt.log
        skip "apt-get install slurm-wlm munge failed (log above)"
    fi
fi
if [ -e "$CONF" ] && ! head -1 "$CONF" | grep -qF "$MARK"; then
    skip "$CONF exists: this machine has a SLURM of its own, not ours to reconfigure"
fi

WORK=$(mktemp -d "${TMPDIR:-/tmp}/obstacle-phase-slurm.XXXXXX")
STARTED_MUNGE=""
cleanup() {
    local rc=$?
    set +e
    if [ -f "$WORK/slurmctld.pid" ]; then
        SLURM_CONF=$CONF scancel --quiet --user=root 2>/dev/null
    fi
    for d in slurmd slurmctld; do
        if [ -f "$WORK/$d.pid" ]; then
            pid=$(cat "$WORK/$d.pid")
            kill "$pid" 2>/dev/null
            for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
            kill -9 "$pid" 2>/dev/null
        fi
    done
    if [ -n "$STARTED_MUNGE" ] && [ -f /run/munge/munged.pid ]; then
        kill "$(cat /run/munge/munged.pid)" 2>/dev/null
    fi
    if [ -f "$CONF" ] && head -1 "$CONF" | grep -qF "$MARK"; then rm -f "$CONF"; fi
    if [ "$rc" != 0 ]; then
        for f in "$WORK"/slurmctld.log "$WORK"/slurmd.log; do
            [ -f "$f" ] && { echo "--- tail of $f"; tail -15 "$f"; }
        done
    fi
    if [ "${SLURM_TEST_KEEP:-}" = 1 ]; then say "work folder kept: $WORK"; else rm -rf "$WORK"; fi
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# munge: the machine's own daemon when one answers, else one started here (and stopped on exit)
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    mkdir -p /run/munge /var/log/munge /var/lib/munge
    [ -s /etc/munge/munge.key ] || mungekey --create 2>/dev/null || create-munge-key -f
    if id munge >/dev/null 2>&1; then
        chown munge:munge /run/munge /var/log/munge /var/lib/munge /etc/munge /etc/munge/munge.key
        runuser -u munge -- munged
    else
        munged --force
    fi
    STARTED_MUNGE=1
    for _ in $(seq 25); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.2; done
    munge -n | unmunge >/dev/null || { say "FAILED: munged does not answer"; exit 1; }
fi

# two free TCP ports on the loopback for slurmctld and slurmd
read -r CTLD_PORT SLURMD_PORT < <(python3 - <<'EOF'
import socket
socks = [socket.socket() for _ in range(2)]
for s in socks:
    s.bind(("127.0.0.1", 0))
print(*(s.getsockname()[1] for s in socks))
EOF
)
HOST=$(hostname -s)
CPUS=$(nproc)
MEM_MB=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' | head -1)
mkdir -p "$WORK/state" "$WORK/spool" /etc/slurm
cat >"$CONF" <<EOF
$MARK
ClusterName=obstaclephase
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/slurmctld.log
SlurmdLogFile=$WORK/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
# a finished job stays visible to squeue this long (s): the plugin's squeue polling needs it
MinJobAge=300
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
# the batch jobs' own srun reads the config from its default place: the jobstep plugin drops SLURM_* variables
export SLURM_CONF=$CONF
slurmctld -i
slurmd
for _ in $(seq 60); do
    state=$(sinfo -h -o %T 2>/dev/null | head -1)
    [ "$state" = idle ] && break
    sleep 0.5
done
[ "${state:-}" = idle ] || { say "FAILED: the node did not come up (state '${state:-none}')"; exit 1; }
say "single-node SLURM up: node $HOST, $CPUS CPUs, $MEM_MB MB, partition local"

copy() {
    mkdir -p "$1"
    cp "$REPO/Snakefile" "$1/"
    cp -r "$REPO/workflow" "$REPO/conf" "$REPO/src" "$1/"
    find "$1" \( -name __pycache__ -o -name '*.egg-info' \) -prune -exec rm -rf {} +
    rm -rf "$1/.snakemake"
}
run_in() {  # run_in FOLDER LOG snakemake-args...: the copy's own code, no public dataset, a time limit
    local dir=$1 log=$2
    shift 2
    (cd "$dir" && PYTHONPATH="$dir/src" NUMBA_CACHE_DIR="$dir/.numba" OBSTACLE_PHASE_EXTERNAL=off \
        timeout "$TIMEOUT_S" snakemake "$@" --config "$OVERRIDES" >"$log" 2>&1)
}

copy "$WORK/slurm"
copy "$WORK/local"
t0=$(date +%s)
if ! run_in "$WORK/slurm" "$WORK/slurm.log" --workflow-profile workflow/profiles/slurm "${TARGETS[@]}" \
    --slurm-init-seconds-before-status-checks 2; then
    tail -40 "$WORK/slurm.log"
    say "FAILED: the quick DAG through the SLURM profile (log above)"
    exit 1
fi
t_slurm=$(($(date +%s) - t0))
submitted=$(grep -c "has been submitted with SLURM jobid" "$WORK/slurm.log" || true)
planned=$(awk '/^total/ {print $2; exit}' "$WORK/slurm.log")
local_rules=$(grep -c "^localrule " "$WORK/slurm.log" || true)
# every job but the local rule `all` went through sbatch, and slurmctld saw each end with exit status 0
completed=$(grep -c "_job_complete: JobId=[0-9]* WEXITSTATUS 0$" "$WORK/slurmctld.log" || true)
if [ "$submitted" != $((planned - local_rules)) ] || [ "$completed" != "$submitted" ]; then
    say "FAILED: $planned jobs planned, $submitted submitted with sbatch, $completed ended with status 0 in slurmctld"
    exit 1
fi

t0=$(date +%s)
run_in "$WORK/local" "$WORK/local.log" -c2 "${TARGETS[@]}" || { tail -40 "$WORK/local.log"; say "FAILED: local run"; exit 1; }
t_local=$(($(date +%s) - t0))

if ! diff -r "$WORK/local/results/tables" "$WORK/slurm/results/tables" >"$WORK/tables.diff"; then
    head -40 "$WORK/tables.diff"
    say "FAILED: the SLURM run's tables differ from the local run's (diff above)"
    exit 1
fi
n_tables=$(find "$WORK/slurm/results/tables" -type f | wc -l)
[ "$n_tables" -gt 0 ] || { say "FAILED: no table written"; exit 1; }
say "quick DAG through sbatch: $submitted jobs in ${t_slurm} s (local -c2: ${t_local} s); $n_tables tables identical"
echo "1 passed, 0 failed"

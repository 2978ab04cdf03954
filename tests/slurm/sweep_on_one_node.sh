#!/usr/bin/env bash
# A vehsim sweep on a real Slurm cluster: brings up a one-node cluster on localhost from Debian's
# slurm-wlm and munge (its own munged, slurmctld and slurmd, their key, sockets, ports, state and
# logs in one temporary directory; nothing under /etc, /run or /var is touched), submits a sweep
# with tools/slurm/submit-sweep.sh as a 4-task job array and its dependent merge job, waits, and
# checks that the merged database holds what one `vehsim sweep --jobs 1` and `vehsim db merge`
# give. Every daemon it started is stopped on exit.
#
#   tests/slurm/sweep_on_one_node.sh VEHSIM_BIN SOURCE_DIR
#
# Exit 0: passed. Exit 77 (ctest: skipped): a one-node Slurm cannot start here (not root, a
# package missing, a daemon failing), with one line saying why. Exit 1: the cluster ran and the
# sweep on it did not give the database it should.
set -uo pipefail

VEHSIM_BIN=$(realpath "${1:?usage: $0 VEHSIM_BIN SOURCE_DIR}")
SOURCE_DIR=$(realpath "${2:?usage: $0 VEHSIM_BIN SOURCE_DIR}")
UP_TIMEOUT=${UP_TIMEOUT:-60}
JOB_TIMEOUT=${JOB_TIMEOUT:-300}
STEP="init"
T=""
MUNGED_PID="" CTLD_PID="" SLURMD_PID=""
STEPD_BEFORE=""

log() { printf '[%(%H:%M:%S)T] %s\n' -1 "$*" >&2; }

# One clear line, then exit (teardown runs from the EXIT trap): 77 while the cluster comes up
# (skipped: Slurm cannot run here), 1 once it is up (the test failed).
CLUSTER_UP=0
fail() {
    local why="$1" logf="${2:-}" tail_txt=""
    if [[ -n "$logf" && -s "$logf" ]]; then
        tail_txt=" | log tail ($(basename "$logf")): $(tail -n 5 "$logf" | tr '\n' ' ' | tr -s ' ')"
    fi
    if (( CLUSTER_UP )); then
        printf 'FAIL step=%s: %s%s\n' "$STEP" "$why" "$tail_txt" >&2
        exit 1
    fi
    printf 'SKIP: a one-node Slurm cannot start here (step %s): %s%s\n' "$STEP" "$why" "$tail_txt" >&2
    exit 77
}

# kill a pid we started, TERM then KILL, bounded
stop_pid() {
    local pid="$1" i
    [[ -n "$pid" ]] || return 0
    kill -0 "$pid" 2>/dev/null || return 0
    kill -TERM "$pid" 2>/dev/null
    for i in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.2; done
    kill -KILL "$pid" 2>/dev/null
    sleep 0.2
}

# slurmstepd processes daemonize away from slurmd, so track them by pid-set diff
stepd_pids() { pgrep -x slurmstepd 2>/dev/null | sort; }
new_stepds() { comm -13 <(printf '%s\n' $STEPD_BEFORE | sort) <(stepd_pids) | grep -v '^$'; }

descendants() {  # all descendant pids of $1 (job processes under a slurmstepd)
    local c
    for c in $(pgrep -P "$1" 2>/dev/null); do echo "$c"; descendants "$c"; done
}

teardown() {
    local rc=$? left="" p i sig
    trap - EXIT INT TERM
    set +e
    if [[ -n "$CTLD_PID" ]] && kill -0 "$CTLD_PID" 2>/dev/null; then
        timeout 10 scancel --full --quiet --user=root >/dev/null 2>&1   # only our private cluster
        # let cancelled steps wind down cleanly (bounded 10 s)
        for i in $(seq 1 20); do [[ -z "$(new_stepds)" ]] && break; sleep 0.5; done
    fi
    stop_pid "$SLURMD_PID"
    for sig in TERM KILL; do
        # shellcheck disable=SC2046  # word splitting of the pid list is intended
        for p in $(new_stepds); do kill -"$sig" $(descendants "$p") "$p" 2>/dev/null; done
        for i in $(seq 1 20); do [[ -z "$(new_stepds)" ]] && break; sleep 0.25; done
    done
    stop_pid "$CTLD_PID"
    stop_pid "$MUNGED_PID"
    wait 2>/dev/null
    for p in $MUNGED_PID $CTLD_PID $SLURMD_PID $(new_stepds); do
        kill -0 "$p" 2>/dev/null && left+=" $p($(ps -o comm= -p "$p"))"
    done
    if [[ -n "$T" && -d "$T" ]]; then
        if [[ "${KEEP_TMP:-0}" == 1 ]]; then log "keeping $T"; else rm -rf -- "$T"; fi
    fi
    if [[ -n "$left" ]]; then
        printf 'FAIL step=teardown: processes it started still run:%s\n' "$left" >&2
        exit 1  # a daemon left behind is a failure, never a skip
    fi
    log "teardown complete, no slurm/munge processes of ours remain"
    exit "$rc"
}
trap teardown EXIT
trap 'fail "interrupted by a signal"' INT TERM

port_busy() {  # is TCP port $1 in LISTEN state (v4 or v6)?
    local hex; hex=$(printf '%04X' "$1")
    awk -v h=":$hex" 'NR>1 && $4=="0A" && substr($2, length($2)-4)==h {f=1} END{exit !f}' \
        /proc/net/tcp /proc/net/tcp6 2>/dev/null
}
free_port() {  # random free port in 20000-59999, not equal to $1
    local p i
    for i in $(seq 1 200); do
        p=$(( 20000 + RANDOM % 40000 ))
        [[ "$p" != "${1:-}" ]] && ! port_busy "$p" && { echo "$p"; return 0; }
    done
    return 1
}

# wait_until <timeout-s> <cmd...> : poll every 0.5 s; cmd rc 2 = give up now
wait_until() {
    local deadline=$(( SECONDS + $1 )) rc; shift
    while :; do
        "$@"; rc=$?
        (( rc == 0 )) && return 0
        (( rc == 2 || SECONDS >= deadline )) && return 1
        sleep 0.5
    done
}

# ---------------------------------------------------------------- preflight
STEP="preflight"
[[ $EUID -eq 0 ]] || fail "must run as root"
for c in munged munge unmunge mungekey slurmctld slurmd sbatch squeue sinfo scancel scontrol setpriv; do
    command -v "$c" >/dev/null || fail "missing command '$c' (apt-get install slurm-wlm munge)"
done
id munge >/dev/null 2>&1 || fail "no 'munge' user (munge package not installed?)"
# The test stops what it started; it does not share a machine with a Slurm already running.
pgrep -x slurmctld >/dev/null || pgrep -x slurmd >/dev/null && fail "a Slurm daemon already runs on this machine"
STEPD_BEFORE=$(stepd_pids)

# All path components of the munge socket must be world-executable, hence 0755.
T=$(mktemp -d "${TMPDIR:-/tmp}/slurmtest.XXXXXX") || fail "mktemp -d failed"
chmod 0755 "$T"
mkdir -p "$T"/{munge,etc,state,spool,log,run,out} "$T/spool/slurmd.$(hostname -s)"
log "work dir $T"

# ---------------------------------------------------------------- munge
STEP="munge"
MK="$T/munge/munge.key"
MS="$T/munge/munge.socket.2"
mungekey --create --keyfile="$MK" 2>"$T/log/mungekey.err" \
    || dd if=/dev/urandom of="$MK" bs=1 count=1024 status=none \
    || fail "cannot create munge key" "$T/log/mungekey.err"
chown -R munge:munge "$T/munge"
chmod 0755 "$T/munge"          # munged: "execute permissions for all required" on socket dir
chmod 0400 "$MK"
setpriv --reuid=munge --regid=munge --init-groups \
    munged --foreground --socket="$MS" --key-file="$MK" \
           --pid-file="$T/munge/munged.pid" --seed-file="$T/munge/munged.seed" \
           --log-file=/dev/null --num-threads=2 \
    >"$T/log/munged.log" 2>&1 &
MUNGED_PID=$!
wait_until 10 test -S "$MS" || fail "munged did not create socket $MS" "$T/log/munged.log"
munge -S "$MS" -n 2>>"$T/log/munged.log" | unmunge -S "$MS" >"$T/log/unmunge.out" 2>&1 \
    || fail "munge -n | unmunge failed" "$T/log/unmunge.out"
grep -q 'STATUS: *Success' "$T/log/unmunge.out" || fail "unmunge status not Success" "$T/log/unmunge.out"
log "munged ok (pid $MUNGED_PID, socket $MS)"

# ---------------------------------------------------------------- slurm.conf
STEP="slurm.conf"
HOST=$(hostname -s)
[[ -n "$HOST" ]] || fail "hostname -s is empty"
NODELINE=$(slurmd -C 2>"$T/log/slurmd-C.err" | head -n 1)
[[ "$NODELINE" == NodeName=* ]] || fail "slurmd -C gave no NodeName line" "$T/log/slurmd-C.err"
# keep CPUs/Boards/Sockets/Cores/Threads/RealMemory, but force our node name + address
HWSPEC=$(sed -e 's/^NodeName=[^ ]* *//' <<<"$NODELINE")
NCPU=$(sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' <<<"$NODELINE")
CTLD_PORT=$(free_port) || fail "no free TCP port"
SLURMD_PORT=$(free_port "$CTLD_PORT") || fail "no free TCP port"
export SLURM_CONF="$T/etc/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=vehsim-test
# node name = short hostname (slurmctld checks it), addresses forced to loopback
SlurmctldHost=${HOST}(127.0.0.1)
SlurmctldPort=${CTLD_PORT}
SlurmdPort=${SLURMD_PORT}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=${MS}
StateSaveLocation=${T}/state
SlurmdSpoolDir=${T}/spool/slurmd.%n
SlurmctldPidFile=${T}/run/slurmctld.pid
SlurmdPidFile=${T}/run/slurmd.%n.pid
SlurmctldLogFile=${T}/log/slurmctld.log
SlurmdLogFile=${T}/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
# reject impossible requests (e.g. -c 3 on a 2-CPU node) at submit time instead of pending forever
EnforcePartLimits=ALL
MailProg=/bin/true
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=5
NodeName=${HOST} NodeAddr=127.0.0.1 NodeHostname=${HOST} ${HWSPEC} State=UNKNOWN
PartitionName=debug Nodes=${HOST} Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
log "slurm.conf: ctld port $CTLD_PORT, slurmd port $SLURMD_PORT, node: $HOST $HWSPEC"

# ---------------------------------------------------------------- daemons
STEP="slurmctld"
# -i: ignore (nonexistent) saved state, -D: foreground so $! is the daemon
slurmctld -D -i -f "$SLURM_CONF" >"$T/log/slurmctld.stdout" 2>&1 &
CTLD_PID=$!
ctld_up() { kill -0 "$CTLD_PID" 2>/dev/null || return 2; timeout 5 scontrol ping 2>/dev/null | grep -q 'is UP'; }
wait_until 30 ctld_up || { kill -0 "$CTLD_PID" 2>/dev/null \
        && fail "slurmctld not answering 'scontrol ping' after 30s" "$T/log/slurmctld.log" \
        || fail "slurmctld exited" "$T/log/slurmctld.stdout"; }
log "slurmctld up (pid $CTLD_PID)"

STEP="slurmd"
slurmd -D -N "$HOST" -f "$SLURM_CONF" >"$T/log/slurmd.stdout" 2>&1 &
SLURMD_PID=$!
node_idle() {
    kill -0 "$SLURMD_PID" 2>/dev/null || return 2
    [[ "$(timeout 5 sinfo -h -N -n "$HOST" -o '%t' 2>/dev/null)" == "idle" ]]
}
wait_until "$UP_TIMEOUT" node_idle || {
    kill -0 "$SLURMD_PID" 2>/dev/null || fail "slurmd exited" "$T/log/slurmd.log"
    fail "node not idle after ${UP_TIMEOUT}s (state: $(timeout 5 sinfo -h -N -o '%t %E' 2>&1 | head -1))" "$T/log/slurmd.log"
}
log "node $HOST idle (slurmd pid $SLURMD_PID)"


# ---------------------------------------------------------------- the sweep
CLUSTER_UP=1
STEP="submit"
OUT="$T/out"
mkdir -p "$OUT/slurm" "$OUT/reference"
SPEC="$OUT/spec.json"
printf '{"worlds": ["%s"], "racers": ["drone", "car"], "seeds": ["1-2"]}\n' \
    "$SOURCE_DIR/worlds/dd2438/terrainC.json" >"$SPEC"
IDS=$(VEHSIM="$VEHSIM_BIN" "$SOURCE_DIR/tools/slurm/submit-sweep.sh" "$SPEC" "$OUT/slurm" 4 \
      --cpus-per-task=1 --time=10 2>"$T/log/submit.err") || fail "submit-sweep.sh failed" "$T/log/submit.err"
ARRAY_ID=$(awk '{print $2}' <<<"$IDS")
MERGE_ID=$(awk '{print $4}' <<<"$IDS")
log "submitted: $IDS"

STEP="wait-jobs"
queue_empty() {
    local q
    q=$(timeout 5 squeue -h -o '%i %t %r' 2>/dev/null) || return 1
    grep -qE ' PD (PartitionConfig|BadConstraints|DependencyNeverSatisfied|ReqNodeNotAvail|PartitionNodeLimit)' \
        <<<"$q" && return 2
    [[ -z "$q" ]]
}
wait_until "$JOB_TIMEOUT" queue_empty || \
    fail "jobs not done after ${JOB_TIMEOUT}s or stuck: $(timeout 5 squeue -h -o '%i/%t/%r' | tr '\n' ' ')" \
        "$T/log/slurmctld.log"
for id in "$ARRAY_ID" "$MERGE_ID"; do
    states=$(timeout 5 scontrol show job "$id" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | sort -u | tr '\n' ' ')
    [[ "$states" == "JobState=COMPLETED " ]] || \
        fail "job $id ended as '$states'" "$(ls -t "$OUT"/slurm/vehsim-*.out 2>/dev/null | head -1)"
done
log "array $ARRAY_ID and merge $MERGE_ID completed"

STEP="compare"
"$VEHSIM_BIN" sweep "$SPEC" --jobs 1 --out "$OUT/reference/results.jsonl" 2>"$T/log/reference.err" \
    || fail "the reference sweep failed" "$T/log/reference.err"
"$VEHSIM_BIN" db merge "$OUT/reference/results.jsonl" --db "$OUT/reference/sweep.sqlite" 2>>"$T/log/reference.err" \
    || fail "the reference merge failed" "$T/log/reference.err"
# What each race did: every column but where and when it ran (host, start, planning wall clock).
python3 - "$OUT/slurm/sweep.sqlite" "$OUT/reference/sweep.sqlite" >"$T/log/compare.out" 2>&1 <<'PY' \
    || fail "the database from Slurm differs from the one-process sweep's" "$T/log/compare.out"
import sqlite3, sys
cols = ("git_commit, world, vehicle, racer, seed, options, finished, refused, race_time_s, collisions, "
        "path_length_m, trajectory_hash, sweep_run")
def rows(db):
    return sqlite3.connect(db).execute(f"SELECT {cols} FROM runs ORDER BY sweep_run").fetchall()
slurm, one = rows(sys.argv[1]), rows(sys.argv[2])
print(f"{len(slurm)} runs from Slurm, {len(one)} from one process")
for a, b in zip(slurm, one):
    if a != b:
        print("differ:", a, b)
sys.exit(0 if slurm == one and len(one) == 4 and all(r[6] == 1 for r in one) else 1)
PY
ls "$OUT/slurm/ompl/"*.log >/dev/null 2>&1 || fail "the merge job wrote no OMPL benchmark logs"
log "$(cat "$T/log/compare.out")"
echo "OK: a 4-shard sweep on a one-node Slurm cluster merged into the database of a one-process sweep"
exit 0

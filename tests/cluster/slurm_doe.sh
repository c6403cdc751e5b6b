#!/usr/bin/env bash
# The design of experiments under a real Slurm, end to end (issue 20).
#
#   bash tests/cluster/slurm_doe.sh                          # as root
#   CIMT=target/debug/cimt bash tests/cluster/slurm_doe.sh   # with a given binary
#
# Brings up a single-node Slurm on this machine (this host the only node, its cores the CPUs,
# its memory the node's memory), then:
#   1. submits examples/doe_slurm_array.sh as an array of 3 tasks over tests/cluster/plan.toml
#      (12 points of the paper case, a few seconds each), with the merge as a job that depends
#      on the array (--dependency=afterok);
#   2. submits a second array, kills one of its running tasks with `scancel --signal=KILL` once
#      it has written some rows, requeues it (`scontrol requeue`), and checks that the requeued
#      task resumed its file (--resume) without running a finished point again;
#   3. checks both merged results.csv against `cimt doe` run locally on the same plan (the same
#      rows, the timing column `seconds` aside) and that every shard holds exactly its points,
#      each once;
#   4. prints `N passed, M failed` as its last line and exits non-zero on any failure.
#
# Needs root: it installs Debian's slurm-wlm and munge with apt-get when they are missing (the
# package registry must be reachable then) and starts munged, slurmctld and slurmd itself. Run
# as another user it says so and exits 1: it never skips silently.
#
# The cimt binary: $CIMT if set (a path, relative to the current directory or absolute; e.g.
# target/debug/cimt, which `cargo test` builds with the dev profile at opt-level 3), else
# target/release/cimt, built with `cargo build --release --locked` when missing.
#
# Leaves nothing behind but the installed packages: the daemons' configuration, key, state,
# spool and logs, the submit directory and the job logs live in one temporary directory,
# removed on every exit path (trap), after the jobs are cancelled and the daemons stopped.
# KEEP_TMP=1 keeps that directory (its path is printed). The daemons listen on two free ports
# above 20000 and use their own munge socket, so a Slurm or munge already running on the
# machine is not touched. Wall time: about 2 minutes on 2 cores, the apt install included.

set -uo pipefail

T0=$SECONDS
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
PLAN=tests/cluster/plan.toml # relative to the submit directory, as a user would give it
TASKS=3                      # array tasks (shards)
JOB_TIMEOUT=150              # seconds to wait for one array and its merge

PASSED=0
FAILED=0
TMP=""
CREATED_POLICY=0
DAEMON_PIDS=()
JOBS=()

say() { printf 'slurm_doe: %s\n' "$*"; }
pass() {
    PASSED=$((PASSED + 1))
    say "PASS $*"
}
fail() {
    FAILED=$((FAILED + 1))
    say "FAIL $*"
}
# check DESCRIPTION COMMAND...: one test, passed when COMMAND succeeds.
check() {
    local what=$1
    shift
    if "$@"; then pass "$what"; else fail "$what"; fi
}
# fatal MESSAGE: a failure after which nothing else can run; the EXIT trap cleans up.
fatal() {
    fail "$*"
    exit 1
}

show_logs() {
    [[ -n $TMP && -d $TMP ]] || return 0
    local f
    for f in "$TMP"/log/*.log "$TMP"/submit/*.log; do
        [[ -f $f ]] || continue
        echo "----- ${f#"$TMP"/} (last 25 lines)"
        tail -n 25 "$f"
    done
}

cleanup() {
    local rc=$?
    trap - EXIT INT TERM HUP
    if ((${#JOBS[@]})) && [[ -n ${SLURM_CONF:-} ]]; then
        scancel --full "${JOBS[@]}" >/dev/null 2>&1
        local i
        for i in $(seq 30); do
            [[ -z $(squeue -h -o %i 2>/dev/null) ]] && break
            sleep 0.5
        done
    fi
    # Stop slurmd, slurmctld, munged (the reverse of their start), each by its own PID.
    local k pid
    for ((k = ${#DAEMON_PIDS[@]} - 1; k >= 0; k--)); do
        pid=${DAEMON_PIDS[k]}
        kill -TERM "$pid" 2>/dev/null || continue
        for i in $(seq 40); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.25
        done
        kill -KILL "$pid" 2>/dev/null
        wait "$pid" 2>/dev/null
    done
    # Any job process left (a slurmstepd that lost its slurmd, a task's cimt): ours carry our
    # SLURM_CONF in their environment, which names this run's temporary directory.
    if [[ -n $TMP ]]; then
        local e
        export -n SLURM_CONF # not in the environment of the tr and grep below
        for e in /proc/[0-9]*/environ; do
            pid=${e#/proc/}
            pid=${pid%/environ}
            [[ $pid == "$$" ]] && continue
            if { tr '\0' '\n' <"$e"; } 2>/dev/null | grep -qxF "SLURM_CONF=$TMP/etc/slurm.conf"; then
                kill -KILL "$pid" 2>/dev/null
            fi
        done
    fi
    if ((CREATED_POLICY)); then rm -f /usr/sbin/policy-rc.d; fi
    if ((FAILED)) || ((rc)); then show_logs; fi
    if [[ -n $TMP && -d $TMP ]]; then
        if [[ ${KEEP_TMP:-0} == 1 ]]; then say "kept $TMP"; else rm -rf "$TMP"; fi
    fi
    if ((rc)) && ((FAILED == 0)); then fail "exited with status $rc"; fi
    say "wall time $((SECONDS - T0)) s"
    echo "$PASSED passed, $FAILED failed"
    ((FAILED == 0)) || exit 1
    exit 0
}
trap cleanup EXIT
trap 'fail "interrupted by a signal"; exit 1' INT TERM HUP

# ---------------------------------------------------------------------------------------------
# Preconditions: root, the packages, the binary.

if [[ $(id -u) -ne 0 ]]; then
    say "NOT RUN: this test needs root (it installs slurm-wlm and munge with apt-get and starts"
    say "munged, slurmctld and slurmd). Run it as root, as CI does: sudo bash $0"
    fatal "not root: the Slurm test cannot run"
fi

TMP=$(mktemp -d /tmp/cimt-slurm-doe.XXXXXX)
mkdir -p "$TMP"/{etc,munge,state,spool,log,run,submit}
chmod 755 "$TMP/munge" # munged: the socket directory must be searchable
export PATH="$PATH:/usr/sbin:/sbin"

missing_tools() {
    local c
    for c in munged slurmctld slurmd sbatch squeue scontrol scancel sinfo; do
        command -v "$c" >/dev/null 2>&1 || return 0
    done
    return 1
}
if missing_tools; then
    say "installing Debian's slurm-wlm and munge (apt-get)"
    # Keep the packages' maintainer scripts from starting the system's munge and Slurm
    # services (they would use the default ports and /etc): this test runs its own daemons.
    if [[ ! -e /usr/sbin/policy-rc.d ]]; then
        CREATED_POLICY=1
        printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d
        chmod 755 /usr/sbin/policy-rc.d
    fi
    apt_install() {
        DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
            slurm-wlm munge >>"$TMP/log/apt.log" 2>&1
    }
    if ! apt_install; then
        # No or stale package lists (a fresh machine): update them once and retry.
        apt-get update -q >>"$TMP/log/apt.log" 2>&1
        apt_install || fatal "apt-get install slurm-wlm munge failed (see log/apt.log)"
    fi
    if ((CREATED_POLICY)); then
        rm -f /usr/sbin/policy-rc.d
        CREATED_POLICY=0
    fi
    missing_tools && fatal "slurm-wlm and munge are installed but a daemon or client is missing"
    say "installed in $((SECONDS - T0)) s"
fi

if [[ -n ${CIMT:-} ]]; then
    CIMT=$(realpath -e "$CIMT" 2>/dev/null) || fatal "CIMT=$CIMT does not exist"
else
    CIMT=$ROOT/target/release/cimt
    if [[ ! -x $CIMT ]]; then
        say "building $CIMT (cargo build --release --locked)"
        (cd "$ROOT" && cargo build --release --locked --bin cimt) >"$TMP/log/cargo.log" 2>&1 ||
            fatal "cargo build --release --locked failed (see log/cargo.log)"
    fi
fi
[[ -x $CIMT ]] || fatal "$CIMT is not an executable"
export CIMT
say "cimt: $CIMT"

# ---------------------------------------------------------------------------------------------
# The cluster: munged, slurmctld, slurmd, all under $TMP.

HOST=$(hostname -s)
CPUS=$(env -u OMP_NUM_THREADS nproc)
MEM_MB=$(awk '/^MemTotal:/ {print int($2 / 1024)}' /proc/meminfo)

port_free() { ! ss -Hltn "sport = :$1" 2>/dev/null | grep -q .; }
PORT=""
for _ in $(seq 50); do
    p=$((20000 + RANDOM % 40000))
    if port_free "$p" && port_free "$((p + 1))"; then
        PORT=$p
        break
    fi
done
[[ -n $PORT ]] || fatal "no two free TCP ports found"

MUNGE_SOCKET=$TMP/munge/munge.socket.2
export SLURM_CONF=$TMP/etc/slurm.conf
cat >"$SLURM_CONF" <<EOF
# A single-node cluster for tests/cluster/slurm_doe.sh (written by it, removed with it).
ClusterName=cimt-test
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
StateSaveLocation=$TMP/state
SlurmdSpoolDir=$TMP/spool
SlurmctldPidFile=$TMP/run/slurmctld.pid
SlurmdPidFile=$TMP/run/slurmd.pid
SlurmctldLogFile=$TMP/log/slurmctld.log
SlurmdLogFile=$TMP/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobRequeue=1
MinJobAge=600
KillWait=5
InactiveLimit=0
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=test Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF

dd if=/dev/urandom of="$TMP/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$TMP/munge/munge.key"
munged --foreground --force --socket="$MUNGE_SOCKET" --key-file="$TMP/munge/munge.key" \
    --pid-file="$TMP/run/munged.pid" --seed-file="$TMP/munge/munged.seed" \
    --log-file="$TMP/log/munged.log" >>"$TMP/log/munged.log" 2>&1 &
DAEMON_PIDS+=($!)
for _ in $(seq 40); do
    [[ -S $MUNGE_SOCKET ]] && break
    sleep 0.25
done
[[ -S $MUNGE_SOCKET ]] || fatal "munged did not create its socket"
say "$(sbatch --version), munge $(dpkg-query -W -f='${Version}' munge 2>/dev/null)"

slurmctld -D -i -f "$SLURM_CONF" >>"$TMP/log/slurmctld.log" 2>&1 &
DAEMON_PIDS+=($!)
slurmd -D -f "$SLURM_CONF" -N "$HOST" >>"$TMP/log/slurmd.log" 2>&1 &
DAEMON_PIDS+=($!)

node_state() { sinfo -h -n "$HOST" -o %T 2>/dev/null; }
for _ in $(seq 120); do
    [[ $(node_state) == idle ]] && break
    for pid in "${DAEMON_PIDS[@]}"; do
        kill -0 "$pid" 2>/dev/null || fatal "a Slurm or munge daemon exited at start"
    done
    sleep 0.25
done
check "the node $HOST ($CPUS CPUs, $MEM_MB MB) is up and idle" [ "$(node_state)" == idle ]
[[ $(node_state) == idle ]] || fatal "no node: $(sinfo -R 2>&1)"
say "cluster up at $((SECONDS - T0)) s"

# ---------------------------------------------------------------------------------------------
# Helpers for jobs and result files.

WORK=$TMP/submit # the submit directory: the repository's layout, linked
for d in examples problems tests; do ln -s "$ROOT/$d" "$WORK/$d"; done
cd "$WORK" || fatal "cd $WORK"

# submit SBATCH-ARGS...: submits the shipped example, prints the job id.
submit() {
    local id
    id=$(sbatch --parsable "$@") || return 1
    id=${id%%;*}
    JOBS+=("$id")
    echo "$id"
}
# job_field ID FIELD: a field of `scontrol show job` (first record).
job_field() { scontrol -o show job "$1" 2>/dev/null | head -n 1 | grep -o "\b$2=[^ ]*" | cut -d= -f2-; }
# wait_gone ID...: waits until the jobs have left the queue (finished); 1 on timeout.
wait_gone() {
    local t0=$SECONDS
    while [[ -n $(squeue -h -j "$(
        IFS=,
        echo "$*"
    )" -o %i 2>/dev/null) ]]; do
        ((SECONDS - t0 > JOB_TIMEOUT)) && return 1
        local reasons
        reasons=$(squeue -h -j "$(
            IFS=,
            echo "$*"
        )" -o %r 2>/dev/null)
        # The jobs left the queue between the two queries: they are done. (Reading the empty
        # list as "only jobs that can never start" failed a CI run whose array had finished.)
        [[ -z $reasons ]] && return 0
        # Only jobs that can never start are left: no use waiting.
        [[ -z $(grep -v DependencyNeverSatisfied <<<"$reasons") ]] && return 1
        sleep 0.5
    done
}
# task_ok JOB T: array task T completed with exit code 0.
task_ok() {
    [[ $(job_field "$1_$2" JobState) == COMPLETED && $(job_field "$1_$2" ExitCode) == 0:0 ]]
}
job_ok() { [[ $(job_field "$1" JobState) == COMPLETED && $(job_field "$1" ExitCode) == 0:0 ]]; }
# without_timing CSV: the table without its `seconds` column.
without_timing() {
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i != "seconds") keep[++n] = i }
             { s = $(keep[1]); for (j = 2; j <= n; j++) s = s "," $(keep[j]); print s }' "$1"
}
same_rows() { diff <(without_timing "$1") <(without_timing "$2") >/dev/null; }
# indices CSV: the index column, one per line, in file order.
indices() { awk -F, 'NR > 1 { print $1 }' "$1"; }
data_rows() { if [[ -f $1 ]]; then echo $(($(wc -l <"$1") - 1)); else echo 0; fi; }
# shard_exact CSV K N P: the file holds each index i < P with i % N == K - 1 exactly once.
shard_exact() {
    diff <(indices "$1" | sort -n) <(seq 0 $(($4 - 1)) | awk -v k="$2" -v n="$3" '$1 % n == k - 1') >/dev/null
}
# all_points CSV P: indices 0..P-1, each once, in order.
all_points() { diff <(indices "$1") <(seq 0 $(($2 - 1))) >/dev/null; }

# ---------------------------------------------------------------------------------------------
# The reference: cimt doe run locally on the same plan.

"$CIMT" doe "$PLAN" -o local --no-progress >"$TMP/log/local.log" 2>&1 ||
    fatal "cimt doe $PLAN (local) failed: $(tail -n 3 "$TMP/log/local.log")"
POINTS=$(data_rows local/results.csv)
check "the local run wrote 12 points, 0..11" all_points local/results.csv 12
check "the local run converged at every point" \
    [ "$(awk -F, 'NR > 1 && $(NF - 1) != "true"' local/results.csv | wc -l)" -eq 0 ]
say "local run: $POINTS points at $((SECONDS - T0)) s"

ARRAY_ARGS=(--array=0-$((TASKS - 1)) --cpus-per-task=1)
MERGE_ARGS=(--cpus-per-task=1 --export=ALL,MERGE=1 --output=cimt-doe-merge-%j.log)

# check_array TAG JOB MERGE OUT: the array's tasks and merge succeeded, each shard holds its
# points once, their logs are where the example names them, the merge equals the local run.
check_array() {
    local tag=$1 job=$2 merge=$3 out=$4 t
    for ((t = 0; t < TASKS; t++)); do
        check "$tag: task $t completed with exit code 0" task_ok "$job" "$t"
        check "$tag: task $t logged to cimt-doe-${job}_$t.log" [ -s "cimt-doe-${job}_$t.log" ]
        check "$tag: shard $((t + 1))/$TASKS holds its points, each once" \
            shard_exact "$out/shard-$((t + 1))/results.csv" $((t + 1)) "$TASKS" "$POINTS"
    done
    check "$tag: the merge job $merge completed with exit code 0" job_ok "$merge"
    check "$tag: the merge logged to cimt-doe-merge-$merge.log" \
        grep -q "^merged $POINTS rows from $TASKS shards" "cimt-doe-merge-$merge.log"
    check "$tag: the merge holds every point once" all_points "$out/results.csv" "$POINTS"
    check "$tag: the merge equals the local run (seconds aside)" \
        same_rows "$out/results.csv" local/results.csv
}

# ---------------------------------------------------------------------------------------------
# 1. An array of 3 tasks and a dependent merge.

JOB1=$(submit "${ARRAY_ARGS[@]}" examples/doe_slurm_array.sh "$PLAN" out1) || fatal "sbatch array 1"
MERGE1=$(submit "${MERGE_ARGS[@]}" --dependency=afterok:"$JOB1" \
    examples/doe_slurm_array.sh "$PLAN" out1) || fatal "sbatch merge 1"
say "array 1: job $JOB1, merge $MERGE1"
wait_gone "$JOB1" "$MERGE1" || fail "array 1 and its merge did not finish in $JOB_TIMEOUT s"
check_array "array 1" "$JOB1" "$MERGE1" out1
check "array 1: the example set RAYON_NUM_THREADS=1 from --cpus-per-task=1" \
    grep -q "RAYON_NUM_THREADS=1\b" "cimt-doe-${JOB1}_0.log"
check "array 1: the tasks ran the shards 1/3, 2/3, 3/3" \
    [ "$(cat cimt-doe-"${JOB1}"_{0,1,2}.log | grep -o "^cimt-doe: shard [0-9]/[0-9]" | tr '\n' ' ')" == \
    "cimt-doe: shard 1/3 cimt-doe: shard 2/3 cimt-doe: shard 3/3 " ]
say "array 1 done at $((SECONDS - T0)) s"

# ---------------------------------------------------------------------------------------------
# 2. A second array; one task is killed (SIGKILL) after some rows and requeued.

KILL_T=0
KILL_FILE=out2/shard-$((KILL_T + 1))/results.csv
SHARD_POINTS=$(seq 0 $((POINTS - 1)) | awk -v k=$((KILL_T + 1)) -v n="$TASKS" '$1 % n == k - 1' | wc -l)
JOB2=$(submit "${ARRAY_ARGS[@]}" examples/doe_slurm_array.sh "$PLAN" out2) || fatal "sbatch array 2"
MERGE2=$(submit "${MERGE_ARGS[@]}" --dependency=afterok:"$JOB2" \
    examples/doe_slurm_array.sh "$PLAN" out2) || fatal "sbatch merge 2"
say "array 2: job $JOB2, merge $MERGE2; task $KILL_T ($SHARD_POINTS points) will be killed"
t0=$SECONDS
until (($(data_rows "$KILL_FILE") >= 1)); do
    ((SECONDS - t0 > JOB_TIMEOUT)) && fatal "task $KILL_T wrote no row in $JOB_TIMEOUT s"
    [[ $(job_field "${JOB2}_$KILL_T" JobState) =~ ^(PENDING|CONFIGURING|RUNNING)$ ]] ||
        fatal "task $KILL_T ended ($(job_field "${JOB2}_$KILL_T" JobState)) before it wrote a row"
    sleep 0.1
done
scancel --signal=KILL "${JOB2}_$KILL_T" || fail "scancel --signal=KILL ${JOB2}_$KILL_T"
t0=$SECONDS
while [[ $(job_field "${JOB2}_$KILL_T" JobState) =~ ^(RUNNING|COMPLETING)$ ]]; do
    ((SECONDS - t0 > 30)) && fatal "task $KILL_T still running 30 s after SIGKILL"
    sleep 0.2
done
KILLED_STATE=$(job_field "${JOB2}_$KILL_T" JobState)
cp "$KILL_FILE" "$TMP/at-kill.csv"
AT_KILL=$(data_rows "$TMP/at-kill.csv")
say "task $KILL_T killed: state $KILLED_STATE, $AT_KILL of $SHARD_POINTS rows written"
check "array 2: the killed task had written some but not all of its rows" \
    [ "$AT_KILL" -ge 1 -a "$AT_KILL" -lt "$SHARD_POINTS" ]
check "array 2: the killed task is not COMPLETED ($KILLED_STATE)" [ "$KILLED_STATE" != COMPLETED ]
scontrol requeue "${JOB2}_$KILL_T" || fail "scontrol requeue ${JOB2}_$KILL_T"
# Slurm holds a requeued job back (BeginTime about 2 minutes on): start it now.
say "requeued: $(job_field "${JOB2}_$KILL_T" JobState), BeginTime $(job_field "${JOB2}_$KILL_T" StartTime)"
scontrol update JobId="${JOB2}_$KILL_T" StartTime=now || fail "scontrol update StartTime=now"
# The cancelled attempt makes an afterok on the whole array never satisfied, even once the
# requeued task has completed (Slurm keeps the array's worst state): make the merge depend on
# the tasks one by one instead (docs/cluster.md says the same).
say "merge $MERGE2 after the kill: $(job_field "$MERGE2" JobState) $(job_field "$MERGE2" Reason)"
TASK_DEPS=$(seq 0 $((TASKS - 1)) | sed "s/^/${JOB2}_/" | paste -sd:)
scontrol update JobId="$MERGE2" Dependency=afterok:"$TASK_DEPS" || fail "scontrol update Dependency"
wait_gone "$JOB2" "$MERGE2" || fail "array 2 and its merge did not finish in $JOB_TIMEOUT s"
say "merge $MERGE2: $(job_field "$MERGE2" JobState) $(job_field "$MERGE2" Reason)"
check "array 2: the requeued task ran again (Restarts=1)" \
    [ "$(job_field "${JOB2}_$KILL_T" Restarts)" == 1 ]
check_array "array 2" "$JOB2" "$MERGE2" out2
LOG=cimt-doe-${JOB2}_$KILL_T.log
check "array 2: the requeued task resumed: $((SHARD_POINTS - AT_KILL)) evaluated, $AT_KILL already done" \
    grep -q "^$((SHARD_POINTS - AT_KILL)) of $POINTS points evaluated ($AT_KILL already done" "$LOG"
check "array 2: the rows written before the kill were kept as they were (not run again)" \
    diff <(tail -n +2 "$TMP/at-kill.csv" | sort) \
    <(grep -Fx -f <(tail -n +2 "$TMP/at-kill.csv") "$KILL_FILE" | sort)
check "array 2: the requeued task's log holds both runs (appended)" \
    [ "$(grep -c "^cimt-doe: shard $((KILL_T + 1))/$TASKS" "$LOG")" -eq 2 ]
check "array 2: the requeued task ran with --resume" grep -q "restart 1, .*--resume" "$LOG"
say "array 2 done at $((SECONDS - T0)) s"

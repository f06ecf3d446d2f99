#!/usr/bin/env bash
# CI's check of scripts/slurm/study-array.sh: starts a real one-node Slurm on localhost (Debian's
# slurm-wlm with munge; its own config, munge socket, ports and state in a temporary folder, so
# nothing of the machine's is touched), submits a small 2 x 3 study as a 3-task array plus its
# merge job, and checks that the merged study.csv, study.json, plots and report.md equal the
# whole study's byte for byte. The daemons it started are stopped by their pid files on exit.
#
# If Slurm cannot run here (not installable, not root, a daemon that will not start), it says
# exactly why and runs the same shards under GNU parallel instead, checking the same result;
# SLURM_REQUIRED=1 makes that a failure. Under CI=true, a missing tool is installed with apt-get
# and anything else wrong fails loudly (exit 1).
#
#   scripts/slurm/ci-check.sh            (DEFORMA=path/to/deforma, default target/release/deforma)
set -euo pipefail
cd "$(dirname "$0")/../.."
here=$(pwd)
bin=${DEFORMA:-${CARGO_TARGET_DIR:-target}/release/deforma}
[ -x "$bin" ] || { echo "ci-check: no deforma binary at $bin (cargo build --release -p deforma-cli)" >&2; exit 1; }
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
export DEFORMA=$bin

work=$(mktemp -d "${TMPDIR:-/tmp}/deforma-slurm-ci.XXXXXX")
chmod 755 "$work"
started=()   # pid files of the daemons this script started, last started first
cleanup() {
  local f pid
  for f in "${started[@]}"; do
    [ -f "$f" ] || continue
    pid=$(cat "$f")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  rm -rf "$work"
}
trap cleanup EXIT

study=(--key net.stiffness --values 50,800 --key ball.mass --values 0.5,1,4 --duration 0.5)
shards=3

echo "ci-check: the whole study"
"$bin" study "${study[@]}" --out "$work/whole" >/dev/null

# Why Slurm cannot run here, or nothing.
why=""
need_install() {
  command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v sbatch >/dev/null &&
    command -v munged >/dev/null
}
if [ "$(id -u)" != 0 ]; then
  why="not root (munged and slurmd must start as root, with the munge and slurm users)"
elif ! need_install; then
  if [ "${CI:-}" = true ] && command -v apt-get >/dev/null; then
    echo "ci-check: installing slurm-wlm and munge"
    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null; } ||
      why="apt-get install slurm-wlm munge failed"
  fi
  need_install || why=${why:-"slurm-wlm and munge are not installed (apt-get install slurm-wlm munge)"}
fi

wait_for() { # SECONDS WHAT COMMAND...: runs COMMAND until it succeeds, at most SECONDS
  local t=$1 what=$2
  shift 2
  for _ in $(seq $((t * 5))); do "$@" >/dev/null 2>&1 && return 0; sleep 0.2; done
  echo "ci-check: $what did not happen within $t s" >&2
  return 1
}

start_slurm() {
  local s=$work/slurm host port
  mkdir -p "$s"/{munge,munge-key,state,spool,log}
  host=$(hostname -s)
  # munge: our own key, socket and pid file.
  # The socket's folder must be searchable by all (munged checks), the key's private.
  chown munge:munge "$s/munge" "$s/munge-key"
  chmod 755 "$s/munge"
  chmod 700 "$s/munge-key"
  if command -v mungekey >/dev/null; then
    mungekey --create --keyfile="$s/munge-key/munge.key" >/dev/null 2>&1
  else
    dd if=/dev/urandom of="$s/munge-key/munge.key" bs=1024 count=1 2>/dev/null
  fi
  chown munge:munge "$s/munge-key/munge.key"
  chmod 400 "$s/munge-key/munge.key"
  runuser -u munge -- /usr/sbin/munged --key-file="$s/munge-key/munge.key" --socket="$s/munge/munge.sock" \
    --pid-file="$s/munge/munged.pid" --log-file="$s/munge/munged.log" --seed-file="$s/munge/seed" ||
    { why="munged does not start: $(tail -3 "$s/munge/munged.log" 2>/dev/null)"; return 1; }
  started=("$s/munge/munged.pid" "${started[@]}")
  wait_for 10 "munged's pid file" test -s "$s/munge/munged.pid" || { why="munged wrote no pid file"; return 1; }
  munge -S "$s/munge/munge.sock" -n | unmunge -S "$s/munge/munge.sock" >/dev/null ||
    { why="munge credentials do not verify on $s/munge/munge.sock"; return 1; }
  chown slurm:slurm "$s/state" "$s/log"
  port=$((20000 + $$ % 20000))
  export SLURM_CONF=$s/slurm.conf
  cat >"$SLURM_CONF" <<CONF
ClusterName=deformaci
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=slurm
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$s/munge/munge.sock
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
StateSaveLocation=$s/state
SlurmdSpoolDir=$s/spool
SlurmctldPidFile=$s/slurmctld.pid
SlurmdPidFile=$s/slurmd.pid
SlurmctldLogFile=$s/log/slurmctld.log
SlurmdLogFile=$s/log/slurmd.log
NodeName=$host CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  slurmctld -i || { why="slurmctld does not start: $(tail -3 "$s/log/slurmctld.log" 2>/dev/null)"; return 1; }
  wait_for 10 "slurmctld's pid file" test -s "$s/slurmctld.pid" || { why="slurmctld wrote no pid file: $(tail -3 "$s/log/slurmctld.log")"; return 1; }
  started=("$s/slurmctld.pid" "${started[@]}")
  slurmd || { why="slurmd does not start: $(tail -3 "$s/log/slurmd.log" 2>/dev/null)"; return 1; }
  wait_for 10 "slurmd's pid file" test -s "$s/slurmd.pid" || { why="slurmd wrote no pid file: $(tail -3 "$s/log/slurmd.log")"; return 1; }
  started=("$s/slurmd.pid" "${started[@]}")
  node_idle() { sinfo -h -o %T | grep -qx idle; }
  wait_for 30 "the node to come up idle" node_idle ||
    { why="the node never became idle: $(sinfo -h -o '%T %E' 2>&1 | head -1); $(tail -3 "$s/log/slurmctld.log")"; return 1; }
}

ran=""
if [ -z "$why" ] && start_slurm; then
  echo "ci-check: one-node Slurm up ($(sinfo -h -o '%P %D %T' | head -1)); submitting the array"
  t0=$(date +%s)
  ids=$(bash scripts/slurm/study-array.sh "$shards" "$work/run" "${study[@]}" | tail -1)
  read -r array merge <<<"$ids"
  jobs_done() { [ -z "$(squeue -h -j "$array,$merge" 2>/dev/null)" ]; }
  if ! wait_for 60 "the array job $array and merge job $merge to finish" jobs_done; then
    squeue >&2 || true
    tail -n 20 "$work"/slurm/log/*.log "$work"/run/logs/* >&2 || true
    exit 1
  fi
  echo "ci-check: array $array and merge $merge done in $(($(date +%s) - t0)) s"
  # A study whose shards fail (a value the scene refuses): the merge job must be cancelled, not
  # left waiting on a dependency that can never be met, and nothing merged.
  ids=$(bash scripts/slurm/study-array.sh 2 "$work/bad" --key net.stiffness --values 100,-1 | tail -1)
  read -r bad_array bad_merge <<<"$ids"
  bad_done() { [ -z "$(squeue -h -j "$bad_array,$bad_merge" 2>/dev/null)" ]; }
  if ! wait_for 30 "the failing array $bad_array to end and its merge $bad_merge to be cancelled" bad_done; then
    squeue >&2 || true
    exit 1
  fi
  if [ -e "$work/bad/study" ] || ! grep -q "net.stiffness" "$work/bad/logs/shard-1.out"; then
    echo "ci-check: FAILED: a failed shard's study was merged, or its log does not name the bad value" >&2
    tail -n 5 "$work"/bad/logs/* >&2 || true
    exit 1
  fi
  echo "ci-check: a failing shard cancels the merge (afterok, --kill-on-invalid-dep)"
  ran=slurm
else
  echo "ci-check: NOTE: Slurm cannot run here: $why" >&2
  if [ "${SLURM_REQUIRED:-}" = 1 ]; then
    echo "ci-check: SLURM_REQUIRED=1: failing" >&2
    exit 1
  fi
  if ! command -v parallel >/dev/null; then
    if [ "${CI:-}" = true ] && command -v apt-get >/dev/null; then
      apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq parallel >/dev/null
    else
      echo "ci-check: neither Slurm nor GNU parallel (apt-get install parallel); skipped" >&2
      [ "${CI:-}" = true ] && exit 1
      exit 0
    fi
  fi
  echo "ci-check: the same $shards shards under GNU parallel"
  mkdir -p "$work/run"
  parallel --will-cite --halt now,fail=1 "$bin" study "${study[@]}" --shard {}/"$shards" \
    --out "$work/run/shard-{}" ">" /dev/null ::: $(seq "$shards")
  "$bin" study merge $(for i in $(seq "$shards"); do echo "$work/run/shard-$i"; done) --out "$work/run/study" >/dev/null
  ran=parallel
fi

fail() {
  echo "ci-check: FAILED ($ran): $*" >&2
  [ -d "$work/run/logs" ] && tail -n 20 "$work"/run/logs/* >&2
  exit 1
}
[ -f "$work/run/study/study.json" ] || fail "no merged study.json"
for i in $(seq "$shards"); do
  [ -f "$work/run/shard-$i/shard.json" ] || fail "shard $i wrote no shard.json"
done
if [ "$ran" = slurm ]; then
  grep -q "shard 2/$shards from the Slurm array task" "$work/run/logs/shard-2.out" ||
    fail "shard 2's log does not say it took its shard from the Slurm array task"
fi
diff -r "$work/whole" "$work/run/study" >&2 || fail "the merged study differs from the whole study"
echo "ci-check: OK ($ran): $shards shards merged equal the whole study ($(ls "$work/whole" | wc -l) files, byte for byte)"
cd "$here"

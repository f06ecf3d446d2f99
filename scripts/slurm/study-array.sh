#!/usr/bin/env bash
#SBATCH --job-name=deforma-study
# A deforma study as a Slurm job array: one array task per shard, and a merge job that runs when
# every shard has succeeded (--dependency=afterok), writing the same study.csv, study.json, plots
# and report.md as the whole study on one machine.
#
#   scripts/slurm/study-array.sh SHARDS OUT STUDY-ARGS...
#
#   scripts/slurm/study-array.sh 8 results/km --key net.stiffness --values 50,200,800 \
#       --key ball.mass --values 0.5,1,2,4 --set net.nodes=[200,100]
#
# submits `sbatch --array=1-SHARDS` running `deforma study STUDY-ARGS --out OUT/shard-I` (deforma
# reads its shard from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT), then a job running
# `deforma study merge OUT/shard-1 ... OUT/shard-SHARDS --out OUT/study`. Logs go to OUT/logs/.
# A failed shard cancels the merge (--kill-on-invalid-dep=yes). OUT must be on a filesystem
# every node sees.
#
# Environment: DEFORMA, the deforma binary (default: `deforma` on PATH; made absolute here, so
# the nodes run the same one); sbatch's own variables (SBATCH_PARTITION, SBATCH_ACCOUNT,
# SBATCH_TIMELIMIT, ...) apply to both jobs; STUDY_ARRAY_CPUS, CPUs per shard (default 1;
# each shard's runs use that many threads). The last line printed is `ARRAY_JOB MERGE_JOB`.
set -euo pipefail

die() {
  echo "study-array.sh: $*" >&2
  exit 2
}

case "${1:-}" in
--task-shard)
  # Inside an array task: run this task's shard.
  out=$2
  shift 2
  : "${SLURM_ARRAY_TASK_ID:?--task-shard runs inside a Slurm array task}"
  export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
  exec "$DEFORMA" study "$@" --out "$out/shard-$SLURM_ARRAY_TASK_ID"
  ;;
--task-merge)
  # The merge job: every shard's folder, in order.
  out=$2 n=$3
  dirs=()
  for ((i = 1; i <= n; i++)); do dirs+=("$out/shard-$i"); done
  exec "$DEFORMA" study merge "${dirs[@]}" --out "$out/study"
  ;;
"" | -h | --help)
  sed -n '3,21p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
  ;;
esac

[ $# -ge 3 ] || die "usage: scripts/slurm/study-array.sh SHARDS OUT STUDY-ARGS... (see --help)"
n=$1 out=$2
shift 2
[[ "$n" =~ ^[1-9][0-9]*$ ]] || die "SHARDS=$n: a whole number >= 1 (the array's tasks)"
command -v sbatch >/dev/null || die "sbatch not found: run this on a Slurm login node"
bin=${DEFORMA:-deforma}
bin=$(command -v "$bin") || die "DEFORMA=${DEFORMA:-deforma}: no such program (set DEFORMA to the deforma binary)"
DEFORMA=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
export DEFORMA
cpus=${STUDY_ARRAY_CPUS:-1}
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || die "STUDY_ARRAY_CPUS=$cpus: a whole number >= 1"
mkdir -p "$out/logs"
out=$(cd "$out" && pwd)
self=$(cd "$(dirname "$0")" && pwd)/$(basename "$0")

array=$(sbatch --parsable --array="1-$n" --cpus-per-task="$cpus" --job-name=deforma-study \
  --output="$out/logs/shard-%a.out" "$self" --task-shard "$out" "$@")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --job-name=deforma-merge --output="$out/logs/merge.out" "$self" --task-merge "$out" "$n")
merge=${merge%%;*}
echo "submitted array job $array ($n shards: $out/shard-1 .. shard-$n) and merge job $merge (afterok:$array) -> $out/study"
echo "$array $merge"

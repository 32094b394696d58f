#!/usr/bin/env bash
# One shard of a benchmark suite per Slurm array task: task I of an array 1-N runs
# `vsopt suite --shard I/N`, writing each run's file into one shared folder. A run's file appears
# only when the run is complete (written to a temporary, then renamed), so a task that is
# cancelled, fails, times out or is requeued (--requeue below: node failure, pre-emption,
# `scontrol requeue`) leaves the finished runs in place, and running it again runs only the
# missing ones, never a run twice. bench/cluster/submit.sh submits the array and the merge after
# it (README.md, "On a Slurm cluster"); tests/cli/slurm_cluster_test.sh runs both under a real
# Slurm.
#
# Without Slurm (tests/cli/cluster_script_test.sh runs it so), set the two variables by hand:
#   SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=4 bash bench/cluster/suite_array.sbatch SUITE OUT
# GNU parallel on one large machine does the same: parallel vsopt suite ... --shard {}/8 ::: $(seq 8)
#
# Run from the repository root (the suite's study paths are relative to the suite file, the
# binary is build/vsopt unless VSOPT_BIN says otherwise). Each task uses one core.
#SBATCH --job-name=vsopt-suite
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=vsopt-suite-%A_%a.log
set -euo pipefail
if [ "$#" -ne 2 ]; then
  echo "usage: suite_array.sbatch SUITE.toml OUT_FOLDER (as a Slurm array job)" >&2
  exit 2
fi
: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=1-N}"
: "${SLURM_ARRAY_TASK_COUNT:?not an array task: submit with sbatch --array=1-N}"
# The shards are I/N of an array 1-N: another index set (--array=3,7 to redo two tasks) would
# give other shards, so it is refused; submit the whole array again instead (done runs are
# skipped, done shards end in a second).
min="${SLURM_ARRAY_TASK_MIN:-1}"
max="${SLURM_ARRAY_TASK_MAX:-$SLURM_ARRAY_TASK_COUNT}"
if [ "$min" -ne 1 ] || [ "$max" -ne "$SLURM_ARRAY_TASK_COUNT" ]; then
  echo "suite_array.sbatch: the array must be 1-N (this one has $SLURM_ARRAY_TASK_COUNT tasks" \
    "from $min to $max): submit --array=1-N again, finished runs are skipped" >&2
  exit 2
fi
vsopt="${VSOPT_BIN:-build/vsopt}"
echo "suite_array.sbatch: job ${SLURM_JOB_ID:-?} (array ${SLURM_ARRAY_JOB_ID:-?} task" \
  "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT), attempt $((${SLURM_RESTART_COUNT:-0} + 1))," \
  "$(date -u +%FT%TZ) on $(hostname -s), $vsopt" >&2
exec "$vsopt" suite --suite "$1" --out "$2" --jobs 1 \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}"

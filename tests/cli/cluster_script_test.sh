#!/usr/bin/env bash
# bench/cluster/suite_array.sbatch run as a Slurm array would run it (the two SLURM_ variables
# set by hand), two shards of a six-task suite: each shard writes only its own tasks, together
# they write all six once, the merged file holds six runs, and a task rerun skips finished work;
# outside an array, or in an array that is not 1-N, it refuses. tests/cli/slurm_cluster_test.sh
# runs it under a real Slurm where one can be started; this test runs everywhere.
# usage: cluster_script_test.sh VSOPT SOURCE_DIR WORK_DIR
set -euo pipefail
vsopt="$1"
source_dir="$2"
work="$3"
rm -rf "$work"
mkdir -p "$work"
cat > "$work/suite.toml" <<SUITE
name = "cluster-test"
budget = 50
seeds = [1]
studies = ["problem:hs035", "problem:hs071"]
optimisers = ["lfopc", "dynamic-q", "nlopt:LD_SLSQP"]
SUITE
cd "$source_dir"
count() { find "$work/out" -name '*.h5' | wc -l; }
SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 VSOPT_BIN="$vsopt" \
  bash bench/cluster/suite_array.sbatch "$work/suite.toml" "$work/out"
first=$(count)
SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_COUNT=2 VSOPT_BIN="$vsopt" \
  bash bench/cluster/suite_array.sbatch "$work/suite.toml" "$work/out"
all=$(count)
[ "$first" -eq 3 ] || { echo "shard 1 wrote $first result files, expected 3" >&2; exit 1; }
[ "$all" -eq 6 ] || { echo "both shards wrote $all result files, expected 6" >&2; exit 1; }
# The shards share the folder of the tasks' logs: the first to end must not remove it (empty)
# while another is starting a task in it.
[ -d "$work/out/.logs" ] || { echo "a shard removed $work/out/.logs" >&2; exit 1; }
# A resubmitted task finds its runs done.
rerun=$(SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_COUNT=2 VSOPT_BIN="$vsopt" \
  bash bench/cluster/suite_array.sbatch "$work/suite.toml" "$work/out" 2>&1)
echo "$rerun" | grep -q "3 skipped (already done)" || { echo "rerun did not skip: $rerun" >&2; exit 1; }
"$vsopt" merge "$work/out" --out "$work/merged.h5"
runs=$("$vsopt" report "$work/merged.h5" | grep -c '^| [a-z]' || true)
# report: one header row per table ("| optimiser | ...") and one row per run.
[ "$runs" -eq 8 ] || { echo "merged report has $runs table rows, expected 6 runs + 2 headers" >&2; exit 1; }
# Outside an array the script refuses with the reason.
if out=$(env -u SLURM_ARRAY_TASK_ID bash bench/cluster/suite_array.sbatch "$work/suite.toml" "$work/x" 2>&1); then
  echo "ran outside an array task" >&2; exit 1
fi
echo "$out" | grep -q "not an array task" || { echo "unexpected refusal: $out" >&2; exit 1; }
# So does an array that is not 1-N (--array=3,7 to redo two tasks would run other shards).
if out=$(SLURM_ARRAY_TASK_ID=3 SLURM_ARRAY_TASK_COUNT=2 SLURM_ARRAY_TASK_MIN=3 SLURM_ARRAY_TASK_MAX=7 \
  VSOPT_BIN="$vsopt" bash bench/cluster/suite_array.sbatch "$work/suite.toml" "$work/x" 2>&1); then
  echo "ran as task 3 of the array 3,7" >&2; exit 1
fi
echo "$out" | grep -q "the array must be 1-N" || { echo "unexpected refusal: $out" >&2; exit 1; }
[ ! -e "$work/x" ] || { echo "the refused task wrote $work/x" >&2; exit 1; }
echo "cluster script: 2 shards, 6 runs, resumable"

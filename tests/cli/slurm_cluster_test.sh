#!/usr/bin/env bash
# The cluster recipe of README.md ("On a Slurm cluster": bench/cluster/submit.sh) under a real
# single-node Slurm: munged, slurmctld and slurmd started here as root without systemd, from a
# slurm.conf generated in a temporary folder that holds every state, spool, pid, log and socket
# path (tests/cli/slurm_test_cluster.sh, which cli.slurm_mpi shares). Then, with the faults a cluster brings:
#   1. a task that fails (tests/cli/data/failing_study.toml, refused at its first evaluation): its
#      array task ends FAILED (scontrol, sacct --completion), the merge after the array runs
#      (afterany: not pending for ever), names the failed run and its log, writes nothing and
#      ends FAILED;
#   2. the array cancelled (scancel) while its first tasks are midway: the merge lists the
#      missing runs; the same line submitted again runs only those;
#   3. a task of that second array requeued midway (scontrol requeue): it runs again, skipping
#      the run it had finished, so that every run is completed exactly once over both arrays;
# and the merged file equals a local `vsopt suite` run of the same suite (`vsopt compare` exit
# 0; status, n_evaluations, f_best and x_best of every run identical). The daemons are stopped
# by their process ids when the test ends, passed or not. Exit status 77 (CTest: skipped), with
# the reason, where they cannot be started (not root, Slurm or munge not installed, a daemon
# that does not come up).
# usage: slurm_cluster_test.sh VSOPT SOURCE_DIR
set -euo pipefail
export LC_ALL=C # sort and comm agree on the order
vsopt="$(realpath "$1")"
source_dir="$(realpath "$2")"
t0=$SECONDS

skip() {
  echo "slurm_cluster_test: SKIPPED: $*" >&2
  exit 77
}
fail() {
  echo "slurm_cluster_test: FAILED: $*" >&2
  exit 1
}
step() { echo "[$((SECONDS - t0)) s] $*"; }

# shellcheck source=tests/cli/slurm_test_cluster.sh
source "$(dirname "$0")/slurm_test_cluster.sh"
test_name=slurm_cluster_test
start_slurm_cluster

# Slurm's view of a job: its state, of one job or of every task of an array.
states() { scontrol show job -o "$1" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 | sort | uniq -c | xargs; }
state() { scontrol show job -o "$1" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2; }
ended() {
  local queued
  queued="$(squeue -h -j "$1" -o %i)" && [ -z "$queued" ]
}
# The run files of a folder with their inode and modification time.
snapshot() { find "$1" -maxdepth 1 -name '*.h5' -printf '%f %i %T@\n' | sort; }
# The progress lines of the runs recorded ("[2/3] <run_id>  converged  f_best ..."; not those of
# a task that failed or was stopped) in array task logs, and how often each run was recorded.
recorded() { cat "$@" 2> /dev/null | grep '^\[[0-9]*/[0-9]*\] ' | grep -v '  stopped after \|  FAILED ' || true; }
completions() { recorded "$@" | cut -d' ' -f2 | sort | uniq -c; }

cd "$source_dir"
export VSOPT_BIN="$vsopt"

# 1. A task that fails.
f="$tmp/fail"
mkdir -p "$f"
cat > "$f/suite.toml" << SUITE
name = "slurm-fail"
budget = 20
studies = ["$source_dir/tests/cli/data/failing_study.toml", "problem:rosenbrock2"]
optimisers = ["ceres"]
SUITE
ids="$(bench/cluster/submit.sh "$f/suite.toml" "$f/out" "$f/merged.h5" 2)"
read -r array merge <<< "$ids"
wait_for 300 "the merge after the array with a failing task" ended "$merge"
step "a failing task: array $array: $(states "$array"); merge $merge: $(state "$merge")"
[ "$(state "${array}_1")" = FAILED ] || fail "the failing task ended $(state "${array}_1")"
[ "$(state "${array}_2")" = COMPLETED ] || fail "the other task ended $(state "${array}_2")"
[ "$(state "$merge")" = FAILED ] || fail "the merge after a failed task ended $(state "$merge")"
raw="$(scontrol show job -o "${array}_1" | grep -o '^JobId=[0-9]*' | cut -d= -f2)"
# sacct reads the job completion log by the task's own job id (its filetxt reader does not know
# array ids, and warns on stderr about the ArrayJobId and ArrayTaskId fields of each record).
record="$(sacct --completion -j "$raw" -n -P -o JobID,State,ExitCode 2> /dev/null)"
[ "$record" = "$raw|FAILED|1:0" ] || fail "sacct --completion -j $raw (task 1): '$record'"
merge_log="$f/out/slurm-$merge-merge.log"
grep -q "1 of 2 tasks of $f/suite.toml have no run" "$merge_log" || fail "merge log: $(cat "$merge_log")"
grep -q "  failing__ceres__s1: failed or stopped, its output: $f/out/.logs/failing__ceres__s1.stderr" \
  "$merge_log" || fail "the merge did not name the failed run and its log: $(cat "$merge_log")"
grep -q "cannot normalise" "$f/out/.logs/failing__ceres__s1.stderr" || fail "the failed run's log"
[ ! -e "$f/merged.h5" ] || fail "the merge wrote $f/merged.h5 without the failed run"

# 2. and 3. The suite the cluster runs, and the same suite run here for reference: six runs of a
# second or two, every one to its budget (none stops early), so that the second run of a shard,
# while which the test cancels or requeues, is not over before it can.
m="$tmp/main"
mkdir -p "$m"
cat > "$m/suite.toml" << SUITE
name = "slurm-main"
budget = 150
seeds = [1]
studies = ["$source_dir/studies/thesis/damper_ditch_bump.toml"]
optimisers = ["lfopc", "dynamic-q", "ipopt", "ceres", "ceres:dogleg", "nlopt:GN_ISRES"]
SUITE
"$vsopt" suite --suite "$m/suite.toml" --out "$m/local" --jobs 2 2> "$m/local.log" ||
  fail "the local run: $(cat "$m/local.log")"
"$vsopt" merge "$m/local" --out "$m/local.h5" 2>> "$m/local.log"
n_runs="$(snapshot "$m/local" | wc -l)"
step "local run: $n_runs runs ($(tail -n 1 "$m/local.log"))"

# 2. The array cancelled as soon as one of its tasks has finished its first run.
ids="$(bench/cluster/submit.sh "$m/suite.toml" "$m/out" "$m/merged.h5" 3)"
read -r array1 merge1 <<< "$ids"
first_run() { [ -n "$(recorded "$m/out/slurm-${array1}_"{1,2,3}.log)" ]; }
wait_for 300 "a first finished run" first_run
scancel "$array1"
wait_for 300 "the merge after the cancelled array" ended "$merge1"
step "cancelled: array $array1: $(states "$array1"); merge $merge1: $(state "$merge1")"
[ "$(state "$merge1")" = FAILED ] || fail "the merge after the cancelled array: $(state "$merge1")"
[ ! -e "$m/merged.h5" ] || fail "the merge wrote a file without every run"
snapshot "$m/out" > "$m/done1"
n_done="$(wc -l < "$m/done1")"
[ "$n_done" -ge 1 ] && [ "$n_done" -lt "$n_runs" ] || fail "$n_done of $n_runs runs done after scancel"
merge_log="$m/out/slurm-$merge1-merge.log"
grep -q "$((n_runs - n_done)) of $n_runs tasks of $m/suite.toml have no run" "$merge_log" ||
  fail "merge log: $(cat "$merge_log")"
grep -q ": failed or stopped, its output: " "$merge_log" ||
  fail "no run was stopped midway by scancel: $(cat "$merge_log")"

# 3. The same line again; a task requeued once it has finished a run and has another to do.
ids="$(bench/cluster/submit.sh "$m/suite.toml" "$m/out" "$m/merged.h5" 3)"
read -r array2 merge2 <<< "$ids"
requeued=""
midway() {
  local i log
  for i in 1 2 3; do
    log="$m/out/slurm-${array2}_$i.log"
    [ -f "$log" ] && grep -q 'running [2-9]' "$log" && [ -n "$(recorded "$log")" ] || continue
    grep -q 'tasks recorded' "$log" && continue
    snapshot "$m/out" > "$m/done2"
    scontrol requeue "${array2}_$i"
    requeued="$i"
    return 0
  done
  ended "$merge2" && fail "no task of the second array was midway with a run still to do"
  return 1
}
wait_for 300 "a task of the second array midway" midway
wait_for 300 "the merge after the second array" ended "$merge2"
step "resubmitted: array $array2: $(states "$array2") (task $requeued requeued:" \
  "$(scontrol show job -o "${array2}_$requeued" | grep -o 'Restarts=[0-9]*')); merge $merge2: $(state "$merge2")"
[ "$(states "$array2")" = "3 COMPLETED" ] || fail "the second array: $(states "$array2")"
[ "$(state "$merge2")" = COMPLETED ] || fail "the merge after the second array: $(cat "$m/out/slurm-$merge2-merge.log")"
scontrol show job -o "${array2}_$requeued" | grep -q 'Restarts=1' || fail "task $requeued was not requeued"

# Only the missing runs ran: the runs done before each submission and the requeue are untouched,
# the second array's tasks found them done, and every run completed exactly once in all logs.
for done in "$m/done1" "$m/done2"; do
  missing="$(comm -23 "$done" <(snapshot "$m/out") | xargs)"
  [ -z "$missing" ] || fail "runs done before were written again: $missing"
done
done_before=0
for i in 1 2 3; do
  n="$(grep -m 1 -o '[0-9]* already done' "$m/out/slurm-${array2}_$i.log" | cut -d' ' -f1)"
  done_before=$((done_before + n))
done
[ "$done_before" -eq "$n_done" ] || fail "the second array found $done_before runs done, not $n_done"
requeue_log="$m/out/slurm-${array2}_$requeued.log"
grep -q 'attempt 2' "$requeue_log" || fail "the requeued task's log has no second attempt"
sed -n '/attempt 2/,$p' "$requeue_log" | grep -q ' [1-9][0-9]* already done' ||
  fail "the requeued task ran its finished run again: $(cat "$requeue_log")"
twice="$(completions "$m/out"/slurm-*_[0-9]*.log | awk '$1 != 1')"
[ -z "$twice" ] || fail "runs completed more than once: $twice"
[ "$(completions "$m/out"/slurm-*_[0-9]*.log | wc -l)" -eq "$n_runs" ] || fail "not every run completed"

# The merged file equals the local run.
"$vsopt" compare "$m/local.h5" "$m/merged.h5" > "$m/compare.md" || fail "vsopt compare: $(cat "$m/compare.md")"
/usr/bin/python3 - "$m/local.h5" "$m/merged.h5" << 'PY' || fail "the merged file differs from the local run"
import sys
import h5py
import numpy as np
local, cluster = (h5py.File(name, "r")["runs"] for name in sys.argv[1:3])
assert sorted(local) == sorted(cluster), (sorted(local), sorted(cluster))
for run in local:
    a, b = local[run], cluster[run]
    for key in ("status", "n_evaluations", "n_iterations", "n_gradient_evaluations"):
        assert a.attrs[key] == b.attrs[key], (run, key, a.attrs[key], b.attrs[key])
    assert np.array_equal(a.attrs["f_best"], b.attrs["f_best"], equal_nan=True), run
    assert np.array_equal(a["x_best"][:], b["x_best"][:], equal_nan=True), run
print(f"{len(local)} runs: identical status, counts, f_best and x_best")
PY
step "merged file = local run: vsopt compare exit 0, $n_runs runs identical"

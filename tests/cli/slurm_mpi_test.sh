#!/usr/bin/env bash
# The MPI recipe of README.md ("One optimisation over MPI ranks": bench/cluster/optimise_mpi.sbatch)
# under a real single-node Slurm (tests/cli/slurm_test_cluster.sh starts it and stops it): one
# optimisation over the two tasks of one job, started by srun --mpi=pmix, ends COMPLETED and its
# file holds the run of the same command without MPI (tests/cli/same_run.py: counts, kinds, x,
# f and criteria to 1e-12, f_best and x_best). Exit status 77 (CTest: skipped), with the reason,
# where the daemons cannot start, vsopt was built without MPI or Slurm has no PMIx plugin.
# usage: slurm_mpi_test.sh VSOPT SOURCE_DIR HAVE_MPI(ON|OFF) PYTHON
set -euo pipefail
vsopt="$(realpath "$1")"
source_dir="$(realpath "$2")"
have_mpi="$3"
python="$4"
here="$(cd "$(dirname "$0")" && pwd)"
t0=$SECONDS

skip() {
  echo "slurm_mpi_test: SKIPPED: $*" >&2
  exit 77
}
fail() {
  echo "slurm_mpi_test: FAILED: $*" >&2
  exit 1
}
step() { echo "[$((SECONDS - t0)) s] $*"; }

[ "$have_mpi" = ON ] || [ "$have_mpi" = TRUE ] || [ "$have_mpi" = 1 ] ||
  skip "vsopt was built without MPI (apt-get install libopenmpi-dev openmpi-bin, as setup.sh does, and configure again)"
command -v srun > /dev/null || skip "srun is not installed (apt-get install slurm-wlm)"

# shellcheck source=tests/cli/slurm_test_cluster.sh
source "$here/slurm_test_cluster.sh"
test_name=slurm_mpi_test
start_slurm_cluster
srun --mpi=list 2>&1 | grep -qw pmix || skip "this Slurm has no PMIx plugin (srun --mpi=list)"

state() { scontrol show job -o "$1" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2; }
ended() {
  local queued
  queued="$(squeue -h -j "$1" -o %i)" && [ -z "$queued" ]
}

cd "$source_dir"
options=(--study studies/thesis/damper_ditch_bump.toml --optimiser dynamic-q --budget 40)
"$vsopt" optimise "${options[@]}" --quiet --out "$tmp/serial.h5" > "$tmp/serial.txt"

# The README's line, with the log in the cluster's folder.
export VSOPT_BIN="$vsopt"
job="$(sbatch --parsable --ntasks=2 --output="$tmp/mpi-%j.log" \
  bench/cluster/optimise_mpi.sbatch "$tmp/mpi.h5" "${options[@]}")"
wait_for 300 "the MPI job" ended "$job"
step "job $job: $(state "$job"): $(head -n 1 "$tmp/mpi-$job.log")"
[ "$(state "$job")" = COMPLETED ] || fail "the MPI job ended $(state "$job"): $(tail -n 20 "$tmp/mpi-$job.log")"
"$python" "$here/same_run.py" "$tmp/serial.h5" "$tmp/mpi.h5" "srun --mpi=pmix over 2 tasks" ||
  fail "the MPI job's run differs from the serial run"
"$vsopt" compare "$tmp/serial.h5" "$tmp/mpi.h5" > "$tmp/compare.md" ||
  fail "vsopt compare: $(cat "$tmp/compare.md")"
step "the job's run = the serial run (vsopt compare exit 0)"

#!/usr/bin/env bash
# The merge after a suite's Slurm array (bench/cluster/submit.sh submits it with
# --dependency=afterany on the array, so that it runs however the array's tasks ended, where
# afterok would leave it pending for ever, DependencyNeverSatisfied, after one failed task).
# `vsopt merge --suite` writes MERGED.h5 only when every task of the suite has its run; else it
# lists the missing ones (with the log of a failed one), writes nothing and exits 1, so that this
# job ends FAILED and says what to submit again.
#SBATCH --job-name=vsopt-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=vsopt-merge-%j.log
set -euo pipefail
if [ "$#" -ne 3 ]; then
  echo "usage: suite_merge.sbatch SUITE.toml OUT_FOLDER MERGED.h5" >&2
  exit 2
fi
vsopt="${VSOPT_BIN:-build/vsopt}"
status=0
"$vsopt" merge "$2" --suite "$1" --out "$3" || status=$?
if [ "$status" -ne 0 ] && [ -n "${SLURM_JOB_DEPENDENCY:-}" ]; then
  echo "suite_merge.sbatch: how the array's tasks ended: sacct -j ${SLURM_JOB_DEPENDENCY#*:}" \
    "(or scontrol show job ${SLURM_JOB_DEPENDENCY#*:})" >&2
fi
exit "$status"

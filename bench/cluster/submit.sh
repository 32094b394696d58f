#!/usr/bin/env bash
# A benchmark suite on a Slurm cluster (README.md, "On a Slurm cluster"): an array of TASKS
# tasks, task I running shard I/TASKS of the suite (suite_array.sbatch), and one merge after the
# whole array, however its tasks ended (suite_merge.sbatch). Both run the same vsopt binary
# (VSOPT_BIN, default build/vsopt, made absolute here) and write their logs into OUT_FOLDER.
#
#   bench/cluster/submit.sh SUITE.toml OUT_FOLDER MERGED.h5 TASKS
#
# Prints the two job ids (array, merge) on stdout. Run it from the repository root on a login
# node whose folders the compute nodes share; site options go through sbatch's own variables
# (SBATCH_PARTITION, SBATCH_ACCOUNT, ...). Submitting the same line again, after a task failed or
# was cancelled, runs only the missing runs. tests/cli/slurm_cluster_test.sh runs this under a
# real Slurm.
set -euo pipefail
if [ "$#" -ne 4 ]; then
  echo "usage: submit.sh SUITE.toml OUT_FOLDER MERGED.h5 TASKS" >&2
  exit 2
fi
suite="$1" out="$2" merged="$3" tasks="$4"
if ! [[ "$tasks" =~ ^[1-9][0-9]*$ ]]; then
  echo "submit.sh: TASKS: '$tasks' is not a whole number of at least 1" >&2
  exit 2
fi
if [ ! -f "$suite" ]; then
  echo "submit.sh: $suite: no such suite file" >&2
  exit 2
fi
if ! vsopt="$(realpath -e "${VSOPT_BIN:-build/vsopt}" 2>/dev/null)" || [ ! -x "$vsopt" ]; then
  echo "submit.sh: ${VSOPT_BIN:-build/vsopt}: no vsopt binary (build it, or set VSOPT_BIN)" >&2
  exit 2
fi
here="$(cd "$(dirname "$0")" && pwd)"
mkdir -p "$out"
# Both jobs get this environment (--export=ALL, whatever SBATCH_EXPORT says), VSOPT_BIN with it.
# (--export=ALL,VSOPT_BIN=... would do too, but makes slurmd load root's login environment.)
export VSOPT_BIN="$vsopt"
array="$(sbatch --parsable --array="1-$tasks" --export=ALL \
  --output="$out/slurm-%A_%a.log" "$here/suite_array.sbatch" "$suite" "$out")"
array="${array%%;*}"  # "id;cluster" on a multi-cluster site
merge="$(sbatch --parsable --dependency="afterany:$array" --export=ALL \
  --output="$out/slurm-%j-merge.log" "$here/suite_merge.sbatch" "$suite" "$out" "$merged")"
merge="${merge%%;*}"
echo "submit.sh: array job $array (tasks 1-$tasks, logs $out/slurm-${array}_I.log), merge job" \
  "$merge into $merged (log $out/slurm-$merge-merge.log), binary $vsopt" >&2
echo "$array $merge"

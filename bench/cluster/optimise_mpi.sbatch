#!/usr/bin/env bash
# One optimisation over the tasks of one Slurm job (README.md, "One optimisation over MPI
# ranks"): `vsopt optimise --mpi` on every task, started by srun as MPI ranks through PMIx (no
# mpirun); rank 0 runs the optimiser and writes OUT.h5, every rank evaluates its share of each
# batch (finite-difference probes, populations). The history is the serial run's.
#
#   sbatch --ntasks=K bench/cluster/optimise_mpi.sbatch OUT.h5 OPTIMISE_OPTIONS...
#   e.g. sbatch --ntasks=7 bench/cluster/optimise_mpi.sbatch roads.h5 \
#          --study studies/damper_roads_and_speeds.toml --optimiser dynamic-q --budget 300
#
# Run from the repository root; the binary is build/vsopt (built with MPI: libopenmpi-dev) unless
# VSOPT_BIN says otherwise. --kill-on-bad-exit=1: a rank that dies ends the whole step at once,
# rather than leaving the others waiting for it. tests/cli/slurm_mpi_test.sh runs this under a
# real Slurm.
#SBATCH --job-name=vsopt-mpi
#SBATCH --ntasks=4
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=vsopt-mpi-%j.log
set -euo pipefail
if [ "$#" -lt 2 ]; then
  echo "usage: sbatch --ntasks=K optimise_mpi.sbatch OUT.h5 OPTIMISE_OPTIONS..." >&2
  exit 2
fi
out="$1"
shift
vsopt="${VSOPT_BIN:-build/vsopt}"
echo "vsopt optimise --mpi over $SLURM_NTASKS tasks on $SLURM_JOB_NODELIST: $*"
srun --mpi=pmix --kill-on-bad-exit=1 "$vsopt" optimise --mpi --quiet --out "$out" "$@"

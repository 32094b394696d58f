#!/usr/bin/env bash
# `vsopt optimise --mpi` under Open MPI's mpirun (README.md, "One optimisation over MPI ranks"):
#   1. the ditch-bump study with Dynamic-Q over 2 ranks (forward differences: each gradient's two
#      probes, one per rank) and over 3 ranks with central differences (four probes: 2 + 1 + 1),
#      each against the serial run of the same command: the same number of evaluations, history
#      rows of the same kinds at the same x, f and every criterion equal to 1e-12 (relative), and
#      the same f_best and x_best (tests/cli/same_run.py), and `vsopt compare` exit 0;
#   2. a rank killed midway (SIGKILL to rank 1) ends the whole run within a bound, with a non-zero
#      exit status and mpirun's message naming the rank, not a hang;
#   3. under mpirun without --mpi, each rank would run the whole optimisation: exit 2, saying so.
# Exit status 77 (CTest: skipped), with the reason, where vsopt was built without MPI or mpirun is
# missing. usage: mpi_optimise_test.sh VSOPT SOURCE_DIR OUT_DIR HAVE_MPI(ON|OFF) PYTHON
set -euo pipefail
vsopt="$(realpath "$1")"
source_dir="$(realpath "$2")"
out="$3"
have_mpi="$4"
python="$5"

skip() {
  echo "mpi_optimise_test: SKIPPED: $*" >&2
  exit 77
}
fail() {
  echo "mpi_optimise_test: FAILED: $*" >&2
  exit 1
}

[ "$have_mpi" = ON ] || [ "$have_mpi" = TRUE ] || [ "$have_mpi" = 1 ] ||
  skip "vsopt was built without MPI (apt-get install libopenmpi-dev openmpi-bin, as setup.sh does, and configure again)"
command -v mpirun > /dev/null || skip "mpirun is not installed (apt-get install openmpi-bin)"
if [ "$(id -u)" -eq 0 ]; then
  # Open MPI refuses root unless told (this test's machines run their tests as root).
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
# More ranks than cores is the point on a small machine; no binding, so that ranks can share one.
mpi=(mpirun --oversubscribe --bind-to none)

here="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$out"
mkdir -p "$out"
cd "$source_dir"
study=studies/thesis/damper_ditch_bump.toml
common=(optimise --study "$study" --optimiser dynamic-q --budget 40 --quiet)

# The serial run and the MPI run of one command line; their files must hold the same run.
check_same() {
  local name="$1" ranks="$2"
  shift 2
  "$vsopt" "${common[@]}" "$@" --out "$out/$name-serial.h5" > "$out/$name-serial.txt"
  timeout 300 "${mpi[@]}" -n "$ranks" "$vsopt" "${common[@]}" "$@" --mpi \
    --out "$out/$name-mpi$ranks.h5" > "$out/$name-mpi$ranks.txt" 2> "$out/$name-mpi$ranks.err" ||
    fail "$name over $ranks ranks: exit $?: $(tail -n 5 "$out/$name-mpi$ranks.err")"
  "$python" "$here/same_run.py" "$out/$name-serial.h5" "$out/$name-mpi$ranks.h5" \
    "$name over $ranks ranks" || fail "$name over $ranks ranks differs from the serial run"
  "$vsopt" compare "$out/$name-serial.h5" "$out/$name-mpi$ranks.h5" > "$out/$name-compare.md" ||
    fail "vsopt compare of $name over $ranks ranks: $(cat "$out/$name-compare.md")"
}
check_same forward 2
check_same central 3 --set harness.fd_scheme=central

# 2. Rank 1 killed midway: the run ends, it does not wait for the dead rank. pagmo's pso_gen
#    stops only at the budget and evaluates each generation as one batch over the ranks, so the
#    run is still going, and rank 1 busy, when it is killed (Dynamic-Q, even with every tolerance
#    at 0, converges in 2 s on a quiet machine).
"${mpi[@]}" -n 2 "$vsopt" optimise --study "$study" --optimiser pagmo:pso_gen --budget 100000 \
  --mpi --quiet > "$out/killed.txt" 2> "$out/killed.err" &
launcher=$!
rank1=""
for _ in $(seq 300); do # up to 60 s for the ranks to start
  for pid in $(ps -o pid= --ppid "$launcher" 2> /dev/null); do
    if tr '\0' '\n' < "/proc/$pid/environ" 2> /dev/null | grep -qx OMPI_COMM_WORLD_RANK=1; then
      rank1="$pid"
    fi
  done
  [ -n "$rank1" ] && break
  sleep 0.2
done
[ -n "$rank1" ] || {
  kill "$launcher" 2> /dev/null || true
  fail "rank 1 of the run to kill did not start"
}
sleep 2 # midway: rank 1 has evaluated probes by now
kill -9 "$rank1" || fail "rank 1 had ended before it could be killed"
status=0
for _ in $(seq 300); do # the run must be over within 60 s
  kill -0 "$launcher" 2> /dev/null || break
  sleep 0.2
done
if kill -0 "$launcher" 2> /dev/null; then
  kill "$launcher" 2> /dev/null || true
  fail "the run went on for 60 s after rank 1 was killed (a hang)"
fi
wait "$launcher" || status=$?
[ "$status" -ne 0 ] || fail "the run with a killed rank exited 0"
grep -q "rank 1" "$out/killed.err" ||
  fail "no message naming rank 1: $(tail -n 5 "$out/killed.err")"
echo "rank 1 killed midway: the run ended with exit $status: $(grep -m1 "rank 1" "$out/killed.err")"

# 3. Under mpirun without --mpi.
status=0
"${mpi[@]}" -n 2 "$vsopt" "${common[@]}" > /dev/null 2> "$out/no-flag.err" || status=$?
[ "$status" -ne 0 ] || fail "mpirun -n 2 without --mpi exited 0"
grep -q "without --mpi" "$out/no-flag.err" || fail "no message: $(tail -n 3 "$out/no-flag.err")"
echo "mpirun -n 2 without --mpi: exit $status, $(grep -m1 "without --mpi" "$out/no-flag.err")"

# 4. An --out rank 0 cannot write: refused before any evaluation (exit 2, naming the file and
#    --out), on every rank, rather than found after the whole run.
status=0
"${mpi[@]}" -n 2 "$vsopt" "${common[@]}" --mpi --out "$out/no-such-folder/run.h5" \
  > "$out/bad-out.txt" 2> "$out/bad-out.err" || status=$?
[ "$status" -eq 2 ] || fail "--mpi with an unwritable --out: exit $status, expected 2"
grep -q "no-such-folder/run.h5: --out: cannot be written" "$out/bad-out.err" ||
  fail "no message naming --out: $(tail -n 3 "$out/bad-out.err")"
! grep -q "evaluations" "$out/bad-out.txt" || fail "--mpi with an unwritable --out ran the optimisation"
echo "mpirun -n 2 --mpi --out <missing folder>: exit $status, $(grep -m1 -- "--out" "$out/bad-out.err")"

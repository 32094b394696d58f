#!/usr/bin/env bash
# The two commands of the README:
#   ./setup.sh          install what is missing, build vsopt, run the main job
#   ./setup.sh test     install what is missing, build everything, run the whole test suite
#   ./setup.sh build    install what is missing and build everything
# Idempotent: packages already installed are not reinstalled, the build is incremental.
set -euo pipefail
cd "$(dirname "$0")"
mode="${1:-run}"
build_dir="${VSOPT_BUILD_DIR:-build}"
jobs="$(nproc 2>/dev/null || echo 2)"

# Debian 12 packages (docs/development.md); the Python ones are Debian's own, for the notebooks
# and scripts, importable under /usr/bin/python3. Slurm and munge for the test that runs the
# cluster recipe under a real single-node Slurm (tests/cli/slurm_cluster_test.sh).
packages=(
  g++ cmake make pkg-config
  libeigen3-dev libnlopt-cxx-dev coinor-libipopt-dev libceres-dev libpagmo-dev libhdf5-dev
  libbenchmark-dev libgtest-dev libgmock-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev libhwy-dev
  nettle-dev  # SHA-256 of the input files a run records (results/provenance.cpp)
  python3 python3-h5py python3-numpy python3-scipy python3-matplotlib python3-pandas
  python3-nbclient python3-nbformat python3-ipykernel jupyter-nbconvert python3-pytest
  python3-dev pybind11-dev python3-pybind11 python3-optuna  # the module vsopt._core, contrib
  slurm-wlm munge
  libopenmpi-dev openmpi-bin  # vsopt optimise --mpi (tests/cli/mpi_optimise_test.sh, slurm_mpi_test.sh)
  chromium  # headless: the HTML report's browser test (tests/python/test_report_browser.py)
  clang-14 libclang-rt-14-dev  # the libFuzzer targets the test suite runs (fuzz/README.md)
)

case "$mode" in
  run|test|build) ;;
  -h|--help) sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "setup.sh: unknown mode '$mode' (use run, test or build)" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup.sh: installing ${missing[*]}" >&2
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -q
  $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
fi
# The main job needs vsopt alone (and `vsopt report --html` its Python package): not the tests,
# the sanitized builds, the benchmarks or the clang build of the fuzz targets, which `test` and
# `build` make too.
targets=()
[ "$mode" = run ] && targets=(--target vsopt vsopt_python)
cmake --build "$build_dir" -j"$jobs" "${targets[@]}"

case "$mode" in
  build) ;;
  run)
    # The main job: the default vehicle over the four shipped road cases, at the speeds of the
    # thesis-style study (docs/roads.md), criteria as one table.
    "$build_dir/vsopt" simulate --vehicle model/vehicles/apc6x6.toml \
      --road model/roads/dirt_road.toml --speed 40 \
      --road model/roads/belgian_paving.toml --speed 30 \
      --road model/roads/ditch_bump.toml --speed 20 \
      --road model/roads/half_round_bump.toml --speed 20
    ;;
  test)
    ctest --test-dir "$build_dir" --output-on-failure -j"$jobs"
    ;;
esac

#!/usr/bin/env bash
# The CI regression gate: runs bench/suites/ci.toml and compares it with the committed baseline
# results/reference/ci.h5 (vsopt compare: f_best not worse, evaluations not more than 1.10x,
# no run missing). The baseline is a regression baseline, not a reference: when a change is
# meant to move the numbers, regenerate it as results/reference/README.md says.
# The same for another suite and its baseline (cli.pagmo_regression_gate: bench/suites/pagmo.toml
# against results/reference/pagmo.h5), with its report written as well.
# usage: ci_regression_gate.sh VSOPT SOURCE_DIR WORK_DIR [SUITE BASELINE]
set -euo pipefail
vsopt="$1"
source_dir="$2"
work="$3"
suite="${4:-bench/suites/ci.toml}"
baseline="${5:-results/reference/ci.h5}"
rm -rf "$work"
mkdir -p "$work"
"$vsopt" suite --suite "$source_dir/$suite" --out "$work/runs" --jobs 2
"$vsopt" merge "$work/runs" --out "$work/merged.h5"
"$vsopt" report "$work/merged.h5" > "$work/report.md"
"$vsopt" compare "$source_dir/$baseline" "$work/merged.h5"

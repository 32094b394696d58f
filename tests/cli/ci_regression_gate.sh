#!/usr/bin/env bash
# The CI regression gate: runs bench/suites/ci.toml and compares it with the committed baseline
# results/reference/ci.h5 (vsopt compare: f_best not worse, evaluations not more than 1.10x,
# no run missing). The baseline is a regression baseline, not a reference: when a change is
# meant to move the numbers, regenerate it as results/reference/README.md says.
# usage: ci_regression_gate.sh VSOPT SOURCE_DIR WORK_DIR
set -euo pipefail
vsopt="$1"
source_dir="$2"
work="$3"
rm -rf "$work"
mkdir -p "$work"
"$vsopt" suite --suite "$source_dir/bench/suites/ci.toml" --out "$work/runs" --jobs 2
"$vsopt" merge "$work/runs" --out "$work/ci.h5"
"$vsopt" compare "$source_dir/results/reference/ci.h5" "$work/ci.h5"

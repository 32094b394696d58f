#!/usr/bin/python3
"""The tables of the hard suite's write-up (optimisers/README.md#the-whole-hard-suite).

One table per study of a suite's result folder: per optimiser, over its seeds and instances, the
median and the worst gap left (f_best - f_L) / (f(x0) - f_L), with f_L the lowest feasible f any
run of the folder found on that (study, instance) (python/vsopt/stats.py states the conventions),
the fraction of runs that reached tau = 0.1 and the median evaluations to do so (an unsolved run
counting as never, so "-" when fewer than half did), the runs, and the failed and refused ones.
Rows sorted by median gap.

Usage: PYTHONPATH=build/python bench/hard_table.py RESULTS_DIR
"""
import sys

import numpy as np

from vsopt import resultfiles, stats


def cell(value: float, digits: int = 2) -> str:
    return "-" if not np.isfinite(value) else f"{value:.{digits}g}"


def main() -> int:
    results = resultfiles.read(sys.argv[1])
    runs = results.runs
    table = stats.runtimes(results, taus=(0.5, 0.1))
    status = runs.set_index("run_id").status
    for study in sorted(runs.study.unique()):
        rows = table[table.study == study]
        of_study = runs[runs.study == study]
        refs = rows.groupby("instance").agg(f0=("f_initial", "first"), fl=("f_low", "first"))
        print(f"\n{study}: f(x0) " + ", ".join(f"{r.f0:.4f}" for r in refs.itertuples()) +
              "; f_L " + ", ".join(f"{r.fl:.4f}" for r in refs.itertuples()) +
              " (instances " + ", ".join(str(i) for i in refs.index) + ")\n")
        print("| optimiser | runs | median gap | worst gap | reached τ = 0.1 | median evaluations "
              "to τ = 0.1 | failed | refused |")
        print("|---|---|---|---|---|---|---|---|")
        lines = []
        for optimiser in sorted(of_study.optimiser.unique()):
            mine = of_study[of_study.optimiser == optimiser]
            refused = int((mine.status == "refused").sum())
            ran = rows[rows.optimiser == optimiser]
            if ran.empty:
                lines.append((np.inf, f"| {optimiser} | {len(mine)} | | | | | | {refused} |"))
                continue
            failed = int(sum(status[r] in ("failure", "evaluation_failed") for r in ran.run_id))
            tau = ran[stats.tau_column(0.1)]
            median_evals = float(np.median(tau.fillna(np.inf)))
            gap = float(ran.gap.median())
            lines.append((gap, f"| {optimiser} | {len(ran)} | {cell(gap)} | {cell(ran.gap.max())} | "
                               f"{stats.success_rate(tau):.2f} | {cell(median_evals, 4)} | "
                               f"{failed} | {refused} |"))
        for _, line in sorted(lines, key=lambda t: t[0]):
            print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""The figure of the hard suite's write-up (optimisers/README.md#the-hard-suite-on-two-cores).

One panel per study of a suite's result folder: per optimiser the median (line) and the range
(band) over instances and seeds of the gap left (f - f_L) / (f(x0) - f_L) of its best feasible f
so far against evaluations (probes included), with f_L the lowest f any run of the folder found
on that (study, instance) (python/vsopt/stats.py states the conventions). Refused runs draw
nothing.

Usage: PYTHONPATH=build/python bench/hard_figure.py RESULTS_DIR OUT.png
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from vsopt import plots, resultfiles, stats  # noqa: E402

FLOOR = 1e-4  # gaps below are drawn at the floor: the runs here end between 0 and 1


def main() -> int:
    folder, out = sys.argv[1], sys.argv[2]
    results = resultfiles.read(folder)
    table = stats.runtimes(results)
    history = results.history
    xs = [c for c in history.columns if c[0] == "x" and c[1:].isdigit()]
    study_of = results.runs.set_index("run_id").study
    size = {s: int(history[history.run_id.map(study_of) == s][xs].notna().any().sum())
            for s in table.study.unique()}
    studies = sorted(table.study.unique(), key=lambda s: (size.get(s, 0), s))
    names = sorted(table.optimiser.unique())
    styles = plots.method_styles(names)
    ncols = 2 if len(studies) > 2 else len(studies)
    nrows = (len(studies) + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols + 1.8, 3.1 * nrows),
                             squeeze=False)
    for ax, study in zip(axes.flat, studies):
        rows = table[table.study == study]
        horizon = int(rows.n_evaluations.max())
        curves = {}
        for name, group in rows.groupby("optimiser"):
            gaps = stats.gap_curves(results, group, horizon)
            curves[name] = stats.quantile_curves(gaps, q=(0.0, 0.5, 1.0))
        plots.convergence(ax, curves, styles, floor=FLOOR, ylabel="")
        ax.set_title(f"{study} ({size[study]} variables)", fontsize=9)
        ax.set_ylim(FLOOR * 0.5, 1.5)
        ax.set_xlabel("evaluations (probes included)", fontsize=8)
    for ax in axes.flat[len(studies):]:
        ax.set_visible(False)
    for row in axes:
        row[0].set_ylabel("gap left (f − f_L) / (f(x0) − f_L)", fontsize=8)
    handles = [plt.Line2D([], [], **{k: styles[n][k] for k in ("color", "linestyle", "linewidth")})
               for n in names]
    fig.legend(handles, names, fontsize=8, loc="center right", frameon=False)
    fig.tight_layout(rect=(0, 0, 1.0 - 1.7 / (4.2 * ncols + 1.8), 1))
    fig.savefig(out, dpi=100)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

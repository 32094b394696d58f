#!/usr/bin/python3
"""The finite-difference step study of the shape targets (optimisers/README.md#finite-difference-steps).

f along a line through a design of a study, one variable at a time: for relative steps h from
1e-6 to 1e-2 of the variable's value, the forward difference (f(x + h x_i e_i) - f(x)) / (h x_i)
and the central one, from `vsopt evaluate` (one process, every design as an --x). Where the
estimates agree over a range of h the derivative is resolved; below it round-off and the
integrator's noise take over, above it the piecewise-linear kinks and the curvature. Writes a CSV
and a figure (docs/images/fd_steps.png).

Usage: bench/fd_steps.py VSOPT STUDY OUT_PREFIX [--at RUN.h5] VARIABLE [VARIABLE ...]
(the variables by name, e.g. damper_bump_1_1 spring_1_1 bump_stop_1_1 tyre_1_1). The design is
the study's initial one, or with --at the best design (x_best) of the one run in a result file
of the study (`vsopt optimise --out`, a suite's task file).
"""
import csv
import json
import subprocess
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STEPS = [10.0 ** (-k / 2.0) for k in range(12, 3, -1)]  # 1e-6 .. 1e-2, half decades


def main() -> int:
    vsopt, study, out, names = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
    at = None
    if names[:1] == ["--at"]:
        at, names = names[1], names[2:]
    listing = json.loads(subprocess.run([vsopt, "evaluate", "--study", study, "--json"],
                                        check=True, capture_output=True, text=True).stdout)
    variables = listing["variables"]
    x0 = listing["x"]
    if at is not None:
        with h5py.File(at, "r") as f:
            (run,) = f["runs"].values()
            if [v.decode() for v in run["variable_names"][()]] != variables:
                raise SystemExit(f"{at}: its run is not of {study}'s variables")
            x0 = [float(v) for v in run["x_best"][()]]
    index = {n: i for i, n in enumerate(variables)}
    designs = [list(x0)]
    where = []
    for name in names:
        i = index[name]
        for h in STEPS:
            for sign in (1.0, -1.0):
                x = list(x0)
                x[i] = x0[i] * (1.0 + sign * h)
                designs.append(x)
                where.append((name, h, sign))
    cmd = [vsopt, "evaluate", "--study", study, "--json", "--threads", "2"]
    for x in designs:
        cmd += ["--x"] + [repr(v) for v in x]
    result = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    rows = result if isinstance(result, list) else result["designs"]
    f0 = rows[0]["objective"]
    table = {}
    for (name, h, sign), row in zip(where, rows[1:]):
        table.setdefault((name, h), {})[sign] = row["objective"]
    with open(out + ".csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["variable", "x", "relative_step", "f_plus", "f_minus", "forward", "central"])
        series = {}
        for (name, h), f in sorted(table.items()):
            dx = x0[index[name]] * h
            fwd = (f[1.0] - f0) / dx
            cen = (f[1.0] - f[-1.0]) / (2.0 * dx)
            w.writerow([name, x0[index[name]], h, f[1.0], f[-1.0], fwd, cen])
            series.setdefault(name, []).append((h, fwd, cen, x0[index[name]]))
    fig, axes = plt.subplots(1, len(series), figsize=(3.2 * len(series), 3.0), squeeze=False)
    for ax, (name, pts) in zip(axes[0], series.items()):
        hs = [p[0] for p in pts]
        scale = pts[-1][3]  # derivative per unit relative change: df/dx * x
        ax.semilogx(hs, [p[1] * scale for p in pts], "o-", label="forward")
        ax.semilogx(hs, [p[2] * scale for p in pts], "s--", label="central")
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("relative step h")
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].set_ylabel("x df/dx")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out + ".png", dpi=110)
    print(f"f0 = {f0!r} ({'the best of ' + at if at else 'the initial design'}); wrote {out}.csv and {out}.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The figures of the notebooks and of the HTML report (matplotlib; the report draws with Agg).

Every function draws on axes it is given, so a notebook places them with plt.subplots and the
report with matplotlib.figure.Figure. Rules they keep:
- one style per method for the whole page (method_styles): 11 well-separated colours times three
  line styles, so up to 33 methods never share both, and our own methods drawn thicker;
- colour scales are linear and every colour bar is labelled with its quantity and unit;
- a path through the design space draws the steps the optimiser took apart from its
  finite-difference probes (history/kind "gradient_probe");
- every axis says what it shows and in which unit (evaluations count simulations, probes
  included).
"""

from __future__ import annotations

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.ticker import LogLocator, MaxNLocator, NullLocator

# tab10 and black: eleven colours that stay apart (also in greyscale print, thanks to the styles).
COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
           "#7f7f7f", "#bcbd22", "#17becf", "#000000"]
LINE_STYLES = ["-", "--", ":"]
MARKERS = ["o", "s", "^", "D", "v", "P", "X"]
OWN_METHODS = ("lfopc", "dynamic-q")
EVALUATIONS_LABEL = "evaluations (simulations, probes included)"
GAP_LABEL = "gap left (f − f_L) / (f(x0) − f_L)"
GAP_FLOOR = 1e-8  # gaps below are drawn at the floor (log axis)
PROBE_KINDS = ("gradient_probe",)


def method_styles(names, emphasise=OWN_METHODS) -> dict:
    """A style per method (colour, line style, width, marker), in the order given: method i takes
    colour i mod 11 and line style i div 11, so no two of the first 33 share both."""
    styles = {}
    for i, name in enumerate(names):
        own = name in emphasise
        styles[name] = {
            "color": COLOURS[i % len(COLOURS)],
            "linestyle": LINE_STYLES[(i // len(COLOURS)) % len(LINE_STYLES)],
            "linewidth": 2.4 if own else 1.3,
            "marker": MARKERS[i % len(MARKERS)],
        }
    return styles


def _line(style: dict) -> dict:
    return {k: style[k] for k in ("color", "linestyle", "linewidth")}


def legend_outside(ax, fontsize=7, ncol=1, title=None):
    """The legend to the right of the axes (many methods cover the curves otherwise)."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(handles, labels, fontsize=fontsize, ncol=ncol, title=title,
                  title_fontsize=fontsize, bbox_to_anchor=(1.01, 1.0), loc="upper left",
                  borderaxespad=0.0, frameon=False)


def convergence(ax, curves: dict, styles: dict, band: bool = True, floor: float = GAP_FLOOR,
                ylabel: str = GAP_LABEL):
    """Median (line) and quartiles (band) of the gap against evaluations, per method.

    curves: method -> (q1, median, q3) arrays over evaluations 1..n (+inf: not yet feasible)."""
    for name, (q1, q2, q3) in curves.items():
        x = np.arange(1, len(q2) + 1)
        style = styles[name]
        ax.step(x, np.clip(q2, floor, None), where="post", label=name, **_line(style))
        if band and np.any(q3 > q1):
            ax.fill_between(x, np.clip(q1, floor, None), np.clip(q3, floor, 1e300), step="post",
                            color=style["color"], alpha=0.15, linewidth=0)
    ax.set_yscale("log")
    ax.set_xlabel(EVALUATIONS_LABEL)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3, which="both")


def _steps(y: np.ndarray) -> np.ndarray:
    """The vertices of a post-step curve over evaluations 1..n, as drawn by step(where="post")."""
    x = np.arange(1, len(y) + 1, dtype=float)
    xs = np.repeat(x, 2)[1:]
    ys = np.repeat(y, 2)[:-1]
    return np.column_stack([xs, ys])


def few_ticks(ax, log_y: bool = False):
    """Few ticks and no minor ones: small panels stay legible (and draw fast)."""
    ax.xaxis.set_major_locator(MaxNLocator(4, integer=True))
    if log_y:
        ax.yaxis.set_major_locator(LogLocator(numticks=5))
        ax.yaxis.set_minor_locator(NullLocator())
    else:
        ax.yaxis.set_major_locator(MaxNLocator(4))


def convergence_grid(fig, curves: dict, styles: dict, ncols: int = 6, floor: float = GAP_FLOOR,
                     title: str = ""):
    """Small multiples: one panel per method, its median and quartiles in its colour over every
    other method's median in light grey, on shared axes."""
    names = list(curves)
    nrows = max(1, int(np.ceil(len(names) / ncols)))
    axes = fig.subplots(nrows, ncols, sharex=True, sharey=True, squeeze=False)
    top = max([len(c[1]) for c in curves.values()] + [1])
    medians = {name: _steps(np.clip(q2, floor, 1e300)) for name, (_, q2, _) in curves.items()}
    for ax, name in zip(axes.flat, names):
        ax.add_collection(LineCollection([m for other, m in medians.items() if other != name],
                                         colors="0.82", linewidths=0.7))
        q1, q2, q3 = curves[name]
        x = np.arange(1, len(q2) + 1)
        style = styles[name]
        ax.fill_between(x, np.clip(q1, floor, None), np.clip(q3, floor, 1e300), step="post",
                        color=style["color"], alpha=0.25, linewidth=0)
        ax.step(x, np.clip(q2, floor, None), where="post", color=style["color"],
                linewidth=1.6)
        ax.set_title(name, fontsize=8, y=1.0)  # y given: no costly automatic placement
        ax.tick_params(labelsize=7)
    for ax in axes.flat:
        ax.set_yscale("log")
        ax.set_xlim(1, top)
        ax.set_ylim(floor * 0.5, 2.0)
        ax.grid(alpha=0.3)
    few_ticks(axes.flat[0], log_y=True)
    for ax in list(axes.flat)[len(names):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("evaluations", fontsize=8)
    for ax in axes[:, 0]:
        ax.set_ylabel("gap left", fontsize=8)
    fig.suptitle(title + ("\n" if title else "") + f"median (line) and quartiles (band) of "
                 f"{GAP_LABEL} over seeds and instances; grey: the other methods' medians; "
                 f"gaps below {floor:g} drawn at {floor:g}", fontsize=8)
    return axes


def ecdf(ax, frame, styles: dict, ends: dict | None = None, logx: bool = True):
    """Runtime ECDFs (frame: index evaluations, one column per method, fractions); a cross marks
    the largest run length of each method (COCO's convention)."""
    for name in frame.columns:
        style = styles[name]
        ax.step(frame.index, frame[name], where="post", label=name, **_line(style))
        if ends and name in ends:
            end = ends[name]
            y = frame[name][frame.index <= end]
            ax.plot([end], [y.iloc[-1] if len(y) else 0.0], "x", color=style["color"], ms=6)
    if logx:
        ax.set_xscale("log")
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel(EVALUATIONS_LABEL)
    ax.set_ylabel("fraction of (run, target) pairs solved")
    ax.grid(alpha=0.3, which="both")


def profile(ax, frame, styles: dict, xlabel: str, ylabel: str = "fraction of cases solved",
            logx: bool = False):
    """A data or performance profile (frame: index budgets or ratios, a column per method)."""
    for name in frame.columns:
        ax.step(frame.index, frame[name], where="post", label=name, **_line(styles[name]))
    if logx:
        ax.set_xscale("log")
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3, which="both")


def design_path(ax, history, colour: str = "white", label: str = "", x: str = "x1",
                y: str = "x2", probes_colour: str = "0.6"):
    """An optimiser's path in two design variables: the evaluations it stepped to, joined in order,
    and apart from them its finite-difference probes (small crosses, not joined)."""
    probe = history["kind"].isin(PROBE_KINDS).to_numpy() if "kind" in history else \
        np.zeros(len(history), bool)
    steps = history[~probe]
    ax.plot(steps[x], steps[y], ".-", color=colour, lw=0.9, ms=4,
            label=f"{label} steps ({len(steps)})".strip())
    if probe.any():
        ax.plot(history[x][probe], history[y][probe], "x", color=probes_colour, ms=3, mew=0.7,
                label=f"{label} finite-difference probes ({int(probe.sum())})".strip())


def objective_map(fig, ax, x, y, values, label: str, vmax: float | None = None,
                  levels: int = 21, cmap: str = "viridis"):
    """A filled contour map on a linear colour scale from the lowest value to `vmax` (default:
    the highest), its colour bar labelled with `label` (quantity and unit) and, when values lie
    above vmax, with the one colour they share; labelled contour lines over the same range."""
    values = np.asarray(values, float)
    lo, hi = float(np.nanmin(values)), float(np.nanmax(values))
    top = hi if vmax is None or vmax >= hi else float(vmax)
    bounds = np.linspace(lo, top, levels)
    above = top < hi
    filled = ax.contourf(x, y, values, levels=bounds, cmap=cmap,
                         extend="max" if above else "neither")
    bar = fig.colorbar(filled, ax=ax)
    bar.set_label(label + (f"\n(the top colour: everything above {top:.4g})" if above else ""))
    lines = ax.contour(x, y, values, levels=bounds[2::4], colors="k", linewidths=0.5, alpha=0.6)
    ax.clabel(lines, fontsize=7, fmt="%.4g")
    return filled, bar


def fronts(ax, points: dict, styles: dict, xlabel: str, ylabel: str):
    """Non-dominated fronts, one per method (points: method -> array of (f1, f2) rows)."""
    for name, p in points.items():
        p = np.asarray(p, float)
        if not p.size:
            continue
        order = np.argsort(p[:, 0])
        style = styles[name]
        ax.plot(p[order, 0], p[order, 1], marker=style["marker"], ms=3.5, label=name,
                **_line(style))
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)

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
from matplotlib.ticker import FuncFormatter, MaxNLocator, NullLocator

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


def power_of_ten(value, _position=None) -> str:
    """A log-axis tick label as "10⁻³" (plain text: matplotlib's mathtext is slow to lay out)."""
    if value <= 0 or not np.isfinite(value):
        return ""
    exponent = np.log10(value)
    if abs(exponent - round(exponent)) > 1e-9:
        return ""
    return "10" + str(int(round(exponent))).translate(_SUPERSCRIPT)


def log_axis(axis):
    """Decade labels in plain text and no minor ticks on a log axis (ax.xaxis or ax.yaxis)."""
    axis.set_major_formatter(FuncFormatter(power_of_ten))
    axis.set_minor_locator(NullLocator())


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
        x, q1, q2, q3 = changes(np.arange(1, len(q2) + 1), q1, q2, q3)
        style = styles[name]
        ax.step(x, np.clip(q2, floor, None), where="post", label=name, **_line(style))
        if band and np.any(q3 > q1):
            ax.fill_between(x, np.clip(q1, floor, None), np.clip(q3, floor, 1e300), step="post",
                            color=style["color"], alpha=0.15, linewidth=0)
    ax.set_yscale("log")
    log_axis(ax.yaxis)
    ax.set_xlabel(EVALUATIONS_LABEL)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3, which="both")


def changes(x, *ys):
    """The points of post-step curves that matter: the first, each where one of ys changes, and
    the last (a best-so-far curve of 2000 evaluations has a few dozen); the same curve drawn
    with step(where="post"), many times faster."""
    x = np.asarray(x)
    ys = [np.asarray(y) for y in ys]
    keep = np.zeros(len(x), bool)
    if len(x):
        keep[0] = keep[-1] = True
        for y in ys:
            keep[1:] |= y[1:] != y[:-1]
    return (x[keep], *(y[keep] for y in ys))


def _vertices(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The vertices of the post-step curve through (x, y), as step(where="post") draws it."""
    return np.column_stack([np.repeat(x, 2)[1:], np.repeat(y, 2)[:-1]])


def _steps(y: np.ndarray) -> np.ndarray:
    """The vertices of a post-step curve over evaluations 1..n, at its changes only."""
    return _vertices(*changes(np.arange(1, len(y) + 1, dtype=float), np.asarray(y, float)))


_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


class Panels:
    """Small multiples drawn in one matplotlib axes: panel k sits in column k mod ncols and row
    k div ncols, and maps its own x and y ranges (y linear or logarithmic) into its cell. One
    axes with a few hundred lines draws many times faster than two dozen axes, which is what the
    report's grids of ~21 panels need; frames, ticks and titles are drawn here."""

    def __init__(self, ax, n: int, ncols: int, xlim, ylim, ylog: bool = False,
                 gap=(0.1, 0.32)):
        self.ax, self.n, self.ncols = ax, n, max(1, ncols)
        self.nrows = max(1, int(np.ceil(n / self.ncols)))
        self.xlim, self.ylim, self.ylog = tuple(map(float, xlim)), tuple(map(float, ylim)), ylog
        self.gx, self.gy = gap
        ax.set_xlim(-0.02, self.ncols + (self.ncols - 1) * self.gx + 0.02)
        ax.set_ylim(-self.nrows - (self.nrows - 1) * self.gy - 0.02, 0.2)
        ax.set_axis_off()

    def origin(self, k: int):
        r, c = divmod(k, self.ncols)
        return c * (1 + self.gx), -r * (1 + self.gy) - 1

    def _unit_y(self, y):
        y = np.asarray(y, float)
        lo, hi = self.ylim
        if self.ylog:
            with np.errstate(divide="ignore", invalid="ignore"):
                return (np.log10(y) - np.log10(lo)) / (np.log10(hi) - np.log10(lo))
        return (y - lo) / (hi - lo)

    def map(self, k: int, x, y, clip: bool = True):
        """Data to axes coordinates in panel k; outside the ranges clipped to the frame, or NaN
        (a break in a line) when clip is False."""
        x0, y0 = self.origin(k)
        u = (np.asarray(x, float) - self.xlim[0]) / (self.xlim[1] - self.xlim[0])
        v = self._unit_y(y)
        if clip:
            u, v = np.clip(u, 0, 1), np.clip(np.nan_to_num(v, nan=0.0, neginf=0.0), 0, 1)
        else:
            outside = (u < 0) | (u > 1) | (v < 0) | (v > 1)
            u, v = np.where(outside, np.nan, u), np.where(outside, np.nan, v)
        return x0 + u, y0 + v

    def frames(self, titles, xticks, yticks, xlabel: str, ylabel: str, fontsize: float = 7):
        """Frames, light grid lines at the ticks, the titles, and the tick labels under the
        lowest panel of each column and left of the first column; ticks: (value, label) pairs."""
        ax, segments, grid = self.ax, [], []
        for k in range(self.n):
            x0, y0 = self.origin(k)
            segments.append([(x0, y0), (x0 + 1, y0), (x0 + 1, y0 + 1), (x0, y0 + 1), (x0, y0)])
            for value, _ in xticks:
                u = self.map(k, [value], [self.ylim[0]])[0][0]
                grid.append([(u, y0), (u, y0 + 1)])
            for value, _ in yticks:
                v = self.map(k, [self.xlim[0]], [value])[1][0]
                grid.append([(x0, v), (x0 + 1, v)])
            ax.text(x0 + 0.5, y0 + 1.03, titles[k], ha="center", va="bottom", fontsize=fontsize + 1)
        ax.add_collection(LineCollection(grid, colors="0.9", linewidths=0.6, zorder=0))
        ax.add_collection(LineCollection(segments, colors="0.25", linewidths=0.8, zorder=3))
        for c in range(min(self.ncols, self.n)):
            k = max(i for i in range(self.n) if i % self.ncols == c)
            x0, y0 = self.origin(k)
            for value, label in xticks:
                u = self.map(k, [value], [self.ylim[0]])[0][0]
                ax.text(u, y0 - 0.03, label, ha="center", va="top", fontsize=fontsize)
            ax.text(x0 + 0.5, y0 - 0.17, xlabel, ha="center", va="top", fontsize=fontsize + 1)
        for r in range(self.nrows):
            x0, y0 = self.origin(r * self.ncols)
            for value, label in yticks:
                v = self.map(r * self.ncols, [self.xlim[0]], [value])[1][0]
                ax.text(x0 - 0.02, v, label, ha="right", va="center", fontsize=fontsize)
            ax.text(x0 - 0.2, y0 + 0.5, ylabel, ha="right", va="center", rotation=90,
                    fontsize=fontsize + 1)


def linear_ticks(lo: float, hi: float, n: int = 4):
    """About n round (value, label) ticks between lo and hi."""
    values = MaxNLocator(n).tick_values(lo, hi)
    values = values[(values >= lo - 1e-12 * abs(hi - lo)) & (values <= hi + 1e-12 * abs(hi - lo))]
    return [(v, f"{v:g}") for v in values]


def decade_ticks(lo: float, hi: float, step: int = 2):
    """(value, "10⁻³") at every step-th power of ten between lo and hi."""
    top = int(np.floor(np.log10(hi)))
    return [(10.0 ** e, "10" + str(e).translate(_SUPERSCRIPT))
            for e in range(top, int(np.ceil(np.log10(lo))) - 1, -step)]


def convergence_grid(fig, curves: dict, styles: dict, ncols: int = 6, floor: float = GAP_FLOOR,
                     title: str = ""):
    """Small multiples: one panel per method, its median and quartiles in its colour over every
    other method's median in light grey, on the same axes ranges (drawn with Panels)."""
    names = list(curves)
    top = max([len(c[1]) for c in curves.values()] + [1])
    ax = fig.add_axes([0.05, 0.02, 0.94, 0.9])
    panels = Panels(ax, len(names), ncols, (1, max(top, 2)), (floor * 0.5, 2.0), ylog=True)
    medians = {name: _steps(np.clip(q2, floor, 1e300)) for name, (_, q2, _) in curves.items()}
    for k, name in enumerate(names):
        others = []
        for other, m in medians.items():
            if other != name:
                others.append(np.column_stack(panels.map(k, m[:, 0], m[:, 1])))
        ax.add_collection(LineCollection(others, colors="0.8", linewidths=0.6, zorder=1))
        q1, q2, q3 = curves[name]
        style = styles[name]
        x, q1, q3 = changes(np.arange(1, len(q2) + 1, dtype=float),
                            np.clip(q1, floor, 1e300), np.clip(q3, floor, 1e300))
        low, high = _vertices(x, q1), _vertices(x, q3)
        x, y_low = panels.map(k, low[:, 0], low[:, 1])
        _, y_high = panels.map(k, high[:, 0], high[:, 1])
        ax.fill_between(x, y_low, y_high, color=style["color"], alpha=0.25, linewidth=0,
                        zorder=2)
        ax.plot(*panels.map(k, medians[name][:, 0], medians[name][:, 1]),
                color=style["color"], linewidth=1.6, zorder=2)
    panels.frames(names, linear_ticks(1, top), decade_ticks(floor, 1.0), "evaluations",
                  "gap left")
    fig.suptitle(title + ("\n" if title else "") + f"median (line) and quartiles (band) of "
                 f"{GAP_LABEL} over seeds and instances; grey: the other methods' medians; "
                 f"gaps below {floor:g} drawn at {floor:g}", fontsize=8)
    return panels


def ecdf(ax, frame, styles: dict, ends: dict | None = None, logx: bool = True):
    """Runtime ECDFs (frame: index evaluations, one column per method, fractions); a cross marks
    the largest run length of each method (COCO's convention)."""
    for name in frame.columns:
        style = styles[name]
        ax.step(*changes(frame.index, frame[name].to_numpy()), where="post", label=name,
                **_line(style))
        if ends and name in ends:
            end = ends[name]
            y = frame[name][frame.index <= end]
            ax.plot([end], [y.iloc[-1] if len(y) else 0.0], "x", color=style["color"], ms=6)
    if logx:
        ax.set_xscale("log")
        log_axis(ax.xaxis)
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel(EVALUATIONS_LABEL)
    ax.set_ylabel("fraction of (run, target) pairs solved")
    ax.grid(alpha=0.3, which="both")


def profile(ax, frame, styles: dict, xlabel: str, ylabel: str = "fraction of cases solved",
            logx: bool = False):
    """A data or performance profile (frame: index budgets or ratios, a column per method)."""
    for name in frame.columns:
        ax.step(*changes(frame.index, frame[name].to_numpy()), where="post", label=name,
                **_line(styles[name]))
    if logx:
        ax.set_xscale("log")
        log_axis(ax.xaxis)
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


def _projection(ax, fronts: list, styles: dict, i: int, j: int, reference=None,
                known=None, size: float = 9):
    """Objective j (x) against objective i (y) of every run's front (fronts: (method, points)
    pairs), a marker per method, the reference point and the known front."""
    labelled = set()
    for name, p in fronts:
        p = np.asarray(p, float)
        if not p.size:
            continue
        style = styles[name]
        ax.scatter(p[:, j], p[:, i], s=size, marker=style["marker"], color=style["color"],
                   alpha=0.7, linewidths=0, label=None if name in labelled else name, zorder=3)
        labelled.add(name)
    if known is not None:
        ax.plot(known[:, j], known[:, i], color="k", linewidth=1.0, zorder=2,
                label="known front")
    if reference is not None:
        ax.plot([reference[j]], [reference[i]], "x", color="k", ms=8, mew=1.8, zorder=4,
                label="reference point " + "(" + ", ".join(f"{v:g}" for v in reference) + ")")
    ax.grid(alpha=0.3)


def front_scatter(ax, fronts: list, styles: dict, names, reference=None, known=None):
    """The fronts of two-objective runs in objective space (fronts: (method, points) pairs, one
    per run, every run of a method in its colour and marker), the reference point (×) and the
    known front (black line; NaN rows break it)."""
    _projection(ax, fronts, styles, 1, 0, reference, known)
    ax.set_xlabel(names[0])
    ax.set_ylabel(names[1])


def front_matrix(fig, fronts: list, styles: dict, names, reference=None):
    """The fronts of runs of three or more objectives as a scatter matrix of the pairwise
    projections: objective j (column j) against objective i (row i - 1) for j < i, the reference
    point (×) in each, the legend in the empty corner above the diagonal. Returns the axes."""
    k = len(names)
    grid = fig.subplots(k - 1, k - 1, squeeze=False)
    axes = []
    for i in range(1, k):
        for j in range(k - 1):
            ax = grid[i - 1][j]
            if j >= i:
                ax.set_axis_off()
                continue
            _projection(ax, fronts, styles, i, j, reference, size=6)
            ax.set_xlabel(names[j])
            ax.set_ylabel(names[i])
            axes.append(ax)
    corner = grid[0][k - 2]
    corner.legend(*axes[0].get_legend_handles_labels(), fontsize=8, loc="upper left",
                  frameon=False, markerscale=2)
    return axes


def hypervolume_curves(ax, curves: dict, styles: dict, ylabel: str = "hypervolume",
                       band: bool = True, known: float | None = None):
    """Median (line) and quartiles (band) of the hypervolume against evaluations, per method
    (curves: method -> (evaluations, q1, median, q3) at the steps); `known`: the known front's
    hypervolume as a dashed line."""
    for name, (x, q1, q2, q3) in curves.items():
        x, q1, q2, q3 = changes(np.asarray(x), q1, q2, q3)
        style = styles[name]
        ax.step(x, q2, where="post", label=name, **_line(style))
        if band and np.any(q3 > q1):
            ax.fill_between(x, q1, q3, step="post", color=style["color"], alpha=0.15,
                            linewidth=0)
    if known is not None:
        ax.axhline(known, color="k", linestyle="--", linewidth=1.0,
                   label=f"the known front's hypervolume {known:.6g}")
    ax.set_xlabel(EVALUATIONS_LABEL)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)


def merged_legend(ax, *sources, fontsize=7):
    """One legend right of `ax` with the entries of every axes in `sources`, each label once."""
    handles, labels = [], []
    for source in sources:
        for h, label in zip(*source.get_legend_handles_labels()):
            if label not in labels:
                handles.append(h)
                labels.append(label)
    ax.legend(handles, labels, fontsize=fontsize, bbox_to_anchor=(1.01, 1.0), loc="upper left",
              borderaxespad=0.0, frameon=False, markerscale=2)


def study_hypervolume(ax, study, styles: dict):
    """The hypervolume so far of a vsopt.fronts.StudyFronts, per optimiser."""
    hv_label = "hypervolume of " + " × ".join(study.names)
    hypervolume_curves(ax, study.quantiles(), styles, ylabel=hv_label,
                       known=study.known_hypervolume)
    ax.set_title("median (line) and quartiles (band) over seeds: hypervolume of the feasible\n"
                 "evaluations so far; each run ends at the file's value (largest relative "
                 f"difference {study.largest_end_difference():.1g})", fontsize=9)


def study_fronts(fig, study, styles: dict, title: str = ""):
    """The figure of a vsopt.fronts.StudyFronts: two objectives, the fronts (with the reference
    point and the known front) beside the hypervolume so far; three or more, the scatter matrix
    of the fronts (its hypervolume: study_hypervolume on axes of its own)."""
    if len(study.names) == 2:
        axes = fig.subplots(1, 2)
        front_scatter(axes[0], study.points, styles, study.names, study.reference, study.known)
        axes[0].set_title("the front of every run as the file records it" +
                          (f"\n(black: the known front of {study.problem})"
                           if study.known is not None else ""), fontsize=10)
        study_hypervolume(axes[1], study, styles)
        merged_legend(axes[1], axes[0], axes[1])
        fig.suptitle(title, fontsize=11)
        return axes
    axes = front_matrix(fig, study.points, styles, study.names, study.reference)
    fig.suptitle((f"{title}: " if title else "") + "the front of every run as the file records "
                 "it, objectives in pairs", fontsize=10)
    return axes

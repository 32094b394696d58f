"""Fronts of multi-objective runs (docs/interface.md §11): non-dominated points, the exact
hypervolume of two or three objectives, the hypervolume after each evaluation of a history, and
the known fronts of ZDT1-3 (docs/test_problems.md).

Every objective is minimised. A point adds to the hypervolume only when it is strictly below the
reference point in every objective, as in the file's (pagmo::hypervolume, optimisers/front.cpp).
The hypervolume is computed exactly: two objectives by one sweep over the points sorted by f1,
three by slicing along f3 (the volume is the sum over the slabs between consecutive f3 values of
the two-objective area of the points below the slab; While et al., IEEE Trans. Evol. Comput. 10
(2006) 29-38, call it HSO). Debian's python3-deap has a hypervolume too, but in a private module
(deap.tools._hypervolume) whose public wrapper takes DEAP individuals; the report needs nothing
beyond numpy for this.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from vsopt.stats import FEASIBILITY_TOLERANCE  # the harness's default (optimisers/harness.hpp)


def nondominated(points) -> np.ndarray:
    """The points (rows, every column minimised) that no other point dominates, duplicates kept
    once, in lexicographic order."""
    p = np.unique(np.asarray(points, float), axis=0)
    if not p.size:
        return p.reshape(0, np.asarray(points).shape[-1] if np.ndim(points) == 2 else 0)
    keep = np.ones(len(p), bool)
    for i in range(len(p)):
        dominates_i = np.all(p <= p[i], axis=1) & np.any(p < p[i], axis=1)
        keep[i] = not dominates_i.any()
    return p[keep]


def _inside(points, reference) -> tuple[np.ndarray, np.ndarray]:
    r = np.asarray(reference, float).ravel()
    p = np.asarray(points, float).reshape(-1, len(r))
    return p[np.all(p < r, axis=1)], r


def _area(p: np.ndarray, r: np.ndarray) -> float:
    """The area dominated by the rows of p (every one below r) up to r: sorted by f1, each point
    that lowers the running minimum of f2 adds the strip from its f1 to the next such point's."""
    if not len(p):
        return 0.0
    p = p[np.lexsort((p[:, 1], p[:, 0]))]
    lowest = np.minimum.accumulate(p[:, 1])
    steps = np.ones(len(p), bool)
    steps[1:] = p[1:, 1] < lowest[:-1]
    front = p[steps]
    widths = np.diff(np.append(front[:, 0], r[0]))
    return float(np.sum(widths * (r[1] - front[:, 1])))


def _volume(p: np.ndarray, r: np.ndarray) -> float:
    """The volume dominated by the rows of p (every one below r) up to r, slab by slab in f3."""
    if not len(p):
        return 0.0
    p = p[np.argsort(p[:, 2], kind="stable")]
    tops = np.append(p[1:, 2], r[2])
    volume = 0.0
    for i in range(len(p)):
        if tops[i] > p[i, 2]:  # a slab of zero height (equal f3) adds nothing
            volume += _area(p[:i + 1, :2], r) * (tops[i] - p[i, 2])
    return volume


def hypervolume(points, reference) -> float:
    """The hypervolume dominated by the points up to the reference point, exactly, for two or
    three objectives (one: the length); points not strictly below the reference in every
    objective add nothing."""
    p, r = _inside(points, reference)
    if len(r) == 1:
        return float(r[0] - p[:, 0].min()) if len(p) else 0.0
    if len(r) == 2:
        return _area(p, r)
    if len(r) == 3:
        return _volume(p, r)
    raise ValueError(f"the exact hypervolume here is for 1 to 3 objectives, not {len(r)}")


def objective_columns(n_objectives: int) -> list[str]:
    """The history's columns of the objectives (vsopt.resultfiles): f1 ... fk."""
    return [f"f{j}" for j in range(1, n_objectives + 1)]


def counting(history: pd.DataFrame, n_objectives: int,
             tolerance: float = FEASIBILITY_TOLERANCE) -> np.ndarray:
    """The evaluations a front takes: successful, feasible (a missing violation is none), every
    objective finite (the harness's rule, optimisers/front.hpp)."""
    f = history[objective_columns(n_objectives)].to_numpy(float)
    ok = history["ok"].to_numpy(bool) if "ok" in history else np.ones(len(history), bool)
    violation = history["constraint_violation"].fillna(0.0).to_numpy(float) \
        if "constraint_violation" in history else np.zeros(len(history))
    return ok & (violation <= tolerance) & np.all(np.isfinite(f), axis=1)


def hypervolume_steps(history: pd.DataFrame, reference,
                      tolerance: float = FEASIBILITY_TOLERANCE) -> tuple[np.ndarray, np.ndarray]:
    """The hypervolume of the non-dominated counting evaluations of a history up to each
    evaluation, as a step function: (evaluations, hypervolumes) at the first evaluation and at
    each one that changed it (the value holds until the next); evaluations count from 1."""
    r = np.asarray(reference, float).ravel()
    f = history[objective_columns(len(r))].to_numpy(float)
    keep = counting(history, len(r), tolerance) & np.all(f < r, axis=1)
    front = np.empty((0, len(r)))
    evaluations, values = [1], [0.0]
    for i in np.nonzero(keep)[0]:
        p = f[i]
        if len(front) and np.any(np.all(front <= p, axis=1)):
            continue  # dominated by or equal to a point of the front: nothing changes
        front = np.vstack([front[~np.all(p <= front, axis=1)], p])
        evaluations.append(i + 1)
        values.append(hypervolume(front, r))
    evaluations, values = np.array(evaluations), np.array(values)
    if len(evaluations) > 1 and evaluations[1] == 1:  # the first evaluation changed it
        evaluations, values = evaluations[1:], values[1:]
    return evaluations, values


def at_evaluations(steps: tuple[np.ndarray, np.ndarray], evaluations) -> np.ndarray:
    """A step function from hypervolume_steps read at the given evaluations."""
    x, y = steps
    return y[np.searchsorted(x, np.asarray(evaluations), side="right") - 1]


@dataclass
class StudyFronts:
    """One multi-objective study of a result file as the report and the notebooks draw it."""
    runs: pd.DataFrame  # the runs that ran, by optimiser, instance and seed
    names: list  # the objectives'
    reference: np.ndarray | None  # the reference point when every run has the same one
    problem: str | None  # the runs' analytic problem (run attribute `problem`), if one
    points: list  # (optimiser, the front the file records as rows of objectives), per run
    steps: dict  # run id -> hypervolume_steps of its history (two or three objectives)
    known: np.ndarray | None = None  # known_front(problem) for two objectives
    known_hypervolume: float | None = None  # known_hypervolume(problem, reference)
    ends: dict = field(default_factory=dict)  # run id -> [the history's last, the file's]

    def largest_end_difference(self) -> float:
        """The largest relative difference between a run's hypervolume after its last
        evaluation and the one the file records (they are the same front's)."""
        return max((abs(a - b) / max(abs(b), 1e-300) for a, b in self.ends.values()
                    if np.isfinite(b)), default=0.0)

    def quantiles(self) -> dict:
        """Per optimiser: (evaluations, q1, median, q3) of its runs' hypervolume so far, at
        every evaluation where one of them changed (numpy's linear rule)."""
        curves = {}
        for name, group in self.runs.groupby("optimiser", sort=True):
            ids = [i for i in group.run_id if i in self.steps]
            if not ids:
                continue
            grid = np.unique(np.concatenate([self.steps[i][0] for i in ids] +
                                            [group.n_evaluations.to_numpy(int).clip(1)]))
            values = np.array([at_evaluations(self.steps[i], grid) for i in ids])
            curves[name] = (grid, *np.quantile(values, [0.25, 0.5, 0.75], axis=0))
        return curves


def study_fronts(results, runs: pd.DataFrame,
                 tolerance: float = FEASIBILITY_TOLERANCE) -> StudyFronts:
    """The fronts of the runs (of one study) that ran, as the file records them, and the
    hypervolume of each one's history so far from its own reference point."""
    ran = runs[runs.status != "refused"].sort_values(["optimiser", "instance", "seed"])
    names = list(ran.objective_names.dropna().iloc[0]) if len(ran) else []
    references = [tuple(r) for r in ran.get("reference_point", pd.Series(dtype=object))
                  if isinstance(r, (list, tuple, np.ndarray))]
    reference = np.array(references[0], float) if references and len(set(references)) == 1 \
        and len(references) == len(ran) else None
    problems = ran.problem.dropna().unique() if "problem" in ran else []
    problem = str(problems[0]) if len(problems) == 1 else None
    table = results.fronts
    points = [(r.optimiser, table[table.run_id == r.run_id][objective_columns(len(names))]
               .to_numpy(float)) for r in ran.itertuples(index=False)]
    histories = results.histories()
    steps, ends = {}, {}
    for r in ran.itertuples(index=False):
        ref = getattr(r, "reference_point", None)
        if isinstance(ref, (list, tuple, np.ndarray)) and 2 <= len(ref) <= 3 and \
                r.run_id in histories:
            steps[r.run_id] = hypervolume_steps(histories[r.run_id], ref, tolerance)
            ends[r.run_id] = [float(steps[r.run_id][1][-1]),
                              float(getattr(r, "hypervolume", np.nan))]
    two = len(names) == 2 and problem is not None
    return StudyFronts(ran, names, reference, problem, points, steps,
                       known=known_front(problem) if two else None,
                       known_hypervolume=known_hypervolume(problem, reference)
                       if two and reference is not None else None, ends=ends)


# ----------------------------------------------------------------------------------------------
# Known fronts (docs/test_problems.md, Zitzler, Deb and Thiele, Evol. Comput. 8 (2000) 173-195)

KNOWN_FRONT_PROBLEMS = ("zdt1", "zdt2", "zdt3")


def zdt_curve(problem: str, f1) -> np.ndarray:
    """f2 = h(f1, g = 1) of ZDT1, ZDT2 or ZDT3 at the given f1 in [0, 1] (every point of the curve,
    the dominated parts of ZDT3's included)."""
    t = np.asarray(f1, float)
    if problem == "zdt1":
        return 1.0 - np.sqrt(t)
    if problem == "zdt2":
        return 1.0 - t ** 2
    if problem == "zdt3":
        return 1.0 - np.sqrt(t) - t * np.sin(10.0 * np.pi * t)
    raise ValueError(f"no known front for '{problem}' (known: {', '.join(KNOWN_FRONT_PROBLEMS)})")


def _zdt3_slope(t):
    """dF/df1 of ZDT3's curve F = 1 - sqrt(t) - t sin(10 pi t)."""
    a = 10.0 * np.pi
    return -0.5 / np.sqrt(t) - np.sin(a * t) - a * t * np.cos(a * t)


def _zdt3_integral(t):
    """An antiderivative of ZDT3's F: t - 2/3 t^(3/2) - (sin(a t) / a^2 - t cos(a t) / a)."""
    a = 10.0 * np.pi
    return t - 2.0 / 3.0 * t ** 1.5 - (np.sin(a * t) / a ** 2 - t * np.cos(a * t) / a)


def known_pieces(problem: str) -> list[tuple[float, float]] | None:
    """The f1 ranges of the pieces of a problem's known Pareto front (None without one): [0, 1]
    for ZDT1 and ZDT2 (F decreasing); for ZDT3 the ranges where F is below every value to its
    left, each ending at a local minimum of F (F' = 0) and the next starting where F comes back
    down to that minimum, both solved to machine precision (scipy.optimize.brentq) from a grid's
    brackets."""
    if problem not in KNOWN_FRONT_PROBLEMS:
        return None
    if problem != "zdt3":
        return [(0.0, 1.0)]
    from scipy.optimize import brentq
    h = 1e-5
    t = np.linspace(0.0, 1.0, int(round(1.0 / h)) + 1)
    f = zdt_curve(problem, t)
    on = np.ones(len(t), bool)
    on[1:] = f[1:] < np.minimum.accumulate(f)[:-1]
    edges = np.diff(np.concatenate([[0], on.astype(int), [0]]))
    starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0] - 1
    pieces, level = [], None
    for s, e in zip(starts, ends):
        start = 0.0 if s == 0 else brentq(lambda u: float(zdt_curve(problem, u)) - level,
                                          t[s - 1], t[s], xtol=1e-15)
        end = 1.0 if e == len(t) - 1 else brentq(_zdt3_slope, t[e - 1], t[e + 1], xtol=1e-15)
        level = float(zdt_curve(problem, end))
        pieces.append((start, end))
    return pieces


def known_front(problem: str, points: int = 4001) -> np.ndarray | None:
    """The Pareto front of a problem with a known one (None otherwise) as (f1, f2) rows, about
    `points` of them spread over its pieces (known_pieces), a NaN row between pieces so that a
    line drawn through the rows breaks there."""
    pieces = known_pieces(problem)
    if pieces is None:
        return None
    total = sum(b - a for a, b in pieces)
    rows = []
    for a, b in pieces:
        if rows:
            rows.append(np.array([[np.nan, np.nan]]))
        t = np.linspace(a, b, max(2, int(round(points * (b - a) / total))))
        rows.append(np.column_stack([t, zdt_curve(problem, t)]))
    return np.vstack(rows)


def known_hypervolume(problem: str, reference) -> float | None:
    """The hypervolume of a problem's known front from `reference` (every front point below it),
    in closed form: the integral over f1 in [0, 1] of r2 minus the front's lower envelope m (F on
    the pieces, constant across a gap), plus (r1 - 1)(r2 - m(1)). That is r1 r2 - 1/3 for ZDT1
    and r1 r2 - 2/3 for ZDT2 (m(1) = 0; docs/test_problems.md); for ZDT3 the pieces' integrals
    (of an antiderivative) and the gaps' rectangles."""
    pieces = known_pieces(problem)
    if pieces is None:
        return None
    r1, r2 = map(float, reference)
    area, level = 0.0, None
    for k, (a, b) in enumerate(pieces):
        if k:
            area += (a - pieces[k - 1][1]) * (r2 - level)  # the gap: m stays at the last minimum
        if problem == "zdt3":
            integral = _zdt3_integral(b) - _zdt3_integral(a)
        elif problem == "zdt1":
            integral = (b - 2.0 / 3.0 * b ** 1.5) - (a - 2.0 / 3.0 * a ** 1.5)
        else:
            integral = (b - b ** 3 / 3.0) - (a - a ** 3 / 3.0)
        area += r2 * (b - a) - integral
        level = float(zdt_curve(problem, b))
    return area + (1.0 - pieces[-1][1]) * (r2 - level) + (r1 - 1.0) * (r2 - level)

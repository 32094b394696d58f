"""Benchmark statistics over result files: the numbers the notebooks and the HTML report share.

Conventions (stated once, used everywhere):
- A run's *problem* is its (study, case, instance). Only successful, feasible evaluations count
  (ok, constraint violation <= FEASIBILITY_TOLERANCE); every evaluation costs one, finite-
  difference probes included (docs/interface.md §6).
- f_L, the reference value of a problem, is the lowest such f that any run of the file found on
  it; f(x0) is the runs' f_initial. A run *solves* the problem to tolerance tau at the first
  evaluation where its best f so far is <= f_L + tau (f(x0) - f_L) (Moré and Wild, SIAM J. Optim.
  20 (2009) 172-191); the *gap* of a value is (f - f_L) / (f(x0) - f_L).
- ERT, the expected running time (COCO's aRT; Hansen et al., "COCO: performance assessment",
  arXiv:1605.03560): the evaluations of every run (to the target when it got there, all of them
  when not) summed, divided by the number of runs that got there; infinite without one. Its
  dispersion is that of simulated restarts: runs drawn with replacement until one succeeds,
  their evaluations summed (the mean of that distribution is the ERT).
- Data profiles (Moré and Wild) and performance profiles (Dolan and Moré, Math. Program. 91
  (2002) 201-213) are over cases (problem, seed): a method that ran once on a problem (a
  deterministic one) stands for every seed of it; a method that did not run on a problem (refused
  it) has not solved it.
- Tests between methods: Wilcoxon rank-sum (Mann-Whitney U, scipy.stats.mannwhitneyu, two-sided,
  exact for small samples without ties) on independent runs, the sign test (scipy.stats.binomtest
  on the signs of paired differences, ties dropped) on paired problems; p-values of a family of
  comparisons are Holm-adjusted (Holm, Scand. J. Statist. 6 (1979) 65-70).
"""

from __future__ import annotations

from itertools import combinations

import numpy as np
import pandas as pd
from scipy import stats as scipy_stats

from vsopt.resultfiles import PROBLEM, Results

FEASIBILITY_TOLERANCE = 1e-6
# Tolerances of the tables and profiles (fractions of the possible reduction left).
TAUS = (1e-1, 1e-2, 1e-3)
# Targets of the runtime ECDFs: five per decade from 10^-0.2 to 10^-4 (COCO takes five per decade).
ECDF_TAUS = tuple(10.0 ** -np.arange(0.2, 4.0001, 0.2))
# Percentiles of the simulated restarts shown beside an ERT (COCO's tables show 10 and 90).
ERT_PERCENTILES = (10, 50, 90)
# Factors of the performance profiles' axis: 1 to 100, 100 per decade.
RATIOS = tuple(10.0 ** np.linspace(0.0, 2.0, 201))
BOOTSTRAP_SIZE = 1000
BOOTSTRAP_SEED = 1  # no unseeded random numbers: the page is the same every time it is made


def tau_column(tau: float) -> str:
    """The column of the evaluations to tolerance tau: "evals to τ=0.01"."""
    return f"evals to τ={tau:g}"


# ----------------------------------------------------------------------------------------------
# Best so far and runtimes to targets


def usable(history: pd.DataFrame, tolerance: float = FEASIBILITY_TOLERANCE) -> np.ndarray:
    """The evaluations that count: successful and feasible (a missing violation is none)."""
    ok = history["ok"].to_numpy(bool) if "ok" in history else np.ones(len(history), bool)
    violation = history["constraint_violation"].fillna(0.0).to_numpy(float) \
        if "constraint_violation" in history else np.zeros(len(history))
    return ok & (violation <= tolerance) & np.isfinite(history["f"].to_numpy(float))


def best_so_far(history: pd.DataFrame, tolerance: float = FEASIBILITY_TOLERANCE) -> np.ndarray:
    """The lowest counting f so far, per evaluation (NaN before the first one)."""
    f = np.where(usable(history, tolerance), history["f"].to_numpy(float), np.inf)
    best = np.minimum.accumulate(f) if len(f) else f
    return np.where(np.isfinite(best), best, np.nan)


def best_curves(results: Results, tolerance: float = FEASIBILITY_TOLERANCE) -> dict:
    """best_so_far of every run's history, by run id, computed once per Results."""
    cache = results.__dict__.setdefault("_best_curves", {})
    if tolerance not in cache:
        cache[tolerance] = {r: best_so_far(h, tolerance) for r, h in results.histories().items()}
    return cache[tolerance]


def evaluations_to_reach(best: np.ndarray, target: float) -> float:
    """The evaluation count (1-based) at which a best-so-far curve first is <= target; NaN when
    it never is."""
    hit = np.nonzero(np.asarray(best) <= target)[0]
    return float(hit[0] + 1) if hit.size else float("nan")


def _evaluations_to_targets(best: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """evaluations_to_reach for many targets at once (best is non-increasing)."""
    key = -np.where(np.isnan(best), np.inf, best)  # non-decreasing
    index = np.searchsorted(key, -np.asarray(targets, float), side="left")
    return np.where(index < len(best), index + 1.0, np.nan)


def ran(runs: pd.DataFrame) -> pd.DataFrame:
    """The runs that ran (not refused)."""
    return runs[runs.status != "refused"]


def reference_values(results: Results, tolerance: float = FEASIBILITY_TOLERANCE) -> pd.DataFrame:
    """Per problem (study, case, instance): f_initial (f(x0)), f_low (f_L) and the number of
    runs."""
    runs = ran(results.runs)
    curves = best_curves(results, tolerance)
    final = pd.Series({r: curves[r][-1] if len(curves[r]) else np.nan for r in runs.run_id},
                      dtype=float)
    table = runs.assign(f_final=runs.run_id.map(final))
    out = table.groupby(PROBLEM).agg(f_initial=("f_initial", "first"), f_low=("f_final", "min"),
                                     runs=("run_id", "count"))
    return out


def runtimes(results: Results, taus=TAUS, tolerance: float = FEASIBILITY_TOLERANCE,
             references: pd.DataFrame | None = None) -> pd.DataFrame:
    """One row per run that ran: its problem, optimiser, seed, n_evaluations, f_initial, f_low,
    f_final (its best counting f), gap, and the evaluations to each tau (NaN: not solved)."""
    runs = ran(results.runs)
    if references is None:
        references = reference_values(results, tolerance)
    curves = best_curves(results, tolerance)
    rows = []
    for run in runs.itertuples(index=False):
        ref = references.loc[(run.study, run.case, run.instance)]
        f0, fl = ref.f_initial, ref.f_low
        best = curves[run.run_id]
        final = best[-1] if len(best) else np.nan
        row = {"run_id": run.run_id, "study": run.study, "case": run.case,
               "instance": run.instance, "optimiser": run.optimiser, "seed": run.seed,
               "n_evaluations": int(run.n_evaluations), "f_initial": f0, "f_low": fl,
               "f_final": final, "gap": (final - fl) / (f0 - fl) if f0 > fl else 0.0}
        targets = fl + np.asarray(taus, float) * (f0 - fl)
        for tau, n in zip(taus, _evaluations_to_targets(best, targets)):
            row[tau_column(tau)] = n
        rows.append(row)
    columns = ["run_id", *PROBLEM, "optimiser", "seed", "n_evaluations", "f_initial", "f_low",
               "f_final", "gap", *map(tau_column, taus)]
    return pd.DataFrame(rows, columns=columns)


def gap_curves(results: Results, table: pd.DataFrame, horizon: int,
               tolerance: float = FEASIBILITY_TOLERANCE) -> np.ndarray:
    """The gap of the best f so far of every run of `table` (rows of runtimes()) at evaluations
    1..horizon: runs × horizon, held at its last value after a run ended, +inf before its first
    counting evaluation."""
    curves = best_curves(results, tolerance)
    out = np.full((len(table), horizon), np.inf)
    for i, run in enumerate(table.itertuples(index=False)):
        best = curves[run.run_id][:horizon]
        if not len(best):
            continue
        span = run.f_initial - run.f_low
        gap = (best - run.f_low) / span if span > 0 else np.where(np.isnan(best), np.nan, 0.0)
        gap = np.where(np.isnan(gap), np.inf, gap)
        out[i, :len(gap)] = gap
        out[i, len(gap):] = gap[-1]
    return out


def quantile_curves(curves: np.ndarray, q=(0.25, 0.5, 0.75)) -> np.ndarray:
    """Quantiles over runs (rows) at each evaluation; +inf stays +inf (not yet feasible counts as
    worse than any value, so a median is finite only once half the runs have a feasible point)."""
    finite = np.where(np.isfinite(curves), curves, 1e300)
    out = np.quantile(finite, q, axis=0)
    return np.where(out >= 1e299, np.inf, out)


# ----------------------------------------------------------------------------------------------
# ECDF, success, ERT


def ecdf(evaluations, budgets) -> np.ndarray:
    """The fraction of `evaluations` (NaN: never) that are <= each budget."""
    e = np.asarray(evaluations, float)
    if not e.size:
        return np.full(len(budgets), np.nan)
    e = np.where(np.isnan(e), np.inf, e)
    return (e[None, :] <= np.asarray(budgets, float)[:, None]).mean(axis=1)


def step_points(values, horizon: int) -> np.ndarray:
    """Where a step function of runtimes can change: 1, the distinct finite values up to the
    horizon, and the horizon; an ECDF or a data profile evaluated there is exact."""
    v = np.asarray(values, float).ravel()
    v = v[np.isfinite(v) & (v >= 1) & (v <= horizon)]
    return np.unique(np.concatenate([[1.0, float(horizon)], v]))


def runtime_ecdf(results: Results, table: pd.DataFrame, budgets=None, taus=ECDF_TAUS,
                 by: str = "optimiser", tolerance: float = FEASIBILITY_TOLERANCE) -> pd.DataFrame:
    """COCO's runtime ECDF: for each group of `by`, the fraction of (run, tau) pairs solved within
    each budget, over the runs of `table` (rows of runtimes()) and the targets `taus`; budgets
    default to the step points (1 to the longest run), where the ECDF is exact."""
    curves = best_curves(results, tolerance)
    taus = np.asarray(taus, float)
    hits = {}
    for name, group in table.groupby(by, sort=True):
        hits[name] = np.concatenate([
            _evaluations_to_targets(curves[run.run_id],
                                    run.f_low + taus * (run.f_initial - run.f_low))
            for run in group.itertuples(index=False)])
    if budgets is None:
        horizon = int(max(table.n_evaluations.max(), 1)) if len(table) else 1
        budgets = step_points(np.concatenate(list(hits.values()) or [[]]), horizon)
    out = {name: ecdf(h, budgets) for name, h in hits.items()}
    return pd.DataFrame(out, index=pd.Index(np.asarray(budgets), name="evaluations"))


def success_rate(evaluations) -> float:
    """The fraction of runs that got there (evaluations not NaN)."""
    e = np.asarray(evaluations, float)
    return float(np.mean(~np.isnan(e))) if e.size else float("nan")


def ert(evaluations, n_evaluations) -> float:
    """Expected running time: sum over runs of the evaluations to the target (all of a run's
    evaluations when it did not get there), divided by the number that got there."""
    e = np.asarray(evaluations, float)
    n = np.asarray(n_evaluations, float)
    if not e.size:
        return float("nan")
    success = ~np.isnan(e)
    if not success.any():
        return float("inf")
    return float(np.where(success, e, n).sum() / success.sum())


def simulated_restarts(evaluations, n_evaluations, size: int = BOOTSTRAP_SIZE,
                       seed: int = BOOTSTRAP_SEED) -> np.ndarray:
    """Runtimes of `size` simulated restarts (COCO): runs drawn uniformly with replacement until a
    successful one is drawn; the evaluations of the unsuccessful draws (all of theirs) and of the
    successful one (to the target) summed. Empty when no run succeeded."""
    e = np.asarray(evaluations, float)
    n = np.asarray(n_evaluations, float)
    success, fail = e[~np.isnan(e)], n[np.isnan(e)]
    if not success.size:
        return np.zeros(0)
    rng = np.random.default_rng(seed)
    p = success.size / (success.size + fail.size)
    failures = rng.geometric(p, size) - 1  # unsuccessful draws before the first success
    total = rng.choice(success, size)
    if fail.size and failures.sum():
        drawn = rng.choice(fail, int(failures.sum()))
        owner = np.repeat(np.arange(size), failures)
        total = total + np.bincount(owner, weights=drawn, minlength=size)
    return total


def ert_with_dispersion(evaluations, n_evaluations, percentiles=ERT_PERCENTILES,
                        size: int = BOOTSTRAP_SIZE, seed: int = BOOTSTRAP_SEED) -> dict:
    """{"ert", "success", "runs", "p10", "p50", "p90"}: the ERT and the percentiles of the
    simulated restarts (inf when no run succeeded)."""
    e = np.asarray(evaluations, float)
    out = {"ert": ert(e, n_evaluations), "success": success_rate(e), "runs": int(e.size)}
    sample = simulated_restarts(e, n_evaluations, size, seed)
    for p in percentiles:
        out[f"p{p}"] = float(np.percentile(sample, p)) if sample.size else float("inf")
    return out


# ----------------------------------------------------------------------------------------------
# Profiles


def cost_table(table: pd.DataFrame, tau: float, optimisers=None) -> pd.DataFrame:
    """Cases (study, case, instance, seed) × methods: evaluations to solve to tau (inf: not
    solved, not run). A method with one run on a problem stands for each seed of the problem."""
    key = tau_column(tau)
    optimisers = sorted(table.optimiser.unique() if optimisers is None else optimisers)
    rows = {}
    for problem, group in table.groupby(PROBLEM, sort=True):
        seeds = sorted(group.seed.unique())
        by_method = {o: g for o, g in group.groupby("optimiser")}
        for seed in seeds:
            row = {}
            for o in optimisers:
                mine = by_method.get(o)
                if mine is None:
                    continue
                if len(mine) > 1:
                    mine = mine[mine.seed == seed]
                if len(mine):
                    row[o] = mine[key].iloc[0]
            rows[(*problem, seed)] = row
    cost = pd.DataFrame.from_dict(rows, orient="index", columns=list(optimisers), dtype=float)
    cost.index = pd.MultiIndex.from_tuples(cost.index, names=[*PROBLEM, "seed"])
    return cost.fillna(np.inf)


def profile_budgets(costs, horizon: int) -> np.ndarray:
    """The step points of data profiles over these cost tables (1 to the horizon)."""
    return step_points(np.concatenate([np.asarray(c, float).ravel() for c in costs]), horizon)


def data_profile(cost: pd.DataFrame, budgets) -> pd.DataFrame:
    """Moré and Wild's data profile: per method, the fraction of cases solved within each
    number of evaluations."""
    budgets = np.asarray(budgets, float)
    values = cost.to_numpy(float)
    out = (values[None, :, :] <= budgets[:, None, None]).mean(axis=1)
    return pd.DataFrame(out, index=pd.Index(budgets, name="evaluations"), columns=cost.columns)


def performance_ratios(cost: pd.DataFrame) -> pd.DataFrame:
    """Each method's cost over the cheapest method's on the case (inf when it did not solve it
    or nobody did)."""
    best = cost.min(axis=1)
    return cost.div(best, axis=0).where(np.isfinite(best), other=np.inf, axis=0)


def performance_profile(cost: pd.DataFrame, ratios) -> pd.DataFrame:
    """Dolan and Moré's performance profile: per method, the fraction of cases it solved within a
    factor r of the cheapest method."""
    r = performance_ratios(cost).to_numpy(float)
    ratios = np.asarray(ratios, float)
    out = (r[None, :, :] <= ratios[:, None, None]).mean(axis=1)
    return pd.DataFrame(out, index=pd.Index(ratios, name="ratio"), columns=cost.columns)


# ----------------------------------------------------------------------------------------------
# Fixed budgets and summaries over seeds and instances


def quartiles(values) -> tuple[float, float, float]:
    """(first quartile, median, third quartile), NaN values left out (numpy's linear rule)."""
    v = np.asarray(values, float)
    v = v[~np.isnan(v)]
    if not v.size:
        return (np.nan, np.nan, np.nan)
    q1, q2, q3 = np.quantile(v, [0.25, 0.5, 0.75])
    return (float(q1), float(q2), float(q3))


def budgets_for(horizon: int, fractions=(0.1, 0.25, 0.5, 1.0)) -> list[int]:
    """Budgets at fractions of a horizon, distinct, at least 1."""
    return sorted({max(1, int(round(horizon * f))) for f in fractions})


def best_at_budgets(results: Results, table: pd.DataFrame, budgets,
                    tolerance: float = FEASIBILITY_TOLERANCE) -> pd.DataFrame:
    """Per run of `table`: its best counting f after each budget (NaN: none yet; a run that
    stopped earlier keeps its last value), one column per budget."""
    curves = best_curves(results, tolerance)
    rows = {}
    for run in table.itertuples(index=False):
        best = curves[run.run_id]
        rows[run.run_id] = [best[min(b, len(best)) - 1] if len(best) else np.nan
                            for b in budgets]
    return pd.DataFrame.from_dict(rows, orient="index", columns=list(budgets))


def fixed_budget_table(results: Results, table: pd.DataFrame, budgets,
                       tolerance: float = FEASIBILITY_TOLERANCE) -> pd.DataFrame:
    """Per optimiser: the median and quartiles over its runs of `table` (seeds and instances) of
    the best f after each budget: columns (budget, "q1"|"median"|"q3")."""
    best = best_at_budgets(results, table, budgets, tolerance)
    out = {}
    for optimiser, group in table.groupby("optimiser"):
        values = best.loc[group.run_id].to_numpy(float)
        row = {}
        for j, b in enumerate(budgets):
            row[(b, "q1")], row[(b, "median")], row[(b, "q3")] = quartiles(values[:, j])
        out[optimiser] = row
    frame = pd.DataFrame.from_dict(out, orient="index")
    frame.columns = pd.MultiIndex.from_tuples(frame.columns, names=["evaluations", "statistic"])
    return frame


def optimiser_summary(table: pd.DataFrame, taus=TAUS) -> pd.DataFrame:
    """Per optimiser over its runs of `table` (seeds and instances): runs, the quartiles of its
    final f, and per tau the success rate, the ERT and the 10th and 90th percentiles of its
    simulated restarts."""
    rows = {}
    for optimiser, group in table.groupby("optimiser"):
        q1, q2, q3 = quartiles(group.f_final)
        row = {"runs": len(group), "f q1": q1, "f median": q2, "f q3": q3}
        for tau in taus:
            e = ert_with_dispersion(group[tau_column(tau)], group.n_evaluations)
            row[f"success τ={tau:g}"] = e["success"]
            row[f"ERT τ={tau:g}"] = e["ert"]
            row[f"ERT p10 τ={tau:g}"] = e["p10"]
            row[f"ERT p90 τ={tau:g}"] = e["p90"]
        rows[optimiser] = row
    return pd.DataFrame.from_dict(rows, orient="index")


def solved_and_median(table: pd.DataFrame, taus=TAUS) -> pd.DataFrame:
    """Per optimiser over its runs of `table`: the fraction that solved their problem to each tau
    ("solved τ=...") and the median evaluations to do so ("median evals τ=...", an unsolved run
    counting as never, so NaN when fewer than half solved)."""
    out = {}
    for optimiser, group in table.groupby("optimiser"):
        row = {}
        for tau in taus:
            e = group[tau_column(tau)]
            median = float(np.median(e.fillna(np.inf))) if len(e) else np.nan
            row[f"solved τ={tau:g}"] = success_rate(e)
            row[f"median evals τ={tau:g}"] = median if np.isfinite(median) else np.nan
        out[optimiser] = row
    columns = [f"{k} τ={tau:g}" for k in ("solved", "median evals") for tau in taus]
    return pd.DataFrame.from_dict(out, orient="index")[columns]


# ----------------------------------------------------------------------------------------------
# Tests between methods


def holm(pvalues) -> np.ndarray:
    """Holm's step-down adjustment of a family of p-values (same order as given): the i-th
    smallest is multiplied by (m - i + 1), made monotone and capped at 1."""
    p = np.asarray(pvalues, float)
    m = p.size
    order = np.argsort(p, kind="stable")
    adjusted = np.minimum(1.0, np.maximum.accumulate(p[order] * (m - np.arange(m))))
    out = np.empty(m)
    out[order] = adjusted
    return out


def rank_sum(a, b) -> tuple[float, float]:
    """Wilcoxon rank-sum test of two independent samples: (U of a, two-sided p)."""
    result = scipy_stats.mannwhitneyu(np.asarray(a, float), np.asarray(b, float),
                                      alternative="two-sided", method="auto")
    return float(result.statistic), float(result.pvalue)


def sign_test(a, b) -> tuple[int, int, float]:
    """Sign test of paired samples: (pairs where a < b, pairs where a > b, two-sided p); ties
    are left out (p = 1 when every pair ties). Under H0 the count below is Binomial(n, 1/2),
    symmetric, so the two-sided p is 2 P(X <= min(below, above)), at most 1 (what
    scipy.stats.binomtest gives for p = 1/2)."""
    d = np.asarray(a, float) - np.asarray(b, float)
    d = d[~np.isnan(d)]
    below, above = int((d < 0).sum()), int((d > 0).sum())
    n = below + above
    if n == 0:
        return below, above, 1.0
    return below, above, float(min(1.0, 2.0 * scipy_stats.binom.cdf(min(below, above), n, 0.5)))


def pairwise_rank_sum(samples: dict, alpha: float = 0.05, min_runs: int = 3) -> pd.DataFrame:
    """Every pair of methods with at least `min_runs` values each (lower is better): the medians,
    U, the two-sided p, the Holm-adjusted p over the pairs, and the better one when the
    adjusted p is below alpha."""
    names = sorted(n for n, v in samples.items() if np.sum(~np.isnan(np.asarray(v, float)))
                   >= min_runs)
    rows = []
    for a, b in combinations(names, 2):
        va = np.asarray(samples[a], float)
        vb = np.asarray(samples[b], float)
        va, vb = va[~np.isnan(va)], vb[~np.isnan(vb)]
        u, p = rank_sum(va, vb)
        rows.append({"a": a, "b": b, "n a": va.size, "n b": vb.size, "median a": np.median(va),
                     "median b": np.median(vb), "U": u, "p": p})
    return _adjusted(rows, alpha)


def pairwise_sign_tests(table: pd.DataFrame, value: str = "gap", alpha: float = 0.05) -> \
        pd.DataFrame:
    """Every pair of methods, paired over the problems both ran (the median of `value` over each
    one's seeds on a problem): wins, losses, the two-sided sign-test p and the Holm-adjusted p."""
    medians = table.groupby([*PROBLEM, "optimiser"])[value].median().unstack("optimiser")
    rows = []
    for a, b in combinations(sorted(medians.columns), 2):
        both = medians[[a, b]].dropna()
        below, above, p = sign_test(both[a], both[b])
        rows.append({"a": a, "b": b, "problems": len(both), "a better": below,
                     "b better": above, "p": p})
    return _adjusted(rows, alpha)


def _adjusted(rows: list[dict], alpha: float) -> pd.DataFrame:
    frame = pd.DataFrame(rows)
    if frame.empty:
        return pd.DataFrame(columns=["a", "b", "p", "p Holm", "better"])
    frame["p Holm"] = holm(frame.p)
    if "median a" in frame:
        better = np.where(frame["median a"] < frame["median b"], frame.a, frame.b)
    else:
        better = np.where(frame["a better"] > frame["b better"], frame.a, frame.b)
    frame["better"] = np.where(frame["p Holm"] < alpha, better, "")
    return frame

"""The sections of the HTML report (vsopt.report): tables, figures and their numbers."""

from __future__ import annotations

import base64
import html
import io
import json
import math
import multiprocessing
from concurrent.futures import ProcessPoolExecutor

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from vsopt import fronts, plots, stats  # noqa: E402
from vsopt.report import NUMBERS_ID  # noqa: E402
from vsopt.resultfiles import PROBLEM, SUMMARY_ATTRIBUTES  # noqa: E402

DPI = 96
CSS = """
body { font: 14px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 0;
       color: #1b1b1b; background: #fff; }
main { max-width: 1400px; margin: 0 auto; padding: 0 1.5em 3em; }
header { background: #203040; color: #fff; padding: 1em 1.5em; }
header h1 { margin: 0 0 .2em; font-size: 1.5em; }
header p { margin: 0; color: #cfd8e0; }
h2 { border-bottom: 2px solid #203040; padding-bottom: .2em; margin-top: 2em; }
h3 { margin-top: 1.6em; }
nav ul { columns: 3; padding-left: 1.2em; }
table { border-collapse: collapse; margin: .6em 0 1em; font-size: 12.5px; }
th, td { border: 1px solid #d0d7de; padding: 2px 7px; }
th { background: #f0f3f6; text-align: left; }
td.n { text-align: right; font-variant-numeric: tabular-nums; }
tr.refused td { color: #888; }
td.sig { background: #fff1c9; }
img { max-width: 100%; height: auto; display: block; margin: .4em 0 1em; }
.note { color: #444; max-width: 70em; }
details { margin: .2em 0; }
summary { cursor: pointer; }
.prov td:first-child { white-space: nowrap; }
pre { white-space: pre-wrap; max-height: 20em; overflow: auto; background: #f6f8fa;
      padding: .5em; margin: 0; }
.scroll { overflow-x: auto; }
"""
COLUMNS_OF_REPORT = ["optimiser", "seed", "status", *SUMMARY_ATTRIBUTES]


def esc(value) -> str:
    return html.escape(str(value), quote=True)


def number(value, digits: int = 4) -> str:
    """A number for people: `digits` significant digits, inf and NaN as words."""
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return str(bool(value))
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    try:
        v = float(value)
    except (TypeError, ValueError):
        return str(value)
    if math.isnan(v):
        return "–"
    if math.isinf(v):
        return "∞" if v > 0 else "−∞"
    return f"{v:.{digits}g}"


def spread(median, q1, q3, digits: int = 6) -> str:
    """"median [q1, q3]", or the value alone when there is no spread (one run)."""
    if q1 == q3 or (math.isnan(q1) and math.isnan(q3)):
        return number(median, digits)
    return f"{number(median, digits)} [{number(q1, digits)}, {number(q3, digits)}]"


def table(header, rows, attrs: str = "", numeric=None, row_classes=None) -> str:
    """An HTML table; `numeric` (default: every column but the first) is right-aligned."""
    numeric = set(range(1, len(header))) if numeric is None else set(numeric)
    out = [f"<table {attrs}>".replace("<table >", "<table>"), "<thead><tr>"]
    out += [f"<th>{esc(h)}</th>" for h in header]
    out.append("</tr></thead><tbody>")
    for i, row in enumerate(rows):
        css = f' class="{row_classes[i]}"' if row_classes and row_classes[i] else ""
        cells = []
        for j, cell in enumerate(row):
            if isinstance(cell, tuple):  # (text, extra class)
                text, extra = cell
            else:
                text, extra = cell, ""
            classes = " ".join(c for c in ("n" if j in numeric else "", extra) if c)
            cells.append(f'<td class="{classes}">{text}</td>' if classes else f"<td>{text}</td>")
        out.append(f"<tr{css}>{''.join(cells)}</tr>")
    out.append("</tbody></table>")
    return "".join(out)


def figure(width: float, height: float, legend: bool = False, top: float = 0.4,
           left: float = 0.8, bottom: float = 0.6, wspace: float = 0.2,
           hspace: float = 0.3) -> Figure:
    """A figure with fixed margins in inches (`legend`: room for a legend on the right); the
    report avoids matplotlib's layout engines, which draw every figure twice."""
    fig = Figure(figsize=(width, height))
    right = 2.6 if legend else 0.25
    fig.subplots_adjust(left=left / width, right=1 - right / width, bottom=bottom / height,
                        top=1 - top / height, wspace=wspace, hspace=hspace)
    return fig


def image(fig, alt: str) -> str:
    """A figure as an embedded PNG."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI)
    width, height = (fig.get_size_inches() * DPI).astype(int)
    data = base64.b64encode(buffer.getvalue()).decode()
    return (f'<img src="data:image/png;base64,{data}" width="{width}" height="{height}" '
            f'alt="{esc(alt)}">')


def plain(value):
    """A value for JSON: inf as "inf", NaN as null, numpy as Python."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray, pd.Index)):
        return [plain(v) for v in value]
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if math.isnan(v):
            return None
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return v
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def frame_numbers(frame: pd.DataFrame) -> dict:
    return {"index": plain(list(frame.index)), "columns": {str(c): plain(frame[c].to_numpy())
                                                          for c in frame.columns}}


def group_title(study: str, case: str) -> str:
    return study + (f" / {case}" if case else "")


def anchor(*parts) -> str:
    text = "-".join(str(p) for p in parts if p != "")
    return "".join(ch if ch.isalnum() else "-" for ch in text).strip("-").lower()


_ACTIVE = None  # the page whose sections forked workers draw


def _render(task):
    return _ACTIVE.render(task)


class Page:
    def __init__(self, results, title: str, links: list[str], jobs: int = 1):
        self.jobs = jobs
        self.results = results
        self.title = title
        self.links = links
        runs = results.runs
        self.multi = runs.get("objective_names", pd.Series([None] * len(runs))).map(
            lambda v: isinstance(v, list) and len(v) > 1).to_numpy(bool)
        # The single-objective runs: the targets, ERT and profiles are theirs.
        self.single = results.select(~self.multi)
        self.single_runs = self.single.runs
        self.table = stats.runtimes(self.single)
        names = sorted(runs.optimiser.unique())
        self.styles = plots.method_styles(names)
        self.numbers = {"file": title, "taus": list(stats.TAUS), "runs": {}, "problems": [],
                        "groups": {}, "overview": {},
                        "feasibility_tolerance": stats.FEASIBILITY_TOLERANCE}
        self.toc: list[tuple[str, str]] = []

    # -- the whole page --------------------------------------------------------------------------

    def html(self) -> str:
        tasks = [("introduction",), ("overview",)]
        tasks += [("group", study, case) for study, case in
                  self.results.runs.groupby(["study", "case"], sort=True).groups]
        tasks.append(("provenance",))
        heavy = [t for t in tasks if t[0] in ("overview", "group")]
        done = {}
        if self.jobs > 1 and len(heavy) > 1:
            # The sections are independent: forked workers draw them (the figures are most of
            # the time), each from this page's tables, and send back text and numbers.
            global _ACTIVE
            _ACTIVE = self
            context = multiprocessing.get_context("fork")
            with ProcessPoolExecutor(min(self.jobs, len(heavy)), mp_context=context) as pool:
                done = dict(zip(heavy, pool.map(_render, heavy)))
            _ACTIVE = None
        body = []
        for task in tasks:
            text, toc, numbers = done[task] if task in done else self.render(task)
            body.append(text)
            self.toc += toc
            self.numbers["groups"].update(numbers["groups"])
            self.numbers["problems"] += numbers["problems"]
            self.numbers["overview"].update(numbers["overview"])
        self.fill_numbers()
        numbers = json.dumps(plain(self.numbers), separators=(",", ":")).replace("</", "<\\/")
        toc = "".join(f'<li><a href="#{a}">{esc(t)}</a></li>' for a, t in self.toc)
        meta = self.results.runs
        subtitle = (f"{len(meta)} runs · {meta.study.nunique()} studies · "
                    f"{meta.optimiser.nunique()} optimisers · made by vsopt report")
        return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
                f'<meta name="viewport" content="width=device-width, initial-scale=1">'
                f"<title>{esc(self.title)}: vsopt report</title><style>{CSS}</style></head>"
                f"<body><header><h1>{esc(self.title)}</h1><p>{esc(subtitle)}</p></header><main>"
                f"<nav><h2>Contents</h2><ul>{toc}</ul></nav>{''.join(body)}"
                f'<script type="application/json" id="{NUMBERS_ID}">{numbers}</script>'
                f"</main></body></html>\n")

    def render(self, task: tuple):
        """One section: (its HTML, its contents entries, its numbers)."""
        saved = self.toc, self.numbers["groups"], self.numbers["problems"], \
            self.numbers["overview"]
        self.toc, self.numbers["groups"], self.numbers["problems"], self.numbers["overview"] = \
            [], {}, [], {}
        try:
            if task[0] == "group":
                runs = self.results.runs
                group = runs[(runs.study == task[1]) & (runs.case == task[2])]
                text = self.group_section(task[1], task[2], group)
            else:
                text = getattr(self, task[0])()
            numbers = {k: self.numbers[k] for k in ("groups", "problems", "overview")}
            return text, self.toc, numbers
        finally:
            self.toc, self.numbers["groups"], self.numbers["problems"], \
                self.numbers["overview"] = saved

    def section(self, level: int, title: str, key: str) -> str:
        if level == 2:
            self.toc.append((key, title))
        return f'<h{level} id="{key}">{esc(title)}</h{level}>'

    # -- introduction ------------------------------------------------------------------------------

    def introduction(self) -> str:
        runs = self.results.runs
        out = [self.section(2, "The file", "file")]
        counts = runs.groupby("status").run_id.count()
        out.append('<p class="note">Runs by status: ' + ", ".join(
            f"{esc(s)} {n}" for s, n in counts.items()) + ". ")
        instances = sorted(runs.instance.unique())
        out.append(f"Instances: {', '.join(map(str, instances))}. Seeds: "
                   f"{', '.join(map(str, sorted(runs.seed.unique())))}.</p>")
        if self.links:
            out.append('<p class="note">Tidy tables: ' + ", ".join(
                f'<a href="{esc(link)}">{esc(link.rsplit("/", 1)[-1])}</a>'
                for link in self.links) + " (one row per run; one row per evaluation).</p>")
        for file, attributes in self.results.files.items():
            out.append(f"<details><summary>Root attributes of {esc(file)}</summary>")
            out.append(table(["attribute", "value"],
                             [[esc(k), esc(v)] for k, v in attributes.items()], numeric=()))
            out.append("</details>")
        taus = ", ".join(f"{t:g}" for t in stats.TAUS)
        out.append(
            '<p class="note"><b>How to read it.</b> Evaluations count every evaluation of the '
            "objective (one simulation each), finite-difference probes included. Only successful, "
            f"feasible evaluations (constraint violation ≤ {stats.FEASIBILITY_TOLERANCE:g}) count. "
            "f_L is the lowest such f any run of this file found on a problem (study, case, "
            "instance) and f(x0) its initial value; a run <i>solves</i> a problem to τ at the "
            "first evaluation where its best f so far is ≤ f_L + τ (f(x0) − f_L) (Moré and Wild "
            f"2009), for τ = {taus}; the gap is (f − f_L) / (f(x0) − f_L). ERT (COCO's aRT): the "
            "evaluations of all runs (to the target, or all of them when it was not reached) "
            "over the number of runs that reached it; p10 and p90 are percentiles of simulated "
            "restarts (runs drawn with replacement until one succeeds). Medians and quartiles "
            "are over seeds and instances. Tests: Wilcoxon rank-sum on the runs of two methods, "
            "the sign test on problems both ran, two-sided, Holm-adjusted over each table's "
            "pairs, significant at 0.05.</p>")
        return "".join(out)

    # -- overview over every problem -----------------------------------------------------------

    def overview(self) -> str:
        t = self.table
        if t.empty:
            return ""
        out = [self.section(2, "Every problem together", "overview")]
        problems = t.groupby(PROBLEM).ngroups
        horizon = int(max(t.n_evaluations.max(), 1))
        out.append(f'<p class="note">{problems} problems (study, case, instance), '
                   f"{len(t)} runs that ran, {t.optimiser.nunique()} optimisers.</p>")

        frame = stats.runtime_ecdf(self.single, t)
        ends = t.groupby("optimiser").n_evaluations.max().to_dict()
        fig = figure(11, 5.2, legend=True)
        ax = fig.subplots()
        plots.ecdf(ax, frame, self.styles, ends)
        ax.set_title(f"Runtime ECDF over {problems} problems and {len(stats.ECDF_TAUS)} targets "
                     f"(τ = 10^-0.2 … 10^-4); ×: longest run")
        plots.legend_outside(ax)
        out.append(image(fig, "runtime ECDF over every problem"))
        self.numbers["overview"]["ecdf"] = frame_numbers(frame)

        self.numbers["overview"]["data_profiles"] = {}
        self.numbers["overview"]["performance_profiles"] = {}
        fig = figure(15, 9.0, legend=True, hspace=0.35, wspace=0.08)
        axes = fig.subplots(2, len(stats.TAUS), sharey=True)
        optimisers = self.single_runs.optimiser.unique()
        costs = {tau: stats.cost_table(t, tau, optimisers) for tau in stats.TAUS}
        budgets = stats.profile_budgets(costs.values(), horizon)
        for k, tau in enumerate(stats.TAUS):
            cost = costs[tau]
            data = stats.data_profile(cost, budgets)
            perf = stats.performance_profile(cost, stats.RATIOS)
            self.numbers["overview"]["data_profiles"][f"{tau:g}"] = frame_numbers(data)
            self.numbers["overview"]["performance_profiles"][f"{tau:g}"] = frame_numbers(perf)
            plots.profile(axes[0, k], data, self.styles, plots.EVALUATIONS_LABEL)
            axes[0, k].set_title(f"data profile, τ = {tau:g} ({len(cost)} cases)")
            plots.profile(axes[1, k], perf, self.styles,
                          "within this factor of the cheapest method", logx=True)
            axes[1, k].set_title(f"performance profile, τ = {tau:g}")
        plots.legend_outside(axes[0, -1])
        out.append('<p class="note">Data profiles (Moré and Wild): the fraction of cases '
                   "(problem, seed) solved within a number of evaluations. Performance profiles "
                   "(Dolan and Moré): the fraction solved within a factor of the cheapest "
                   "method's evaluations on that case. A deterministic method's one run stands "
                   "for every seed; a problem a method refused counts as not solved.</p>")
        out.append(image(fig, "data and performance profiles"))

        ranking = stats.solved_and_median(t)
        self.numbers["overview"]["solved_and_median"] = frame_numbers(ranking)
        counts = t.groupby("optimiser").run_id.count()
        rows = [[esc(name), int(counts[name])] + [number(v, 3) for v in row]
                for name, row in ranking.iterrows()]
        out.append("<h3>Per optimiser over every problem</h3>")
        out.append('<p class="note">The fraction of its runs that solved their problem and the '
                   "median evaluations to do so (–: fewer than half did).</p>")
        out.append(table(["optimiser", "runs", *ranking.columns], rows, 'class="overview"'))
        out.append(self.sign_tests(t))
        return "".join(out)

    def sign_tests(self, t) -> str:
        tests = stats.pairwise_sign_tests(t)
        problems = t.groupby(PROBLEM).ngroups
        out = ["<h3>Pairwise sign tests over problems</h3>"]
        if tests.empty:
            return "".join(out) + '<p class="note">Fewer than two optimisers.</p>'
        significant = tests[tests.better != ""]
        smallest = 2.0 ** (1 - problems) if problems else 1.0
        out.append(f'<p class="note">Per pair of optimisers, over the problems both ran: how '
                   f"often each had the smaller median gap; sign test (two-sided), Holm-adjusted "
                   f"over the {len(tests)} pairs. With {problems} problems the smallest possible "
                   f"p is {smallest:.3g}. {len(significant)} pairs differ at 0.05.</p>")
        out.append(self.test_table(tests, ["a", "b", "problems", "a better", "b better", "p",
                                           "p Holm", "better"], len(significant)))
        return "".join(out)

    def test_table(self, tests, columns, significant: int) -> str:
        rows, classes = [], []
        for _, row in tests.sort_values("p").iterrows():
            rows.append([esc(row[c]) if c in ("a", "b", "better") else number(row[c], 3)
                         for c in columns])
            classes.append("" if row["better"] == "" else "significant")
        body = table(columns, rows, 'class="tests"', numeric=range(2, len(columns) - 1),
                     row_classes=classes)
        label = f"All {len(tests)} pairs" if significant == 0 else \
            f"All {len(tests)} pairs ({significant} significant, marked)"
        return f"<details><summary>{label}</summary>{body}</details>"

    # -- one study and case ------------------------------------------------------------------------

    def group_section(self, study: str, case: str, runs) -> str:
        key = anchor("g", study, case)
        title = group_title(study, case)
        out = [self.section(2, title, key)]
        out.append(self.report_table(study, case, runs))
        is_multi = self.multi[runs.index.to_numpy()].any()
        numbers = self.numbers["groups"].setdefault(title, {})
        if is_multi:
            out.append(self.multi_objective(study, case, runs, numbers))
            return "".join(out)
        t = self.table[(self.table.study == study) & (self.table.case == case)]
        if t.empty:
            out.append('<p class="note">No run of this study ran.</p>')
            return "".join(out)
        out.append(self.references(t))
        out.append(self.summary_table(t, numbers))
        out.append(self.convergence(title, t, numbers))
        out.append(self.fixed_budget(t, numbers))
        out.append(self.rank_sum(t))
        out.append(self.paths(title, runs))
        return "".join(out)

    def report_table(self, study, case, runs) -> str:
        """The table of `vsopt report`: a row per run sorted by f_best (NaN last)."""
        ordered = runs.assign(_nan=runs.f_best.isna()).sort_values(["_nan", "f_best"],
                                                                   kind="stable")
        instances = runs.instance.nunique() > 1
        header = ["optimiser", "seed"] + (["instance"] if instances else []) + [
            "status", "f_initial", "f_best", "max_constraint_violation", "n_evaluations",
            "n_gradient_evaluations", "n_iterations", "wall_time_s"]
        rows, classes = [], []
        for r in ordered.itertuples(index=False):
            row = [f'<a href="#{anchor("run", r.run_id)}">{esc(r.optimiser)}</a>', r.seed]
            if instances:
                row.append(r.instance)
            row += [esc(r.status), number(r.f_initial, 6), number(r.f_best, 6),
                    number(r.max_constraint_violation, 6), r.n_evaluations,
                    r.n_gradient_evaluations, r.n_iterations, number(r.wall_time_s, 6)]
            rows.append(row)
            classes.append("refused" if r.status == "refused" else "")
        attrs = (f'class="runs" data-study="{esc(study)}" data-case="{esc(case)}" '
                 f'data-runs="{len(runs)}"')
        return (f'<p class="note">{len(runs)} runs, as <code>vsopt report</code> lists them.</p>'
                f'<div class="scroll">{table(header, rows, attrs, numeric=range(1, len(header)))}'
                f"</div>")

    def references(self, t) -> str:
        refs = t.groupby(PROBLEM)[["f_initial", "f_low"]].first()
        for (study, case, instance), row in refs.iterrows():
            self.numbers["problems"].append({"study": study, "case": case, "instance": instance,
                                             "f_initial": row.f_initial, "f_low": row.f_low})
        text = "; ".join(f"instance {i}: f(x0) = {number(r.f_initial, 8)}, f_L = "
                         f"{number(r.f_low, 8)}" for (_, _, i), r in refs.iterrows())
        return f'<p class="note">{text}.</p>'

    def summary_table(self, t, numbers) -> str:
        summary = stats.optimiser_summary(t)
        numbers["summary"] = frame_numbers(summary)
        header = ["optimiser", "runs", "f median [q1, q3]"]
        for tau in stats.TAUS:
            header += [f"solved τ={tau:g}", f"ERT τ={tau:g} [p10, p90]"]
        rows = []
        order = summary.sort_values([f"ERT τ={stats.TAUS[1]:g}", "f median"]).index
        for name in order:
            row = summary.loc[name]
            cells = [esc(name), int(row.runs), spread(row["f median"], row["f q1"], row["f q3"])]
            for tau in stats.TAUS:
                cells.append(number(row[f"success τ={tau:g}"], 3))
                cells.append(spread(row[f"ERT τ={tau:g}"], row[f"ERT p10 τ={tau:g}"],
                                    row[f"ERT p90 τ={tau:g}"], 4))
            rows.append(cells)
        return ("<h3>Per optimiser over seeds and instances</h3>" +
                table(header, rows, 'class="summary"'))

    def convergence(self, title: str, t, numbers) -> str:
        """Best so far against evaluations and the runtime ECDF side by side (one legend), then
        the small multiples."""
        horizon = int(t.n_evaluations.max())
        if horizon < 1:
            return ""
        curves = {}
        for name, group in t.groupby("optimiser", sort=True):
            g = stats.gap_curves(self.single, group, horizon)
            curves[name] = tuple(stats.quantile_curves(g))
        frame = stats.runtime_ecdf(self.single, t)
        numbers["ecdf"] = frame_numbers(frame)
        ends = t.groupby("optimiser").n_evaluations.max().to_dict()
        fig = figure(15, 5.2, legend=True, wspace=0.22, top=0.7)
        left, right = fig.subplots(1, 2)
        plots.convergence(left, curves, self.styles, band=False)
        left.set_ylim(plots.GAP_FLOOR * 0.5, 2.0)
        left.set_title(f"median gap over seeds and instances\n(below {plots.GAP_FLOOR:g} drawn "
                       f"at {plots.GAP_FLOOR:g})", fontsize=10)
        plots.ecdf(right, frame, self.styles, ends, logx=False)
        right.set_title(f"runtime ECDF, {len(stats.ECDF_TAUS)} targets τ = 10^-0.2 … 10^-4\n"
                        f"(×: the longest run)", fontsize=10)
        plots.legend_outside(right)
        fig.suptitle(title, fontsize=11)
        out = ["<h3>Best so far and runtime distribution</h3>",
               image(fig, f"{title}: convergence and runtime ECDF")]
        ncols = 6 if len(curves) > 8 else max(1, min(4, len(curves)))
        rows = int(np.ceil(len(curves) / ncols))
        fig = Figure(figsize=(2.3 * ncols + 0.6, 2.0 * rows + 0.7))
        plots.convergence_grid(fig, curves, self.styles, ncols=ncols)
        out.append(image(fig, f"{title}: convergence per optimiser"))
        return "".join(out)

    def fixed_budget(self, t, numbers) -> str:
        horizon = int(t.n_evaluations.max())
        budgets = stats.budgets_for(horizon)
        frame = stats.fixed_budget_table(self.single, t, budgets)
        numbers["fixed_budget"] = {str(b): {name: [frame.loc[name, (b, s)] for s in
                                                   ("q1", "median", "q3")]
                                            for name in frame.index} for b in budgets}
        header = ["optimiser"] + [f"f after {b} evaluations" for b in budgets]
        order = frame.sort_values((budgets[-1], "median")).index
        rows = [[esc(name)] + [spread(*(frame.loc[name, (b, k)] for k in ("median", "q1", "q3")))
                               for b in budgets] for name in order]
        return ("<h3>Fixed budgets</h3><p class=\"note\">Best f after a number of evaluations: "
                "median [first, third quartile] over seeds and instances (– : nothing "
                "feasible yet).</p>" + table(header, rows, 'class="fixed-budget"'))

    def rank_sum(self, t) -> str:
        samples = {name: g.f_final.to_numpy() for name, g in t.groupby("optimiser")}
        tests = stats.pairwise_rank_sum(samples)
        eligible = sum(1 for v in samples.values() if np.sum(~np.isnan(v)) >= 3)
        out = ["<h3>Pairwise rank-sum tests</h3>"]
        if tests.empty:
            out.append(f'<p class="note">No test: {eligible} optimiser(s) have three or more '
                       "runs here (more seeds or instances give more).</p>")
            return "".join(out)
        significant = int((tests.better != "").sum())
        out.append(f'<p class="note">Final f of the optimisers with three or more runs '
                   f"({eligible}): Wilcoxon rank-sum, two-sided, Holm-adjusted over the "
                   f"{len(tests)} pairs; {significant} differ at 0.05.</p>")
        out.append(self.test_table(tests, ["a", "b", "n a", "n b", "median a", "median b", "U",
                                           "p", "p Holm", "better"], significant))
        return "".join(out)

    def paths(self, title: str, runs) -> str:
        """For two-variable studies: each optimiser's path (its first run), steps apart from
        probes."""
        ran = runs[(runs.status != "refused") & (runs.n_variables == 2)]
        if ran.empty or (runs.n_variables != 2).any():
            return ""
        first = ran.sort_values(["instance", "seed"]).groupby("optimiser", sort=True).head(1)
        histories = self.results.histories()
        ncols = 6 if len(first) > 8 else max(1, min(4, len(first)))
        nrows = int(np.ceil(len(first) / ncols))
        fig = Figure(figsize=(2.4 * ncols + 0.6, 2.5 * nrows + 0.6))
        ax = fig.add_axes([0.05, 0.02, 0.94, 1 - 0.5 / (2.5 * nrows + 0.6) - 0.02])
        names = first.variable_names.iloc[0]
        ordered = list(first.sort_values("optimiser").itertuples(index=False))
        lower, upper = np.array(ordered[0].lower, float), np.array(ordered[0].upper, float)
        if not (np.all(np.isfinite(lower)) and np.all(np.isfinite(upper))):
            # Unbounded: the box of every design these runs evaluated, and a margin.
            x = np.vstack([histories[r.run_id][["x1", "x2"]].to_numpy(float) for r in ordered])
            x = x[np.all(np.isfinite(x), axis=1)]
            if not len(x):
                return ""
            lo, hi = x.min(axis=0), x.max(axis=0)
            margin = 0.05 * np.maximum(hi - lo, 1e-12)
            lower = np.where(np.isfinite(lower), lower, lo - margin)
            upper = np.where(np.isfinite(upper), upper, hi + margin)
        panels = plots.Panels(ax, len(ordered), ncols, (lower[0], upper[0]),
                              (lower[1], upper[1]))
        for k, run in enumerate(ordered):
            h = histories[run.run_id]
            probe = h["kind"].isin(plots.PROBE_KINDS).to_numpy() if "kind" in h else \
                np.zeros(len(h), bool)
            colour = self.styles[run.optimiser]["color"]
            steps, probes = h[~probe], h[probe]
            ax.plot(*panels.map(k, steps.x1, steps.x2, clip=False),
                    ".-" if len(steps) <= 300 else "-", color=colour, lw=0.9, ms=3)
            ax.plot(*panels.map(k, probes.x1, probes.x2, clip=False), "x", color="0.55",
                    ms=3, mew=0.6)
            ax.plot(*panels.map(k, [run.x_initial[0]], [run.x_initial[1]]), "s", color="k",
                    ms=4)
            ax.plot(*panels.map(k, [run.x_best[0]], [run.x_best[1]]), "*", color="red", ms=9)
        panels.frames([f"{r.optimiser} (seed {r.seed})" for r in ordered],
                      plots.linear_ticks(lower[0], upper[0]),
                      plots.linear_ticks(lower[1], upper[1]), names[0], names[1])
        fig.suptitle(f"{title}: design space (the first run of each optimiser), dots joined = "
                     f"the evaluations stepped to, grey × = finite-difference probes, ■ = x0, "
                     f"★ = best", fontsize=8)
        return "<h3>Paths through the design space</h3>" + image(fig, f"{title}: paths")

    # -- multi-objective runs (docs/interface.md §11) -------------------------------------

    def multi_objective(self, study, case, runs, numbers) -> str:
        """Fronts and hypervolume: a table of the hypervolume each run's front has in the file,
        the fronts the file records (with the reference point, and the known front of ZDT1-3),
        and the hypervolume of the history so far against evaluations (vsopt.fronts)."""
        title = group_title(study, case)
        out = ["<h3>Fronts and hypervolume</h3>"]
        s = fronts.study_fronts(self.results, runs)
        if s.runs.empty:
            return "".join(out) + '<p class="note">No run of this study ran.</p>'
        out.append(self.hypervolume_table(s, numbers))
        numbers["hypervolume_ends"] = s.ends  # [the history's, the file's] per run
        if len(s.names) == 2:
            fig = figure(14, 5.4, legend=True, wspace=0.28, top=0.7)
            plots.study_fronts(fig, s, self.styles, title)
            out.append(image(fig, f"{title}: fronts and hypervolume"))
            return "".join(out)
        k = len(s.names)
        fig = figure(3.4 * (k - 1) + 1.0, 3.0 * (k - 1) + 1.0, wspace=0.3, hspace=0.35, top=0.5)
        plots.study_fronts(fig, s, self.styles, title)
        out.append(image(fig, f"{title}: fronts"))
        if s.steps:
            fig = figure(9, 4.6, legend=True)
            ax = fig.subplots()
            plots.study_hypervolume(ax, s, self.styles)
            plots.legend_outside(ax)
            out.append(image(fig, f"{title}: hypervolume"))
        return "".join(out)

    def hypervolume_table(self, s, numbers) -> str:
        """Each optimiser's hypervolume as the file records it: median [q1, q3] over its runs,
        the points of its fronts, and the fraction of the known front's hypervolume."""
        hv, rows = {}, []
        known_hv = s.known_hypervolume
        for name, group in s.runs.groupby("optimiser", sort=True):
            values = group.get("hypervolume", pd.Series(np.nan, index=group.index)).astype(float)
            size = self.results.fronts[self.results.fronts.run_id.isin(group.run_id)] \
                .groupby("run_id").size().reindex(group.run_id, fill_value=0)
            q1, q2, q3 = stats.quartiles(values)
            hv[name] = [q1, q2, q3]
            s1, s2, s3 = stats.quartiles(size.to_numpy(float))
            row = [esc(name), len(group), spread(q2, q1, q3), spread(s2, s1, s3, 4)]
            if known_hv:
                f1, f2, f3 = (v / known_hv for v in (q1, q2, q3))
                row.append(spread(f2, f1, f3, 4))
            rows.append(row)
        numbers["hypervolume"] = hv
        numbers["hypervolume_runs"] = {r.run_id: getattr(r, "hypervolume", np.nan)
                                       for r in s.runs.itertuples(index=False)}
        numbers["reference_point"] = s.reference
        numbers["known_hypervolume"] = known_hv
        header = ["optimiser", "runs", "hypervolume median [q1, q3]", "front points"]
        if known_hv:
            header.append("of the known front's")
        where = f"from the reference point ({', '.join(f'{v:g}' for v in s.reference)})" \
            if s.reference is not None else \
            "each from its own run's reference point (they differ)"
        known = (f"; the known front of {esc(s.problem)} has {number(known_hv, 7)} "
                 f"(docs/test_problems.md)") if known_hv else ""
        return (f'<p class="note">The hypervolume of each run\'s front as the file records it '
                f"(pagmo's exact hypervolume) {where}: median and quartiles over seeds and "
                f"instances{known}.</p>" +
                table(header, rows, 'class="hypervolume"'))

    # -- provenance ----------------------------------------------------------------------------

    def provenance(self) -> str:
        out = [self.section(2, "Provenance of every run", "provenance"),
               '<p class="note">Every attribute the file holds for each run, by HDF5 object.</p>']
        for run_id, objects in sorted(self.results.provenance.items()):
            parts = []
            for path, attributes in objects.items():
                rows = []
                for k, v in attributes.items():
                    text = v if isinstance(v, str) else json.dumps(plain(v))
                    cell = f"<pre>{esc(text)}</pre>" if "\n" in text or len(text) > 160 else \
                        esc(text)
                    rows.append([esc(k), cell])
                parts.append(f"<p><code>{esc(path)}</code></p>" +
                             table(["attribute", "value"], rows, 'class="prov"', numeric=()))
            out.append(f'<details id="{anchor("run", run_id)}"><summary>{esc(run_id)}</summary>'
                       f"{''.join(parts)}</details>")
        return "".join(out)

    # -- numbers -------------------------------------------------------------------------------

    def fill_numbers(self):
        for row in self.table.to_dict("records"):
            entry = {k: row[k] for k in ("gap", "f_final", "f_low", "f_initial", "n_evaluations")}
            entry["evals"] = {f"{tau:g}": row[stats.tau_column(tau)] for tau in stats.TAUS}
            self.numbers["runs"][row["run_id"]] = entry

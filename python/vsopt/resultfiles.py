"""Result files (docs/interface.md §6, §10, §11) as tidy pandas frames.

    results = vsopt.resultfiles.read("ci.h5")         # a file, or a suite's folder of them
    results.runs       # one row per run: every attribute of /runs/<id>, x_best, ..., file
    results.history    # one row per history row: run_id, evaluation (1-based), f, kind, ...
    results.fronts     # one row per point of a run's front (multi-objective runs; else empty)

A run's provenance (docs/results_schema.md) is in `runs` too: `budget` (NaN when not recorded),
`settings` (harness./stop. -> value), `options`, `f_known` and `x_known` (a built-in problem's
published optimum, NaN and empty when none) and `suite` (the suite's name, "" when none); every
other attribute and small dataset of the run is in `results.provenance`. The reader refuses a
defective provenance as `vsopt merge` does (an input whose sha256 is not that of its text, ...).

A run's problem is its (study, case, instance): `instance` is 1 when the run does not record it
(docs/interface.md §10). In a multi-objective run (§11) `history/f` has one column per
objective: the history has them as f1..fk (names in the run's `objective_names`) and `f` is the
first, as `f_best` is (a run scalarised by `weights`: their weighted sum, history/weighted_sum).
Nothing here computes a result; vsopt.stats does.
"""

from __future__ import annotations

import csv
import hashlib
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np
import pandas as pd

# The columns that name a run and its problem, first in every table.
PROBLEM = ["study", "case", "instance"]
RUN_COLUMNS = ["run_id", "study", "case", "instance", "optimiser", "seed", "status"]
# The attributes of a run (docs/interface.md §6) in the order `vsopt report` prints them; the
# others follow.
SUMMARY_ATTRIBUTES = ["f_initial", "f_best", "max_constraint_violation", "n_evaluations",
                      "n_gradient_evaluations", "n_iterations", "wall_time_s"]
# The datasets of a run group that are read into the runs table (one value per variable).
VECTORS = ["lower", "upper", "x_initial", "x_best"]
# The members of a run group that the tables hold; anything else is provenance (issue 10 adds
# more), kept as it is found.
_TABLE_MEMBERS = {"history", "iterations", "front", "variable_names", "criterion_names",
                  "criteria_best", *VECTORS}


class ResultFileError(ValueError):
    """A file that is not a result file (docs/interface.md §6): names the file, the object and
    the reason."""

    def __init__(self, path, obj: str, reason: str):
        super().__init__(f"{path}: {obj}: {reason}")
        self.path, self.obj, self.reason = Path(path), obj, reason


@dataclass
class Results:
    runs: pd.DataFrame
    history: pd.DataFrame
    fronts: pd.DataFrame
    # Root attributes of each file read, by path.
    files: dict[str, dict] = field(default_factory=dict)
    # Per run id, everything else the file holds about the run: {"/runs/<id>": attributes,
    # "/runs/<id>/options": attributes, ...} plus small datasets that are not tables.
    provenance: dict[str, dict[str, dict]] = field(default_factory=dict)

    def histories(self) -> dict[str, pd.DataFrame]:
        """The history of every run, by run id (runs without evaluations have an empty one)."""
        if not hasattr(self, "_histories"):
            groups = dict(iter(self.history.groupby("run_id", sort=False)))
            empty = self.history.iloc[0:0]
            self._histories = {r: groups.get(r, empty) for r in self.runs.run_id}
        return self._histories

    def select(self, mask) -> "Results":
        """The runs where `mask` (a boolean per row of runs) holds, with their histories."""
        runs = self.runs[np.asarray(mask, bool)]
        keep = set(runs.run_id)
        chosen = Results(runs, self.history, self.fronts[self.fronts.run_id.isin(keep)],
                         self.files, {r: p for r, p in self.provenance.items() if r in keep})
        all_histories = self.histories()
        chosen._histories = {r: all_histories[r] for r in runs.run_id}
        return chosen

    def objective_names(self) -> list[str]:
        """The objectives of the multi-objective runs (empty when every run has one)."""
        names: list[str] = []
        for value in self.runs.get("objective_names", pd.Series(dtype=object)).dropna():
            for name in value:
                if name not in names:
                    names.append(name)
        return names


def run_files(path) -> list[Path]:
    """`path` itself when it is a file, else every *.h5 file below it, sorted (as the command
    line's merge and report take a suite's folder)."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such file or folder")
    if path.is_dir():
        files = sorted(p for p in path.rglob("*.h5") if p.is_file())
        if not files:
            raise ResultFileError(path, "*.h5", "no result files in this folder")
        return files
    return [path]


def _text(value):
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray):
        return [_text(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        return value.item()
    return value


def _strings(dataset) -> list[str]:
    return [v.decode() if isinstance(v, bytes) else str(v) for v in dataset[()]]


def _attributes(obj) -> dict:
    return {key: _text(value) for key, value in obj.attrs.items()}


def _read_provenance(group, run_path: str, known=None) -> dict[str, dict]:
    """Every attribute of a run group and of its groups, by object path, and the datasets that no
    table holds (text of input files, settings): what the report's provenance section shows.
    `known`: attributes already read, by member name ("" for the group itself)."""
    known = known or {}
    out: dict[str, dict] = {run_path: known[""] if "" in known else _attributes(group)}
    for name in group:
        if name in ("history", "iterations") or name in _TABLE_MEMBERS - {"front"}:
            continue
        path = f"{run_path}/{name}"
        if name in known:
            out[path] = known[name]
            continue
        obj = group[name]
        if isinstance(obj, h5py.Group):
            if name == "front":
                out[path] = _attributes(obj)
            else:
                out.update(_read_provenance(obj, path))
            continue
        entry = _attributes(obj)
        if obj.size <= 4096 or h5py.check_string_dtype(obj.dtype) is not None:
            entry["value"] = _text(obj[()])
        else:
            entry["value"] = f"<{obj.dtype} dataset of shape {obj.shape}>"
        out[path] = entry
    return out


# The history columns of a run (docs/results_schema.md): one row per counted evaluation.
HISTORY_COLUMNS = ["f", "x", "iteration", "kind", "constraint_violation", "ok", "failure_reason",
                   "time_s", "criteria", "weighted_sum"]


def _validate_run(file: Path, where: str, run, attrs: dict) -> None:
    """Refuses a run that breaks the layout of docs/results_schema.md, naming the first thing
    wrong, as `vsopt merge`, `compare` and `report` do: the summary attributes, one value per
    variable in x_best (and lower, upper, x_initial), a history with a numeric `f` and a `kind`,
    n_evaluations rows in every history column, and a summary that agrees with its history."""
    for key in ("study", "optimiser", "status", "f_best", "n_evaluations"):
        if key not in attrs:
            raise ResultFileError(file, where, f"attribute '{key}' missing")
    n_evaluations = attrs["n_evaluations"]
    if isinstance(n_evaluations, (bool, float, str)) or int(n_evaluations) < 0:
        raise ResultFileError(file, f"{where}@n_evaluations",
                              f"not a count of evaluations: {n_evaluations!r}")
    names = _strings(run["variable_names"]) if "variable_names" in run else []
    for key in VECTORS:
        if key in run and run[key].shape != (len(names),):
            raise ResultFileError(file, f"{where}/{key}",
                                  f"shape {run[key].shape} for {len(names)} variables")
    if "history" not in run:
        raise ResultFileError(file, f"{where}/history", "missing")
    h = run["history"]
    for key in ("f", "kind"):
        if key not in h:
            raise ResultFileError(file, f"{where}/history/{key}", "missing")
    if h["f"].dtype.kind not in "fiu":
        raise ResultFileError(file, f"{where}/history/f",
                              f"not numeric (its type is {h['f'].dtype})")
    if h.get("ok") is not None and h["ok"].dtype.kind not in "iub":
        raise ResultFileError(file, f"{where}/history/ok", f"not integers ({h['ok'].dtype})")
    for key in HISTORY_COLUMNS:
        if key in h and (h[key].ndim == 0 or h[key].shape[0] != int(n_evaluations)):
            rows = h[key].shape[0] if h[key].ndim else 0
            raise ResultFileError(file, f"{where}/history/{key}",
                                  f"{rows} rows but n_evaluations is {int(n_evaluations)} (one "
                                  f"row per evaluation, docs/interface.md §6)")
    if "x" in h and h["x"].ndim == 2 and h["x"].shape[1] != len(names):
        raise ResultFileError(file, f"{where}/history/x",
                              f"{h['x'].shape[1]} columns for {len(names)} variables")
    f_best = attrs["f_best"]
    if isinstance(f_best, str):
        raise ResultFileError(file, f"{where}@f_best", f"not a number: {f_best!r}")
    _validate_summary_against_history(file, where, run, h, attrs)
    _validate_provenance(file, where, run, attrs, len(names))


def _validate_provenance(file: Path, where: str, run, attrs: dict, n_variables: int) -> None:
    """The provenance, when present, is whole (docs/results_schema.md, "Provenance"), as the C++
    reader checks it (results/provenance.cpp, ReadRunProvenance): budget >= 0, settings strings
    named harness.* or stop.*, inputs columns of one length each with the SHA-256 of its text,
    known_optimum/x empty or one value per variable, a suite/ with its suite file in inputs."""
    budget = attrs.get("budget")
    if budget is not None and (isinstance(budget, (bool, float, str)) or int(budget) < 0):
        raise ResultFileError(file, f"{where}@budget", f"not a budget >= 0: {budget!r}")
    if "settings" in run:
        for key, value in run["settings"].attrs.items():
            if not (key.startswith("harness.") or key.startswith("stop.")):
                raise ResultFileError(file, f"{where}/settings@{key}",
                                      "not a harness. or stop. setting")
            if not isinstance(_text(value), str):
                raise ResultFileError(file, f"{where}/settings@{key}", "not a string")
    roles = []
    if "inputs" in run:
        g = run["inputs"]
        columns = {key: _strings(g[key]) if key in g else None
                   for key in ("role", "path", "sha256", "text")}
        for key, values in columns.items():
            if values is None:
                raise ResultFileError(file, f"{where}/inputs/{key}", "missing")
        if len({len(v) for v in columns.values()}) != 1:
            raise ResultFileError(file, f"{where}/inputs", "columns of different lengths")
        for i, (role, path, sha, text) in enumerate(zip(*columns.values())):
            if hashlib.sha256(text.encode()).hexdigest() != sha:
                raise ResultFileError(file, f"{where}/inputs/sha256",
                                      f"entry {i} ({role} {path}) is not the SHA-256 of its text")
        roles = columns["role"]
    if "known_optimum" in run:
        x = run["known_optimum"]["x"] if "x" in run["known_optimum"] else None
        if x is None or x.ndim != 1 or len(x) not in (0, n_variables):
            raise ResultFileError(file, f"{where}/known_optimum/x",
                                  f"not 0 or {n_variables} values (one per variable)")
    if "suite" in run:
        suite = run["suite"]
        for key in ("name", "budget", "task_study", "task_optimiser", "task_seed",
                    "task_instance"):
            if key not in suite.attrs:
                raise ResultFileError(file, f"{where}/suite@{key}", "missing")
        if "suite" not in roles:
            raise ResultFileError(file, f"{where}/inputs",
                                  f"the run is a task of suite '{_text(suite.attrs['name'])}' "
                                  "but its inputs hold no suite file (role suite)")


def _validate_summary_against_history(file: Path, where: str, run, h, attrs: dict) -> None:
    """The summary is what the harness made of the history, as the C++ reader checks it
    (results/run_file.cpp, ValidateSummaryAgainstHistory): f_best, max_constraint_violation and
    x_best are those of one successful row, no successful row beats it (a lower violation and a
    lower f; or, for a best of no violation, no violation and a lower f: the harness's rule
    without its feasibility tolerance, which the file does not hold), and n_failed_evaluations
    counts the failed rows. A file without the columns it needs is not checked here."""
    if any(key not in h for key in ("f", "ok", "constraint_violation")):
        return
    f = h["f"][()].astype(float)
    if "weighted_sum" in h:  # scalarised (§11): f_best is the weighted sum's
        f = h["weighted_sum"][()].astype(float)
    elif f.ndim == 2:  # multi-objective: f_best is the first objective's
        f = f[:, 0]
    ok = h["ok"][()] != 0
    violation = h["constraint_violation"][()].astype(float)
    failed = int((~ok).sum())
    if "n_failed_evaluations" in attrs and int(attrs["n_failed_evaluations"]) != failed:
        raise ResultFileError(file, f"{where}@n_failed_evaluations",
                              f"{int(attrs['n_failed_evaluations'])}, but the history has "
                              f"{failed} failed rows (ok = 0)")
    f_best = float(attrs["f_best"])
    if not ok.any():
        if not np.isnan(f_best):
            raise ResultFileError(file, f"{where}@f_best",
                                  f"{f_best!r}, but no history row succeeded (a run without a "
                                  "best point has NaN)")
        return
    if np.isnan(f_best):
        raise ResultFileError(file, f"{where}@f_best",
                              f"NaN, but {int(ok.sum())} history rows succeeded")
    v_best = float(attrs.get("max_constraint_violation", np.nan))
    rows = np.flatnonzero(ok & (f == f_best) & (violation == v_best))
    if "x_best" in run and "x" in h and h["x"].ndim == 2:
        x_best = run["x_best"][()].astype(float)
        rows = [i for i in rows
                if np.array_equal(h["x"][int(i)].astype(float), x_best, equal_nan=True)]
    if len(rows) == 0:
        raise ResultFileError(file, f"{where}@f_best",
                              f"{f_best!r} with max_constraint_violation {v_best!r} at x_best is "
                              "no successful row of the history")
    better = np.flatnonzero(ok & (f < f_best) &
                            ((violation < v_best) | ((v_best <= 0) & (violation <= 0))))
    if len(better):
        i = int(better[0])
        raise ResultFileError(file, f"{where}@f_best",
                              f"{f_best!r} (max_constraint_violation {v_best!r}), but history row "
                              f"{i} has f {f[i]!r} with violation {violation[i]!r}")


def _read_run(file: Path, run_id: str, run, with_history: bool, with_criteria: bool):
    where = f"/runs/{run_id}"
    attrs = _attributes(run)
    members = set(run.keys())  # one listing instead of a lookup per name
    _validate_run(file, where, run, attrs)
    row = {"run_id": run_id, **attrs}
    row.setdefault("case", "")
    row.setdefault("instance", 1)
    row.setdefault("seed", 0)
    for key in SUMMARY_ATTRIBUTES:
        row.setdefault(key, np.nan)
    names = _strings(run["variable_names"]) if "variable_names" in members else []
    row["variable_names"] = names
    row["n_variables"] = len(names)
    for key in VECTORS:
        row[key] = run[key][()].astype(float) if key in members else np.full(len(names), np.nan)
    if "options" in members:
        row["options"] = _attributes(run["options"])
    else:
        row["options"] = {}
    # Provenance (docs/results_schema.md): the harness and stop settings as resolved, the known
    # optimum of a built-in problem, the suite of a suite task; NaN/empty where not recorded.
    row.setdefault("budget", np.nan)
    row["settings"] = _attributes(run["settings"]) if "settings" in members else {}
    if "known_optimum" in members:
        row["f_known"] = float(run["known_optimum"].attrs["f"])
        row["x_known"] = run["known_optimum"]["x"][()].astype(float)
    else:
        row["f_known"], row["x_known"] = np.nan, np.zeros(0)
    row["suite"] = _text(run["suite"].attrs["name"]) if "suite" in members else ""

    history = None
    if "history" in members:
        h = run["history"]
        history_members = set(h.keys())
        if "f" not in history_members:
            raise ResultFileError(file, f"{where}/history", "dataset 'f' missing")
        if h["f"].ndim == 2:  # multi-objective (§11): one column per objective
            k = h["f"].shape[1]
            row["objective_names"] = list(_text(h["f"].attrs.get(
                "names", np.array([f"f{i + 1}" for i in range(k)], dtype=object))))
    if "history" in members and with_history:
        f = h["f"][()].astype(float)
        rows = f.shape[0]
        columns = {"run_id": np.full(rows, run_id, dtype=object),
                   "evaluation": np.arange(1, rows + 1)}
        if f.ndim == 2:
            columns["f"] = f[:, 0] if f.shape[1] else np.full(rows, np.nan)
            if "weighted_sum" in history_members:  # what a scalarised run minimised
                columns["f"] = h["weighted_sum"][()].astype(float)
            for i in range(f.shape[1]):
                columns[f"f{i + 1}"] = f[:, i]
        else:
            columns["f"] = f
        failed = row.get("n_failed_evaluations")
        for key, kind in (("kind", "text"), ("iteration", int), ("constraint_violation", float),
                          ("ok", bool), ("failure_reason", "text"), ("time_s", float)):
            if key not in history_members:
                continue
            if key == "failure_reason" and failed is not None and failed == 0:
                columns[key] = np.full(rows, "", dtype=object)  # no failure: every reason ""
                continue
            if kind == "text":
                columns[key] = np.asarray(h[key].asstr()[()], dtype=object)
            else:
                columns[key] = h[key][()].astype(kind)
        x = h["x"][()] if "x" in history_members else np.zeros((rows, 0))
        for i in range(x.shape[1] if x.ndim == 2 else 0):
            columns[f"x{i + 1}"] = x[:, i].astype(float)
        if with_criteria and "criteria" in history_members:
            criteria = h["criteria"][()]
            for i, name in enumerate(_text(h["criteria"].attrs.get("names", []))):
                columns[name] = criteria[:, i]
        n = row.get("n_evaluations")
        if n is not None and not pd.isna(n) and int(n) != rows:
            raise ResultFileError(file, f"{where}/history",
                                  f"{rows} rows but n_evaluations is {int(n)} (one row per "
                                  f"evaluation, docs/interface.md §6)")
        history = pd.DataFrame(columns)

    front = None
    if "front" in members:
        g = run["front"]
        row["hypervolume"] = _text(g.attrs["hypervolume"]) if "hypervolume" in g.attrs else np.nan
        if "reference_point" in g.attrs:
            row["reference_point"] = np.asarray(g.attrs["reference_point"], dtype=float)
        pf = g["f"][()].astype(float) if "f" in g else np.zeros((0, 0))
        px = g["x"][()].astype(float) if "x" in g else np.zeros((len(pf), 0))
        columns = {"run_id": np.full(len(pf), run_id, dtype=object),
                   "point": np.arange(1, len(pf) + 1)}
        for i in range(pf.shape[1] if pf.ndim == 2 else 0):
            columns[f"f{i + 1}"] = pf[:, i]
        for i in range(px.shape[1] if px.ndim == 2 else 0):
            columns[f"x{i + 1}"] = px[:, i]
        front = pd.DataFrame(columns)
    return row, history, front, _read_provenance(run, where, {"": attrs,
                                                               "options": row["options"]})


def read(path, history: bool = True, criteria: bool = False) -> Results:
    """Every run of a result file, or of every *.h5 below a folder.

    history=False reads the summaries only (fast); criteria=True adds the criteria of every
    history row as columns named by the criterion ("ditch-20/wk_rms_driver_acceleration").
    Raises ResultFileError (file, object, reason) for a file that is not a result file and for
    a run id found twice."""
    rows, histories, fronts, files, provenance, owner = [], [], [], {}, {}, {}
    for file in run_files(path):
        try:
            handle = h5py.File(file, "r")
        except OSError as error:
            raise ResultFileError(file, "/", f"not an HDF5 file ({error})") from None
        with handle:
            if "runs" not in handle:
                raise ResultFileError(file, "/runs", "missing: not a vsopt result file "
                                      "(docs/interface.md §6)")
            files[str(file)] = _attributes(handle)
            for run_id, run in handle["runs"].items():
                if run_id in owner:
                    raise ResultFileError(file, f"/runs/{run_id}",
                                          f"duplicate run id, also in {owner[run_id]}")
                owner[run_id] = file
                row, h, front, prov = _read_run(file, run_id, run, history, criteria)
                row["file"] = str(file)
                rows.append(row)
                provenance[run_id] = prov
                if h is not None:
                    histories.append(h)
                if front is not None:
                    fronts.append(front)
    runs = pd.DataFrame(rows)
    if runs.empty:
        runs = pd.DataFrame(columns=RUN_COLUMNS + SUMMARY_ATTRIBUTES)
    runs["instance"] = runs["instance"].astype(int)
    runs["seed"] = runs["seed"].astype(int)
    others = [c for c in runs.columns if c not in RUN_COLUMNS + SUMMARY_ATTRIBUTES]
    runs = runs[RUN_COLUMNS + SUMMARY_ATTRIBUTES + others]
    runs = runs.sort_values("run_id", kind="stable").reset_index(drop=True)
    history_frame = (pd.concat(histories, ignore_index=True) if histories else
                     pd.DataFrame(columns=["run_id", "evaluation", "f", "kind", "iteration",
                                           "constraint_violation", "ok"]))
    front_frame = (pd.concat(fronts, ignore_index=True) if fronts else
                   pd.DataFrame(columns=["run_id", "point"]))
    return Results(runs, history_frame, front_frame, files, provenance)


def _cell(value):
    """A cell of a CSV file: lists joined by ';', settings as key=value;..."""
    if isinstance(value, dict):
        return ";".join(f"{k}={v}" for k, v in value.items())
    if isinstance(value, (list, tuple, np.ndarray)):
        return ";".join(repr(float(v)) if isinstance(v, (float, np.floating)) else str(v)
                        for v in value)
    return value


def write_csv(results: Results, folder) -> list[Path]:
    """The tidy tables as CSV files in `folder`: runs.csv (one row per run: every attribute,
    vectors and settings joined by ';'), history.csv (one row per evaluation) and fronts.csv
    (one row per front point, only when a run has a front). Numbers keep 17 significant digits:
    pandas.read_csv(path, float_precision="round_trip") gives the file's doubles back."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    runs = results.runs.copy()
    for column in runs.columns:
        if runs[column].dtype == object:
            runs[column] = runs[column].map(_cell)
    tables = [("runs.csv", runs), ("history.csv", results.history)]
    if len(results.fronts):
        tables.append(("fronts.csv", results.fronts))
    for name, table in tables:
        path = folder / name
        table.to_csv(path, index=False, float_format="%.17g", quoting=csv.QUOTE_MINIMAL)
        written.append(path)
    return written

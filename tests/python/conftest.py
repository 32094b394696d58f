"""Shared by the Python tests (run by CTest under Debian's python3 with PYTHONPATH=<build>/python).

Environment: VSOPT_BIN (the vsopt executable), VSOPT_SOURCE_DIR (the checkout), VSOPT_TEST_OUT
(a folder for what a test keeps, e.g. the browser test's screenshot)."""

import os
from pathlib import Path

import h5py
import numpy as np
import pytest

SOURCE_DIR = Path(os.environ.get("VSOPT_SOURCE_DIR", Path(__file__).resolve().parents[2]))
VSOPT_BIN = Path(os.environ.get("VSOPT_BIN", SOURCE_DIR / "build" / "vsopt"))
CI_FILE = SOURCE_DIR / "results" / "reference" / "ci.h5"


@pytest.fixture
def out_dir(tmp_path, request):
    """VSOPT_TEST_OUT/<test name> (kept after the test) when set, else a temporary folder."""
    root = os.environ.get("VSOPT_TEST_OUT")
    if not root:
        return tmp_path
    path = Path(root) / request.node.name
    path.mkdir(parents=True, exist_ok=True)
    return path


def strings(values):
    return np.array(list(values), dtype=h5py.string_dtype())


def write_result_file(path, runs, root=None):
    """A result file (docs/interface.md §6) written with h5py, independently of vsopt's writer.
    Each run: a dict with run_id, attrs (study, optimiser, ...), variable_names, and history
    columns f (1-D, or 2-D for several objectives with objective_names), x, kind, ok,
    constraint_violation; optional front (f, x, hypervolume, reference_point) and options."""
    with h5py.File(path, "w") as f:
        attrs = {"schema_version": 1, "vsopt_version": "test", "git_commit": "test",
                 "created_utc": "2026-01-01T00:00:00Z", "content": "runs"}
        attrs.update(root or {})
        for k, v in attrs.items():
            f.attrs[k] = v
        group = f.create_group("runs")
        for run in runs:
            g = group.create_group(run["run_id"])
            history = run["history"]
            fv = np.asarray(history["f"], float)
            rows = fv.shape[0]
            n = len(run["variable_names"])
            defaults = {"case": "", "seed": 1, "status": "max_evaluations", "f_initial": fv.flat[0]
                        if rows else np.nan, "n_evaluations": rows, "n_iterations": rows,
                        "n_gradient_evaluations": 0, "wall_time_s": 0.1,
                        "max_constraint_violation": 0.0}
            for k, v in {**defaults, **run["attrs"]}.items():
                g.attrs[k] = v
            if "f_best" not in run["attrs"]:  # NaN: no best point (a run with no evaluation)
                g.attrs["f_best"] = np.min(fv if fv.ndim == 1 else fv[:, 0]) if rows else np.nan
            g["variable_names"] = strings(run["variable_names"])
            for key in ("lower", "upper", "x_initial", "x_best"):
                g[key] = np.asarray(run.get(key, np.zeros(n)), float)
            h = g.create_group("history")
            h["f"] = fv
            if fv.ndim == 2:
                h["f"].attrs["names"] = strings(run["objective_names"])
            h["x"] = np.asarray(history.get("x", np.zeros((rows, n))), float).reshape(rows, n)
            h["iteration"] = np.asarray(history.get("iteration", np.arange(rows)), np.int64)
            h["kind"] = strings(history.get("kind", ["value"] * rows))
            h["constraint_violation"] = np.asarray(history.get("constraint_violation",
                                                               np.zeros(rows)), float)
            h["ok"] = np.asarray(history.get("ok", np.ones(rows)), np.int64)
            h["failure_reason"] = strings([""] * rows)
            h["time_s"] = np.zeros(rows)
            o = g.create_group("options")
            for k, v in run.get("options", {}).items():
                o.attrs[k] = v
            if "front" in run:
                fr = g.create_group("front")
                fr["f"] = np.asarray(run["front"]["f"], float)
                fr["x"] = np.asarray(run["front"].get("x", np.zeros((len(fr["f"]), n))), float)
                fr.attrs["hypervolume"] = run["front"]["hypervolume"]
                fr.attrs["reference_point"] = np.asarray(run["front"]["reference_point"], float)
            for k, v in run.get("extra", {}).items():
                g[k] = v
    return Path(path)


def simple_run(run_id, study, optimiser, f, seed=1, instance=None, case="", x=None, **more):
    """A single-objective run with history f (and x), for the synthetic files."""
    f = np.asarray(f, float)
    attrs = {"study": study, "optimiser": optimiser, "seed": seed, "case": case}
    if instance is not None:
        attrs["instance"] = instance
    attrs.update(more.pop("attrs", {}))
    history = {"f": f}
    if x is not None:
        history["x"] = x
    history.update(more.pop("history", {}))
    return {"run_id": run_id, "attrs": attrs, "variable_names": more.pop("variable_names",
                                                                         ["a", "b"]),
            "history": history, **more}

"""What the notebooks share: running `vsopt`, reading its HDF5 files, where outputs go.

The notebooks drive the command line (the same commands a user types, docs/interface.md §1) and
read its files (simulation and result files, docs/results_schema.md) with h5py; nothing here
computes a result of its own. Environment variables:

  VSOPT_BIN            the vsopt executable (default: build/vsopt of this checkout)
  VSOPT_NOTEBOOK_QUICK 1: small budgets and grids (what CI runs, about a minute in all)
  VSOPT_NOTEBOOK_WORK  folder for the files the notebooks write (default: notebooks/work)
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parent.parent
VSOPT = Path(os.environ.get("VSOPT_BIN", ROOT / "build" / "vsopt"))
QUICK = os.environ.get("VSOPT_NOTEBOOK_QUICK", "") == "1"
WORK = Path(os.environ.get("VSOPT_NOTEBOOK_WORK", ROOT / "notebooks" / "work"))


def vsopt(*args: str, parse_json: bool = True, allow_status: tuple[int, ...] = (0,)):
    """Runs `vsopt ARGS` from the repository root; returns its JSON (or its stdout).

    Raises RuntimeError with the command's stderr when the exit status is not allowed, so that a
    notebook cell stops with the tool's own message (file, key, reason)."""
    if not VSOPT.exists():
        raise RuntimeError(f"{VSOPT} not found: build first (./setup.sh build) or set VSOPT_BIN")
    command = [str(VSOPT), *map(str, args)]
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    if done.returncode not in allow_status:
        raise RuntimeError(
            f"{' '.join(command)} exited with {done.returncode}:\n{done.stderr.strip()}")
    return json.loads(done.stdout) if parse_json else done.stdout


def work_dir(name: str) -> Path:
    """A fresh-enough folder under WORK for one notebook's files."""
    path = WORK / name
    path.mkdir(parents=True, exist_ok=True)
    return path


def read_simulation(path: Path) -> dict:
    """A simulation file (docs/results_schema.md) as {'attrs', 'time', 'driver_acceleration', ...,
    'axles': [...]}."""
    with h5py.File(path, "r") as f:
        sim = f["simulation"]
        out = {"attrs": dict(sim.attrs)}
        for name, item in sim.items():
            if isinstance(item, h5py.Dataset):
                out[name] = item[()]
        out["axles"] = []
        k = 1
        while f"axle_{k}" in sim:
            axle = sim[f"axle_{k}"]
            out["axles"].append({name: axle[name][()] for name in axle})
            k += 1
    return out


def read_runs(path: Path) -> tuple[pd.DataFrame, dict]:
    """A result file (docs/results_schema.md) or a suite folder of them as (summary table,
    histories by run id).

    The table has one row per run: its root attributes plus x_best; a history is a DataFrame
    with one row per evaluation (f, kind, iteration, constraint_violation, ok, x1..xn)."""
    files = sorted(Path(path).glob("*.h5")) if Path(path).is_dir() else [Path(path)]
    rows, histories = [], {}
    for file in files:
        with h5py.File(file, "r") as f:
            for run_id, run in f["runs"].items():
                row = {"run_id": run_id}
                for key, value in run.attrs.items():
                    row[key] = value.decode() if isinstance(value, bytes) else value
                row["x_best"] = run["x_best"][()]
                row["variable_names"] = [v.decode() if isinstance(v, bytes) else v
                                         for v in run["variable_names"][()]]
                rows.append(row)
                h = run["history"]
                history = pd.DataFrame({
                    "f": h["f"][()],
                    "kind": h["kind"].asstr()[()],
                    "iteration": h["iteration"][()],
                    "constraint_violation": h["constraint_violation"][()],
                    "ok": h["ok"][()].astype(bool),
                })
                x = h["x"][()]
                for i in range(x.shape[1] if x.ndim == 2 else 0):
                    history[f"x{i + 1}"] = x[:, i]
                histories[run_id] = history
    return pd.DataFrame(rows), histories


def best_so_far(history: pd.DataFrame, feasibility_tolerance: float = 1e-6) -> np.ndarray:
    """The lowest f among the successful, feasible evaluations so far, per evaluation (NaN before
    the first such one): the curve optimisers are compared by under one budget."""
    usable = history["ok"] & (history["constraint_violation"].fillna(0.0) <= feasibility_tolerance)
    f = np.where(usable, history["f"], np.inf)
    best = np.minimum.accumulate(f)
    return np.where(np.isfinite(best), best, np.nan)


def evaluations_to_reach(history: pd.DataFrame, target: float) -> float:
    """The evaluation count (1-based, probes included) at which the best f first is <= target;
    NaN when the run never gets there."""
    best = best_so_far(history)
    hit = np.nonzero(best <= target)[0]
    return float(hit[0] + 1) if hit.size else float("nan")

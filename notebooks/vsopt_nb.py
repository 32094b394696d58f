"""What the notebooks share: running `vsopt`, reading its HDF5 files, where outputs go.

The notebooks drive the command line (the same commands a user types, docs/interface.md §1) and
read its files (docs/results_schema.md): simulation files here, result files with the vsopt
Python package (vsopt.resultfiles), whose statistics (vsopt.stats) and figures (vsopt.plots) the
HTML report (`vsopt report --html`) uses too, so the notebooks and the page compute every shared
number alike. Importing this module makes that package importable. Environment variables:

  VSOPT_BIN            the vsopt executable (default: build/vsopt of this checkout)
  VSOPT_NOTEBOOK_QUICK 1: small budgets and grids (what CI runs, about a minute in all)
  VSOPT_NOTEBOOK_WORK  folder for the files the notebooks write (default: notebooks/work)
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import h5py

ROOT = Path(__file__).resolve().parent.parent
VSOPT = Path(os.environ.get("VSOPT_BIN", ROOT / "build" / "vsopt"))
QUICK = os.environ.get("VSOPT_NOTEBOOK_QUICK", "") == "1"
WORK = Path(os.environ.get("VSOPT_NOTEBOOK_WORK", ROOT / "notebooks" / "work"))
# The vsopt package: the build tree's copy beside VSOPT_BIN (what `vsopt report --html` runs),
# else the source tree's python/.
PACKAGE = next((p for p in (VSOPT.parent / "python", ROOT / "python")
                if (p / "vsopt" / "__init__.py").exists()), ROOT / "python")
if str(PACKAGE) not in sys.path:
    sys.path.insert(0, str(PACKAGE))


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

"""vsopt.Run and vsopt.optimise (docs/interface.md §13): the budget holds, finite-difference
probes are counted, the history is kept, and a Run's result file joins a C++ run in
`vsopt merge` and is judged by `vsopt compare` as any other run."""

import json
import subprocess

import h5py
import numpy as np
import pytest

import vsopt
from conftest import SOURCE_DIR, VSOPT_BIN

DITCH = SOURCE_DIR / "studies" / "thesis" / "damper_ditch_bump.toml"


def vsopt_cli(*args):
    return subprocess.run([str(VSOPT_BIN), *args], capture_output=True, text=True)


def random_search(run, n=None):
    rng = np.random.default_rng(run.seed)
    for _ in range(n or 10**9):
        run.f(rng.uniform(run.lower, run.upper))
        run.end_iteration()


def test_the_budget_holds():
    p = vsopt.problem("hs071")
    with vsopt.Run(p, optimiser="python:test:random", budget=50, seed=3) as run:
        assert run.n_evaluations == 1  # the initial design, as every built-in run starts
        random_search(run)
    s = run.summary
    assert s.n_evaluations == 50 == len(s.history["f"])
    assert s.status == "max_evaluations" and "budget" in s.message
    assert s.f_initial == 16.0  # hs071 at x0, closed form
    with pytest.raises(RuntimeError, match="closed"):
        run.f(p.x0)
    # Past the budget the harness raises, and the count stays at the budget.
    run = vsopt.Run(p, budget=5)
    for k in range(4):
        run.f(p.x0 + 0.1 * (k + 1))
    with pytest.raises(vsopt.BudgetExhausted):
        run.f(p.x0 + 1.0)
    assert run.n_evaluations == 5 and run.evaluations_left == 0
    run.f(p.x0)  # a point already seen is a cache hit: free, past the budget too
    assert run.close().n_evaluations == 5


def test_finite_difference_gradient_counts_its_probes():
    p = vsopt.load_study(DITCH)  # no exact gradient; forward differences, fd_step 0.01
    x = np.array([1.3, 0.7])
    with vsopt.Run(p, budget=20) as run:
        g = run.gradient(x)
        assert run.n_evaluations == 1 + 3  # x0, then the base point and one probe per variable
        assert run.n_gradient_evaluations == 1
        f = p.evaluate(x).f
        for i in range(2):
            step = np.zeros(2)
            step[i] = 0.01
            assert g[i] == pytest.approx((p.evaluate(x + step).f - f) / 0.01, rel=1e-9)
        assert run.f(x) == f and run.n_evaluations == 4  # the cache
    kinds = run.summary.history["kind"]
    assert kinds == ["value", "gradient_base", "gradient_probe", "gradient_probe"]


def test_optimise_equals_the_command_line(tmp_path):
    p = vsopt.problem("hs071")
    s = vsopt.optimise(p, "dynamic-q", budget=200, seed=1, out=tmp_path / "dq.h5")
    ref = json.loads(vsopt_cli("optimise", "--problem", "hs071", "--optimiser", "dynamic-q",
                               "--budget", "200", "--json").stdout)
    assert s.f_best == ref["f_best"] and s.n_evaluations == ref["n_evaluations"]
    assert s.status == ref["status"]
    np.testing.assert_array_equal(s.x_best, ref["x_best"])
    refused = vsopt.optimise(p, "nlopt:LN_BOBYQA", budget=50)
    assert refused.status == "refused" and "constraints" in refused.message


def test_a_run_file_merges_with_a_cpp_run_and_is_compared(tmp_path):
    p = vsopt.load_study(DITCH)

    def python_run(budget, out):
        with vsopt.Run(p, optimiser="python:test:random", budget=budget, seed=7,
                       out=out) as run:
            random_search(run)
        return run.summary

    s = python_run(12, tmp_path / "py.h5")
    cpp = vsopt_cli("optimise", "--study", str(DITCH), "--optimiser", "dynamic-q", "--budget",
                    "12", "--quiet", "--out", str(tmp_path / "dq.h5"))
    assert cpp.returncode == 0, cpp.stderr
    with h5py.File(tmp_path / "py.h5") as f:
        run = f["runs"][list(f["runs"])[0]]
        assert run.attrs["optimiser"] == "python:test:random"
        assert run.attrs["study"] == "damper-ditch-bump"
        assert run.attrs["n_evaluations"] == 12 == len(run["history/f"])
        assert run.attrs["f_best"] == s.f_best == np.min(run["history/f"][:])
        assert f.attrs["git_commit"] and "python_version" in f.attrs
    merged = vsopt_cli("merge", str(tmp_path / "py.h5"), str(tmp_path / "dq.h5"), "--out",
                       str(tmp_path / "both.h5"))
    assert merged.returncode == 0, merged.stderr
    runs = vsopt.resultfiles.read(tmp_path / "both.h5").runs
    assert sorted(runs["optimiser"]) == ["dynamic-q", "python:test:random"]
    # The same seed again: the same run, which the gate passes; the same method spending more
    # than 1.1 times the evaluations (30 against 12) is a regression it flags.
    python_run(12, tmp_path / "again.h5")
    vsopt_cli("merge", str(tmp_path / "again.h5"), str(tmp_path / "dq.h5"), "--out",
              str(tmp_path / "again_both.h5"))
    same = vsopt_cli("compare", str(tmp_path / "both.h5"), str(tmp_path / "again_both.h5"))
    assert same.returncode == 0, same.stdout + same.stderr
    python_run(30, tmp_path / "long.h5")
    worse = vsopt_cli("compare", str(tmp_path / "py.h5"), str(tmp_path / "long.h5"))
    assert worse.returncode == 1 and "python:test:random" in worse.stdout

"""Python optimisers (docs/interface.md §12): python:<module>:<function> in `vsopt optimise` and in
suites, run through the same harness; the SciPy and Optuna adapters reach the published optima
(Hock and Schittkowski 1981) and refuse what they cannot take, as the C++ families do."""

import hashlib
import json
import os
import subprocess
import textwrap

import h5py
import numpy as np
import pytest

import vsopt
from conftest import SOURCE_DIR, VSOPT_BIN

HS071_F = 17.0140173  # Hock and Schittkowski (1981), problem 71


def optimise(*args, env=None):
    return subprocess.run([str(VSOPT_BIN), "optimise", *args], capture_output=True, text=True,
                          env=env)


def test_a_researchers_function_in_the_command_line(tmp_path):
    (tmp_path / "mysearch.py").write_text(textwrap.dedent("""
        import numpy as np

        def search(run, n="1000000"):
            rng = np.random.default_rng(run.seed)
            for _ in range(int(n)):
                run.f(rng.uniform(run.lower, run.upper))
            return "max_iterations", "done"
        """))
    env = {**os.environ, "PYTHONPATH": f"{tmp_path}:{os.environ.get('PYTHONPATH', '')}"}
    out = tmp_path / "r.h5"
    done = optimise("--problem", "hs038", "--optimiser", "python:mysearch:search", "--budget",
                    "40", "--seed", "2", "--out", str(out), "--json", env=env)
    assert done.returncode == 0, done.stderr
    j = json.loads(done.stdout)
    assert j["status"] == "max_evaluations" and j["n_evaluations"] == 40
    assert j["optimiser"] == "python:mysearch:search" and j["f_known_optimum"] == 0
    short = optimise("--problem", "hs038", "--optimiser", "python:mysearch:search", "--set",
                     "python.n=5", "--json", env=env)
    j = json.loads(short.stdout)
    assert (j["status"], j["n_evaluations"], j["options"]) == ("max_iterations", 6, {"n": "5"})
    with h5py.File(out) as f:
        (run,) = f["runs"].values()
        assert run.attrs["n_evaluations"] == 40 and run.attrs["seed"] == 2
    bad = optimise("--problem", "hs038", "--optimiser", "python:nosuchmodule:f", env=env)
    assert bad.returncode == 2 and "nosuchmodule" in bad.stderr


def test_scipy_slsqp_reaches_hs071():
    done = optimise("--problem", "hs071", "--optimiser", "python:vsopt.contrib.scipy:SLSQP",
                    "--budget", "300", "--json")
    assert done.returncode == 0, done.stderr
    j = json.loads(done.stdout)
    assert j["status"] == "converged" and j["n_evaluations"] <= 300
    assert j["f_best"] == pytest.approx(HS071_F, rel=1e-6)
    assert j["max_constraint_violation"] <= 1e-6


@pytest.mark.parametrize("method", ["trust-constr", "COBYLA"])
def test_scipy_constrained_methods_reach_hs035(method):
    s = vsopt.optimise(vsopt.problem("hs035"), f"python:vsopt.contrib.scipy:{method}",
                       budget=2000)
    assert s.f_best == pytest.approx(1 / 9, rel=1e-4)  # HS 35: f* = 1/9 at (4/3, 7/9, 4/9)
    assert s.n_evaluations <= 2000


def test_scipy_bound_methods_on_rosenbrock():
    p = vsopt.problem("rosenbrock2")
    for method in ("L-BFGS-B", "Nelder-Mead", "Powell"):
        s = vsopt.optimise(p, f"python:vsopt.contrib.scipy:{method}", budget=3000)
        assert s.f_best < 1e-6, method  # f* = 0 at (1, 1)


def test_an_unwritable_out_is_refused_before_the_first_evaluation(tmp_path):
    (tmp_path / "counting.py").write_text(textwrap.dedent(f"""
        def search(run):
            open({str(tmp_path / "evaluated")!r}, "w").close()
            run.f(run.x0)
            return "max_iterations", "done"
        """))
    env = {**os.environ, "PYTHONPATH": f"{tmp_path}:{os.environ.get('PYTHONPATH', '')}"}
    missing = tmp_path / "no-such-folder" / "r.h5"
    study = SOURCE_DIR / "studies/thesis/damper_ditch_bump.toml"
    done = optimise("--study", str(study), "--optimiser", "python:counting:search", "--out",
                    str(missing), env=env)
    assert done.returncode == 2 and done.stdout == ""
    assert f"{missing}: --out: cannot be written: its folder" in done.stderr
    # The study itself is an input: never overwritten by a result.
    done = optimise("--study", str(study), "--optimiser", "python:counting:search", "--out",
                    str(study), env=env)
    assert done.returncode == 2 and "is also an input" in done.stderr
    assert not (tmp_path / "evaluated").exists()
    # In Python: vsopt.Run and vsopt.optimise refuse it before x0 is evaluated.
    problem = vsopt.problem("hs071")
    with pytest.raises(ValueError, match="out: cannot be written"):
        vsopt.Run(problem, out=missing)
    with pytest.raises(ValueError, match="out: cannot be written"):
        vsopt.optimise(problem, "lfopc", budget=10, out=missing)


def test_a_study_run_records_what_it_read(tmp_path):
    study = SOURCE_DIR / "studies/thesis/damper_ditch_bump.toml"
    out = tmp_path / "r.h5"
    done = optimise("--study", str(study), "--optimiser", "python:vsopt.contrib.scipy:Powell",
                    "--budget", "5", "--quiet", "--out", str(out))
    assert done.returncode == 0, done.stderr
    with h5py.File(out) as f:
        (run,) = f["runs"].values()
        inputs = run["inputs"]
        roles = [r.decode() for r in inputs["role"][()]]
        assert roles[:2] == ["study", "vehicle"] and "road" in roles
        assert "vsopt.optimise_command" in inputs.attrs["command_line"]
        text = inputs["text"][0].decode()
        assert text == study.read_text()
        assert inputs["sha256"][0].decode() == hashlib.sha256(study.read_bytes()).hexdigest()


def test_refusals_as_the_cpp_families_give_them(tmp_path):
    done = optimise("--problem", "hs071", "--optimiser", "python:vsopt.contrib.scipy:Nelder-Mead")
    assert done.returncode == 2
    assert "does not take inequality constraints (the problem has 1)" in done.stderr
    out = tmp_path / "refused.h5"
    recorded = optimise("--problem", "hs035", "--optimiser", "python:vsopt.contrib.optuna:tpe",
                        "--record-refusal", "--out", str(out), "--json")
    j = json.loads(recorded.stdout)
    assert recorded.returncode == 0 and j["status"] == "refused" and j["n_evaluations"] == 0
    assert "needs finite bounds" in j["message"]


def test_optuna_tpe_is_seeded_and_holds_the_budget():
    p = vsopt.problem("hs023")  # -50 <= x <= 50, five inequalities; f* = 2
    a = vsopt.optimise(p, "python:vsopt.contrib.optuna:tpe", budget=30, seed=4)
    b = vsopt.optimise(p, "python:vsopt.contrib.optuna:tpe", budget=30, seed=4)
    assert a.status == "max_evaluations" and a.n_evaluations == 30
    assert a.f_best == b.f_best
    np.testing.assert_array_equal(a.history["x"], b.history["x"])
    assert a.f_best < a.f_initial or a.max_constraint_violation < 1e-6


def test_python_optimisers_in_a_suite(tmp_path):
    # A small suite of its own (bench/suites/python.toml has the adapters too; its file is checked
    # by Suite.ShippedSuitesAreValid): one task per kind of outcome, each its own process.
    suite = tmp_path / "suite.toml"
    suite.write_text(textwrap.dedent("""
        name = "python-test"
        budget = 40
        studies = ["problem:hs071"]
        optimisers = ["dynamic-q", "python:vsopt.contrib.scipy:SLSQP",
                      "python:vsopt.contrib.scipy:Nelder-Mead"]
        """))
    done = subprocess.run([str(VSOPT_BIN), "suite", "--suite", str(suite), "--out",
                           str(tmp_path / "out"), "--jobs", "2"], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    runs = vsopt.resultfiles.read(tmp_path / "out").runs.set_index("optimiser")
    assert (runs["n_evaluations"] <= 40).all()
    slsqp = runs.loc["python:vsopt.contrib.scipy:SLSQP"]
    assert slsqp["status"] == "converged"
    assert slsqp["f_best"] == pytest.approx(HS071_F, rel=1e-6)
    assert runs.loc["python:vsopt.contrib.scipy:Nelder-Mead", "status"] == "refused"
    # Each Python task, run or refused, records its suite as a built-in one's does (suite/ and the
    # suite file among its inputs, docs/results_schema.md "Provenance").
    digest = hashlib.sha256(suite.read_bytes()).hexdigest()
    for name in ("SLSQP", "Nelder-Mead"):
        optimiser = f"python:vsopt.contrib.scipy:{name}"
        with h5py.File(tmp_path / "out" / f"problem:hs071__{optimiser}__s1.h5") as f:
            ((_, run),) = f["runs"].items()
            recorded = run["suite"].attrs
            assert recorded["name"] == "python-test" and recorded["budget"] == 40
            assert recorded["task_optimiser"] == optimiser and recorded["task_seed"] == 1
            assert recorded["task_study"] == "problem:hs071"
            roles = list(run["inputs/role"].asstr()[:])
            assert roles.count("suite") == 1
            assert run["inputs/sha256"].asstr()[roles.index("suite")] == digest
    # A task started with another digest than its suite file's is refused before any work.
    edited = optimise("--problem", "hs071", "--optimiser", "python:vsopt.contrib.scipy:SLSQP",
                      "--suite-file", str(suite), "--suite-sha256", "0" * 64,
                      "--out", str(tmp_path / "edited.h5"))
    assert edited.returncode == 2, edited.stderr
    assert "changed since the suite started" in edited.stderr
    assert not (tmp_path / "edited.h5").exists()


def test_weights_are_refused_for_a_python_optimiser():
    # --weights scalarise a multi-objective study for a built-in optimiser; a python: one takes a
    # single objective, so they are refused rather than silently dropped.
    done = optimise("--problem", "zdt1", "--optimiser", "python:vsopt.contrib.scipy:SLSQP",
                    "--weights", "1,1")
    assert done.returncode == 2, done.stderr
    assert "--weights" in done.stderr and "python:vsopt.contrib.scipy:SLSQP" in done.stderr


def test_an_instance_reseeds_the_study_for_a_python_optimiser(tmp_path):
    # docs/interface.md §10: --instance reaches the Python process; the run is recorded with it and
    # starts from the value a built-in optimiser sees on the same instance.
    dirt = SOURCE_DIR / "studies" / "thesis" / "damper_dirt_road.toml"
    (tmp_path / "once.py").write_text(textwrap.dedent("""
        def once(run):
            run.f(run.x0)
            return "max_iterations", "one evaluation"
        """))
    env = {**os.environ, "PYTHONPATH": f"{tmp_path}:{os.environ.get('PYTHONPATH', '')}"}
    out = tmp_path / "r.h5"
    done = optimise("--study", str(dirt), "--optimiser", "python:once:once", "--instance", "2",
                    "--out", str(out), "--json", env=env)
    assert done.returncode == 0, done.stderr
    f_python = json.loads(done.stdout)["f_initial"]
    cpp = optimise("--study", str(dirt), "--optimiser", "nlopt:LN_NELDERMEAD", "--instance", "2",
                   "--budget", "1", "--json")
    assert cpp.returncode == 0, cpp.stderr
    assert f_python == json.loads(cpp.stdout)["f_initial"]
    p = vsopt.load_study(dirt, instance=2)
    assert p.evaluate(p.x0).f == f_python
    assert vsopt.load_study(dirt).evaluate(p.x0).f != f_python  # another realisation of the road
    with h5py.File(out) as f:
        ((run_id, run),) = f["runs"].items()
        assert run.attrs["instance"] == 2 and run_id.endswith("__i2")
    with pytest.raises(ValueError):
        vsopt.load_study(dirt, instance=0)

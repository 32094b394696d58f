"""The compiled module (docs/interface.md §13): problems, evaluations and simulations from Python
equal the command line's (`vsopt evaluate --json`, `vsopt simulate --json`, independent
processes) to 1e-12, analytic problems their closed forms, and C++ errors arrive as Python
exceptions carrying the C++ message."""

import json
import resource
import subprocess

import numpy as np
import pytest

import vsopt
from conftest import SOURCE_DIR, VSOPT_BIN

DITCH = SOURCE_DIR / "studies" / "thesis" / "damper_ditch_bump.toml"
SPRINGS = SOURCE_DIR / "studies" / "springs_all_roads.toml"


def cli_json(*args):
    done = subprocess.run([str(VSOPT_BIN), *args, "--json"], capture_output=True, text=True)
    assert done.returncode in (0, 1), done.stderr
    return json.loads(done.stdout)


def close(a, b, tol=1e-12):
    return abs(a - b) <= tol * max(1.0, abs(b))


@pytest.mark.parametrize("study, x", [(DITCH, [1.7, 0.45]), (SPRINGS, None)])
def test_evaluation_equals_the_command_line(study, x):
    p = vsopt.load_study(study)
    x = p.x0 if x is None else np.array(x)
    e = p.evaluate(x)
    ref = cli_json("evaluate", "--study", str(study), "--x", ",".join(repr(v) for v in x))
    assert e.ok and ref["status"] == "ok"
    assert p.variable_names == ref["variables"]
    assert close(e.f, ref["objective"])
    assert p.constraint_names == list(ref["constraints"])
    assert len(e.constraints) == len(ref["constraints"])
    for value, expected in zip(e.constraints, ref["constraints"].values()):
        assert close(value, expected)
    assert set(e.criteria) == set(ref["cases"])
    for case, criteria in ref["cases"].items():
        assert set(e.criteria[case]) == set(criteria)
        for name, expected in criteria.items():
            value = e.criteria[case][name]
            assert (np.isnan(value) and expected is None) or close(value, expected), name


def test_problem_attributes_and_closed_form():
    p = vsopt.problem("hs071")
    # Hock and Schittkowski (1981), problem 71: x0 = (1, 5, 5, 1), 1 <= x <= 5,
    # f = x1 x4 (x1 + x2 + x3) + x3 = 16 at x0; g1 = 25 - x1 x2 x3 x4 <= 0 (feasible form),
    # h = x1^2 + x2^2 + x3^2 + x4^2 - 40 = 0.
    assert p.dimension == 4 and p.n_objectives == 1
    np.testing.assert_array_equal(p.x0, [1, 5, 5, 1])
    np.testing.assert_array_equal(p.lower, [1, 1, 1, 1])
    np.testing.assert_array_equal(p.upper, [5, 5, 5, 5])
    assert sorted(p.constraint_kinds) == ["equality", "inequality"]
    e = p.evaluate([1, 5, 5, 1])
    assert e.ok and e.f == 16.0
    by_kind = dict(zip(p.constraint_kinds, e.constraints))
    assert by_kind["inequality"] == pytest.approx(0.0)  # 25 - 25
    assert by_kind["equality"] == pytest.approx(12.0)  # 52 - 40
    assert p.known_optimum["f"] == pytest.approx(17.0140173, rel=1e-7)
    assert p.study == "problem:hs071"


def test_batch_is_the_evaluations_in_order():
    p = vsopt.load_study(DITCH)
    X = np.array([[1.0, 1.0], [0.5, 2.0], [2.5, 0.3], [1.0, 1.0]])
    batch = p.evaluate_batch(X, threads=2)
    assert [e.f for e in batch] == [p.evaluate(x).f for x in X]
    assert batch[0].f == batch[3].f and batch[0].f != batch[1].f
    with pytest.raises(ValueError, match="designs x variables"):
        p.evaluate_batch(np.ones((3, 3)))


def test_batch_runs_in_lockstep_and_equals_one_by_one_bit_for_bit():
    # One thread: the five designs are one Objective::EvaluateBatch, which a study runs in lockstep
    # (3 designs or more); two threads: parts of 2 (scalar) and 3 (lockstep). Either way each
    # design's values are those of evaluating it alone (docs/interface.md §9).
    p = vsopt.load_study(DITCH)
    X = np.array([[1.0, 1.0], [0.5, 2.0], [2.5, 0.3], [1.7, 0.9], [0.8, 1.4]])
    alone = [p.evaluate(x) for x in X]
    for threads in (1, 2):
        batch = p.evaluate_batch(X, threads=threads)
        for a, b in zip(alone, batch):
            assert b.f == a.f and list(b.constraints) == list(a.constraints)
            assert b.criteria == a.criteria


def test_simulation_equals_the_command_line():
    vehicle = SOURCE_DIR / "model" / "vehicles" / "apc6x6.toml"
    road = SOURCE_DIR / "model" / "roads" / "ditch_bump.toml"
    r = vsopt.simulate(vehicle, road, speed_kmh=20)
    ref = cli_json("simulate", "--vehicle", str(vehicle), "--road", str(road), "--speed", "20")
    assert len(r["time"]) == ref["samples"] == len(r["driver_acceleration"])
    assert isinstance(r["time"], np.ndarray) and r["time"].flags["OWNDATA"] is False  # no copy
    assert r["time"][1] - r["time"][0] == pytest.approx(ref["dt"])
    for name, expected in ref["criteria"].items():
        value = r["criteria"][name]
        assert (np.isnan(value) and expected is None) or close(value, expected), name
    assert len(r["axles"]) == len(ref["static_tyre_force_N"])


def test_errors_are_python_exceptions_with_the_cpp_message(tmp_path):
    missing = tmp_path / "missing.toml"
    done = subprocess.run([str(VSOPT_BIN), "evaluate", "--study", str(missing)],
                          capture_output=True, text=True)
    assert done.returncode == 2
    cpp_message = done.stderr.strip().removeprefix("vsopt: ")
    with pytest.raises(vsopt.InputError) as error:
        vsopt.load_study(missing)
    assert str(error.value) == cpp_message
    with pytest.raises(ValueError, match="hs071 has 4 variables"):
        vsopt.problem("hs071").evaluate([1.0, 2.0])
    with pytest.raises(ValueError, match="hs071"):  # the known problems are listed
        vsopt.problem("no-such-problem")
    with pytest.raises(vsopt.OptionError, match="delta"):
        vsopt.optimise(vsopt.problem("hs071"), "lfopc", settings={"lfopc.delta": -1})


def test_many_evaluations_neither_leak_nor_crash():
    p = vsopt.problem("hs071")
    X = np.random.default_rng(1).uniform(1, 5, size=(2000, 4))

    def rss_kb():
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss

    for x in X[:200]:
        p.evaluate(x).criteria
    before = rss_kb()
    for _ in range(10):
        for x in X:
            e = p.evaluate(x)
            e.constraints
        p.evaluate_batch(X)
    # 40000 evaluations; a leak of even one evaluation's vectors (~100 bytes) would add ~4 MB.
    assert rss_kb() - before < 2000

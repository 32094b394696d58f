"""vsopt.fronts: the exact hypervolume against areas and volumes worked by hand, against
inclusion-exclusion over random point sets, and against the value vsopt's C++ stores in a result
file (pagmo::hypervolume); the hypervolume after each evaluation; the known ZDT fronts against
their closed forms and the published bounds of ZDT3's pieces."""

import subprocess
from itertools import combinations

import numpy as np
import pandas as pd
import pytest

from conftest import VSOPT_BIN
from vsopt import fronts, resultfiles


def inclusion_exclusion(points, reference) -> float:
    """The union of the boxes [p, r] by inclusion-exclusion over every subset (the box of a
    subset's intersection has its corner at the subset's componentwise maximum): exact and
    independent of the sweeps, for a handful of points."""
    p = [q for q in np.asarray(points, float) if np.all(q < reference)]
    total = 0.0
    for size in range(1, len(p) + 1):
        for subset in combinations(p, size):
            total += (-1) ** (size + 1) * np.prod(reference - np.max(subset, axis=0))
    return total


def test_areas_worked_by_hand():
    # (1, 3), (2, 2), (3, 1) against (4, 4): strips 1 x 1 + 1 x 2 + 1 x 3 = 6; a dominated point,
    # a duplicate and a point beyond the reference add nothing.
    points = [[1, 3], [2, 2], [3, 1], [2.5, 2.5], [2, 2], [5, 0.5]]
    assert fronts.hypervolume(points, [4, 4]) == 6.0
    # A point on the reference's edge (f2 = 4) is not strictly below it: nothing.
    assert fronts.hypervolume([[1, 4]], [4, 4]) == 0.0
    assert fronts.hypervolume(np.empty((0, 2)), [4, 4]) == 0.0
    np.testing.assert_array_equal(fronts.nondominated([[1, 3], [2, 2], [2.5, 2.5], [2, 2]]),
                                  [[1, 3], [2, 2]])


def test_volumes_worked_by_hand():
    # One box: 1 x 2 x 3.
    assert fronts.hypervolume([[1, 1, 1]], [2, 3, 4]) == 6.0
    # (0, 0, 1) and (1, 1, 0) from (2, 2, 2): 4 + 2 less their common [1, 2]^3 = 5.
    assert fronts.hypervolume([[0, 0, 1], [1, 1, 0]], [2, 2, 2]) == 5.0
    # The three points one unit in from a corner: 3 x 2 - 3 x 1 + 1 = 4 (inclusion-exclusion by
    # hand); a fourth point they dominate, a copy of one and one outside change nothing.
    corner = [[0, 1, 1], [1, 0, 1], [1, 1, 0]]
    assert fronts.hypervolume(corner, [2, 2, 2]) == 4.0
    assert fronts.hypervolume(corner + [[1, 1, 1], [0, 1, 1], [3, 0, 0]], [2, 2, 2]) == 4.0
    with pytest.raises(ValueError, match="1 to 3 objectives"):
        fronts.hypervolume([[0, 0, 0, 0]], [1, 1, 1, 1])


@pytest.mark.parametrize("k", [2, 3])
def test_random_sets_against_inclusion_exclusion(k):
    rng = np.random.default_rng(7)
    reference = np.full(k, 1.0)
    for _ in range(40):
        n = rng.integers(1, 9)
        points = rng.uniform(0.0, 1.1, size=(n, k))
        if rng.uniform() < 0.3:  # ties in one coordinate, as fronts of real runs have
            points[:, rng.integers(k)] = np.round(points[:, 0], 1)
        expected = inclusion_exclusion(points, reference)
        assert fronts.hypervolume(points, reference) == pytest.approx(expected, rel=1e-12,
                                                                      abs=1e-15)


def test_hypervolume_after_each_evaluation():
    # From (4, 4): (3, 3) gives 1; (5, 5) is beyond the reference; (1, 3) dominates (3, 3):
    # 3 x 1 = 3; (2, 2) infeasible, then feasible: strips 1 x 1 + 2 x 2 = 5; (2, 2) again and the
    # dominated (3, 3) change nothing; a failed evaluation neither.
    history = pd.DataFrame({
        "f1": [3, 5, 1, 2, 2, 2, 3, 0.5], "f2": [3, 5, 3, 2, 2, 2, 3, 0.5],
        "constraint_violation": [0, 0, 0, 0.1, 0, 0, 0, 0],
        "ok": [True] * 7 + [False]})
    evaluations, values = fronts.hypervolume_steps(history, [4, 4])
    np.testing.assert_array_equal(evaluations, [1, 3, 5])
    np.testing.assert_array_equal(values, [1.0, 3.0, 5.0])
    np.testing.assert_array_equal(fronts.at_evaluations((evaluations, values), [1, 2, 4, 8]),
                                  [1.0, 1.0, 3.0, 5.0])
    # Nothing counts at the first evaluation: the curve starts at 0 there.
    evaluations, values = fronts.hypervolume_steps(history.iloc[1:], [4, 4])
    np.testing.assert_array_equal(evaluations, [1, 2, 4])
    np.testing.assert_array_equal(values, [0.0, 3.0, 5.0])


@pytest.mark.parametrize("problem", ["zdt1", "zdt3"])
def test_the_files_hypervolume(tmp_path, problem):
    # vsopt's C++ stores pagmo's exact hypervolume of the run's front; the sweep over that front,
    # and the hypervolume of the history after its last evaluation, agree to 1e-12 relative.
    out = tmp_path / "run.h5"
    done = subprocess.run([str(VSOPT_BIN), "optimise", "--problem", problem, "--optimiser",
                           "pagmo:nsga2", "--budget", "3000", "--seed", "1", "--out", str(out)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    results = resultfiles.read(out)
    run = results.runs.iloc[0]
    front = results.fronts[["f1", "f2"]].to_numpy(float)
    assert len(front) > 10 and run.hypervolume > 0.1
    assert fronts.hypervolume(front, run.reference_point) == pytest.approx(run.hypervolume,
                                                                           rel=1e-12)
    _, values = fronts.hypervolume_steps(results.histories()[run.run_id], run.reference_point)
    assert values[-1] == pytest.approx(run.hypervolume, rel=1e-12)
    assert np.all(np.diff(values) > 0)  # a front only grows


def test_known_zdt_fronts():
    # Closed forms (docs/test_problems.md): ZDT1 f2 = 1 - sqrt(f1), ZDT2 1 - f1^2, ZDT3
    # 1 - sqrt(f1) - f1 sin(10 pi f1).
    np.testing.assert_allclose(fronts.zdt_curve("zdt1", [0, 0.25, 1]), [1, 0.5, 0], atol=1e-15)
    np.testing.assert_allclose(fronts.zdt_curve("zdt2", [0, 0.5, 1]), [1, 0.75, 0], atol=1e-15)
    np.testing.assert_allclose(fronts.zdt_curve("zdt3", [0.25, 0.05]),
                               [0.25, 1 - np.sqrt(0.05) - 0.05], atol=1e-15)
    # ZDT3's five pieces: the f1 ranges published with its front (to ten digits).
    published = [(0.0, 0.0830015349), (0.1822287280, 0.2577623634), (0.4093136748, 0.4538821041),
                 (0.6183967944, 0.6525117038), (0.8233317983, 0.8518328654)]
    np.testing.assert_allclose(fronts.known_pieces("zdt3"), published, atol=1e-10)
    assert fronts.known_pieces("zdt1") == [(0.0, 1.0)] and fronts.known_pieces("hs071") is None
    # The front's hypervolume from (1.1, 1.1): r1 r2 - 1/3 and r1 r2 - 2/3; ZDT3's 1.331763
    # (docs/test_problems.md); each a little above that of 4001 points of its known front (the
    # staircase under the curve leaves out at most the sample's spacing times the height).
    reference = [1.1, 1.1]
    assert fronts.known_hypervolume("zdt1", reference) == pytest.approx(1.21 - 1 / 3, rel=1e-14)
    assert fronts.known_hypervolume("zdt2", reference) == pytest.approx(1.21 - 2 / 3, rel=1e-14)
    assert fronts.known_hypervolume("zdt3", reference) == pytest.approx(1.331763, abs=5e-7)
    for problem in fronts.KNOWN_FRONT_PROBLEMS:
        front = fronts.known_front(problem)
        points = front[~np.isnan(front[:, 0])]
        # None dominates another (ZDT3's piece starts left out: they come back down to the
        # level of the piece before, equal f2 to rounding at a larger f1).
        first = np.isin(points[:, 0], [a for a, _ in fronts.known_pieces(problem)[1:]])
        assert len(fronts.nondominated(points[~first])) == len(points) - first.sum()
        exact = fronts.known_hypervolume(problem, reference)
        sampled = fronts.hypervolume(points, reference)
        assert 0 < exact - sampled < 2e-3
    # Breaks between ZDT3's pieces only.
    assert np.isnan(fronts.known_front("zdt3")[:, 0]).sum() == 4
    assert not np.isnan(fronts.known_front("zdt1")).any()

"""vsopt.stats against hand-computed references (each number below is worked out in the comment
beside it, not taken from the code)."""

import math

import numpy as np
import pandas as pd
import pytest

from conftest import simple_run, write_result_file
from vsopt import resultfiles, stats


def history(f, ok=None, cv=None):
    n = len(f)
    return pd.DataFrame({"f": np.asarray(f, float),
                         "ok": np.ones(n, bool) if ok is None else np.asarray(ok, bool),
                         "constraint_violation": np.zeros(n) if cv is None else np.asarray(cv)})


def test_best_so_far_counts_only_successful_feasible_evaluations():
    # Row 3 failed and row 4 violates the constraints by 1e-3 > 1e-6: neither counts.
    h = history([5, 3, 1, 4, 2], ok=[1, 1, 0, 1, 1], cv=[0, 0, 0, 1e-3, 0])
    np.testing.assert_array_equal(stats.best_so_far(h), [5, 3, 3, 3, 2])
    best = stats.best_so_far(h)
    assert stats.evaluations_to_reach(best, 3.0) == 2
    assert stats.evaluations_to_reach(best, 2.5) == 5
    assert math.isnan(stats.evaluations_to_reach(best, 1.0))
    # Nothing counts before the first feasible evaluation.
    h = history([1, 7, 6], cv=[1.0, 0, 0])
    assert np.isnan(stats.best_so_far(h)[0]) and stats.best_so_far(h)[2] == 6


def test_ecdf_of_evaluations_to_a_target():
    # Runtimes 1, 3, never, 3: none within 0 evaluations, one of four within 1 and 2, three of
    # four from 3 on.
    np.testing.assert_allclose(stats.ecdf([1, 3, np.nan, 3], [0, 1, 2, 3, 4]),
                               [0, 0.25, 0.25, 0.75, 0.75])


def test_ert_with_known_successes():
    # Two runs reach the target after 10 and 20 evaluations, two never do and stop after 100
    # each: (10 + 20 + 100 + 100) / 2 = 115; success rate 2 / 4.
    evaluations, n = [10, 20, np.nan, np.nan], [50, 50, 100, 100]
    assert stats.ert(evaluations, n) == 115.0
    assert stats.success_rate(evaluations) == 0.5
    assert stats.ert([np.nan], [100]) == math.inf
    assert stats.ert([7, 9], [10, 10]) == 8.0  # all succeed: the mean


def test_simulated_restarts_follow_the_geometric_law():
    # One run succeeds after 10 evaluations, one fails after 100. A simulated restart draws one
    # of the two until it draws the success: K failures first with P(K = k) = 2^-(k+1), runtime
    # 10 + 100 K. Its mean is 10 + 100 E[K] = 110 = ERT; P(K <= 2) = 0.875 < 0.9 < P(K <= 3) =
    # 0.9375, so the 90th percentile is 310, and the 10th is 10.
    sample = stats.simulated_restarts([10, np.nan], [10, 100], size=200_000, seed=3)
    k = (sample - 10) / 100
    for value, probability in ((0, 0.5), (1, 0.25), (2, 0.125)):
        assert abs(np.mean(k == value) - probability) < 0.005
    assert abs(sample.mean() / 110 - 1) < 0.02
    e = stats.ert_with_dispersion([10, np.nan], [10, 100], size=20_000)
    assert e["ert"] == 110 and e["p10"] == 10 and e["p90"] == 310
    # Without a success there is no runtime to simulate.
    assert stats.ert_with_dispersion([np.nan], [5])["p90"] == math.inf


def test_data_and_performance_profiles_on_a_toy_table():
    # Three cases; method A solves them in 1, 4 and never, B in 2, never, never.
    cost = pd.DataFrame({"A": [1, 4, np.inf], "B": [2, np.inf, np.inf]})
    data = stats.data_profile(cost, [1, 2, 4])
    # Within 1 evaluation A solved case 1 (1/3), within 4 also case 2 (2/3); B solves case 1
    # with 2 evaluations.
    np.testing.assert_allclose(data.A, [1 / 3, 1 / 3, 2 / 3])
    np.testing.assert_allclose(data.B, [0, 1 / 3, 1 / 3])
    perf = stats.performance_profile(cost, [1, 2, 10])
    # Ratios: case 1 A = 1, B = 2; case 2 A = 1, B = inf; case 3 nobody (inf).
    np.testing.assert_allclose(perf.A, [2 / 3, 2 / 3, 2 / 3])
    np.testing.assert_allclose(perf.B, [0, 1 / 3, 1 / 3])


def test_cost_table_lets_a_deterministic_run_stand_for_every_seed():
    table = pd.DataFrame({
        "study": "s", "case": "", "instance": 1,
        "optimiser": ["det", "rnd", "rnd", "rnd"], "seed": [1, 1, 2, 3],
        stats.tau_column(0.1): [5.0, 3.0, np.nan, 9.0]})
    cost = stats.cost_table(table, 0.1)
    assert list(cost.index.get_level_values("seed")) == [1, 2, 3]
    np.testing.assert_array_equal(cost.det, [5, 5, 5])
    np.testing.assert_array_equal(cost.rnd, [3, np.inf, 9])


def test_rank_sum_exact_small_cases():
    # [1, 2, 3] below all of [4, 5, 6]: U = 0, the most extreme of C(6, 3) = 20 equally likely
    # rank sets; two-sided p = 2 / 20.
    u, p = stats.rank_sum([1, 2, 3], [4, 5, 6])
    assert u == 0 and p == pytest.approx(0.1, abs=1e-12)
    # m = n = 2: U takes 0..4 with counts 1, 1, 2, 1, 1 out of 6; [1, 3] against [2, 4] has
    # U = 1 (3 > 2), two-sided p = 2 P(U <= 1) = 2 * 2 / 6.
    u, p = stats.rank_sum([1, 3], [2, 4])
    assert u == 1 and p == pytest.approx(2 / 3, abs=1e-12)
    # [1, 2] against [3, 4, 5]: 2 / C(5, 2) = 0.2.
    assert stats.rank_sum([1, 2], [3, 4, 5])[1] == pytest.approx(0.2, abs=1e-12)


def test_sign_test_and_holm():
    # Five pairs favour a, one ties (dropped): p = 2 * 2^-5.
    below, above, p = stats.sign_test([1, 1, 1, 1, 1, 2], [2, 2, 2, 2, 2, 2])
    assert (below, above) == (5, 0) and p == pytest.approx(0.0625, abs=1e-12)
    # Holm: sorted 0.01, 0.03, 0.04 times 3, 2, 1 = 0.03, 0.06, 0.04, made monotone: 0.03,
    # 0.06, 0.06, back in the given order.
    np.testing.assert_allclose(stats.holm([0.01, 0.04, 0.03]), [0.03, 0.06, 0.06])
    np.testing.assert_allclose(stats.holm([0.5, 0.9]), [1.0, 1.0])


def test_pairwise_rank_sum_marks_the_better_method_after_holm():
    samples = {"low": [1, 2, 3, 4, 5, 6], "high": [11, 12, 13, 14, 15, 16],
               "also_high": [10.5, 12.5, 13.5, 14.5, 15.5, 16.5], "short": [0, 0]}
    tests = stats.pairwise_rank_sum(samples)
    # "short" has two runs (fewer than three): left out; three pairs remain.
    assert len(tests) == 3
    # low against either high: U = 0, exact p = 2 / C(12, 6) = 2 / 924; Holm over 3 pairs
    # multiplies the smallest by 3 and the next by 2, then keeps them monotone.
    row = tests[(tests.a == "high") & (tests.b == "low")].iloc[0]
    assert row.p == pytest.approx(2 / 924, abs=1e-12)
    assert row["p Holm"] == pytest.approx(3 * 2 / 924, abs=1e-12)
    assert row.better == "low"
    assert tests[(tests.a == "also_high") & (tests.b == "high")].iloc[0].better == ""


def test_quartiles_and_quantile_curves():
    # numpy's linear rule: positions (n - 1) p over 1, 2, 3, 4 give 1.75, 2.5, 3.25.
    assert stats.quartiles([4, 1, 3, 2, np.nan]) == (1.75, 2.5, 3.25)
    # Not yet feasible (+inf) counts as worse than any value: two of three runs have nothing
    # after one evaluation, so the median is +inf; after two, the median of (1, inf, 0.5) is 1.
    curves = np.array([[np.inf, 1.0], [np.inf, np.inf], [2.0, 0.5]])
    q1, q2, q3 = stats.quantile_curves(curves)
    assert q2[0] == math.inf and q2[1] == 1.0 and q3[1] == math.inf


def test_runtimes_on_a_file(tmp_path):
    # One problem, f(x0) = 10; a finds f = 1 = f_L at evaluation 4, b ends at 7. To tau = 0.5
    # (target 1 + 0.5 * 9 = 5.5) a needs 3 evaluations (f = 2), b never gets there; to 0.1
    # (target 1.9) a needs 4. b's gap: (7 - 1) / 9.
    path = write_result_file(tmp_path / "t.h5", [
        simple_run("p__a__s1", "p", "a", [10, 6, 2, 1]),
        simple_run("p__b__s1", "p", "b", [10, 9, 8, 7]),
    ])
    results = resultfiles.read(path)
    table = stats.runtimes(results, taus=(0.5, 0.1)).set_index("optimiser")
    assert table.loc["a", "f_low"] == 1 and table.loc["a", "f_initial"] == 10
    assert table.loc["a", stats.tau_column(0.5)] == 3
    assert table.loc["a", stats.tau_column(0.1)] == 4
    assert np.isnan(table.loc["b", stats.tau_column(0.5)])
    assert table.loc["b", "gap"] == pytest.approx(6 / 9)
    # Fixed budgets: a's best after 1, 2 and 10 evaluations is 10, 6 and 1 (held at its end).
    best = stats.best_at_budgets(results, table.reset_index(), [1, 2, 10])
    np.testing.assert_array_equal(best.loc["p__a__s1"], [10, 6, 1])
    # The runtime ECDF over the targets 0.5 and 0.1: a solves both within 4 evaluations, one
    # within 3; b none.
    frame = stats.runtime_ecdf(results, table.reset_index(), [3, 4], taus=(0.5, 0.1))
    np.testing.assert_allclose(frame.a, [0.5, 1.0])
    np.testing.assert_allclose(frame.b, [0.0, 0.0])
    # By default the ECDF is given at its step points only: 1, where a run reaches a target (3
    # and 4) and the longest run (4); read as a step function it equals the ECDF at every budget.
    steps = stats.runtime_ecdf(results, table.reset_index(), taus=(0.5, 0.1))
    np.testing.assert_array_equal(steps.index, [1, 3, 4])
    every = stats.runtime_ecdf(results, table.reset_index(), np.arange(1, 5), taus=(0.5, 0.1))
    for budget in range(1, 5):
        at = steps.index[steps.index <= budget][-1]
        np.testing.assert_array_equal(steps.loc[at], every.loc[budget])


def test_sign_test_equals_the_exact_binomial_test():
    # The closed form against SciPy's binomtest for every split of up to 12 untied pairs.
    from scipy import stats as scipy_stats
    for n in range(1, 13):
        for below in range(n + 1):
            a = [0.0] * below + [2.0] * (n - below)
            _, _, p = stats.sign_test(a, [1.0] * n)
            assert p == pytest.approx(scipy_stats.binomtest(below, n, 0.5).pvalue, rel=1e-12)

"""`vsopt compare --rank-sum-level`: the C++ rank-sum p-values against SciPy's mannwhitneyu
(an implementation of its own), through result files made from a run of the CI baseline."""

import re
import subprocess

import h5py
import pytest
from scipy import stats as scipy_stats

from conftest import CI_FILE, VSOPT_BIN

TEMPLATE = "problem:hs071__lfopc__s1"


def seeded_file(path, groups):
    """A result file with, per optimiser name, one run per seed with the given f_best (copies of
    a CI run with new ids, seeds and values; the history shifted with f_best, so that the two
    agree as the readers check)."""
    with h5py.File(CI_FILE) as source, h5py.File(path, "w") as f:
        for key, value in source.attrs.items():
            f.attrs[key] = value
        runs = f.create_group("runs")
        for optimiser, values in groups.items():
            for seed, value in enumerate(values, start=1):
                run_id = f"problem:hs071__{optimiser}__s{seed}"
                source.copy(source["runs"][TEMPLATE], runs, name=run_id)
                runs[run_id].attrs["optimiser"] = optimiser
                runs[run_id].attrs["seed"] = seed
                run = runs[run_id]
                old = float(run.attrs["f_best"])
                f = run["history/f"][()]
                shifted = f + (float(value) - old)
                shifted[f == old] = float(value)  # the best row's f is f_best exactly
                run["history/f"][...] = shifted
                run.attrs["f_best"] = float(value)
                run.attrs["f_initial"] = float(run.attrs["f_initial"]) + float(value) - old
    return path


SAMPLES = {
    # exact (no ties, at most 8 values)
    "small": ([1.0, 1.1, 1.2, 1.3], [1.05, 1.25, 1.4, 1.5, 1.6]),
    # ties: the normal approximation with the tie correction
    "ties": ([1.0, 1.0, 2.0, 3.0, 3.0], [2.0, 3.0, 3.0, 4.0, 1.0]),
    # nine values each: the normal approximation
    "large": ([0.1 * i for i in range(9)], [0.1 * i + 0.35 for i in range(9)]),
}


def test_p_values_agree_with_scipy(tmp_path):
    base = seeded_file(tmp_path / "base.h5", {k: v[0] for k, v in SAMPLES.items()})
    cand = seeded_file(tmp_path / "cand.h5", {k: v[1] for k, v in SAMPLES.items()})
    done = subprocess.run([str(VSOPT_BIN), "compare", str(base), str(cand),
                           "--rank-sum-level", "0.05"], capture_output=True, text=True)
    assert done.returncode in (0, 1), done.stderr
    rows = {}
    for line in done.stdout.splitlines():
        m = re.match(r"\| problem:hs071__(\w+) \| (\w+) \| (\d+) \| (\d+) \| [^|]+ \| [^|]+ \| "
                     r"([^|]+) \| ([^|]+) \| ([^|]+) \|", line)
        if m:
            rows[m.group(1)] = (m.group(2), float(m.group(5)), float(m.group(6)),
                                float(m.group(7)))
    assert set(rows) == set(SAMPLES)
    family = []
    for name, (b, c) in SAMPLES.items():
        expected = scipy_stats.mannwhitneyu(c, b, alternative="greater", method="auto")
        verdict, u, p, _ = rows[name]
        assert u == expected.statistic
        assert p == pytest.approx(expected.pvalue, rel=1e-5)  # printed to 6 digits
        family.append(expected.pvalue)
    # Holm over the three groups, and the verdict at 0.05.
    ordered = sorted(family)
    holm = [min(1, max((3 - j) * ordered[j] for j in range(i + 1))) for i in range(3)]
    for name, p in zip(SAMPLES, family):
        _, _, _, p_holm = rows[name]
        assert p_holm == pytest.approx(holm[ordered.index(p)], rel=1e-5)
        assert (rows[name][0] == "WORSE_F") == (p_holm < 0.05)
    assert "Holm-adjusted over the 3 groups, level 0.05" in done.stdout


def test_without_the_level_the_gate_is_run_by_run(tmp_path):
    # The default gate is unchanged: the same candidate fails run by run.
    base = seeded_file(tmp_path / "base.h5", {"small": SAMPLES["small"][0]})
    cand = seeded_file(tmp_path / "cand.h5", {"small": SAMPLES["small"][0][::-1]})
    done = subprocess.run([str(VSOPT_BIN), "compare", str(base), str(cand)],
                          capture_output=True, text=True)
    assert done.returncode == 1 and "WORSE_F" in done.stdout and "groups" not in done.stdout
    done = subprocess.run([str(VSOPT_BIN), "compare", str(base), str(cand), "--rank-sum-level",
                           "0.05"], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout

"""The HTML report (vsopt report --html): its numbers against hand-computed ones, its tables
against the file, its figures as PNG, and its refusals."""

import base64
import re
import struct
import subprocess

import numpy as np
import pytest

from conftest import VSOPT_BIN, simple_run, write_result_file
from vsopt import report


def vsopt(*args):
    return subprocess.run([str(VSOPT_BIN), *map(str, args)], capture_output=True, text=True)


def png_size(data: bytes):
    """Width and height from a PNG's IHDR chunk (PNG specification, section 11.2.2)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


@pytest.fixture
def toy_file(tmp_path):
    # Study "s" on two instances (2 has f(x0) = 20), two optimisers, a seeded one ("r", seeds 1
    # and 2 on instance 1) and a deterministic one ("d"); a two-objective study "mo".
    runs = [
        simple_run("s__d__s1", "s", "d", [10, 6, 2, 1]),
        simple_run("s__r__s1", "s", "r", [10, 9, 8, 7]),
        simple_run("s__r__s2", "s", "r", [10, 4, 3, 3], seed=2),
        simple_run("s__d__s1__i2", "s", "d", [20, 15, 12], instance=2),
        simple_run("s__r__s1__i2", "s", "r", [20, 11], instance=2),
        simple_run("s__x__s1", "s", "x", [], attrs={"status": "refused", "f_initial": np.nan,
                                                     "f_best": np.nan}),
        {"run_id": "mo__n__s1", "attrs": {"study": "mo", "optimiser": "n", "f_initial": np.nan},
         "variable_names": ["a"], "objective_names": ["comfort", "force"],
         "history": {"f": [[3.0, 1.0], [2.0, 2.0], [1.0, 4.0]]},
         "front": {"f": [[3.0, 1.0], [2.0, 2.0], [1.0, 4.0]], "hypervolume": 8.0,
                   "reference_point": [4.0, 5.0]}},
        # Three objectives: (1, 1, 1), then the three points one unit in from the corner of
        # (2, 2, 2), which dominate it: 1, 2, 2 + 2 - 1, 4 (inclusion-exclusion by hand).
        {"run_id": "mo3__n__s1", "attrs": {"study": "mo3", "optimiser": "n", "f_initial": np.nan},
         "variable_names": ["a"], "objective_names": ["comfort", "force", "travel"],
         "history": {"f": [[1.0, 1.0, 1.0], [0.0, 1.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 0.0]]},
         "front": {"f": [[0.0, 1.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 0.0]], "hypervolume": 4.0,
                   "reference_point": [2.0, 2.0, 2.0]}},
    ]
    return write_result_file(tmp_path / "toy.h5", runs)


def test_page_numbers_tables_and_figures(toy_file, tmp_path):
    page_dir = tmp_path / "page"
    done = vsopt("report", toy_file, "--html", page_dir, "--csv", page_dir)
    assert done.returncode == 0, done.stderr
    page = (page_dir / "index.html").read_text()
    numbers = report.read_numbers(page_dir / "index.html")

    # f_L and f(x0) per problem: instance 1 has f(x0) = 10 and the lowest f 1 (d); instance 2
    # has 20 and 11 (r).
    problems = {(p["study"], p["instance"]): p for p in numbers["problems"]}
    assert problems[("s", 1)]["f_low"] == 1 and problems[("s", 1)]["f_initial"] == 10
    assert problems[("s", 2)]["f_low"] == 11 and problems[("s", 2)]["f_initial"] == 20
    # To tau = 0.1 (instance 1: target 1.9; instance 2: 11.9): d needs 4 on instance 1 and
    # never gets there on 2; r seed 2 stops at 3 > 1.9; r on instance 2 needs 2.
    runs = numbers["runs"]
    assert runs["s__d__s1"]["evals"]["0.1"] == 4
    assert runs["s__d__s1__i2"]["evals"]["0.1"] is None
    assert runs["s__r__s2"]["evals"]["0.1"] is None
    assert runs["s__r__s1__i2"]["evals"]["0.1"] == 2
    # The gap of r seed 1 on instance 1: (7 - 1) / 9; of d on instance 2: (12 - 11) / 9.
    assert runs["s__r__s1"]["gap"] == pytest.approx(6 / 9)
    assert runs["s__d__s1__i2"]["gap"] == pytest.approx(1 / 9)
    # Per optimiser over seeds and instances, tau = 0.1: d solved 1 of 2 runs with 4 + 3
    # evaluations spent, ERT 7; r solved 1 of 3 with 4 + 4 + 2, ERT 10.
    summary = numbers["groups"]["s"]["summary"]["columns"]
    index = numbers["groups"]["s"]["summary"]["index"]
    d, r = index.index("d"), index.index("r")
    assert summary["success τ=0.1"][d] == 0.5 and summary["ERT τ=0.1"][d] == 7
    assert summary["success τ=0.1"][r] == pytest.approx(1 / 3) and summary["ERT τ=0.1"][r] == 10
    # Data profile at tau = 0.1 over the cases (problem, seed): instance 1 has seeds 1 and 2
    # (d stands for both), instance 2 seed 1: three cases. d solves one case of instance 1...
    # twice (seeds 1 and 2, at 4 evaluations): 2/3 from 4 evaluations on; r solves instance 2
    # at 2 evaluations: 1/3.
    profile = numbers["overview"]["data_profiles"]["0.1"]

    def at(name, budget):  # the profile is a step function given at its step points
        index = np.asarray(profile["index"])
        return profile["columns"][name][int(np.nonzero(index <= budget)[0][-1])]

    assert at("d", 3) == 0 and at("d", 4) == pytest.approx(2 / 3)
    assert at("r", 1) == 0 and at("r", 2) == pytest.approx(1 / 3)
    # The optimiser that refused the study solved none of its cases.
    assert max(profile["columns"]["x"]) == 0
    # Fronts: the hypervolume the file records; the history's after its last evaluation, by
    # the sweep: (1, 4), (2, 2), (3, 1) from (4, 5): 1 x 1 + 1 x 3 + 1 x 4 = 8.
    mo, mo3 = numbers["groups"]["mo"], numbers["groups"]["mo3"]
    assert mo["hypervolume"]["n"] == [8.0, 8.0, 8.0]
    assert mo["hypervolume_ends"] == {"mo__n__s1": [8.0, 8.0]}
    assert mo["reference_point"] == [4.0, 5.0] and mo["known_hypervolume"] is None
    assert mo3["hypervolume_ends"] == {"mo3__n__s1": [4.0, 4.0]}
    for title in ("mo: fronts and hypervolume", "mo3: fronts", "mo3: hypervolume"):
        assert f'alt="{title}"' in page
    hypervolume_tables = re.findall(r'<table class="hypervolume">(.*?)</table>', page)
    assert len(hypervolume_tables) == 2 and all(t.count("<tr") == 2 for t in hypervolume_tables)

    # One table per (study, case) holding every run of it, refused ones included.
    tables = re.findall(r'<table class="runs" data-study="([^"]*)" data-case="([^"]*)" '
                        r'data-runs="(\d+)">(.*?)</table>', page)
    counts = {study: (int(n), body.count("<tr") - 1) for study, _, n, body in tables}
    assert counts == {"s": (6, 6), "mo": (1, 1), "mo3": (1, 1)}
    # Every figure an embedded PNG of the size the page gives it.
    images = re.findall(r'<img src="data:image/png;base64,([^"]+)" width="(\d+)" '
                        r'height="(\d+)"', page)
    assert len(images) == page.count("<img") >= 5
    for data, width, height in images:
        assert png_size(base64.b64decode(data)) == (int(width), int(height))
    # Provenance: every attribute of every run.
    assert 'id="run-mo--n--s1"' in page and "hypervolume" in page
    # The CSV tables beside the page, linked from it.
    assert (page_dir / "runs.csv").exists() and 'href="history.csv"' in page


def test_refusals_and_missing_packages(toy_file, tmp_path, capsys, monkeypatch):
    done = vsopt("report", tmp_path / "missing.h5", "--html", tmp_path / "p")
    assert done.returncode == 2 and "no file or folder" in done.stderr
    not_results = tmp_path / "text.h5"
    not_results.write_text("x")
    done = vsopt("report", not_results, "--html", tmp_path / "p")
    assert done.returncode == 2 and "text.h5: /: not an HDF5 file" in done.stderr
    done = vsopt("report", toy_file, "--html", toy_file)
    assert done.returncode == 2 and "is a file, not a folder" in done.stderr
    assert not (tmp_path / "p").exists()
    # A module that is not installed: the line names the Debian package.
    monkeypatch.setitem(report.REQUIRED, "vsopt_no_such_module", "python3-no-such-package")
    assert report.main([str(toy_file), "--html", str(tmp_path / "q")]) == 1
    assert "apt-get install python3-no-such-package" in capsys.readouterr().err
    assert not (tmp_path / "q").exists()

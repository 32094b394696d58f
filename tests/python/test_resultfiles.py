"""vsopt.resultfiles against the raw HDF5 (h5py) and against files written here by hand."""

import hashlib
import re
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pytest

from conftest import CI_FILE, simple_run, write_result_file
from vsopt import resultfiles


def test_reads_every_run_and_history_row_of_the_ci_baseline():
    results = resultfiles.read(CI_FILE)
    with h5py.File(CI_FILE) as f:
        ids = sorted(f["runs"])
        assert list(results.runs.run_id) == ids
        rows = sum(f["runs"][i]["history/f"].shape[0] for i in ids)
        assert len(results.history) == rows
        run = f["runs"]["problem:hs071__lfopc__s1"]
        mine = results.histories()["problem:hs071__lfopc__s1"]
        np.testing.assert_array_equal(mine.f, run["history/f"][()])
        np.testing.assert_array_equal(mine[["x1", "x2", "x3", "x4"]], run["history/x"][()])
        assert list(mine.kind) == list(run["history/kind"].asstr()[()])
        assert list(mine.evaluation) == list(range(1, len(mine) + 1))
        row = results.runs.set_index("run_id").loc["problem:hs071__lfopc__s1"]
        for key in ("f_best", "n_evaluations", "status", "optimiser", "message"):
            assert row[key] == run.attrs[key]
        np.testing.assert_array_equal(row.x_best, run["x_best"][()])
        assert row.options == dict(run["options"].attrs)
    # Runs recorded before instances existed are instance 1 (docs/interface.md §10).
    assert set(results.runs.instance) == {1}
    assert results.fronts.empty and results.objective_names() == []


def texts(values):
    return np.array(values, dtype=h5py.string_dtype())


def test_instances_fronts_and_provenance(tmp_path):
    # A run with an instance, a two-objective run with its front, and its provenance (an input
    # file's text and SHA-256, a group the reader does not know).
    f2 = np.array([[3.0, 1.0], [2.0, 2.0], [1.0, 4.0]])
    runs = [
        simple_run("s__a__s1__i2", "s", "a", [3, 2, 1], instance=2),
        {"run_id": "mo__nsga2__s1", "attrs": {"study": "mo", "optimiser": "pagmo:nsga2"},
         "variable_names": ["a"], "objective_names": ["comfort", "tyre_force"],
         "history": {"f": f2},
         "front": {"f": f2[1:], "hypervolume": 5.0, "reference_point": [4.0, 5.0]},
         "extra": {"inputs/role": texts(["study"]), "inputs/path": texts(["mo.toml"]),
                   "inputs/text": texts(['name = "mo"\n']),
                   # sha256sum of the text above
                   "inputs/sha256": texts([hashlib.sha256(b'name = "mo"\n').hexdigest()]),
                   "lineage/parent": "run 7"}},
    ]
    path = write_result_file(tmp_path / "t.h5", runs)
    with h5py.File(path, "a") as f:
        f["runs/mo__nsga2__s1/inputs"].attrs["command_line"] = "vsopt optimise ..."
    results = resultfiles.read(path)
    runs = results.runs.set_index("run_id")
    assert runs.loc["s__a__s1__i2", "instance"] == 2
    assert runs.loc["mo__nsga2__s1", "instance"] == 1
    assert runs.loc["mo__nsga2__s1", "objective_names"] == ["comfort", "tyre_force"]
    assert runs.loc["mo__nsga2__s1", "hypervolume"] == 5.0
    np.testing.assert_array_equal(runs.loc["mo__nsga2__s1", "reference_point"], [4, 5])
    h = results.histories()["mo__nsga2__s1"]
    np.testing.assert_array_equal(h.f1, f2[:, 0])
    np.testing.assert_array_equal(h.f2, f2[:, 1])
    np.testing.assert_array_equal(h.f, f2[:, 0])  # the first objective, as f_best holds it
    assert results.objective_names() == ["comfort", "tyre_force"]
    front = results.fronts[results.fronts.run_id == "mo__nsga2__s1"]
    np.testing.assert_array_equal(front[["f1", "f2"]], f2[1:])
    prov = results.provenance["mo__nsga2__s1"]
    assert prov["/runs/mo__nsga2__s1/inputs"]["command_line"] == "vsopt optimise ..."
    assert prov["/runs/mo__nsga2__s1/inputs/text"]["value"] == ['name = "mo"\n']
    assert prov["/runs/mo__nsga2__s1/lineage/parent"]["value"] == "run 7"
    assert prov["/runs/mo__nsga2__s1/front"]["hypervolume"] == 5.0
    assert prov["/runs/mo__nsga2__s1"]["optimiser"] == "pagmo:nsga2"


def test_csv_tables_give_the_values_back(tmp_path):
    results = resultfiles.read(CI_FILE)
    written = resultfiles.write_csv(results, tmp_path / "csv")
    assert [p.name for p in written] == ["runs.csv", "history.csv"]
    runs = pd.read_csv(tmp_path / "csv" / "runs.csv", float_precision="round_trip",
                       keep_default_na=False, na_values=[""])
    history = pd.read_csv(tmp_path / "csv" / "history.csv", float_precision="round_trip")
    assert len(runs) == len(results.runs) == 30
    assert len(history) == len(results.history)
    # 17 significant digits: the doubles come back exactly.
    np.testing.assert_array_equal(history.f.to_numpy(), results.history.f.to_numpy())
    np.testing.assert_array_equal(runs.f_best.to_numpy(), results.runs.f_best.to_numpy())
    row = runs.set_index("run_id").loc["problem:hs071__lfopc__s1"]
    x_best = [float(v) for v in row.x_best.split(";")]
    np.testing.assert_array_equal(
        x_best, results.runs.set_index("run_id").loc["problem:hs071__lfopc__s1", "x_best"])
    assert "delta=" in row.options


def test_refuses_what_is_not_a_result_file(tmp_path):
    text = tmp_path / "notes.h5"
    text.write_text("not hdf5")
    with pytest.raises(resultfiles.ResultFileError, match="notes.h5: /: not an HDF5 file"):
        resultfiles.read(text)
    with h5py.File(tmp_path / "empty.h5", "w"):
        pass
    with pytest.raises(resultfiles.ResultFileError, match="/runs: missing"):
        resultfiles.read(tmp_path / "empty.h5")
    path = write_result_file(tmp_path / "short.h5", [simple_run("r", "s", "a", [3, 2])])
    with h5py.File(path, "a") as f:
        f["runs/r"].attrs["n_evaluations"] = 3
    with pytest.raises(resultfiles.ResultFileError, match="2 rows but n_evaluations is 3"):
        resultfiles.read(path)
    with pytest.raises(FileNotFoundError):
        resultfiles.read(tmp_path / "missing.h5")


def test_reads_a_suite_folder_and_refuses_a_run_twice(tmp_path):
    folder = tmp_path / "suite"
    (folder / "deep").mkdir(parents=True)
    write_result_file(folder / "one.h5", [simple_run("r1", "s", "a", [2, 1])])
    write_result_file(folder / "deep" / "two.h5", [simple_run("r2", "s", "b", [2, 1.5])])
    results = resultfiles.read(folder)
    assert list(results.runs.run_id) == ["r1", "r2"]
    write_result_file(folder / "three.h5", [simple_run("r1", "s", "a", [2, 1])])
    with pytest.raises(resultfiles.ResultFileError, match="duplicate run id"):
        resultfiles.read(folder)


def test_refuses_a_run_that_breaks_the_layout_naming_the_object(tmp_path):
    # Each defect of issue 10 that merge and report used to copy on, on a run of the CI baseline.
    def defective(name, edit):
        path = tmp_path / f"{name}.h5"
        with h5py.File(CI_FILE) as source, h5py.File(path, "w") as f:
            for k, v in source.attrs.items():
                f.attrs[k] = v
            source.copy(source["runs/problem:hs071__lfopc__s1"], f.create_group("runs"), name="r")
            edit(f["runs/r"])
        return path

    def replace(path, value):
        def edit(run):
            del run[path]
            run[path] = value
        return edit

    def best_of_row(k):  # the summary's best point moved to history row k
        def edit(run):
            h = run["history"]
            run.attrs["f_best"] = h["f"][k]
            run.attrs["max_constraint_violation"] = h["constraint_violation"][k]
            replace("x_best", h["x"][k])(run)
        return edit

    def extra_row(run):
        replace("history/f", np.append(run["history/f"][()], 1.0))(run)

    cases = [
        ("no_f_best", lambda run: run.attrs.__delitem__("f_best"), "/runs/r: attribute 'f_best'"),
        ("extra_row", extra_row, "/runs/r/history/f: 101 rows but n_evaluations is 100"),
        ("text_f", replace("history/f", np.array(["1"] * 100, dtype=h5py.string_dtype())),
         "/runs/r/history/f: not numeric"),
        ("short_x_best", replace("x_best", np.zeros(3)),
         r"/runs/r/x_best: shape \(3,\) for 4 variables"),
        ("no_kind", lambda run: run.__delitem__("history/kind"), "/runs/r/history/kind: missing"),
        # The summary against its history (the same rule as the C++ reader's).
        ("f_best_of_no_row", lambda run: run.attrs.__setitem__("f_best", 70.0),
         "/runs/r@f_best: 70.0 with max_constraint_violation .* is no successful row"),
        ("f_best_beaten", best_of_row(15),
         "/runs/r@f_best: 178.16.*, but history row 0 has f"),
        ("x_best_elsewhere", replace("x_best", np.array([1.0, 4.0, 4.0, 1.0])),
         "/runs/r@f_best: .* at x_best is no successful row"),
        ("n_failed", lambda run: run.attrs.__setitem__("n_failed_evaluations", 3),
         "/runs/r@n_failed_evaluations: 3, but the history has 0 failed rows"),
        ("no_success", lambda run: (replace("history/ok", np.zeros(100, np.int64))(run),
                                    run.attrs.__setitem__("n_failed_evaluations", 100)),
         "/runs/r@f_best: 76.36.*, but no history row succeeded"),
    ]
    for name, edit, message in cases:
        path = defective(name, edit)
        for history in (True, False):  # the summaries alone are checked as strictly
            with pytest.raises(resultfiles.ResultFileError, match=message):
                resultfiles.read(path, history=history)
    # The untouched copy reads.
    assert len(resultfiles.read(defective("intact", lambda run: None)).runs) == 1


def test_refuses_defective_provenance_as_the_command_line_does(tmp_path):
    # The provenance defects of the hostile corpus (tests/hostile/result/make_files.py), which
    # merge, compare and report refuse: the Python reader names the same object.
    import sys
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "hostile" / "result"))
    import make_files
    provenance = ["budget_negative", "budget_text", "setting_not_harness", "setting_not_text",
                  "input_text_edited", "input_columns_short", "known_x_short",
                  "suite_without_file"]
    for name in provenance:
        key = make_files.DEFECTS[name][1]
        path = tmp_path / f"{name}.h5"
        make_files.write_defective(name, path)
        with pytest.raises(resultfiles.ResultFileError, match=re.escape(key)) as error:
            resultfiles.read(path, history=False)
        assert str(path) in str(error.value)

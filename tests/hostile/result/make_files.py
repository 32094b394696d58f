"""The defective result files of the `result` cases: one run of the CI baseline with one defect,
written with h5py (independently of vsopt's writer). run_corpus.py writes a case's file into its
work folder when the case says `result_defect = "<name>"`, so no binary file is committed.
Run this to write the cases' case.toml files again after adding a defect:

    /usr/bin/python3 tests/hostile/result/make_files.py
"""

import hashlib
from pathlib import Path

import h5py
import numpy as np

HERE = Path(__file__).resolve().parent
SOURCE = HERE.parents[2] / "results" / "reference" / "ci.h5"
RUN = "problem:hs071__lfopc__s1"  # 100 evaluations, 4 variables


def strings(values):
    return np.array(list(values), dtype=h5py.string_dtype())


def delete(path):
    return lambda run: run.__delitem__(path)


def delete_attribute(name):
    return lambda run: run.attrs.__delitem__(name)


def replace(path, value):
    def edit(run):
        del run[path]
        run[path] = value
    return edit


def set_attribute(name, value):
    return lambda run: run.attrs.__setitem__(name, value)


def extra_history_row(run):
    f = run["history/f"][()]
    replace("history/f", np.append(f, f[-1]))(run)


def best_of_a_worse_row(run):
    """The summary's best point moved to a successful row that a row of lower violation and
    lower f beats (the row of the highest f among those of more violation than the best's)."""
    h = run["history"]
    f, violation = h["f"][()], h["constraint_violation"][()]
    ok = h["ok"][()] != 0
    best = int(np.flatnonzero(f == run.attrs["f_best"])[0])
    worse = np.flatnonzero(ok & (violation > violation[best]))
    k = int(worse[np.argmax(f[worse])])
    assert f[k] > f[best]
    run.attrs["f_best"] = f[k]
    run.attrs["max_constraint_violation"] = violation[k]
    replace("x_best", h["x"][k])(run)


def shift_x_best(run):
    x = run["x_best"][()]
    x[0] += 0.5
    replace("x_best", x)(run)


def new_group(run, name):
    """The group `name` of the run, empty: the one the baseline recorded, if any, is replaced."""
    if name in run:
        del run[name]
    return run.create_group(name)


def add_inputs(role, path, text, sha=None):
    """An inputs/ group of one file (docs/results_schema.md, "Provenance"), in place of the
    run's own."""
    def edit(run):
        g = new_group(run, "inputs")
        g.attrs["command_line"] = "vsopt optimise --problem hs071"
        digest = sha if sha is not None else hashlib.sha256(text.encode()).hexdigest()
        for key, value in (("role", role), ("path", path), ("sha256", digest), ("text", text)):
            g[key] = strings([value])
    return edit


def add_settings(key, value):
    def edit(run):
        run.require_group("settings").attrs[key] = value
    return edit


def add_known_optimum(x):
    def edit(run):
        g = new_group(run, "known_optimum")
        g.attrs["f"] = 17.0140173
        g.attrs["source"] = "Hock and Schittkowski (1981), problem 71"
        g["x"] = np.asarray(x, float)
    return edit


def add_suite(run):
    g = new_group(run, "suite")
    g.attrs["name"] = "ci"
    g.attrs["budget"] = 100
    g["seeds"] = np.array([1], np.int64)
    g["instances"] = np.array([1], np.int64)
    g["studies"] = strings(["problem:hs071"])
    g["optimisers"] = strings(["lfopc"])
    g["settings"] = strings([])
    g.attrs["task_study"] = "problem:hs071"
    g.attrs["task_optimiser"] = "lfopc"
    g.attrs["task_seed"] = 1
    g.attrs["task_instance"] = 1
    g["task_settings"] = strings([])


def inputs_short_column(run):
    add_inputs("study", "s.toml", "name = \"s\"\n")(run)
    replace("inputs/sha256", strings([]))(run)


# case folder -> (what, the key the message must name, the defect)
DEFECTS = {
    "f_best_missing": ("no f_best attribute", "f_best", delete_attribute("f_best")),
    "f_best_text": ("f_best is a string", "f_best", set_attribute("f_best", "76.4")),
    "n_evaluations_missing": ("no n_evaluations attribute", "n_evaluations",
                              delete_attribute("n_evaluations")),
    "n_evaluations_negative": ("n_evaluations of -1", "n_evaluations",
                               set_attribute("n_evaluations", -1)),
    "history_extra_row": ("101 history/f rows for n_evaluations 100", "history/f",
                          extra_history_row),
    "history_fewer_rows": ("n_evaluations 101 for 100 history rows", "history",
                           set_attribute("n_evaluations", 101)),
    "history_f_text": ("history/f holds strings", "history/f",
                       replace("history/f", strings(["1.0"] * 100))),
    "history_kind_missing": ("no history/kind", "history/kind", delete("history/kind")),
    "history_kind_unknown": ("a history/kind that is not a kind", "history/kind",
                             replace("history/kind", strings(["value"] * 99 + ["guess"]))),
    "history_missing": ("no history group", "history", delete("history")),
    "history_x_columns": ("history/x with 3 columns for 4 variables", "history/x",
                          replace("history/x", np.zeros((100, 3)))),
    "history_ok_text": ("history/ok holds strings", "history/ok",
                        replace("history/ok", strings(["1"] * 100))),
    "x_best_short": ("x_best of 3 values for 4 variables", "x_best",
                     replace("x_best", np.zeros(3))),
    "x_best_long": ("x_best of 5 values for 4 variables", "x_best",
                    replace("x_best", np.zeros(5))),
    "lower_short": ("lower of 2 values for 4 variables", "lower", replace("lower", np.zeros(2))),
    "criteria_best_short": ("criteria_best with fewer values than criterion_names",
                            "criteria_best", replace("criteria_best", np.zeros(3))),
    "status_unknown": ("a status that is not a status", "status",
                       set_attribute("status", "finished")),
    "seed_negative": ("a seed of -1", "seed", set_attribute("seed", -1)),
    "study_missing": ("no study attribute", "study", delete_attribute("study")),
    "f_best_of_no_row": ("an f_best that no history row has", "f_best",
                         set_attribute("f_best", 70.0)),
    "f_best_beaten": ("a best point that a history row beats (lower f, lower violation)",
                      "f_best", best_of_a_worse_row),
    "x_best_of_no_row": ("an x_best that is not the x of the best row", "x_best", shift_x_best),
    "f_best_without_success": ("an f_best although every history row failed", "f_best",
                               lambda run: (replace("history/ok", np.zeros(100, np.int64))(run),
                                            set_attribute("n_failed_evaluations", 100)(run))),
    "n_failed_wrong": ("n_failed_evaluations 3 for a history of no failed row",
                       "n_failed_evaluations", set_attribute("n_failed_evaluations", 3)),
    # The provenance (docs/results_schema.md, "Provenance"), when present, must be whole.
    "budget_negative": ("a budget of -1", "budget", set_attribute("budget", -1)),
    "budget_text": ("a budget that is a string", "budget", set_attribute("budget", "100")),
    "setting_not_harness": ("an optimiser option among the harness and stop settings",
                            "settings", add_settings("lfopc.delta", "0.5")),
    "setting_not_text": ("a harness setting that is a number, not text", "harness.threads",
                         add_settings("harness.threads", 1)),
    "input_text_edited": ("an input file whose text is not the one its sha256 was taken of",
                          "inputs/sha256",
                          add_inputs("study", "s.toml", "name = \"s\"\n",
                                     hashlib.sha256(b'name = "t"\n').hexdigest())),
    "input_columns_short": ("input columns of different lengths", "inputs",
                            inputs_short_column),
    "known_x_short": ("a known optimum x of 3 values for 4 variables", "known_optimum/x",
                      add_known_optimum([1.0, 4.743, 3.82115])),
    "suite_without_file": ("a suite task whose inputs hold no suite file", "inputs",
                           lambda run: (add_inputs("study", "s.toml", "")(run), add_suite(run))),
}


# The commands that read result files; merge takes every defect, report and compare the ones
# issue 10 found copied on.
COMMANDS = {
    "merge": (["merge", "run.h5", "--out", "merged.h5"], list(DEFECTS)),
    "report": (["report", "run.h5"], ["f_best_missing", "history_extra_row", "history_f_text",
                                      "x_best_short", "history_kind_missing", "f_best_beaten"]),
    "compare": (["compare", "{root}/results/reference/ci.h5", "run.h5"],
                ["f_best_missing", "history_extra_row", "history_f_text", "x_best_short",
                 "history_kind_missing", "f_best_of_no_row", "input_text_edited",
                 "budget_negative"]),
}


def write_defective(name: str, path: Path) -> None:
    """The run of the CI baseline with defect `name` as the result file `path`."""
    defect = DEFECTS[name][2]
    with h5py.File(SOURCE) as source, h5py.File(path, "w") as f:
        for k, v in source.attrs.items():
            f.attrs[k] = v
        runs = f.create_group("runs")
        source.copy(source["runs"][RUN], runs, name=RUN)
        defect(runs[RUN])


def main():
    for command, (args, names) in COMMANDS.items():
        for name in names:
            what, key = DEFECTS[name][:2]
            folder = HERE / f"{command}_{name}"
            folder.mkdir(exist_ok=True)
            (folder / "case.toml").write_text(
                f'what = "{what}: {command} refuses the file"\n'
                f"args = {args!r}\n".replace("'", '"') +
                "status = 2\n"
                f'names = ["run.h5", "{key}"]\n'
                f'result_defect = "{name}"\n' +
                ('absent = ["merged.h5"]\n' if command == "merge" else ""))


if __name__ == "__main__":
    main()

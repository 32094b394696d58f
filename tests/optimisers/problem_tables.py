#!/usr/bin/env python3
"""The problem tables of optimisers/README.md, made from the rows of the problem-table runner
(tests/optimisers/problem_table.hpp: one `TABLE key=value ...` line per case).

    problem_tables.py --run build/tests/test_optimisers --write optimisers/README.md
    problem_tables.py --rows DIR --newer-than build/tests/test_optimisers --check optimisers/README.md

--run runs the binary's ProblemTable cases and reads their rows; --rows reads the *.row files a
test run left in DIR (CTest's docs.optimiser_tables: every optimisers.* test sets
VSOPT_TABLE_ROWS), ignoring those older than --newer-than. --write puts the tables between their
markers in the README; --check exits 1 with a diff where the README's tables differ.
"""
import argparse
import difflib
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

MARK = "<!-- problem_tables.py {} {} -->"


def parse(line):
    fields = dict(part.split("=", 1) for part in line.split()[1:])
    fields.setdefault("options", "")  # "m=0.2,crossover=sbx": the options the case set
    for key in ("evaluations", "iterations", "problem_index"):
        fields[key] = int(fields[key])
    for key in ("f", "relative_error", "violation"):
        fields[key] = float(fields[key])
    return fields


def read_rows(directory, newer_than):
    limit = os.path.getmtime(newer_than) if newer_than else 0.0
    rows = []
    for path in sorted(Path(directory).glob("*.row")):
        if path.stat().st_mtime >= limit:
            rows += [parse(l) for l in path.read_text().splitlines() if l.startswith("TABLE ")]
    return rows


def run_rows(binary):
    with tempfile.TemporaryDirectory() as directory:
        env = dict(os.environ, VSOPT_TABLE_ROWS=directory)
        subprocess.run([binary, "--gtest_filter=*/ProblemTable.*", "--gtest_brief=1"], env=env,
                       check=False, stdout=subprocess.DEVNULL)
        return read_rows(directory, None)


def ratio(r):
    return f"{r:.2f}" if r < 0.2 else f"{r:.1f}"


def snyman_table(rows):
    """LFOPC and Dynamic-Q on every problem: evals/it/rel per gradient, and LFOPC it / DQ it."""
    cell = {(r["optimiser"], r["problem"], r["gradient"]): r for r in rows}
    problems = sorted({(r["problem_index"], r["problem"]) for r in rows
                       if r["optimiser"] in ("lfopc", "dynamic-q")})
    out = ["| problem | LFOPC exact evals/it/rel | LFOPC FD evals/it/rel | DQ exact evals/it/rel "
           "| DQ FD evals/it/rel | it ratio exact | it ratio FD |",
           "|---|---|---|---|---|---|---|"]
    for _, problem in problems:
        line = [problem]
        for optimiser in ("lfopc", "dynamic-q"):
            for gradient in ("exact", "fd"):
                r = cell.get((optimiser, problem, gradient))
                line.append("missing" if r is None else
                            f"{r['evaluations']}/{r['iterations']}/{r['relative_error']:.1e}" +
                            ("*" if r["expected"] == "other_local_solution" else ""))
        for gradient in ("exact", "fd"):
            a, b = cell.get(("lfopc", problem, gradient)), cell.get(("dynamic-q", problem, gradient))
            line.append("missing" if a is None or b is None else
                        ratio(a["iterations"] / b["iterations"]))
        out.append("| " + " | ".join(line) + " |")
    return out


def method_table(rows, with_options):
    """One line per optimiser (and options set), one column per problem: relative error /
    evaluations, † for an expected failure."""
    problems = sorted({(r["problem_index"], r["problem"]) for r in rows})
    cell = {(r["optimiser"], r["options"], r["problem"]): r for r in rows}
    out = ["| optimiser | " + ("options | " if with_options else "") +
           " | ".join(p for _, p in problems) + " |",
           "|---|" + ("---|" if with_options else "") + "---|" * len(problems)]
    for optimiser, options in sorted({(r["optimiser"], r["options"]) for r in rows}):
        line = [optimiser] + ([options.replace(",", ", ")] if with_options else [])
        for _, problem in problems:
            r = cell.get((optimiser, options, problem))
            line.append("" if r is None else f"{r['relative_error']:.1e} / {r['evaluations']}" +
                        (" †" if r["expected"] != "none" else ""))
        out.append("| " + " | ".join(line) + " |")
    return out


def adapter_table(rows):
    """The library adapters (NLopt, Ipopt, Ceres) on the problems each runs."""
    rows = [dict(r, options="") for r in rows
            if r["optimiser"] not in ("lfopc", "dynamic-q") and
            not r["optimiser"].startswith("pagmo:")]
    return method_table(rows, with_options=False)


def pagmo_table(rows):
    """The pagmo methods, a line per method and options set."""
    return method_table([r for r in rows if r["optimiser"].startswith("pagmo:")],
                        with_options=True)


TABLES = {"lfopc-dynamic-q": snyman_table, "adapters": adapter_table, "pagmo": pagmo_table}


def with_tables(text, rows):
    for name, make in TABLES.items():
        begin, end = MARK.format("begin", name), MARK.format("end", name)
        pattern = re.compile(re.escape(begin) + r"\n.*?" + re.escape(end), re.S)
        if not pattern.search(text):
            sys.exit(f"problem_tables.py: no '{begin}' ... '{end}' in the README")
        table = "\n".join([begin] + make(rows) + [end])
        text = pattern.sub(lambda _: table, text)
    return text


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--run", help="the test binary (test_optimisers) to run")
    source.add_argument("--rows", help="a folder of *.row files")
    parser.add_argument("--newer-than", help="with --rows: ignore rows older than this file")
    action = parser.add_mutually_exclusive_group(required=True)
    action.add_argument("--write", help="the README to update")
    action.add_argument("--check", help="the README to compare")
    args = parser.parse_args()
    rows = run_rows(args.run) if args.run else read_rows(args.rows, args.newer_than)
    if not rows:
        sys.exit("problem_tables.py: no rows (run the ProblemTable tests)")
    readme = Path(args.write or args.check)
    text = readme.read_text()
    new = with_tables(text, rows)
    if args.write:
        readme.write_text(new)
        return 0
    if new != text:
        sys.stdout.writelines(difflib.unified_diff(
            text.splitlines(True), new.splitlines(True), str(readme), "from the rows"))
        print(f"\n{readme}: the tables differ from the problem table's rows; regenerate with\n"
              f"  {sys.argv[0]} --run <build>/tests/test_optimisers --write {readme}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

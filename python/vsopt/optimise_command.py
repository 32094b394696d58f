"""`vsopt optimise --optimiser python:<module>:<function>` (docs/interface.md §12): the command
line runs this module under Debian's python3 with the same options, and it runs the function as
vsopt.run_python_optimiser does, through the same harness and result-file writer as the built-in
optimisers. Bad input: one line on stderr and exit 2 before any evaluation; exit 1 when the
optimiser failed, as `vsopt optimise` does."""

from __future__ import annotations

import argparse
import sys


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="vsopt optimise")
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--study")
    source.add_argument("--problem")
    parser.add_argument("--optimiser", required=True)
    parser.add_argument("--budget", type=int, default=0)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--instance", type=int, default=1)
    parser.add_argument("--set", dest="settings", action="append", default=[])
    parser.add_argument("--out")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--quiet", action="store_true")
    parser.add_argument("--record-refusal", action="store_true")
    # A suite's task (vsopt suite passes both): the suite is recorded with the run (suite/).
    parser.add_argument("--suite-file")
    parser.add_argument("--suite-sha256", default="")
    args = parser.parse_args(argv)

    import vsopt
    from vsopt import _api, _core

    try:
        problem = (vsopt.load_study(args.study, args.instance) if args.study else vsopt.problem(args.problem))
        if args.out:
            _core.require_output_file("--out", args.out, problem)
        function = _api.resolve_python_optimiser(args.optimiser)
        suite = (_core.suite_task(args.suite_file, args.suite_sha256, problem, args.optimiser,
                                  args.seed, args.settings) if args.suite_file else None)
        refusal = _core.refusal(args.optimiser, dict(getattr(function, "capabilities", {})),
                                problem)
    except (ValueError, RuntimeError) as error:
        print(f"vsopt: {error}", file=sys.stderr)
        return 2
    source = problem.study if args.study else args.problem
    if refusal is not None and not args.record_refusal:
        print(f"vsopt: {args.optimiser} refuses {source}: {refusal}", file=sys.stderr)
        return 2
    if not args.quiet and not args.json and args.study:
        print(f"optimising {source} with {args.optimiser} (budget "
              f"{args.budget or problem.default_budget} evaluations)", file=sys.stderr)
    try:
        summary = _api.run_python_optimiser(problem, args.optimiser, args.budget, args.seed,
                                            args.out, args.settings, _suite=suite)
    except (ValueError, RuntimeError) as error:  # a bad setting, before any evaluation
        print(f"vsopt: {error}", file=sys.stderr)
        return 2
    if args.out and not args.json:
        print(f"wrote {args.out}", file=sys.stderr)
    budget = args.budget or problem.default_budget
    if args.json:
        print(_core.optimise_json(summary, problem, budget))
    else:
        print(summary.full_report(), end="")
    return 1 if summary.status in ("failure", "evaluation_failed") else 0


if __name__ == "__main__":
    sys.exit(main())

"""vsopt from Python (docs/interface.md §13).

The result-file modules below are importable on their own: they read only result files and need
only Debian's numpy, pandas, scipy, h5py and matplotlib, never the compiled binding.

  vsopt.resultfiles  result files (docs/results_schema.md) as tidy pandas frames
  vsopt.stats        targets, runtimes to targets, ERT, success rates, profiles, tests
  vsopt.plots        the figures of the notebooks and of the HTML report (matplotlib)
  vsopt.report       the HTML report: python3 -m vsopt.report F.h5 --html DIR (vsopt report --html)

Problems, evaluations, simulations and counted runs come from the compiled module vsopt._core
(built with the project), loaded on first use of one of these names (vsopt._api):

  load_study, problem, simulate, Run, optimise, BudgetExhausted, ...
  vsopt.contrib.scipy, vsopt.contrib.optuna  SciPy's and Optuna's optimisers as python: optimisers
"""

_API = {"load_study", "problem", "simulate", "Run", "RunValues", "optimise", "capabilities",
        "run_python_optimiser", "resolve_python_optimiser", "Problem", "Evaluation", "Summary",
        "BudgetExhausted", "TimeLimitReached", "EvaluationAborted", "InputError", "OptionError",
        "problem_names", "optimiser_names", "__version__"}


_SUBMODULES = {"resultfiles", "stats", "plots", "report", "contrib"}


def __getattr__(name):
    if name in _API:
        from vsopt import _api
        return getattr(_api, name)
    if name in _SUBMODULES:  # vsopt.resultfiles without importing it first
        import importlib
        return importlib.import_module(f"vsopt.{name}")
    raise AttributeError(f"module 'vsopt' has no attribute '{name}'")


def __dir__():
    return sorted(set(globals()) | _API | _SUBMODULES)

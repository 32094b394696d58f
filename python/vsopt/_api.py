"""Problems, evaluations, simulations and counted runs (docs/interface.md §13), over the compiled
module vsopt._core. `import vsopt` loads this module only when one of these names is used, so the
result-file modules work without the build."""

from __future__ import annotations

import importlib
import math
import os
import sys
import traceback
from collections import namedtuple

try:
    from vsopt import _core
except ImportError as error:  # not built, or built for another interpreter
    raise ImportError(
        "vsopt: the compiled module vsopt._core is missing or cannot be loaded "
        f"({error}); build the project (./setup.sh build) and run Debian's /usr/bin/python3 "
        "with PYTHONPATH=<build>/python") from error

Problem = _core.Problem
Evaluation = _core.Evaluation
Summary = _core.Summary
BudgetExhausted = _core.BudgetExhausted
TimeLimitReached = _core.TimeLimitReached
EvaluationAborted = _core.EvaluationAborted
InputError = _core.InputError
OptionError = _core.OptionError
problem_names = _core.problem_names
optimiser_names = _core.optimiser_names
__version__ = _core.version

# What Run.evaluate returns: f, the constraints (the problem's order, feasible <= 0), whether
# the evaluation succeeded and max(0, max g, max |h|).
RunValues = namedtuple("RunValues", "f constraints ok constraint_violation")


def load_study(file, instance: int = 1) -> Problem:
    """A study file (docs/file_formats.md) as a problem; InputError names the file and key.

    instance (>= 1) re-seeds every random road of the study (docs/interface.md §10); 1 keeps the
    road files' own seeds."""
    return _core.load_study(os.fspath(file), instance)


def problem(name: str) -> Problem:
    """A built-in analytic problem (`vsopt list problems`, problem_names())."""
    return _core.problem(name)


def simulate(vehicle, road, speed_kmh: float, dt: float = 1e-3, duration: float | None = None):
    """One simulation (docs/interface.md §4): a dict of numpy time histories (time,
    driver_acceleration, body_*, axles[i][...]) and criteria {name: value}."""
    return _core.simulate(os.fspath(vehicle), os.fspath(road), float(speed_kmh), float(dt),
                          duration)


def _settings(settings) -> list[str]:
    """Settings as `optimise --set` takes them: a dict {"harness.threads": 1} or "K=V" texts."""
    if settings is None:
        return []
    if isinstance(settings, dict):
        return [f"{k}={_text(v)}" for k, v in settings.items()]
    if isinstance(settings, str):
        return [settings]
    return [str(s) for s in settings]


def _text(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


class Run:
    """A counted run of Python code on a problem through vsopt's harness (docs/interface.md §13).

    Every call counts (finite-difference probes included, repeated points served from the cache
    and not counted), the budget holds (BudgetExhausted past it), the history is kept, and
    closing the run writes the §6 result file when `out` is given. As every built-in optimiser's
    run does, it starts by evaluating the initial design x0 (one evaluation of the budget; a
    later call at x0 is a cache hit). As a context manager it closes itself on leaving; a
    BudgetExhausted that ends the block is the run's normal end (status max_evaluations) and is
    not raised further; another exception closes the run with status failure and propagates.

    capabilities: what the optimiser takes, as the built-in optimisers declare it (keys
    needs_gradient, inequality_constraints, equality_constraints, respects_bounds,
    needs_finite_bounds, stochastic); when the problem has what it does not take, `refusal`
    says why, nothing is evaluated and the run closes with status refused. Default: bounds and
    constraints of every kind (the code is the caller's own)."""

    def __init__(self, problem: Problem, optimiser: str = "python", budget: int | None = None,
                 seed: int = 1, out=None, settings=None, capabilities: dict | None = None,
                 libraries: dict | None = None, *, _suite=None):
        if capabilities is None:
            capabilities = {"inequality_constraints": True, "equality_constraints": True}
        if out is not None:  # before x0 is evaluated: no run is lost to an unwritable output
            _core.require_output_file("out", os.fspath(out), problem)
        self._core = _core.RunCore(problem, optimiser, int(budget or 0), int(seed),
                                   _settings(settings), dict(capabilities),
                                   [(k, str(v)) for k, v in (libraries or {}).items()],
                                   _suite)
        self.out = None if out is None else os.fspath(out)
        self.options: dict = {}

    # The problem and the run's settings.
    problem = property(lambda self: self._core.problem)
    optimiser = property(lambda self: self._core.optimiser)
    seed = property(lambda self: self._core.seed)
    budget = property(lambda self: self._core.budget)
    refusal = property(lambda self: self._core.refusal, doc="why the optimiser refuses, or None")
    lower = property(lambda self: self._core.problem.lower)
    upper = property(lambda self: self._core.problem.upper)
    x0 = property(lambda self: self._core.problem.x0)
    dimension = property(lambda self: self._core.problem.dimension)
    # Counts and results so far.
    n_evaluations = property(lambda self: self._core.n_evaluations)
    n_gradient_evaluations = property(lambda self: self._core.n_gradient_evaluations)
    evaluations_left = property(lambda self: self._core.evaluations_left)
    iteration = property(lambda self: self._core.iteration)
    x_best = property(lambda self: self._core.x_best)
    f_best = property(lambda self: self._core.f_best)
    history = property(lambda self: self._core.history,
                       doc="one entry per counted evaluation: dict of f, x, kind, ok, ...")
    closed = property(lambda self: self._core.closed)

    def f(self, x) -> float:
        """The objective at x (the failure penalty when the evaluation fails), counted."""
        return self._core.f(x)

    def constraints(self, x) -> list[float]:
        """The constraints at x in the problem's order (feasible <= 0); counted as f is, and
        free after f(x) at the same x (the cache)."""
        return self._core.constraints(x)

    def evaluate(self, x, kind: str = "value") -> RunValues:
        """f, constraints, ok and violation at x in one counted evaluation; kind is the history's
        (value, line_search, subproblem, ...)."""
        return RunValues(*self._core.evaluate(x, kind))

    def gradient(self, x):
        """df/dx at x: the problem's exact gradient, else finite differences in the harness
        (every probe counted, kind gradient_probe; one-sided at a bound)."""
        return self._core.gradient(x)[1]

    def jacobian(self, x):
        """The constraints' first derivatives at x, (constraints x variables), as gradient()."""
        return self._core.gradient(x)[3]

    def value_and_gradient(self, x):
        """(f, df/dx, constraints, jacobian) at x from one gradient evaluation."""
        return self._core.gradient(x)

    def end_iteration(self, f: float = math.nan, step_norm: float = math.nan, note: str = ""):
        """Marks the end of one iteration of the method (the file's iterations/ table)."""
        self._core.end_iteration(float(f), float(step_norm), note)

    def close(self, status: str | None = None, message: str = "", options: dict | None = None):
        """Ends the run and returns its Summary, writing `out` when given. status: a §6 status
        name (converged, max_iterations, failure, ...); default max_evaluations (or max_time)
        when the harness stopped the run, refused when refused, else max_iterations (the method
        ended by its own count). options: recorded with the run (its options/ group)."""
        recorded = {**self.options, **(options or {})}
        return self._core.close(status or "", message, self.out or "",
                                {k: _text(v) for k, v in recorded.items()})

    @property
    def summary(self) -> Summary:
        return self._core.summary

    def __enter__(self):
        return self

    def __exit__(self, kind, error, tb):
        if self._core.closed:
            return False
        if kind is None:
            self.close()
            return False
        if issubclass(kind, BudgetExhausted):
            self.close()
            return True
        self.close("failure", f"{kind.__name__}: {error}")
        return False

    def __repr__(self):
        state = "closed" if self.closed else "open"
        return (f"<vsopt.Run {self.optimiser} on {self.problem.study}: {self.n_evaluations} of "
                f"{self.budget} evaluations, {state}>")


def resolve_python_optimiser(name: str):
    """The function of `python:<module>:<function>` (docs/interface.md §12)."""
    parts = name.split(":", 2)
    if len(parts) != 3 or parts[0] != "python" or not parts[1] or not parts[2]:
        raise ValueError(f"optimiser '{name}': expected python:<module>:<function>")
    try:
        module = importlib.import_module(parts[1])
    except ImportError as error:
        raise ValueError(f"optimiser '{name}': cannot import {parts[1]}: {error}") from error
    try:
        function = getattr(module, parts[2])
    except AttributeError as error:
        raise ValueError(f"optimiser '{name}': {error}") from error
    if not callable(function):
        raise ValueError(f"optimiser '{name}': {parts[1]}.{parts[2]} is not callable")
    return function


def capabilities(name: str) -> dict:
    """What an optimiser takes: a built-in one's capabilities, or those a Python optimiser
    function declares in its `capabilities` attribute (default: bounds only)."""
    if name.startswith("python:"):
        return dict(getattr(resolve_python_optimiser(name), "capabilities", {}))
    return _core.optimiser_capabilities(name)


def _python_options(settings: list[str]) -> dict:
    """The `python.KEY=VALUE` settings: the Python optimiser's own options (texts)."""
    options = {}
    for s in settings:
        key, _, value = s.partition("=")
        if key.startswith("python."):
            options[key[len("python."):]] = value
    return options


def run_python_optimiser(problem: Problem, name: str, budget: int | None = None, seed: int = 1,
                         out=None, settings=None, *, _suite=None) -> Summary:
    """Runs the Python optimiser `python:<module>:<function>` as a counted run. The function is
    called as function(run, **options) with a Run (its problem, budget and seed on it) and the
    `python.KEY=VALUE` settings as text keyword arguments; it returns None, a status name or
    (status, message). Its attributes `capabilities` (dict, see Run) and `libraries` ({name:
    version}, recorded in the file) are optional."""
    function = resolve_python_optimiser(name)
    settings = _settings(settings)
    options = _python_options(settings)
    run = Run(problem, name, budget, seed, out, settings,
              dict(getattr(function, "capabilities", {})), getattr(function, "libraries", None),
              _suite=_suite)
    run.options.update(options)
    if run.refusal is not None:
        return run.close()
    try:
        outcome = function(run, **options)
    except BudgetExhausted:
        return run.close()
    except EvaluationAborted:
        return run.close()
    except Exception as error:  # the optimiser's own failure is a result, as in C++ (failure)
        traceback.print_exc(file=sys.stderr)
        return run.close("failure", f"{type(error).__name__}: {error}")
    if isinstance(outcome, tuple):
        return run.close(*outcome)
    return run.close(outcome)


def optimise(problem: Problem, optimiser: str = "dynamic-q", budget: int | None = None,
             seed: int = 1, out=None, settings=None) -> Summary:
    """One run of any optimiser, as `vsopt optimise` runs it: a built-in one (lfopc, dynamic-q,
    nlopt:<ALGORITHM>, ...) in C++ with the GIL released, or python:<module>:<function>.
    budget: evaluations (default: 500 for studies, 20000 for problems); settings: as --set
    (dict or "K=V" texts); out: the §6 result file. A refusal is a summary with status
    refused, as in the files of a suite."""
    if optimiser.startswith("python:"):
        return run_python_optimiser(problem, optimiser, budget, seed, out, settings)
    return _core.optimise(problem, optimiser, int(budget or 0), int(seed), _settings(settings),
                          "" if out is None else os.fspath(out))

"""SciPy's scipy.optimize.minimize as vsopt Python optimisers: python:vsopt.contrib.scipy:<method>
(docs/interface.md §12). Every evaluation goes through the run's harness, so it is counted and
logged, the budget holds (a BudgetExhausted ends the run) and gradients are the harness's (exact,
or finite differences with every probe counted), never SciPy's own finite differences.

Options (--set python.KEY=VALUE, or keyword arguments): `tol`, and every other key is passed in
minimize's `options` (maxiter, ftol, xatol, ...), as SciPy documents them for the method."""

from __future__ import annotations

import numpy as np
import scipy
import scipy.optimize

from vsopt.contrib import option_value

# What each method takes (the keys of vsopt.Run's capabilities; SciPy's documentation of
# minimize). COBYLA has no bounds in SciPy 1.10: they are given to it as inequalities, which it
# may violate on the way (respects_bounds false).
METHODS = {
    "SLSQP": {"needs_gradient": True, "inequality_constraints": True,
              "equality_constraints": True},
    "trust-constr": {"needs_gradient": True, "inequality_constraints": True,
                     "equality_constraints": True},
    "COBYLA": {"inequality_constraints": True, "respects_bounds": False},
    "L-BFGS-B": {"needs_gradient": True},
    "TNC": {"needs_gradient": True},
    "Nelder-Mead": {},
    "Powell": {},
}


def _split(run):
    kinds = run.problem.constraint_kinds
    return (np.array([k == "inequality" for k in kinds], dtype=bool),
            np.array([k == "equality" for k in kinds], dtype=bool))


def _constraints(run, method, ineq, eq, bounds_as_constraints):
    """The constraints in SciPy's form (its inequalities are >= 0, vsopt's <= 0)."""
    needs_gradient = METHODS[method].get("needs_gradient", False)
    out = []
    if method == "trust-constr":
        if ineq.any() or eq.any():
            lower = np.where(eq, 0.0, -np.inf)
            out.append(scipy.optimize.NonlinearConstraint(
                lambda x: np.asarray(run.constraints(x)), lower, np.zeros(len(eq)),
                jac=run.jacobian))
        return out
    for mask, kind in ((ineq, "ineq"), (eq, "eq")):
        if mask.any():
            c = {"type": kind, "fun": lambda x, m=mask: -np.asarray(run.constraints(x))[m]}
            if needs_gradient:
                c["jac"] = lambda x, m=mask: -run.jacobian(x)[m]
            out.append(c)
    if bounds_as_constraints:
        lower, upper = run.lower, run.upper
        for i in range(run.dimension):
            if np.isfinite(lower[i]):
                out.append({"type": "ineq", "fun": lambda x, i=i: x[i] - lower[i]})
            if np.isfinite(upper[i]):
                out.append({"type": "ineq", "fun": lambda x, i=i: upper[i] - x[i]})
    return out


def minimise(run, method: str, **options):
    """Runs scipy.optimize.minimize(method) on the run from its initial design; returns (status,
    SciPy's message): converged when SciPy reports success, else failure."""
    options = {k: option_value(v) for k, v in options.items()}
    tol = options.pop("tol", None)
    needs_gradient = METHODS[method].get("needs_gradient", False)
    ineq, eq = _split(run)
    bounds_as_constraints = method == "COBYLA"
    bounds = None if bounds_as_constraints else scipy.optimize.Bounds(run.lower, run.upper)
    result = scipy.optimize.minimize(
        run.f, run.x0, method=method, jac=run.gradient if needs_gradient else None,
        bounds=bounds, constraints=_constraints(run, method, ineq, eq, bounds_as_constraints),
        tol=tol, options=options or None, callback=lambda *_: run.end_iteration())
    return ("converged" if result.success else "failure"), str(result.message)


def _adapter(method: str):
    def adapter(run, **options):
        return minimise(run, method, **options)
    adapter.__name__ = adapter.__qualname__ = method
    adapter.__doc__ = f"scipy.optimize.minimize(method='{method}') over a vsopt.Run."
    adapter.capabilities = dict(METHODS[method])
    adapter.libraries = {"scipy": scipy.__version__}
    return adapter


def __getattr__(name):
    """python:vsopt.contrib.scipy:<method> for every method of METHODS (also those whose names are
    not Python identifiers, such as Nelder-Mead)."""
    if name in METHODS:
        return _adapter(name)
    raise AttributeError(f"vsopt.contrib.scipy has no method '{name}' (known: "
                         f"{', '.join(METHODS)})")

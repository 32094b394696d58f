"""Optuna's TPE sampler as a vsopt Python optimiser: python:vsopt.contrib.optuna:tpe
(docs/interface.md §12), from Debian's python3-optuna. One trial is one counted evaluation; the
first trial is the initial design (a cache hit); inequality constraints go to TPE's
constraints_func (feasible <= 0, Optuna's convention too). The run ends at the budget.

Options: n_startup_trials (TPE's random trials before the model, default Optuna's),
multivariate (true/false)."""

from __future__ import annotations

import optuna

from vsopt.contrib import option_value


def tpe(run, **options):
    options = {k: option_value(v) for k, v in options.items()}
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    names = run.problem.variable_names
    lower, upper = run.lower, run.upper
    has_constraints = len(run.problem.constraint_names) > 0
    sampler = optuna.samplers.TPESampler(
        seed=run.seed, **options,
        constraints_func=(lambda t: t.user_attrs["constraints"]) if has_constraints else None)
    study = optuna.create_study(direction="minimize", sampler=sampler)
    study.enqueue_trial(dict(zip(names, run.x0)))

    def objective(trial):
        x = [trial.suggest_float(n, lo, hi) for n, lo, hi in zip(names, lower, upper)]
        values = run.evaluate(x)
        trial.set_user_attr("constraints", list(values.constraints))
        return values.f

    # Repeated points are cache hits and do not count, so trials go on until the budget ends
    # the run (BudgetExhausted, raised through Optuna).
    while True:
        study.optimize(objective, n_trials=max(1, run.evaluations_left))


tpe.capabilities = {"inequality_constraints": True, "needs_finite_bounds": True,
                    "stochastic": True}
tpe.libraries = {"optuna": optuna.__version__}

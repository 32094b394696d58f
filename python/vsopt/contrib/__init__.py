"""Other libraries' optimisers as vsopt Python optimisers (docs/interface.md §12):

  python:vsopt.contrib.scipy:<method>  SciPy's minimize (SLSQP, trust-constr, Nelder-Mead, ...)
  python:vsopt.contrib.optuna:tpe      Optuna's TPE sampler

Each is a function f(run, **options) over a vsopt.Run with the attributes `capabilities` (what it
takes; the harness refuses a problem with more, as for the built-in optimisers) and `libraries`
(the library's version, recorded in the result file)."""


def option_value(text):
    """An option given as text (--set python.maxiter=50): int, float or bool when it reads as
    one, else the text. Values given from Python pass through."""
    if not isinstance(text, str):
        return text
    lowered = text.strip().lower()
    if lowered in ("true", "false"):
        return lowered == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text

"""vsopt from Python (docs/interface.md §13).

This package is importable on its own: the modules below read only result files and need only
Debian's numpy, pandas, scipy, h5py and matplotlib, never the compiled binding.

  vsopt.resultfiles  result files (docs/results_schema.md) as tidy pandas frames
  vsopt.stats        targets, runtimes to targets, ERT, success rates, profiles, tests
  vsopt.plots        the figures of the notebooks and of the HTML report (matplotlib)
  vsopt.report       the HTML report: python3 -m vsopt.report F.h5 --html DIR (vsopt report --html)
"""

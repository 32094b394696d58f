"""The run of a serial `vsopt optimise --out A.h5` and of the same command with --mpi (B.h5) are
the same run: the same counts and status, history rows of the same kinds at the same x, f and
every criterion equal to 1e-12 (relative; the ranks evaluate the same designs with the same
binary), some finite-difference probes among them (what the ranks share), and the same f_best
and x_best. usage: same_run.py A.h5 B.h5 WHAT"""

import sys

import h5py
import numpy as np

serial_path, mpi_path, what = sys.argv[1:]
with h5py.File(serial_path) as a, h5py.File(mpi_path) as b:
    (ra,), (rb,) = a["runs"].values(), b["runs"].values()
    for key in ("n_evaluations", "n_gradient_evaluations", "n_failed_evaluations", "status"):
        assert ra.attrs[key] == rb.attrs[key], (what, key, ra.attrs[key], rb.attrs[key])
    ha, hb = ra["history"], rb["history"]
    n = len(ha["f"])
    assert n == ra.attrs["n_evaluations"] and len(hb["f"]) == n, (what, n, len(hb["f"]))
    kinds = ha["kind"].asstr()[()]
    probes = int(np.sum(kinds == "gradient_probe"))
    assert probes > 0, (what, "no finite-difference probes: nothing was spread over the ranks")
    assert list(kinds) == list(hb["kind"].asstr()[()]), what
    np.testing.assert_array_equal(ha["x"][()], hb["x"][()], err_msg=what)
    np.testing.assert_allclose(hb["f"][()], ha["f"][()], rtol=1e-12, atol=0, err_msg=what)
    np.testing.assert_allclose(hb["criteria"][()], ha["criteria"][()], rtol=1e-12, atol=0,
                               err_msg=what)
    assert abs(rb.attrs["f_best"] - ra.attrs["f_best"]) <= 1e-12 * abs(ra.attrs["f_best"]), what
    np.testing.assert_array_equal(ra["x_best"][()], rb["x_best"][()], err_msg=what)
    print(f"{what}: {n} evaluations ({probes} probes), f_best {ra.attrs['f_best']:.12g}: "
          f"the same as the serial run")

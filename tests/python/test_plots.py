"""vsopt.plots: the rules the figures keep (distinct styles, linear labelled colour scales, probes
apart from steps, small multiples in the right cells)."""

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from vsopt import plots  # noqa: E402


def test_up_to_33_methods_never_share_colour_and_line_style():
    names = [f"m{i}" for i in range(33)]
    styles = plots.method_styles(names)
    pairs = {(s["color"], s["linestyle"]) for s in styles.values()}
    assert len(pairs) == 33
    # Our own methods are drawn thicker.
    assert plots.method_styles(["lfopc", "x"])["lfopc"]["linewidth"] > \
        plots.method_styles(["lfopc", "x"])["x"]["linewidth"]


def test_objective_map_has_a_linear_labelled_colour_scale():
    x = y = np.linspace(0, 1, 5)
    values = np.add.outer(y, x) * 3.0 + 1.0  # 1 .. 7
    fig = Figure()
    ax = fig.subplots()
    filled, bar = plots.objective_map(fig, ax, x, y, values, label="f (m/s²)")
    np.testing.assert_allclose(np.diff(filled.levels), (7 - 1) / 20)  # 21 equal steps
    assert bar.ax.get_ylabel() == "f (m/s²)"
    # With vmax below the top: linear up to vmax, everything above in one colour, said on the bar.
    fig = Figure()
    ax = fig.subplots()
    filled, bar = plots.objective_map(fig, ax, x, y, values, label="f (m/s²)", vmax=4.0)
    np.testing.assert_allclose(filled.levels[[0, -1]], [1, 4])
    np.testing.assert_allclose(np.diff(filled.levels), 3 / 20)
    assert filled.extend == "max" and "above 4" in bar.ax.get_ylabel()


def test_design_path_draws_probes_apart_from_steps():
    history = pd.DataFrame({"x1": [0.0, 0.1, 0.0, 1.0], "x2": [0.0, 0.0, 0.1, 1.0],
                            "kind": ["gradient_base", "gradient_probe", "gradient_probe",
                                     "line_search"]})
    fig = Figure()
    ax = fig.subplots()
    plots.design_path(ax, history, label="q")
    steps, probes = ax.lines
    np.testing.assert_array_equal(steps.get_xdata(), [0.0, 1.0])
    np.testing.assert_array_equal(probes.get_xdata(), [0.1, 0.0])
    assert probes.get_linestyle() == "None" and steps.get_label() == "q steps (2)"
    assert probes.get_label() == "q finite-difference probes (2)"


def test_panels_map_each_panel_into_its_own_cell():
    fig = Figure()
    ax = fig.add_axes([0, 0, 1, 1])
    panels = plots.Panels(ax, n=8, ncols=3, xlim=(0, 10), ylim=(1e-4, 1), ylog=True,
                          gap=(0.1, 0.3))
    # Panel 4: row 1, column 1: its cell spans x 1.1 .. 2.1 and y -2.3 .. -1.3.
    x, y = panels.map(4, [0, 10, 5], [1e-4, 1, 1e-2])
    np.testing.assert_allclose(x, [1.1, 2.1, 1.6])
    np.testing.assert_allclose(y, [-2.3, -1.3, -1.8])
    # Outside the ranges: on the frame, or a break in the line.
    x, y = panels.map(0, [20], [1e-9])
    np.testing.assert_allclose([x[0], y[0]], [1.0, -1.0])
    x, y = panels.map(0, [20], [1e-2], clip=False)
    assert np.isnan(x[0]) and np.isnan(y[0])
    assert [label for _, label in plots.decade_ticks(1e-8, 1.0)] == \
        ["10⁰", "10⁻²", "10⁻⁴", "10⁻⁶", "10⁻⁸"]
    assert plots.linear_ticks(0.1, 3.0)[0][0] >= 0.1 - 1e-12


def test_convergence_grid_draws_one_panel_per_method():
    curves = {name: (np.full(5, 0.1), np.full(5, 0.2), np.full(5, 0.3)) for name in "abc"}
    fig = Figure()
    panels = plots.convergence_grid(fig, curves, plots.method_styles(list(curves)), ncols=2)
    titles = [t.get_text() for t in panels.ax.texts]
    assert {"a", "b", "c"} <= set(titles) and panels.nrows == 2
    with pytest.raises(KeyError):
        plots.convergence_grid(Figure(), curves, {}, ncols=2)  # every method needs its style

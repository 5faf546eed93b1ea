"""The notebook-series figures build under a non-interactive back-end and show the data."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure

from fdlab import analysis as course
from fdlab import paper
from fdlab.inputs import square
from fdlab.plots import analysis as series
from fdlab.simulation import simulate


def test_energy_figure_has_one_bar_per_term() -> None:
    b = course.energy_balance(paper.sharp_stage(10.0, n_points=501))
    fig = series.energy_figure(b)
    assert isinstance(fig, Figure)
    (ax,) = fig.axes
    assert len(ax.patches) == 5
    assert max(p.get_width() for p in ax.patches) == pytest.approx(b.electric_in)


def test_peak_loss_figure_marks_the_optimum() -> None:
    alphas = np.array([1.0, 5.0, 10.0])
    fig = series.peak_loss_figure(alphas, [1.0, 3.0, 2.0], 5.3, 6.4)
    (ax,) = fig.axes
    np.testing.assert_allclose(ax.lines[0].get_xdata(), alphas)
    assert len(ax.lines) == 3 and ax.get_legend() is not None


def test_restart_figure_zooms_on_one_stop() -> None:
    duty = simulate(square(20.0, 10_000.0, 10.0), t_end=3 * 10_010.0)
    fig = series.restart_figure(duty, cycle=2, before=5.0, after=5.0)
    ax_v, ax_d = fig.axes
    x = ax_d.lines[0].get_xdata()
    assert x.min() >= -5.0 and x.max() <= 15.0 + 1e-9
    with pytest.raises(ValueError, match="cycle"):
        series.restart_figure(duty, cycle=5)


def test_quasi_steady_figure_draws_every_curve() -> None:
    life = paper.step_life()
    fig = series.quasi_steady_figure(life, {"qs": course.quasi_steady_trajectory(n_points=20)})
    (ax,) = fig.axes
    assert len(ax.lines) == 3  # full model, quadrature, threshold
    assert ax.lines[1].get_ydata()[-1] == pytest.approx(0.99)

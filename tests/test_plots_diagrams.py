"""The course's concept figures say what they are drawn to say (fdlab.plots.diagrams)."""

from __future__ import annotations

import numpy as np
import pytest

import fdlab as fd
from fdlab.plots import diagrams


def _texts(fig) -> str:
    found = []
    for ax in fig.axes:
        found += [t.get_text() for t in ax.texts] + [ax.get_title()]
        legend = ax.get_legend()
        if legend is not None:
            found += [t.get_text() for t in legend.get_texts()]
    return "\n".join(found)


def test_the_loop_diagram_has_every_block_of_the_adaptive_loop() -> None:
    text = _texts(diagrams.loop_diagram())
    for block in (
        "reference",
        "Σ",
        "PI",
        "anti-windup",
        "saturation",
        "I_{max}",
        "drive",
        "encoders",
        "estimator (UKF)",
        "derating policy",
        "v_{ref}",
        "measured",
    ):
        assert block in text, block
    assert "[0,\\ I_{max}(\\hat{\\bar D})]" in text  # the current limit follows the estimate


def test_the_kalman_cycle_has_both_steps_and_their_equations() -> None:
    text = _texts(diagrams.kalman_cycle_diagram())
    for piece in (
        "PREDICT",
        "UPDATE",
        "F_x P F_x^{T} + Q",
        "K = P^- H^{T} S^{-1}",
        "(I - K H) P^-",
        "+ R",
    ):
        assert piece in text, piece


def test_the_sigma_points_figure_draws_seven_points_before_and_after() -> None:
    cloud = fd.experiments.sigma_point_cloud(samples=50, rng=0)
    fig = diagrams.sigma_points_figure(cloud)
    for ax, points in zip(fig.axes, (cloud.sigma_before, cloud.sigma_after), strict=True):
        marks = [c for c in ax.collections if len(c.get_offsets()) == 7]
        assert len(marks) == 1
        np.testing.assert_allclose(marks[0].get_offsets(), points[:, 1:])
    assert "EKF 2σ" in _texts(fig) and "unscented 2σ" in _texts(fig)


def test_the_consistency_figure_reports_the_fraction_inside_the_band() -> None:
    rng = np.random.default_rng(3)
    t = np.linspace(0.0, 1.0, 101)
    nees = rng.chisquare(3, size=(20, t.size))
    nis = 0.5 * rng.chisquare(2, size=(20, t.size))  # a conservative NIS
    text = _texts(diagrams.consistency_band_figure(t, nees, nis, burn_in=0.1))
    for values, dof in ((nees, 3), (nis, 2)):
        c = fd.estimation.check_consistency(values[:, t >= 0.1], dof)
        assert f"{100 * c.fraction_inside:.0f} % inside" in text


def test_the_prognostic_metrics_figure_marks_the_horizon() -> None:
    t, rul, eol = fd.experiments.example_predictions()
    text = _texts(
        diagrams.prognostic_metrics_figure(t, rul, eol, epsilon=0.2, horizon_epsilon=0.05)
    )
    ph = fd.reliability.prognostic_horizon(t, rul, eol, alpha=0.05)
    assert f"PH = {ph / 3600:.0f} h" in text and "ε = 0.2" in text
    assert "θ = 0.25" in text and "θ = 0.75" in text


def test_the_filter_tuning_explorer_draws_the_run_it_judges() -> None:
    data = fd.experiments.startup_runs(2, duration=0.15, rng=0)
    fig = diagrams.filter_tuning_figure(data, log10_q=-2.0, r_scale=1.0)
    ekf = fd.estimation.FilterConfig("ekf", "unknown")
    runs = fd.experiments.filter_runs(
        data,
        fd.estimation.FilterConfig(
            "ekf", "unknown", q_motor=ekf.q_motor / 100, q_wheel=ekf.q_wheel / 100
        ),
    )
    assert f"{100 * runs.fraction_inside('nees'):.0f} % inside" in _texts(fig)
    np.testing.assert_allclose(fig.axes[0].lines[0].get_ydata(), runs.alpha_hat[0])
    with pytest.raises(ValueError, match="r_scale"):
        diagrams.filter_tuning_figure(data, r_scale=0.0)


@pytest.mark.slow
def test_the_derating_explorer_shows_the_soft_stage_loops_life() -> None:
    # two whole lives (the closed loop twice would be a third): the notebook's explorer at k = 0
    pi = fd.loop.design_pi(crossover=2.0, dt=0.01)
    open_loop = fd.loop.open_loop_life(fd.inputs.FIG10)
    soft = fd.loop.closed_loop_life(fd.inputs.FIG10, pi, fd.loop.SOFT_ONLY)
    fig = diagrams.derating_figure(k_speed=0.0, k_current=0.0, ctrl=pi, open_loop=open_loop)
    ratio = soft.life / open_loop.life
    assert f"life {soft.life / 3600:.0f} h ({ratio:.2f}×)" in _texts(fig)
    bars = [patch.get_height() for patch in fig.axes[0].patches]
    assert bars == pytest.approx([1.0, ratio], rel=1e-12)
    from dataclasses import replace

    with pytest.raises(ValueError, match="open_loop must end in failure"):
        fd.experiments.derating_point(0.0, 0.0, ctrl=pi, open_loop=replace(open_loop, life=None))

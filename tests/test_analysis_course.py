"""The course's experiments on fdlab.analysis: the peak loss at any current and drive, and
the one-call integration with and without a step cap."""

from __future__ import annotations

import math

import numpy as np
import pytest

import fdlab as fd

PAPER = fd.PAPER
HOUR = 3600.0


def test_the_peak_loss_curve_scales_as_the_square_of_the_current() -> None:
    alphas = np.array([2.0, 5.0, 20.0])
    at20 = fd.analysis.peak_loss_curve(alphas, n_points=1001)
    at10 = fd.analysis.peak_loss_curve(alphas, current=10.0, n_points=1001)
    np.testing.assert_allclose(at10, at20 / 4.0, rtol=1e-6)
    with pytest.raises(ValueError, match="current"):
        fd.analysis.peak_loss_curve(alphas, current=-1.0)


def test_the_optimum_alpha_ignores_the_current_and_follows_the_motor_damping() -> None:
    a20, p20 = fd.paper.alpha_at_peak_loss(xatol=1e-3, n_points=2001)
    a10, p10 = fd.paper.alpha_at_peak_loss(xatol=1e-3, n_points=2001, current=10.0)
    assert a10 == pytest.approx(a20, rel=2e-3) and p10 == pytest.approx(p20 / 4.0, rel=1e-6)
    double = PAPER.with_values(B1=2.0 * PAPER.B1)
    a2, p2 = fd.paper.alpha_at_peak_loss(xatol=1e-3, n_points=2001, params=double)
    # the matched-load argument: optimum at B1/r1², peak (Km·I)²/(4·B1): twice, half
    assert a2 / a20 == pytest.approx(2.0, rel=0.01)
    assert p2 / p20 == pytest.approx(0.5, rel=0.01)


def test_one_call_without_a_cap_misses_the_stops_and_with_one_sees_them() -> None:
    t_end = 3 * 10_010.0 + 1000.0  # three stops
    blind = fd.analysis.single_call_run(fd.FIG10, t_end=t_end)
    capped = fd.analysis.single_call_run(fd.FIG10, t_end=t_end, max_step=9.0)
    segmentwise = fd.simulate(fd.FIG10, t_end=t_end).deterioration[-1]
    step_only = fd.simulate(fd.step(20.0), t_end=t_end).deterioration[-1]
    assert blind.failure_time is None and capped.failure_time is None
    assert blind.deterioration == pytest.approx(step_only, rel=1e-4)
    assert capped.deterioration == pytest.approx(segmentwise, rel=1e-5)
    assert capped.n_steps >= t_end / 9.0 > 10 * blind.n_steps
    assert capped.to_dict()["max_step_s"] == 9.0 and blind.to_dict()["failure_time_h"] is None


def test_one_call_reports_the_step_life_for_the_duty_cycle() -> None:
    run = fd.analysis.single_call_run(fd.FIG10)
    assert run.failure_time is not None
    assert run.failure_time / HOUR == pytest.approx(fd.paper.step_life().failure_time_h, rel=1e-4)
    assert fd.analysis.single_call_failure_time(fd.FIG10) == run.failure_time
    assert run.deterioration == pytest.approx(0.99 * PAPER.d_max, rel=1e-6)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan])
def test_a_bad_step_cap_is_refused_by_name(bad: float) -> None:
    with pytest.raises(ValueError, match="max_step"):
        fd.analysis.single_call_run(fd.FIG10, t_end=100.0, max_step=bad)

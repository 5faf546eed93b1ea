"""Tests of fdlab.linear.observability: observability matrix, Gramian, Cramér–Rao bound."""

from __future__ import annotations

import numpy as np
import pytest

from fdlab import inputs, model
from fdlab.estimation import DEFAULT_SENSORS, EncoderSpec
from fdlab.linear import observability as ob
from fdlab.params import PAPER
from fdlab.simulation import simulate


def _dw_star_ddbar(current: float, dbar: float, h: float = 1e-4) -> np.ndarray:
    """d(ω1*, ω2*)/dD̄ of the closed-form steady state (independent of the Gramian code)."""
    a = [PAPER.alpha0 * (1 - (dbar + s * h)) for s in (-1, 1)]
    lo, hi = (np.array(model.steady_state(current, x, PAPER)) for x in a)
    return (hi - lo) / (2 * h)


def test_rank_and_conditioning_steady_vs_startup():
    steady = ob.observability_vs_dbar(20.0, [0.0, 0.5, 0.9], mode="steady")
    start = ob.observability_vs_dbar(20.0, [0.0, 0.5, 0.9], mode="startup")
    assert all(r.rank == 3 for r in steady + start)
    # at steady state D is weakly observable (tiny slip), and better as the drive wears
    conds = [r.condition for r in steady]
    assert conds[0] > 300 and conds[0] > conds[1] > conds[2]
    # a start-up (slip ~ 1.5 m/s instead of 7 mm/s) is well conditioned at every D̄
    assert all(r.condition < 10 for r in start)
    assert start[0].slip_speed > 100 * steady[0].slip_speed


def test_rank_drops_without_slip():
    at_rest = ob.local_observability((0.0, 0.0, 300.0), PAPER)
    assert at_rest.rank == 2 and at_rest.condition == np.inf


def test_steady_gramian_sensitivity_matches_closed_form_slope():
    g = ob.steady_gramian(20.0, 0.0, window=10.0)
    # long after t = 0, perturbing D̄(0) moves the speeds to the new steady state
    np.testing.assert_allclose(g.sensitivities[-1, :, 2], _dw_star_ddbar(20.0, 0.0), rtol=5e-3)


def test_startup_sensitivity_matches_perturbed_simulations():
    """The variational equation against central differences of the nonlinear simulator."""
    g = ob.startup_gramian(20.0, 0.5, window=0.5)
    idx = [49, 199, 499]  # t = 0.05, 0.2, 0.5 s
    h = 1e-3  # in D̄
    runs = []
    for s in (-1, 1):
        d0 = (0.5 + s * h) * PAPER.d_max
        r = simulate(
            inputs.step(20.0),
            PAPER,
            t_end=0.5,
            initial_state=(0.0, 0.0, d0),
            t_eval=g.t[idx],
            rtol=1e-11,
            atol=(1e-10, 1e-10, 1e-10),
        )
        runs.append(r.states[-3:, :2])  # the simulator also returns t = 0
    empirical = (runs[1] - runs[0]) / (2 * h)
    np.testing.assert_allclose(g.sensitivities[idx, :, 2], empirical, rtol=1e-4, atol=1e-6)


def test_crb_orientation_numbers_of_the_issue():
    steady = ob.steady_gramian(20.0, 0.0)  # 2 s at 1 kHz, σ = 0.5 / 0.05 rad/s
    assert steady.t.size == 2000
    assert steady.sigma_dbar == pytest.approx(0.07, rel=0.1)
    start = ob.startup_gramian(20.0, 0.0)
    assert start.sigma_dbar < 1e-3
    # information is additive and the bound cannot beat the known-speeds bound
    assert steady.sigma_dbar >= steady.sigma_dbar_known_speeds


def test_crb_known_speeds_matches_steady_slope_formula():
    """Known speeds, long window: σ ≈ 1/√(N·Σ (∂ω*/∂D̄)²/σ²) (transient ≪ window)."""
    g = ob.steady_gramian(20.0, 0.5, window=20.0)
    slope = _dw_star_ddbar(20.0, 0.5)
    sig = np.array([DEFAULT_SENSORS.sigma_motor, DEFAULT_SENSORS.sigma_wheel])
    bound = 1.0 / np.sqrt(g.t.size * np.sum((slope / sig) ** 2))
    assert g.sigma_dbar_known_speeds == pytest.approx(bound, rel=0.05)


def test_crb_improves_with_wear_and_with_more_samples():
    s = ob.crb_vs_dbar(20.0, [0.0, 0.5, 0.9])
    assert np.all(np.diff(s) < 0)
    one = ob.steady_gramian(20.0, 0.5, window=1.0).sigma_dbar_known_speeds
    four = ob.steady_gramian(20.0, 0.5, window=4.0).sigma_dbar_known_speeds
    assert four < one / 1.8  # ≈ 1/√N once the transient part is small


@pytest.mark.parametrize(
    "bad", [dict(window=0.0), dict(window=0.001), dict(sensors=EncoderSpec(rate=1.0))]
)
def test_gramian_bad_input(bad):
    with pytest.raises(ValueError, match="window"):
        ob.steady_gramian(20.0, 0.5, **bad)


def test_observability_uses_the_filters_encoder_description():
    coarse = EncoderSpec(rate=100.0, sigma_motor=1.0, sigma_wheel=0.1)
    g = ob.steady_gramian(20.0, 0.5, window=2.0, sensors=coarse)
    assert g.t.size == 200 and g.sigma == (1.0, 0.1)
    quantised = EncoderSpec(sigma_motor=0.0, sigma_wheel=0.0, quantum_motor=1.0, quantum_wheel=0.1)
    assert ob.steady_gramian(20.0, 0.5, sensors=quantised).sigma == pytest.approx(
        (1.0 / np.sqrt(12.0), 0.1 / np.sqrt(12.0)), rel=1e-15
    )


def test_mode_is_validated():
    with pytest.raises(ValueError, match="mode"):
        ob.observability_vs_dbar(20.0, [0.1], mode="transient")


def test_observability_figure_plots_the_bounds():
    from fdlab.plots.linear import observability_figure

    grid = [0.0, 0.5]
    fig = observability_figure(
        grid,
        ob.observability_vs_dbar(20.0, grid),
        ob.observability_vs_dbar(20.0, grid, mode="startup"),
        ob.crb_vs_dbar(20.0, grid),
        ob.crb_vs_dbar(20.0, grid, mode="startup"),
    )
    steady_line, start_line = fig.axes[1].lines[:2]
    assert np.all(steady_line.get_ydata() > 10 * start_line.get_ydata())

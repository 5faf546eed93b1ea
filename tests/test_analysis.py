"""Physics checks of the studies in :mod:`fdlab.analysis`."""

from __future__ import annotations

import math

import numpy as np
import pytest
from quoted import assert_quoted
from scipy.optimize import minimize_scalar

from fdlab import analysis as course
from fdlab import model, paper
from fdlab.inputs import square, step
from fdlab.params import PAPER
from fdlab.simulation import simulate


@pytest.mark.parametrize(("alpha", "current"), [(10.0, 20.0), (1.0, 20.0), (100.0, 7.5)])
def test_energy_balance_of_a_start_up_closes(alpha: float, current: float) -> None:
    """∫Pmotor = ΔEkin + ∫PB1 + ∫PB2 + Ec (eqs. 6–9) to the quadrature's accuracy."""
    b = course.energy_balance(paper.sharp_stage(alpha, current=current))
    assert b.electric_in > 0 and b.contact > 0 and b.kinetic_gain > 0
    assert abs(b.relative_residual) < 1e-5
    parts = b.kinetic_gain + b.damping_motor + b.damping_wheel + b.contact
    assert math.isclose(parts + b.residual, b.electric_in, rel_tol=1e-12)


def test_energy_balance_detects_a_missing_term() -> None:
    """The balance is not a tautology: a trajectory of other parameters breaks it."""
    run = paper.sharp_stage(10.0)
    wrong = simulate(
        step(20.0),
        run.params.with_values(B1=2 * PAPER.B1),
        t_end=5.0,
        t_eval=run.t,
    )
    mixed = type(run)(run.t, run.states, wrong.params, run.schedule, 0.99, None, run.stats)
    assert abs(course.energy_balance(mixed).relative_residual) > 0.1


def test_matched_load_is_the_optimum_when_the_wheel_cannot_move() -> None:
    """With a huge wheel inertia the peak Pc over α is at α = B1/r1², worth (Km·I)²/(4·B1)."""
    locked = PAPER.with_values(J2=1e9)

    def neg_peak(log_a: float) -> float:
        return -paper.peak_contact_loss(math.exp(log_a), n_points=1001, params=locked)[0]

    opt = minimize_scalar(neg_peak, bounds=(0.0, math.log(50.0)), method="bounded")
    alpha_best = math.exp(opt.x)
    assert alpha_best == pytest.approx(course.matched_load_alpha(locked), rel=0.02)
    assert_quoted(course.matched_load_alpha(PAPER), "core", "matched_load_alpha")
    assert -opt.fun == pytest.approx((PAPER.Km * 20.0) ** 2 / (4 * PAPER.B1), rel=0.01)


def test_peak_loss_curve_is_unimodal_with_its_top_near_5_25() -> None:
    alphas = np.geomspace(1.0, 100.0, 13)
    peaks = course.peak_loss_curve(alphas, n_points=1001)
    k = int(np.argmax(peaks))
    assert np.all(np.diff(peaks[: k + 1]) > 0) and np.all(np.diff(peaks[k:]) < 0)
    alpha_star, _ = paper.alpha_at_peak_loss(xatol=1e-2, n_points=1001)
    assert alphas[k - 1] < alpha_star < alphas[k + 1]  # the grid's top brackets the optimum


def test_quasi_steady_rate_is_the_rhs_at_the_steady_state() -> None:
    d = np.array([0.0, 250.0, 800.0])
    rate = model.quasi_steady_wear_rate(20.0, PAPER.alpha(d), PAPER)
    w1, w2 = model.steady_state(20.0, PAPER.alpha(d), PAPER)
    f = model.rhs(np.vstack([w1, w2, d]), 20.0, PAPER)
    np.testing.assert_allclose(f[:2], 0.0, atol=1e-9)
    np.testing.assert_allclose(rate, f[2], rtol=1e-12)
    assert np.all(np.diff(rate) > 0), "wear accelerates as α falls"


def test_quasi_steady_life_matches_the_full_step_life() -> None:
    """Started from the start-up's deposit the quadrature is the step life (≤ 0.01 %).

    From D = 0 it is longer by about the time the smooth stage needs to deposit what the
    start-up deposits in a second: D0 / Ḋ(0).
    """
    full = simulate(step(20.0)).failure_time
    d0 = float(paper.sharp_stage(10.0).deterioration[-1])
    t_with = course.quasi_steady_life(initial_deterioration=d0)
    t_without = course.quasi_steady_life()
    assert t_with == pytest.approx(full, rel=1e-4)
    rate0 = model.quasi_steady_wear_rate(20.0, PAPER.alpha0, PAPER)
    assert t_without - t_with == pytest.approx(d0 / rate0, rel=0.01)


def test_quasi_steady_trajectory_ends_at_the_quadrature_life() -> None:
    t, d = course.quasi_steady_trajectory(n_points=50)
    assert np.all(np.diff(t) > 0) and np.all(np.diff(d) > 0)
    assert t[-1] == pytest.approx(course.quasi_steady_life(), rel=1e-6)
    assert d[-1] == pytest.approx(0.99 * PAPER.d_max)


def test_quasi_steady_life_edge_cases() -> None:
    assert course.quasi_steady_life(0.0) == math.inf
    assert course.quasi_steady_life(initial_deterioration=995.0) == 0.0
    with pytest.raises(ValueError, match="initial_deterioration"):
        course.quasi_steady_life(initial_deterioration=-1.0)
    with pytest.raises(ValueError, match="current"):
        course.quasi_steady_life(-1.0)
    with pytest.raises(ValueError, match="threshold"):
        course.quasi_steady_life(threshold=1.5)


def test_wear_budget_splits_step_and_duty_cycle() -> None:
    life = simulate(step(20.0))
    duty = simulate(square(20.0, 10_000.0, 10.0))
    b_step, b_duty = course.wear_budget(life), course.wear_budget(duty)
    for b, r in ((b_step, life), (b_duty, duty)):
        assert b.sharp + b.smooth == pytest.approx(r.deterioration[-1] - r.deterioration[0])
        assert 0.0 < b.sharp_time_fraction < 0.01
    assert b_step.n_switches == 1 and b_step.sharp_fraction < 0.01
    assert b_duty.sharp_fraction > 0.5
    assert_quoted(b_duty.sharp_fraction, "core", "wear_budget_fig10.sharp_fraction")
    assert_quoted(b_duty.sharp_time_fraction, "core", "wear_budget_fig10.sharp_time_fraction")
    with pytest.raises(ValueError, match="window"):
        course.wear_budget(life, window=0.0)


def test_time_scales_match_a_simulated_settling() -> None:
    """After 10 slow mechanical time constants a start-up is at its steady state; after 1 not."""
    ts = course.time_scales(20.0)
    tau_fast, tau_slow = ts.mechanical
    assert 0 < tau_fast < tau_slow < 1.0
    assert ts.ratio > 1e6
    run = paper.sharp_stage(10.0, t_end=10 * tau_slow, n_points=501)
    w1, w2 = model.steady_state(20.0, 10.0, PAPER)
    assert run.omega_wheel[-1] == pytest.approx(w2, rel=1e-3)
    k = int(np.searchsorted(run.t, tau_slow))
    assert abs(run.omega_wheel[k] / w2 - 1) > 0.1
    assert ts.quasi_steady_slip == pytest.approx(PAPER.r1 * w1 - PAPER.r2 * w2)


@pytest.mark.parametrize("method", ["LSODA", "BDF", "Radau"])
def test_one_solver_call_steps_over_the_off_phases(method: str) -> None:
    """The documented trap: one solve_ivp call over Fig. 10's square wave misses the stops
    and returns the 20 A step's life (Fig. 8's), at the README's precision, per method."""
    one = course.single_call_failure_time(square(20.0, 10_000.0, 10.0), method=method)
    assert one is not None
    assert_quoted(one / 3600.0, "core", f"single_call_h.{method}")
    assert_quoted(one / 3600.0, "core", "fig08.failure_time_h", ".0f")

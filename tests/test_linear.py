"""Tests of fdlab.linear: operating points, linearization, wear pole, DC gains."""

from __future__ import annotations

import warnings

import control as ct
import numpy as np
import pytest

from fdlab import linear, model
from fdlab.params import PAPER


def _wear_pole_formula(current: float, dbar: float, p=PAPER) -> float:
    """Independent closed form of dḊ*/dD on the slow manifold (linear wear law).

    Δv* = Km·I·r1·B2/(B1·B2 + α·S), S = B1·r2² + B2·r1², Ḋ* = c·α·Δv*², dα/dD = −m.
    """
    alpha = p.alpha0 * (1.0 - dbar)
    s = p.B1 * p.r2**2 + p.B2 * p.r1**2
    k = (p.Km * current * p.r1 * p.B2) ** 2
    den = p.B1 * p.B2 + alpha * s
    dgdalpha = p.c * k * (p.B1 * p.B2 - alpha * s) / den**3
    return -p.wear.m * dgdalpha


# --- operating points --------------------------------------------------------------------
@pytest.mark.parametrize("current, dbar", [(20.0, 0.0), (20.0, 0.5), (5.0, 0.9), (20.0, 0.99)])
def test_operating_point_matches_closed_form(current, dbar):
    op = linear.operating_point(current, dbar)
    w1, w2 = model.steady_state(current, PAPER.alpha(dbar * PAPER.d_max), PAPER)
    assert op.omega_motor == pytest.approx(float(w1), rel=1e-9)
    assert op.omega_wheel == pytest.approx(float(w2), rel=1e-9)
    assert op.slip_speed == pytest.approx(PAPER.r1 * float(w1) - PAPER.r2 * float(w2), rel=1e-6)
    # the quasi-steady point is not an equilibrium of D: it wears at c·α·Δv²
    assert op.deterioration_rate > 0


def test_operating_point_paper_smooth_stage_slip():
    # MODEL.md: "between them is a smooth stage with slip near 7 mm/s" (new drive, 20 A)
    assert linear.operating_point(20.0, 0.0).slip_speed == pytest.approx(6.77e-3, rel=1e-2)


@pytest.mark.parametrize(
    "bad",
    [
        dict(current=-1.0, dbar=0.1),
        dict(current=20.0, dbar=1.0),
        dict(current=20.0, dbar=float("nan")),
    ],
)
def test_operating_point_bad_input(bad):
    with pytest.raises(ValueError, match="current|dbar"):
        linear.operating_point(**bad)


def test_operating_point_failure_is_an_error_not_none():
    with pytest.raises(linear.OperatingPointError, match="failed"):
        linear.operating_point(20.0, 0.5, initial_guess=(np.nan, np.nan))


def test_python_control_traps_still_exist():
    """The traps linear.py works around (control 0.10.2); if one disappears, simplify."""
    sys = linear.drive_system()
    x0 = [0.0, 0.0, 500.0]
    # state_indices + input_indices without deriv_indices: shape error inside scipy root
    with pytest.raises(TypeError, match="shape"), warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # it also warns about the count
        ct.find_operating_point(sys, x0, [20.0], state_indices=[2], input_indices=[0])
    # the right indices still warn (unused outputs are counted as constraints)
    with pytest.warns(UserWarning, match="number of constraints"):
        op = ct.find_operating_point(
            sys, x0, [20.0], state_indices=[2], input_indices=[0], deriv_indices=[0, 1]
        )
    assert op.states[0] == pytest.approx(linear.operating_point(20.0, 0.5).omega_motor)
    # a failed search returns None silently unless return_result=True
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        bad = ct.find_operating_point(linear.mechanical_system(), [np.nan, np.nan], [20.0])
    assert bad.states is None


# --- linearization -------------------------------------------------------------------------
def test_linearization_names_and_shapes():
    g = linear.linearize_at(20.0, 0.5)
    assert g.state_labels == list(model.STATE_NAMES)
    assert g.input_labels == ["current"]
    assert g.output_labels == list(linear.OUTPUT_NAMES)
    gm = linear.linearize_at(20.0, 0.5, mechanical_only=True)
    assert gm.state_labels == ["omega_motor", "omega_wheel"]
    np.testing.assert_allclose(gm["v2", "current"].C, [[0.0, PAPER.r2]], atol=1e-9)
    # ∂f/∂I = (Km/J1, 0, 0) (eq. 32)
    assert g.B[:, 0] == pytest.approx([PAPER.Km / PAPER.J1, 0.0, 0.0], rel=1e-9)


def test_poles_match_analytic_jacobian():
    g = linear.linearize_at(20.0, 0.5)
    ev = np.sort(
        np.linalg.eigvals(model.jacobian(linear.operating_point(20.0, 0.5).states, PAPER)).real
    )
    poles = np.sort(g.poles().real)
    assert np.all(np.abs(g.poles().imag) == 0)
    np.testing.assert_allclose(poles, ev, rtol=1e-5)


def test_wear_pole_sign_and_value_at_dbar_09():
    pm = linear.pole_migration(20.0, [0.9])
    lam = pm.wear[0]
    assert lam > 0  # self-accelerating: less α → more slip → more wear
    assert lam == pytest.approx(_wear_pole_formula(20.0, 0.9), rel=1e-2)
    assert lam == pytest.approx(4.34e-5, rel=1e-2)
    assert np.all(pm.mechanical < 0)


def test_too_coarse_difference_step_gets_the_wear_pole_wrong():
    op = linear.operating_point(20.0, 0.9)
    sys = linear.drive_system()
    exact = _wear_pole_formula(20.0, 0.9)

    def wear(lin):
        return float(np.min(np.abs(lin.poles().real)))

    coarse = wear(ct.linearize(sys, op.states, [20.0], eps=1e-2))
    assert abs(coarse / exact - 1) > 0.03  # one-sided error eps·r2/(2Δv) on ∂Ḋ/∂ω2
    fine = wear(linear.linearize_at(20.0, 0.9, eps=1e-2))  # Richardson cancels it
    assert fine == pytest.approx(exact, rel=1e-3)


def test_default_python_control_step_is_not_enough_at_dbar_05():
    op = linear.operating_point(20.0, 0.5)
    plain = ct.linearize(linear.drive_system(), op.states, [20.0])  # eps = 1e-6
    ev = np.sort(np.linalg.eigvals(model.jacobian(op.states, PAPER)).real)
    err = np.abs(np.sort(plain.poles().real) / ev - 1)
    assert err.max() > 1e-5


def test_wear_pole_positive_and_growing_along_the_wear_path():
    pm = linear.pole_migration(20.0, np.linspace(0.0, 0.99, 12))
    assert np.all(pm.wear > 0)
    assert np.all(np.diff(pm.wear) > 0)
    # the wheel mode slows down as α falls; the roller mode tends to −B1/J1
    assert np.all(np.diff(pm.mechanical[:, 1]) > 0)
    assert pm.mechanical[-1, 0] == pytest.approx(-PAPER.B1 / PAPER.J1, rel=0.05)


def test_slow_manifold_pole_agrees_where_time_scales_separate():
    for dbar in (0.0, 0.5, 0.9):
        lam = linear.pole_migration(20.0, [dbar]).wear[0]
        assert linear.wear_pole_slow_manifold(20.0, dbar) == pytest.approx(lam, rel=1e-3)


# --- DC gains -------------------------------------------------------------------------------
@pytest.mark.parametrize("dbar", [0.0, 0.5, 0.9])
def test_dc_gain_is_slope_of_nonlinear_steady_state(dbar):
    gains = linear.dc_gains(20.0, dbar)
    h = 0.05
    lo, hi = linear.operating_point(20.0 - h, dbar), linear.operating_point(20.0 + h, dbar)
    for name in linear.MECH_OUTPUT_NAMES:
        slope = (getattr(hi, name) - getattr(lo, name)) / (2 * h)
        assert gains[name] == pytest.approx(slope, rel=1e-6), name

"""Tests of fdlab.linear: operating points, linearization, wear pole, DC gains."""

from __future__ import annotations

import json
import subprocess
import sys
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
    # signal names are not accepted as indices
    with pytest.raises(IndexError), warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        ct.find_operating_point(
            sys,
            x0,
            [20.0],
            state_indices=["deterioration"],
            input_indices=["current"],
            deriv_indices=["omega_motor", "omega_wheel"],
        )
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


def test_three_state_dc_gain_is_not_the_steady_state_slope():
    """With the wear pole in the RHP the 3-state 'DC gain' is no physical steady state."""
    g3 = np.asarray(linear.linearize_at(20.0, 0.5).dcgain()).reshape(-1)
    slip = linear.OUTPUT_NAMES.index("slip_speed")
    assert g3[slip] < 0 < linear.dc_gains(20.0, 0.5)["slip_speed"]


# --- frequency response and step figures ----------------------------------------------------
def test_slip_channel_is_band_pass_and_bandwidth_is_inf():
    s = linear.channel_summary(20.0, 0.5, "slip_speed")
    assert s.band_pass
    assert s.bandwidth == np.inf  # control.bandwidth: never 3 dB below the tiny DC gain
    lo, hi = s.half_power_band
    assert 0 < lo < s.peak_frequency < hi < np.inf
    assert s.peak_gain > 100 * s.dc_gain
    # with an explicit time grid the slip step response settles (auto grid: NaN)
    assert np.isfinite(s.step["SettlingTime"])
    assert s.step["SteadyStateValue"] == pytest.approx(s.dc_gain, rel=1e-9)


def test_speed_channel_is_low_pass_and_slows_with_wear():
    new, worn = (linear.channel_summary(20.0, x, "v2") for x in (0.0, 0.9))
    assert not new.band_pass and np.isnan(new.half_power_band[0])
    assert worn.bandwidth < new.bandwidth / 3  # the wheel decouples as α falls
    # bandwidth ≈ the wheel pole for a first-order-like channel
    wheel = -linear.pole_migration(20.0, [0.0]).mechanical[0, 1]
    assert new.bandwidth == pytest.approx(wheel, rel=0.05)
    assert new.step["Overshoot"] == 0.0


def test_frequency_responses_are_python_control_objects():
    frs = linear.frequency_responses(20.0, [0.0, 0.9], "omega_wheel", omega=[1e-3, 1.0])
    assert [f.sysname for f in frs] == ["dbar_0_00", "dbar_0_90"]
    assert frs[0].magnitude[0] == pytest.approx(linear.dc_gains(20.0, 0.0)["omega_wheel"], 1e-4)
    with pytest.raises(ValueError, match="output"):
        linear.frequency_responses(20.0, [0.5], "dbar")


# --- linear versus nonlinear ----------------------------------------------------------------
def test_linear_vs_nonlinear_error_grows_with_the_square_of_the_step():
    c = linear.compare_small_steps(20.0, 0.5, steps=(0.02, 0.2), t_end=2.0, n_points=401)
    assert c.error_exponent("dbar") == pytest.approx(2.0, abs=0.02)
    assert c.error_exponent("slip_speed") > 1.3
    # the speeds themselves are linear to better than 1e-5 relative for δI ≤ 0.2 A
    v2 = c.outputs.index("v2")
    assert np.all(c.relative_error[:, v2] < 1e-5)
    with pytest.raises(ValueError, match="steps"):
        linear.compare_small_steps(20.0, 0.5, steps=(0.1,))


# --- CLI ------------------------------------------------------------------------------------
def test_cli_json_contract(capsys):
    from fdlab.cli import main

    assert main(["linearize", "--current", "20", "--dbar", "0.5", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["states"] == list(model.STATE_NAMES)
    a = np.array(data["A"])
    assert a.shape == (3, 3) and np.array(data["B"]).shape == (3, 1)
    assert np.array(data["C"]).shape == (5, 3) and np.array(data["D"]).shape == (5, 1)
    ev = np.linalg.eigvals(linear.jacobian_at(20.0, 0.5))
    np.testing.assert_allclose(sorted(p[0] for p in data["poles"]), np.sort(ev.real), rtol=1e-5)
    assert all(p[1] == 0.0 for p in data["poles"])
    assert data["operating_point"]["omega_wheel"] == pytest.approx(13.4444, rel=1e-5)
    assert data["wear_pole"] > 0
    assert data["channels"]["slip_speed"]["bandwidth_rad_s"] is None  # inf → null
    assert data["channels"]["v2"]["bandwidth_rad_s"] == pytest.approx(1.65, rel=0.01)


def test_cli_mechanical_and_bode(tmp_path, capsys):
    from fdlab.cli import main

    png = tmp_path / "bode.png"
    assert main(["linearize", "--dbar", "0.9", "--mechanical", "--json", "--bode", str(png)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["states"] == ["omega_motor", "omega_wheel"] and "wear_pole" not in data
    assert png.stat().st_size > 10_000


@pytest.mark.parametrize(
    "args, word",
    [
        (["--dbar", "1.0"], "--dbar"),
        (["--dbar", "-0.1"], "--dbar"),
        (["--dbar", "x"], "--dbar"),
        (["--current", "-2"], "--current"),
        (["--set", "m=0"], "m"),
    ],
)
def test_cli_bad_input_exits_2(args, word, capsys):
    from fdlab.cli import main

    assert main(["linearize", *args]) == 2
    err = capsys.readouterr().err
    assert word in err and err.count("\n") == 1


def test_cli_module_does_not_import_control_or_matplotlib():
    code = (
        "import sys, fdlab.commands.linearize as m; "
        "bad = [k for k in ('control', 'matplotlib') if k in sys.modules]; "
        "print(bad)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == "[]", out.stderr


# --- figures --------------------------------------------------------------------------------
def test_figures_build_with_the_expected_content():
    from fdlab.plots import linear as figs

    pm = linear.pole_migration(20.0, [0.0, 0.5, 0.9])
    fig = figs.pole_migration_figure(pm)
    ax_m = fig.axes[0]
    np.testing.assert_allclose(ax_m.lines[1].get_ydata(), -pm.mechanical[:, 1])
    frs = {o: linear.frequency_responses(20.0, [0.0, 0.9], o) for o in linear.BODE_OUTPUTS}
    bode = figs.bode_figure(frs, ["new", "worn"])
    assert len(bode.axes) == 6 and len(bode.axes[0].lines) >= 2
    c = linear.compare_small_steps(20.0, 0.5, steps=(0.05, 0.1), t_end=1.0, n_points=101)
    assert len(figs.step_comparison_figure(c).axes) == 3

"""Tests of fdlab.linear: operating points, linearization, wear pole, DC gains."""

from __future__ import annotations

import json
import subprocess
import sys
import warnings

import control as ct
import numpy as np
import pytest
from quoted import assert_quoted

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


def test_operating_point_relies_on_return_result_not_on_states_being_none():
    """What operating_point needs from python-control: ``return_result=True`` gives the
    root-finder's verdict beside the states, on the mechanical subsystem (no indices)."""
    sys = linear.mechanical_system(PAPER, 500.0)
    op = ct.find_operating_point(sys, [0.0, 0.0], [20.0], return_result=True)
    assert op.result.success
    w1, w2 = model.steady_state(20.0, PAPER.alpha(500.0), PAPER)
    np.testing.assert_allclose(op.states, [w1, w2], rtol=1e-9)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        bad = ct.find_operating_point(sys, [np.nan, np.nan], [20.0], return_result=True)
    assert not bad.result.success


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


def _one_sided_wear_pole_error(dbar: float, eps: float) -> float:
    """Relative error of the wear pole of a one-sided difference Jacobian with step ``eps``.

    The difference quotient ``(f(x + eps·e_k) − f(x))/eps`` is what ``control.linearize``
    computes (its default step is 1e-6); written here so that the figure does not depend
    on python-control keeping that scheme.
    """
    x = linear.operating_point(20.0, dbar).states
    f0 = model.rhs(x, 20.0, PAPER)
    jac = np.column_stack([(model.rhs(x + eps * e, 20.0, PAPER) - f0) / eps for e in np.eye(3)])
    approx, exact = (np.linalg.eigvals(j).real for j in (jac, model.jacobian(x, PAPER)))
    wear, wear_exact = (float(v[np.argmin(np.abs(v))]) for v in (approx, exact))
    return abs(wear / wear_exact - 1.0)


def test_poles_match_analytic_jacobian_at_the_quoted_precision():
    """Richardson-extrapolated linearize_at against the analytic Jacobian over the wear path."""
    errors = []
    for dbar in np.linspace(0.0, 0.99, 34):  # benchmarks/bench_linear.py's grid
        g = linear.linearize_at(20.0, float(dbar))
        assert np.all(g.poles().imag == 0)
        poles = np.sort(g.poles().real)
        exact = np.sort(np.linalg.eigvals(linear.jacobian_at(20.0, float(dbar))).real)
        errors.append(np.max(np.abs(poles / exact - 1.0)))
    assert_quoted(max(errors), "linear", "pole_error_max")
    poles = np.sort(linear.linearize_at(20.0, 0.5).poles().real)
    for key, value in zip(("fast", "wheel", "wear"), poles, strict=True):
        assert_quoted(value, "linear", f"poles_at_dbar_05.{key}")


def test_wear_pole_sign_and_value_at_dbar_09():
    pm = linear.pole_migration(20.0, [0.9])
    lam = pm.wear[0]
    assert lam > 0  # self-accelerating: less α → more slip → more wear
    # the 3-state pole and the slow-manifold rate differ by about |λ_wear/λ_wheel| ≈ 1e-4
    assert lam == pytest.approx(_wear_pole_formula(20.0, 0.9), rel=1e-3)
    assert np.all(pm.mechanical < 0)


def test_doubling_times_of_the_wear_pole():
    pm = linear.pole_migration(20.0, [0.0, 0.9])
    assert_quoted(pm.wear_doubling_time_h[0], "linear", "doubling_time_h.dbar_0")
    assert_quoted(pm.wear_doubling_time_h[1], "linear", "doubling_time_h.dbar_09")
    np.testing.assert_allclose(pm.wear_doubling_time_h, np.log(2) / pm.wear / 3600.0, rtol=1e-15)


def test_one_sided_differences_get_the_wear_pole_wrong_and_richardson_does_not():
    """A one-sided step of 1e-6 (python-control's default) or 1e-2 against the exact pole.

    Its error is ``eps·f''/2``: at 1e-2 it is dominated by ``eps·r2/(2·Δv)`` on ∂Ḋ/∂ω2,
    which is why linearize_at combines two steps. The figures are the README's.
    """
    assert_quoted(_one_sided_wear_pole_error(0.5, 1e-6), "linear", "one_sided.eps_1e-6")
    assert_quoted(_one_sided_wear_pole_error(0.5, 1e-2), "linear", "one_sided.eps_1e-2")
    exact = float(np.min(np.abs(np.linalg.eigvals(linear.jacobian_at(20.0, 0.9)).real)))
    fine = float(np.min(np.abs(linear.linearize_at(20.0, 0.9, eps=1e-2).poles().real)))
    assert fine == pytest.approx(exact, rel=1e-6)  # Richardson cancels it even at 1e-2
    plain = linear.linearize_at(20.0, 0.9, eps=1e-2, richardson=False)
    assert abs(float(np.min(np.abs(plain.poles().real))) / exact - 1) > 0.03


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
    assert_quoted(new.dc_gain, "linear", "v2.dc_gain_m_s_per_A")
    assert_quoted(new.bandwidth, "linear", "v2.bandwidth_rad_s_dbar_0")
    assert_quoted(worn.bandwidth, "linear", "v2.bandwidth_rad_s_dbar_09")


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
    # the numbers are the library's (the command only prints them)
    lib = np.sort(linear.linearize_at(20.0, 0.5).poles().real)
    np.testing.assert_array_equal([p[0] for p in data["poles"]], lib)
    assert all(p[1] == 0.0 for p in data["poles"])
    ev = np.linalg.eigvals(linear.jacobian_at(20.0, 0.5))
    np.testing.assert_allclose(lib, np.sort(ev.real), rtol=1e-8)
    w2 = float(model.steady_state(20.0, PAPER.alpha(500.0), PAPER)[1])  # closed form, eqs. 4-5
    assert data["operating_point"]["omega_wheel"] == pytest.approx(w2, rel=1e-9)
    wear = linear.pole_migration(20.0, [0.5])
    assert data["wear_pole"] == pytest.approx(wear.wear[0], rel=1e-12)
    assert data["wear_doubling_time_h"] == pytest.approx(wear.wear_doubling_time_h[0], rel=1e-12)
    assert data["channels"]["slip_speed"]["bandwidth_rad_s"] is None  # inf → null
    v2 = linear.channel_summary(20.0, 0.5, "v2")
    assert data["channels"]["v2"]["bandwidth_rad_s"] == pytest.approx(v2.bandwidth, rel=1e-12)
    assert data["channels"]["v2"]["dc_gain"] == pytest.approx(v2.dc_gain, rel=1e-12)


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

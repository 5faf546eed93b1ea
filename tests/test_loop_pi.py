"""The PI controller, the derating policy and the design on the linear plant."""

import math

import control as ct
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fdlab import inputs, loop, model
from fdlab.params import PAPER
from fdlab.simulation import simulate


@pytest.fixture(scope="module")
def ctrl():
    return loop.design_pi()


# --- design on the linear model -------------------------------------------------------
def test_plant_matches_the_model_jacobian():
    """linear.py's python-control plant has the poles and DC gain of model.jacobian/steady_state."""
    for dbar in (0.0, 0.5, 0.9):
        d = PAPER.deterioration_at(dbar)
        alpha = float(PAPER.alpha(d))
        w1, w2 = model.steady_state(20.0, alpha, PAPER)
        a = model.jacobian([w1, w2, d], PAPER)[:2, :2]
        g = loop.plant(dbar, params=PAPER)
        assert np.sort(g.poles().real) == pytest.approx(
            np.sort(np.linalg.eigvals(a).real), rel=1e-6
        )
        assert float(np.real(g.dcgain())) == pytest.approx(PAPER.r2 * w2 / 20.0, rel=1e-6)


def test_phase_margin_new_drive_and_over_the_wear_path(ctrl):
    new = loop.loop_margins(ctrl, [0.0])[0]
    assert new["phase_margin_deg"] >= 60.0
    worn = loop.loop_margins(ctrl, np.linspace(0.0, 0.9, 10))
    assert min(m["phase_margin_deg"] for m in worn) >= 45.0
    # the quoted design figures: 86.9° new, 49.2° at D̄ = 0.9 (the lowest on the path)
    assert new["phase_margin_deg"] == pytest.approx(86.9, abs=0.05)
    assert worn[-1]["phase_margin_deg"] == pytest.approx(49.2, abs=0.05)
    assert min(m["phase_margin_deg"] for m in worn) == worn[-1]["phase_margin_deg"]
    assert min(m["gain_margin"] for m in worn) > 10.0
    # the plant slows down as α falls: the crossover drops along the wear path
    wc = [m["crossover_rad_s"] for m in worn]
    assert wc[0] > wc[-1] > 0.5


def test_discrete_margins_close_to_continuous(ctrl):
    """At 100 Hz the sampled loop loses only the ZOH's half-sample delay (≈ ωc·dt/2)."""
    d = loop.loop_margins(ctrl, [0.0], discrete=True)[0]
    c = loop.loop_margins(ctrl, [0.0], discrete=False)[0]
    lag = math.degrees(c["crossover_rad_s"] * ctrl.dt / 2)
    assert c["phase_margin_deg"] - d["phase_margin_deg"] == pytest.approx(lag, abs=0.5)


def test_reference_step_no_overshoot_new_drive(ctrl):
    info = loop.reference_step_info(ctrl, 0.0)
    assert info["Overshoot"] < 1.0
    assert info["SettlingTime"] < 5.0


def test_nominal_speed_is_the_open_loop_steady_speed():
    """Independent: the nonlinear simulator at 20 A with (almost) no wear settles there."""
    p = PAPER.with_values(c=1e-12)
    res = simulate(inputs.step(20.0), p, t_end=30.0)
    assert loop.nominal_speed(20.0) == pytest.approx(p.r2 * res.omega_wheel[-1], rel=1e-6)


def test_steady_current_holds_the_speed():
    p = PAPER.with_values(c=1e-12, b=4.0)  # a worn contact, frozen
    i = float(loop.steady_current(4.0, p.alpha0, params=p))
    res = simulate(inputs.step(i), p, t_end=60.0)
    assert p.r2 * res.omega_wheel[-1] == pytest.approx(4.0, rel=1e-6)


# --- the controller law ---------------------------------------------------------------
def test_bumpless_reference_change(ctrl):
    """β = 0: a reference step does not move the output; β = 1 kicks it by kp·Δr."""
    u0, _ = ctrl.step(20.0, 4.0, 4.0, 25.0, 20.0)
    u1, _ = ctrl.step(20.0, 4.5, 4.0, 25.0, 20.0)
    assert u1 == u0
    k1 = ctrl.with_values(setpoint_weight=1.0)
    a, _ = k1.step(20.0, 4.0, 4.0, 25.0, 20.0)
    b, _ = k1.step(20.0, 4.5, 4.0, 25.0, 20.0)
    assert b - a == pytest.approx(0.5 * ctrl.kp)


def test_bumpless_integral_reproduces_the_current(ctrl):
    xi = ctrl.bumpless_integral(17.3, 4.2, 4.1)
    u, _ = ctrl.step(xi, 4.2, 4.1, 25.0, 17.3)
    assert u == pytest.approx(17.3)


@pytest.mark.parametrize("mode", ["back-calculation", "conditional"])
def test_integrator_bounded_in_saturation(ctrl, mode):
    """A persistent error at the limit: the integral settles (anti-windup) or ramps (none)."""
    c = ctrl.with_values(anti_windup=mode)
    e = 1.0  # ref 5, measured 4, limit 10 A (the plant cannot follow)
    # equilibrium of the back-calculation: v − u = tt·ki·e, with v = kp·(β·r − y) + x_I
    bound = 10.0 + c.tt * c.ki * e + c.kp * abs(c.setpoint_weight * 5.0 - 4.0) + 1e-9
    xi, u = 0.0, 0.0
    hist = []
    for _ in range(20000):  # 200 s
        u, xi = c.step(xi, 5.0, 4.0, 10.0, u)
        hist.append(xi)
    assert max(abs(x) for x in hist) <= bound
    assert u == 10.0
    xi_n, u = 0.0, 0.0
    n = ctrl.with_values(anti_windup="none")
    for _ in range(20000):
        u, xi_n = n.step(xi_n, 5.0, 4.0, 10.0, u)
    assert xi_n == pytest.approx(n.ki * e * 200.0, rel=1e-6)  # unbounded growth


def test_windup_recovery_overshoot(ctrl):
    """Derating event 25 → 15 → 25 A, the quoted figures: the integral peaks at 335 A
    without anti-windup and 38 A with back-calculation; the recovery overshoot is 25 %
    without it and 0 % with it (conditional integration: 4 %)."""
    demo = loop.windup_demo(ctrl)
    v0 = loop.nominal_speed()
    assert demo.v_nominal == v0 and demo.t_recovery == 35.0
    # the overshoot is measured independently of WindupDemo.overshoot
    r = demo.records["none"]
    over_none = (PAPER.r2 * r.omega_wheel[r.t >= 35.0].max() - v0) / v0
    assert demo.overshoot("none") == pytest.approx(over_none, rel=1e-12)
    assert 100 * demo.overshoot("none") == pytest.approx(25.0, abs=0.5)
    assert 100 * demo.overshoot("back-calculation") == pytest.approx(0.0, abs=0.5)
    assert 100 * demo.overshoot("conditional") == pytest.approx(4.0, abs=0.5)
    assert demo.integral_peak("none") == pytest.approx(335.0, abs=0.5)
    assert demo.integral_peak("back-calculation") == pytest.approx(38.0, abs=0.5)
    assert demo.to_dict()["modes"]["none"]["integral_peak_A"] == demo.integral_peak("none")
    # the current never leaves [0, I_max] in any mode
    for rec in demo.records.values():
        assert rec.current.min() >= 0.0 and rec.current.max() <= 25.0


def test_current_slew_limit(ctrl):
    c = ctrl.with_values(slew_current=50.0)
    u, _ = c.step(20.0, 5.0, 0.0, 25.0, 0.0)  # unlimited output would be 20 A
    assert u == pytest.approx(50.0 * c.dt)


# --- the derating law -----------------------------------------------------------------
@settings(max_examples=60, deadline=None)
@given(
    k=st.floats(0.0, 0.99),
    knee=st.floats(0.0, 0.95),
    x=st.floats(0.0, 1.0),
    y=st.floats(0.0, 1.0),
)
def test_derating_never_raises_the_limit(k, knee, x, y):
    pol = loop.AdaptivePolicy(k_current=k, knee=knee, k_speed=k)
    und = loop.AdaptivePolicy()
    assert pol.i_max(x) <= und.i_max(x) == pol.i_max0
    lo, hi = min(x, y), max(x, y)
    assert pol.i_max(hi) <= pol.i_max(lo)
    assert pol.speed_reference(4.7, hi) <= pol.speed_reference(4.7, lo) <= 4.7


@pytest.mark.parametrize("dbar", [0.3, 0.7, 0.9])
def test_derated_loop_never_draws_more_current(ctrl, dbar):
    """Closed loop on the plant: with derating, every sample of a start and the smooth
    stage's current stay at or below those of the undegraded law at the same D̄."""
    d = PAPER.deterioration_at(dbar)
    v0 = loop.nominal_speed()
    out = {}
    for name, pol in (
        ("undegraded", loop.SOFT_ONLY),
        ("derated", loop.DEFAULT_POLICY.with_values(k_current=0.6)),
    ):
        st0 = loop.LoopState(deterioration=d, reference=3.0)
        alpha = float(PAPER.alpha(d))
        i3 = float(loop.steady_current(3.0, alpha, params=PAPER))
        w1, w2 = model.steady_state(i3, alpha, PAPER)
        st0 = loop.LoopState(float(w1), float(w2), d, ctrl.bumpless_integral(i3, 3.0, 3.0), 3.0, i3)
        start = loop.sharp_stage(
            st0,
            ctrl,
            target=pol.speed_reference(v0, dbar),
            duration=40.0,
            i_max=pol.i_max(dbar),
            rate_up=pol.accel,
            rate_down=1.0,
            record=True,
        )
        rec = start.record
        smooth = loop.smooth_stage(
            start.state, ctrl, pol, duration=100.0, v_nominal=v0, dbar_feedback=dbar
        )
        i_smooth = smooth.totals.mean_current
        out[name] = (rec.current, i_smooth)
        assert rec.current.max() <= pol.i_max(dbar) <= pol.i_max0
    assert np.all(out["derated"][0] <= out["undegraded"][0] + 1e-9)
    assert out["derated"][1] <= out["undegraded"][1] + 1e-9


@pytest.mark.parametrize(
    "kwargs",
    [
        {"kp": -1.0, "ti": 1.0},
        {"kp": 1.0, "ti": 0.0},
        {"kp": 1.0, "ti": 1.0, "anti_windup": "magic"},
        {"kp": 1.0, "ti": 1.0, "setpoint_weight": 2.0},
        {"kp": 1.0, "ti": 1.0, "dt": 0.01, "tt": 0.005},
    ],
)
def test_bad_controller_raises(kwargs):
    with pytest.raises(ValueError):
        loop.PIController(**kwargs)


@pytest.mark.parametrize(
    "kwargs",
    [{"k_speed": 1.0}, {"k_current": -0.1}, {"i_floor": 30.0}, {"accel": 0.0}, {"decel": -1.0}],
)
def test_bad_policy_raises(kwargs):
    with pytest.raises(ValueError):
        loop.AdaptivePolicy(**kwargs)


def test_linear_plant_is_python_control():
    assert isinstance(loop.plant(0.2), ct.StateSpace)


# --- presets and the --derate text ----------------------------------------------------
def test_every_preset_is_named_once():
    assert set(loop.PRESETS) == {"default", "soft", "none", "switch-off"}
    assert loop.PRESETS["default"] is loop.DEFAULT_POLICY
    assert loop.PRESETS["none"] is loop.OPEN_LOOP_LIKE
    assert loop.SWITCH_OFF == loop.DEFAULT_POLICY.with_values(off_phase="switch-off")
    assert loop.DEFAULT_POLICY.off_phase == "track"


@pytest.mark.parametrize(
    ("spec", "expected"),
    [
        ("soft", loop.SOFT_ONLY),
        (" switch-off ", loop.SWITCH_OFF),
        ("k_speed=0.1", loop.DEFAULT_POLICY.with_values(k_speed=0.1)),
        ("accel=inf, decel=coast", loop.DEFAULT_POLICY.with_values(accel=math.inf, decel=None)),
        ("decel=0.6,i_max0=21", loop.DEFAULT_POLICY.with_values(decel=0.6, i_max0=21.0)),
    ],
)
def test_policy_from_spec(spec, expected):
    assert loop.policy_from_spec(spec) == expected


@pytest.mark.parametrize(
    "spec", ["banana=1", "k_speed", "k_speed=nan", "k_speed=2", "decel=-1", "hard", ""]
)
def test_policy_from_spec_rejects_bad_text(spec):
    with pytest.raises(ValueError) as info:
        loop.policy_from_spec(spec)
    assert "\n" not in str(info.value)


def test_unknown_policy_field_and_off_phase_raise():
    with pytest.raises(ValueError, match="unknown AdaptivePolicy field 'speed'"):
        loop.DEFAULT_POLICY.with_values(speed=1.0)
    with pytest.raises(ValueError, match="off_phase"):
        loop.AdaptivePolicy(off_phase="coast")

"""The closed loop against the nonlinear drive: sampled stages, the quasi-steady shortcut,
whole lives and the floors of issue 6."""

import json
import math

import numpy as np
import pytest
from scipy.linalg import expm

from fdlab import inputs, loop, model
from fdlab.cli import main
from fdlab.fleet.propagator import ZeroOrderHold
from fdlab.loop.stages import _Totals
from fdlab.params import PAPER
from fdlab.simulation import simulate

PAPER_SQUARE = inputs.square(20.0, 10000.0, 10.0)


@pytest.fixture(scope="module")
def ctrl():
    return loop.design_pi()


@pytest.fixture(scope="module")
def open_loop():
    return loop.open_loop_life(PAPER_SQUARE)


@pytest.fixture(scope="module")
def adaptive(ctrl):
    return loop.closed_loop_life(PAPER_SQUARE, ctrl, loop.DEFAULT_POLICY)


def test_discretisation_equals_van_loan_expm():
    """The closed-form ZOH coefficients against scipy's expm of Van Loan's block matrix."""
    d = ZeroOrderHold(PAPER, 0.01)
    for alpha in (10.0, 1.0, 0.1):
        phi0, phi1, W, s0, s1 = d.get(alpha)
        F, h = d.matrix(alpha), 0.01
        q = np.array([PAPER.r1, -PAPER.r2, 0.0])
        M = np.zeros((6, 6))
        M[:3, :3], M[:3, 3:], M[3:, 3:] = -F.T, np.outer(q, q), F
        E = expm(M * h)
        N = np.zeros((6, 6))
        N[:3, :3], N[:3, 3:] = F, np.eye(3)
        S = expm(N * h)[:3, 3:]
        assert np.array([phi0, phi1]) == pytest.approx(E[3:5, 3:], rel=1e-12, abs=1e-14)
        assert np.reshape(W, (3, 3)) == pytest.approx(E[3:, 3:].T @ E[:3, 3:], rel=1e-10, abs=1e-16)
        assert np.array([s0, s1]) == pytest.approx(S[:2], rel=1e-12, abs=1e-16)


@pytest.mark.parametrize("accel", [0.1, math.inf])
def test_sampled_stage_matches_solve_ivp_replay(ctrl, accel):
    """Replay the controller's held current through the core simulator (solve_ivp on the
    nonlinear model): same speeds and the same wear, soft and hard starts."""
    v0 = loop.nominal_speed()
    d0 = 300.0
    st, rec, _ = loop.sharp_stage(
        loop.LoopState(deterioration=d0),
        ctrl,
        PAPER,
        target=v0,
        duration=60.0,
        i_max=25.0,
        rate_up=accel,
        rate_down=1.0,
        record=True,
    )
    sched = inputs.from_arrays(rec.t, rec.current, "previous")
    res = simulate(
        sched,
        PAPER,
        t_end=st.t,
        initial_state=(0, 0, d0),
        t_eval=np.append(rec.t[1:], st.t),
        rtol=1e-10,
        atol=(1e-9, 1e-10, 1e-9),
    )
    assert st.deterioration - d0 == pytest.approx(res.deterioration[-1] - d0, rel=2e-4)
    assert np.max(np.abs(res.omega_wheel[1:-1] - rec.omega_wheel[1:])) < 1e-3
    assert st.omega_wheel == pytest.approx(res.omega_wheel[-1], rel=1e-6)


def test_soft_start_and_coast_stop_cut_the_sharp_wear(ctrl):
    """Hard start and stop cost several units of D; the soft start and coast-rate stop ≪ 1."""
    v0 = loop.nominal_speed()
    wear = {}
    for name, pol in (("hard", loop.OPEN_LOOP_LIKE), ("soft", loop.SOFT_ONLY)):
        st, _, _ = loop.sharp_stage(
            loop.LoopState(),
            ctrl,
            PAPER,
            target=v0,
            duration=90.0,
            i_max=25.0,
            rate_up=pol.accel,
            rate_down=pol.decel_limit(v0),
            settle=(2e-3, 1.0),
        )
        d1 = st.deterioration
        st2, _, _ = loop.sharp_stage(
            st,
            ctrl,
            PAPER,
            target=0.0,
            duration=10.0,
            i_max=25.0,
            rate_up=pol.accel,
            rate_down=pol.decel_limit(v0),
        )
        wear[name] = (d1, st2.deterioration - d1)
    # the PI with reference steps (25 A limit) starts and stops almost as hard as the open
    # loop's 20 A step (≈ 6.4 and ≈ 6.3)
    assert wear["hard"][0] > 3.0 and wear["hard"][1] > 3.0
    assert wear["hard"][0] > 10 * wear["soft"][0] and wear["hard"][1] > 300 * wear["soft"][1]
    assert wear["soft"][0] < 0.25 and wear["soft"][1] < 0.01


def test_quasi_steady_shortcut_matches_full_sampling(ctrl):
    """Three whole cycles (on 600 s, off 10 s) from D̄ = 0.5: fully sampled at 100 Hz
    against sampled starts/stops + quasi-steady smooth stages. Wear, distance, energy
    agree to 0.5 %."""
    pol = loop.DEFAULT_POLICY
    v0 = loop.nominal_speed()
    d0 = PAPER.deterioration_at(0.5)
    alpha = float(PAPER.alpha(d0))
    i0 = float(loop.steady_current(v0 * 0.97, alpha, PAPER))
    w1, w2 = model.steady_state(i0, alpha, PAPER)
    start = loop.LoopState(
        float(w1), float(w2), d0, ctrl.bumpless_integral(i0, v0 * 0.97, v0 * 0.97), v0 * 0.97, i0
    )
    totals = {}
    for mode in ("full", "shortcut"):
        tot = _Totals()
        st = start
        for _ in range(3):
            x = st.deterioration / PAPER.d_max
            kw = dict(
                target=pol.speed_reference(v0, x),
                i_max=pol.i_max(x),
                rate_up=pol.accel,
                rate_down=pol.decel_limit(v0),
                _totals=tot,
            )
            t_on_end = st.t + 600.0
            if mode == "full":
                st, _, _ = loop.sharp_stage(st, ctrl, PAPER, duration=600.0, **kw)
            else:
                st, _, _ = loop.sharp_stage(
                    st, ctrl, PAPER, duration=600.0, settle=(2e-3, 1.0), **kw
                )
                st, _, _ = loop.smooth_stage(
                    st,
                    ctrl,
                    pol,
                    PAPER,
                    duration=t_on_end - st.t,
                    v_nominal=v0,
                    dbar_feedback=None,
                    _totals=tot,
                )
            st, _, _ = loop.sharp_stage(
                st,
                ctrl,
                PAPER,
                target=0.0,
                duration=10.0,
                i_max=pol.i_max(x),
                rate_up=pol.accel,
                rate_down=pol.decel_limit(v0),
                _totals=tot,
            )
        totals[mode] = (tot.wear, tot.distance, tot.energy, st.deterioration)
    full, short = totals["full"], totals["shortcut"]
    assert short[0] == pytest.approx(full[0], rel=5e-3)
    assert short[1] == pytest.approx(full[1], rel=1e-4)
    assert short[2] == pytest.approx(full[2], rel=1e-3)


def test_controller_rate_does_not_change_the_soft_start_wear():
    v0 = loop.nominal_speed()
    wear = []
    for dt in (0.01, 0.001):
        c = loop.design_pi(dt=dt)
        st, _, _ = loop.sharp_stage(
            loop.LoopState(),
            c,
            PAPER,
            target=v0,
            duration=60.0,
            i_max=25.0,
            rate_up=0.1,
            rate_down=1.0,
        )
        wear.append(st.deterioration)
    assert wear[0] == pytest.approx(wear[1], rel=0.02)


def test_open_loop_baseline(open_loop):
    assert open_loop.life_h == pytest.approx(96.5, abs=0.2)
    # distance: 35 cycles at ≈ 4.7 m/s
    assert open_loop.distance_per_cycle_km == pytest.approx(4.71 * 10000 / 1e3, rel=0.01)


def test_energy_against_the_steady_power(open_loop, adaptive):
    """Independent closed form: the open loop converts Km·20 A·ω1* nearly all the time."""
    w1, _ = model.steady_state(20.0, PAPER.alpha0, PAPER)
    on_s = open_loop.end_time_h * 3600 * 10000 / 10010
    assert open_loop.energy_kJ == pytest.approx(PAPER.Km * 20.0 * w1 * on_s / 1e3, rel=0.01)
    # per km, both loops need about the new drive's steady Km·I·ω1/v2
    per_km = PAPER.Km * 20.0 * w1 / loop.nominal_speed()  # [J/m] = [kJ/km]
    for r in (open_loop, adaptive):
        assert r.energy_kJ / r.distance_km == pytest.approx(per_km, rel=0.05)


def test_floor_true_feedback(open_loop, adaptive):
    """Issue 6: life ≥ 3× the open loop at ≥ 97 % of its distance per cycle."""
    assert adaptive.life_h / open_loop.life_h >= 3.0
    assert adaptive.distance_per_cycle_km / open_loop.distance_per_cycle_km >= 0.97
    assert adaptive.sharp_wear_fraction < 0.05  # the soft stages removed the sharp wear
    assert np.all(adaptive.history["i_max"] <= loop.DEFAULT_POLICY.i_max0)
    assert np.all(np.diff(adaptive.history["dbar"]) > 0)


@pytest.mark.slow
def test_stop_within_the_off_phase_cannot_reach_3x(ctrl, open_loop):
    """Physics check: a full stop in ≈ 8 s costs ≥ (J2·ω0/r2)²/(α·T) per cycle, which caps
    the life near 2.7× — why the adaptive stop decelerates at the coast-down rate."""
    r = loop.closed_loop_life(PAPER_SQUARE, ctrl, loop.SOFT_ONLY.with_values(decel=0.6))
    assert 2.3 < r.life_h / open_loop.life_h < 3.0


@pytest.mark.slow
def test_floor_estimated_feedback(ctrl, open_loop, adaptive):
    """With the UKF's D̄̂ in the loop the life gain is ≥ 90 % of the true-feedback gain."""
    est = loop.closed_loop_life(
        PAPER_SQUARE, ctrl, loop.DEFAULT_POLICY, feedback="estimated", seed=1
    )
    gain_true = adaptive.life_h / open_loop.life_h - 1.0
    gain_est = est.life_h / open_loop.life_h - 1.0
    assert gain_est >= 0.9 * gain_true
    assert est.distance_per_cycle_km / open_loop.distance_per_cycle_km >= 0.97
    err = est.history["dbar_feedback"][5:] - est.history["dbar"][5:]
    assert np.max(np.abs(err)) < 0.15


def test_cli_json_contract(capsys):
    assert main(["control", "--scenario", "paper-square", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("open_loop", "adaptive"):
        assert {"life_h", "distance_km", "energy_kJ"} <= set(data[key])
    assert data["life_ratio"] >= 3.0 and data["distance_ratio"] >= 0.97
    assert data["controller"]["margins"][0]["phase_margin_deg"] >= 60.0


@pytest.mark.parametrize(
    "args",
    [
        ["--feedback", "psychic"],
        ["--scenario", "moon"],
        ["--derate", "k_speed=2"],
        ["--derate", "banana=1"],
        ["--rate", "1"],
    ],
)
def test_cli_bad_input_exits_2(args, capsys):
    assert main(["control", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "Traceback" not in err


def test_figures_build(ctrl, open_loop, adaptive):
    from matplotlib.figure import Figure

    from fdlab.plots import control as figs

    front = {
        "value": np.array([0.0, 0.1]),
        "life_h": np.array([300.0, 320.0]),
        "distance_per_cycle_km": np.array([47.0, 46.0]),
    }
    for fig in (
        figs.design_figure(ctrl),
        figs.windup_figure(loop.windup_demo(ctrl, t_low=5.0, t_after=5.0)),
        figs.pareto_figure({"k_speed": front}, open_loop),
        figs.life_comparison_figure(simulate(PAPER_SQUARE), adaptive),
        figs.estimator_figure(adaptive),
    ):
        assert isinstance(fig, Figure) and fig.axes


@pytest.mark.parametrize("dbar", [0.0, 0.8])
def test_noise_wear_rate_matches_sampled_loop(ctrl, dbar):
    """Lyapunov prediction of the measurement-noise wear against a noisy sampled loop."""
    from fdlab.estimation.sensors import DEFAULT_SENSORS

    sens = loop.averaged_sensors(DEFAULT_SENSORS, ctrl.dt)
    v0 = loop.nominal_speed()
    d = PAPER.deterioration_at(dbar)
    alpha = float(PAPER.alpha(d))
    i = float(loop.steady_current(v0, alpha, PAPER))
    w1, w2 = model.steady_state(i, alpha, PAPER)
    st = loop.LoopState(float(w1), float(w2), d, ctrl.bumpless_integral(i, v0, v0), v0, i)
    wear = []
    for s in (None, sens):
        end, _, _ = loop.sharp_stage(
            st,
            ctrl,
            PAPER,
            target=v0,
            duration=400.0,
            i_max=25.0,
            rate_up=0.1,
            rate_down=1.0,
            sensors=s,
            rng=np.random.default_rng(0),
        )
        wear.append(end.deterioration - d)
    measured = (wear[1] - wear[0]) / 400.0
    predicted = loop.noise_wear_rate(ctrl, PAPER, alpha, PAPER.r2 * sens.sigma_wheel)
    assert measured == pytest.approx(predicted, rel=0.05)


def test_noise_wear_grows_with_the_gain():
    """The reason for the 2 rad/s crossover: noise wear ∝ kp² (a fast loop wears the contact)."""
    from fdlab.estimation.sensors import DEFAULT_SENSORS

    sigma = PAPER.r2 * loop.averaged_sensors(DEFAULT_SENSORS, 0.01).sigma_wheel
    rates = [
        loop.noise_wear_rate(loop.design_pi(crossover=w), PAPER, 10.0, sigma) for w in (1, 2, 4, 8)
    ]
    assert np.all(np.diff(rates) > 0)
    assert rates[2] / rates[1] == pytest.approx(4.0, rel=0.25)
    v0 = loop.nominal_speed()
    w1, w2 = model.steady_state(float(loop.steady_current(v0, 10.0)), 10.0, PAPER)
    steady = PAPER.c * 10.0 * (PAPER.r1 * w1 - PAPER.r2 * w2) ** 2
    assert rates[1] < 0.02 * steady  # the default design: < 2 % extra wear

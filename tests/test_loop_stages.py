"""The closed-loop engine against the nonlinear drive: sampled sharp stages and the
quasi-steady shortcut."""

import math

import numpy as np
import pytest
from scipy.linalg import expm

from fdlab import inputs, loop, model
from fdlab.fleet.propagator import ZeroOrderHold
from fdlab.params import PAPER
from fdlab.simulation import simulate


@pytest.fixture(scope="module")
def ctrl():
    return loop.design_pi()


def cruising(ctrl, dbar=0.0, speed=None):
    """A settled loop at the nominal speed (or ``speed``) and D̄."""
    v = loop.nominal_speed() if speed is None else speed
    d = PAPER.deterioration_at(dbar)
    alpha = float(PAPER.alpha(d))
    i = float(loop.steady_current(v, alpha))
    w1, w2 = model.steady_state(i, alpha, PAPER)
    return loop.LoopState(float(w1), float(w2), d, ctrl.bumpless_integral(i, v, v), v, i)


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
    nonlinear model): same speeds, the same wear, distance and energy, soft and hard."""
    v0 = loop.nominal_speed()
    d0 = 300.0
    res = loop.sharp_stage(
        loop.LoopState(deterioration=d0),
        ctrl,
        target=v0,
        duration=60.0,
        i_max=25.0,
        rate_up=accel,
        rate_down=1.0,
        record=True,
    )
    st, rec = res.state, res.record
    sched = inputs.from_arrays(rec.t, rec.current, "previous")
    t_eval = np.append(rec.t[1:], st.t)
    sim = simulate(
        sched,
        PAPER,
        t_end=st.t,
        initial_state=(0, 0, d0),
        t_eval=t_eval,
        rtol=1e-10,
        atol=(1e-9, 1e-10, 1e-9),
    )
    assert st.deterioration - d0 == pytest.approx(sim.deterioration[-1] - d0, rel=2e-4)
    assert res.totals.wear == pytest.approx(st.deterioration - d0, rel=1e-9)
    assert np.max(np.abs(sim.omega_wheel[1:-1] - rec.omega_wheel[1:])) < 1e-3
    assert st.omega_wheel == pytest.approx(sim.omega_wheel[-1], rel=1e-6)
    # distance and energy: trapezoid on the replay's 100-Hz samples
    assert sim.t[0] == 0.0 and sim.t[1:] == pytest.approx(t_eval, abs=1e-12)
    w1, w2 = sim.omega_motor, sim.omega_wheel
    h = np.diff(sim.t)
    dist = PAPER.r2 * np.sum(0.5 * (w2[1:] + w2[:-1]) * h)
    energy = PAPER.Km * np.sum(rec.current * 0.5 * (w1[1:] + w1[:-1]) * h)
    assert res.totals.distance == pytest.approx(dist, rel=1e-3)
    assert res.totals.energy == pytest.approx(energy, rel=1e-3)
    assert res.totals.charge == pytest.approx(np.sum(rec.current) * ctrl.dt, rel=1e-12)


def test_soft_start_and_coast_stop_cut_the_sharp_wear(ctrl):
    """Hard start and stop cost several units of D; the soft start and coast-rate stop ≪ 1."""
    v0 = loop.nominal_speed()
    wear = {}
    for name, pol in (("hard", loop.OPEN_LOOP_LIKE), ("soft", loop.SOFT_ONLY)):
        kw = dict(i_max=25.0, rate_up=pol.accel, rate_down=pol.decel_limit(v0))
        st = loop.sharp_stage(
            loop.LoopState(), ctrl, target=v0, duration=90.0, settle=(2e-3, 1.0), **kw
        ).state
        d1 = st.deterioration
        st2 = loop.sharp_stage(st, ctrl, target=0.0, duration=10.0, **kw).state
        wear[name] = (d1, st2.deterioration - d1)
    # the PI with reference steps (25 A limit) starts and stops almost as hard as the open
    # loop's 20 A step (≈ 6.4 and ≈ 6.3)
    assert wear["hard"][0] > 3.0 and wear["hard"][1] > 3.0
    assert wear["hard"][0] > 10 * wear["soft"][0] and wear["hard"][1] > 300 * wear["soft"][1]
    assert wear["soft"][0] < 0.25 and wear["soft"][1] < 0.01


def test_open_loop_cycle_wear_budget():
    """The quoted budget of one Fig. 10 cycle: a start ≈ 6.4, a stop ≈ 6.3, 9990 s of
    cruising ≈ 4.6 (solve_ivp on the nonlinear model)."""
    res = simulate(inputs.FIG10, PAPER, t_end=10_010.0, t_eval=[0.0, 10.0, 10_000.0, 10_010.0])
    d = res.deterioration
    assert d[1] - d[0] == pytest.approx(6.4, abs=0.05)
    assert d[2] - d[1] == pytest.approx(4.6, abs=0.05)
    assert d[3] - d[2] == pytest.approx(6.3, abs=0.05)


def test_coasting_off_phase_keeps_the_motor_on(ctrl):
    """The coast-rate stop: the wheel coasts from 4.71 to 4.34 m/s in the 10-s pause while
    the motor keeps the roller in step, drawing ≈ the current its viscous friction needs,
    ``B1·ω1/Km`` with ω1 ≈ v2/r1 (eq. 4 with no contact force)."""
    v0 = loop.nominal_speed()
    st = cruising(ctrl)
    res = loop.sharp_stage(
        st,
        ctrl,
        target=0.0,
        duration=10.0,
        i_max=25.0,
        rate_up=0.1,
        rate_down=loop.coast_deceleration(v0),
        record=True,
    )
    v2 = PAPER.r2 * res.record.omega_wheel
    assert v2[0] == pytest.approx(4.71, abs=0.005)
    assert PAPER.r2 * res.state.omega_wheel == pytest.approx(4.34, abs=0.005)
    friction_current = PAPER.B1 * np.mean(v2) / PAPER.r1 / PAPER.Km
    assert res.totals.mean_current == pytest.approx(friction_current, rel=0.02)
    assert res.totals.mean_current > 18.0
    assert res.totals.wear < 0.01  # nearly no contact force


def test_switched_off_stage_brakes_the_wheel_through_the_contact(ctrl):
    """I = 0 in the off phase (i_max = 0): no current, the roller's friction stops the wheel
    in ≈ 2 s and the stop wears as much as the open loop's (≈ 6.3)."""
    st = cruising(ctrl)
    res = loop.sharp_stage(
        st, ctrl, target=0.0, duration=10.0, i_max=0.0, rate_up=0.1, rate_down=0.04, record=True
    )
    assert np.all(res.record.current == 0.0) and res.totals.charge == 0.0
    assert res.totals.energy == 0.0
    v2 = PAPER.r2 * res.record.omega_wheel
    stop = res.record.t[np.argmax(v2 < 0.01 * v2[0])]
    assert 1.0 < stop < 3.0
    assert res.totals.wear == pytest.approx(6.3, abs=0.1)


def test_quasi_steady_shortcut_matches_full_sampling(ctrl):
    """Three whole cycles (on 600 s, off 10 s) from D̄ = 0.5: fully sampled at 100 Hz
    against sampled starts/stops + quasi-steady smooth stages. Wear, distance, energy
    agree to 0.5 %."""
    pol = loop.DEFAULT_POLICY
    v0 = loop.nominal_speed()
    start = cruising(ctrl, 0.5, v0 * 0.97)
    totals = {}
    for mode in ("full", "shortcut"):
        tot = loop.StageTotals()
        st = start
        for _ in range(3):
            x = st.deterioration / PAPER.d_max
            kw = dict(
                target=pol.speed_reference(v0, x),
                i_max=pol.i_max(x),
                rate_up=pol.accel,
                rate_down=pol.decel_limit(v0),
            )
            t_on_end = st.t + 600.0
            if mode == "full":
                res = loop.sharp_stage(st, ctrl, duration=600.0, **kw)
                st, tot = res.state, tot + res.totals
            else:
                res = loop.sharp_stage(st, ctrl, duration=600.0, settle=(2e-3, 1.0), **kw)
                st, tot = res.state, tot + res.totals
                res = loop.smooth_stage(
                    st,
                    ctrl,
                    pol,
                    duration=t_on_end - st.t,
                    v_nominal=v0,
                    dbar_feedback=None,
                )
                st, tot = res.state, tot + res.totals
            res = loop.sharp_stage(
                st,
                ctrl,
                target=0.0,
                duration=10.0,
                i_max=pol.i_max(x),
                rate_up=pol.accel,
                rate_down=pol.decel_limit(v0),
            )
            st, tot = res.state, tot + res.totals
        totals[mode] = tot
    full, short = totals["full"], totals["shortcut"]
    assert short.duration == pytest.approx(full.duration, rel=1e-12)
    assert short.wear == pytest.approx(full.wear, rel=5e-3)
    assert short.distance == pytest.approx(full.distance, rel=1e-4)
    assert short.energy == pytest.approx(full.energy, rel=1e-3)
    assert short.charge == pytest.approx(full.charge, rel=1e-3)
    assert 0.0 < short.sharp_wear < short.wear and full.sharp_wear == full.wear


def test_controller_rate_does_not_change_the_soft_start_wear():
    v0 = loop.nominal_speed()
    wear = []
    for dt in (0.01, 0.001):
        c = loop.design_pi(dt=dt)
        st = loop.sharp_stage(
            loop.LoopState(), c, target=v0, duration=60.0, i_max=25.0, rate_up=0.1, rate_down=1.0
        ).state
        wear.append(st.deterioration)
    assert wear[0] == pytest.approx(wear[1], rel=0.02)


def test_stage_totals_add_up():
    a = loop.StageTotals(duration=2.0, wear=1.0, charge=10.0)
    b = loop.StageTotals(duration=3.0, wear=0.5, charge=50.0, distance=7.0)
    s = a + b
    assert (s.duration, s.wear, s.charge, s.distance) == (5.0, 1.5, 60.0, 7.0)
    assert s.mean_current == 12.0
    assert math.isnan(loop.StageTotals().mean_current)


def test_zoh_of_another_rate_is_rejected(ctrl):
    with pytest.raises(ValueError, match="zoh"):
        loop.sharp_stage(
            loop.LoopState(),
            ctrl,
            target=1.0,
            duration=1.0,
            i_max=25.0,
            rate_up=1.0,
            rate_down=1.0,
            zoh=ZeroOrderHold(PAPER, 0.001),
        )


def test_sensor_noise_is_reproducible_from_the_seed(ctrl):
    from fdlab.estimation.sensors import DEFAULT_SENSORS

    sens = loop.averaged_sensors(DEFAULT_SENSORS, ctrl.dt)
    kw = dict(target=4.0, duration=5.0, i_max=25.0, rate_up=0.1, rate_down=1.0, sensors=sens)
    a = loop.sharp_stage(loop.LoopState(), ctrl, rng=7, **kw).state
    b = loop.sharp_stage(loop.LoopState(), ctrl, rng=np.random.default_rng(7), **kw).state
    c = loop.sharp_stage(loop.LoopState(), ctrl, rng=8, **kw).state
    assert a == b and a != c


@pytest.mark.parametrize("dbar", [0.0, 0.8])
def test_noise_wear_rate_matches_sampled_loop(ctrl, dbar):
    """Lyapunov prediction of the measurement-noise wear against a noisy sampled loop."""
    from fdlab.estimation.sensors import DEFAULT_SENSORS

    sens = loop.averaged_sensors(DEFAULT_SENSORS, ctrl.dt)
    v0 = loop.nominal_speed()
    st = cruising(ctrl, dbar)
    alpha = float(PAPER.alpha(st.deterioration))
    wear = []
    for s in (None, sens):
        end = loop.sharp_stage(
            st,
            ctrl,
            target=v0,
            duration=400.0,
            i_max=25.0,
            rate_up=0.1,
            rate_down=1.0,
            sensors=s,
            rng=0,
        ).state
        wear.append(end.deterioration - st.deterioration)
    measured = (wear[1] - wear[0]) / 400.0
    predicted = loop.noise_wear_rate(ctrl, alpha, PAPER.r2 * sens.sigma_wheel)
    assert measured == pytest.approx(predicted, rel=0.05)


def test_noise_wear_grows_with_the_gain():
    """The reason for the 2 rad/s crossover: noise wear ∝ kp² (a fast loop wears the contact)."""
    from fdlab.estimation.sensors import DEFAULT_SENSORS

    sigma = PAPER.r2 * loop.averaged_sensors(DEFAULT_SENSORS, 0.01).sigma_wheel
    rates = [loop.noise_wear_rate(loop.design_pi(crossover=w), 10.0, sigma) for w in (1, 2, 4, 8)]
    assert np.all(np.diff(rates) > 0)
    assert rates[2] / rates[1] == pytest.approx(4.0, rel=0.25)
    v0 = loop.nominal_speed()
    w1, w2 = model.steady_state(float(loop.steady_current(v0, 10.0)), 10.0, PAPER)
    steady = PAPER.c * 10.0 * (PAPER.r1 * w1 - PAPER.r2 * w2) ** 2
    assert rates[1] < 0.02 * steady  # the default design: < 2 % extra wear

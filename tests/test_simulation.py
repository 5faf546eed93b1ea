import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.integrate import cumulative_simpson, quad, solve_ivp

from fdlab import inputs, model
from fdlab.params import PAPER, DriveParams, ExponentialWear
from fdlab.simulation import simulate

HOUR = 3600.0


def _augmented(params, current):
    """Drive + energy accumulators, integrated independently of fdlab.simulate."""

    def f(_t, y):
        w1, w2, d = y[:3]
        dx = model.rhs(y[:3], current, params)
        return np.concatenate(
            [
                dx,
                [
                    model.power_motor(current, w1, params),
                    model.power_damping_motor(w1, params) + model.power_damping_wheel(w2, params),
                ],
            ]
        )

    return f


def test_energy_balance_over_a_sharp_stage():
    """Electrical energy in = kinetic energy + ∫(PB1 + PB2 + Pc) dt, from simulate()'s output."""
    t = np.linspace(0.0, 5.0, 20001)
    res = simulate(inputs.step(20.0), t_end=5.0, t_eval=t, rtol=1e-11, atol=1e-12)
    s = res.signals()
    e_in = cumulative_simpson(s["power_motor"], x=res.t, initial=0.0)[-1]
    e_damp = cumulative_simpson(
        s["power_damping_motor"] + s["power_damping_wheel"], x=res.t, initial=0.0
    )[-1]
    e_contact = res.deterioration[-1] / PAPER.c  # eq. 13: D = c·Ec
    balance = s["kinetic_energy"][-1] + e_damp + e_contact
    assert abs(e_in - balance) / e_in <= 1e-6


def test_energy_balance_over_a_whole_life():
    """Over 300 h (~1.5e8 J in), the books close to 1e-6 and D agrees with simulate().

    D is compared at 250 h: at 300 h the drive is at D̄ ≈ 0.99, where D(t) is so steep
    that a 1-s difference in the failure time shows as 5e-5 in D.
    """
    f = _augmented(PAPER, 20.0)
    t_end = 300 * HOUR
    sol = solve_ivp(
        f,
        (0, t_end),
        np.zeros(5),
        method="Radau",
        rtol=1e-10,
        atol=[1e-8, 1e-9, 1e-8, 1e-6, 1e-6],
        t_eval=[250 * HOUR, t_end],
    )
    w1, w2, d, e_in, e_damp = sol.y[:, -1]
    ke = model.kinetic_energy(w1, w2, PAPER)
    assert abs(e_in - (ke + e_damp + d / PAPER.c)) / e_in <= 1e-6
    res = simulate(inputs.step(20.0), t_end=250 * HOUR, stop_at_failure=False)
    assert res.deterioration[-1] == pytest.approx(sol.y[2, 0], rel=1e-5)


def test_fig8_and_fig10_failure_times():
    assert simulate(inputs.step(20.0)).failure_time_h == pytest.approx(300.0, rel=0.01)
    assert simulate(inputs.square(20.0, 10000.0, 10.0)).failure_time_h == pytest.approx(
        96.7, rel=0.01
    )


@pytest.mark.parametrize(
    "schedule", [inputs.step(20.0), inputs.square(20.0, 10000.0, 10.0)], ids=["step", "square"]
)
def test_failure_time_is_converged(schedule):
    coarse = simulate(schedule).failure_time
    fine = simulate(
        schedule, rtol=1e-7 / 2, atol=tuple(a / 2 for a in (1e-6, 1e-7, 1e-6))
    ).failure_time
    assert abs(coarse - fine) / fine < 5e-4


def test_methods_agree():
    sq = inputs.square(20.0, 2000.0, 10.0)
    lives = [
        simulate(sq, t_end=20 * HOUR, stop_at_failure=False, method=m).final_dbar
        for m in ("LSODA", "BDF", "Radau")
    ]
    assert max(lives) - min(lives) < 1e-5


def test_quasi_steady_quadrature_agrees_with_full_simulation():
    """The slow-manifold life T = ∫ dD / (c·α·Δv*(α)²) matches the full model within 2%.

    They differ because the quadrature ignores the start-up sharp stage: the transient
    slip of the first second deposits ≈ 6.3 units of D (0.6% of Dmax) that the
    quasi-steady slip would take ~4 h to deposit.
    """
    p = PAPER

    def dt_dd(d):
        alpha = float(p.alpha(d))
        w1, w2 = model.steady_state(20.0, alpha, p)
        dv = p.r1 * w1 - p.r2 * w2
        return 1.0 / (p.c * alpha * dv * dv)

    t_qs, _ = quad(dt_dd, 0.0, 0.99 * p.d_max, limit=200)
    t_full = simulate(inputs.step(20.0)).failure_time
    assert abs(t_qs - t_full) / t_full < 0.02
    assert t_qs > t_full  # the neglected start-up wear only shortens the life


def test_failure_stops_and_t_end_is_respected():
    res = simulate(inputs.step(20.0), t_end=10 * HOUR)
    assert res.failure_time is None and res.t[-1] == pytest.approx(10 * HOUR)
    res = simulate(inputs.step(20.0), threshold=0.5)
    assert res.final_dbar == pytest.approx(0.5, abs=1e-9)
    assert res.t[-1] == res.failure_time


def test_bounded_output_size():
    res = simulate(inputs.step(20.0))
    assert res.t.size < 5000
    grid = np.linspace(0, 100 * HOUR, 101)
    res = simulate(inputs.square(20.0, 10000.0, 10.0), t_eval=grid)
    assert res.t.size <= grid.size + 2


def test_starting_from_a_worn_state():
    d0 = 0.5 * PAPER.d_max
    res = simulate(inputs.step(20.0), initial_state=(0.0, 0.0, d0))
    full = simulate(inputs.step(20.0))
    # a half-worn drive has less life left than a new one has in total, and more than half of it
    assert 0.0 < res.failure_time < full.failure_time


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"threshold": 1.0}, "threshold"),
        ({"threshold": float("nan")}, "threshold"),
        ({"initial_state": (0, 0, -1)}, "deterioration"),
        ({"initial_state": (float("nan"), 0, 0)}, "omega_motor"),
        ({"initial_state": (0, 0)}, "shape"),
        ({"method": "RK45"}, "method"),
        ({"t_end": -5.0}, "t_end"),
    ],
)
def test_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        simulate(inputs.step(20.0), **kwargs)


param_factor = st.floats(0.5, 2.0)


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    b1=param_factor,
    b2=param_factor,
    j1=param_factor,
    j2=param_factor,
    km=param_factor,
    m=st.floats(0.005, 0.05),
    b=st.floats(2.0, 30.0),
    amplitude=st.floats(1.0, 30.0),
    exponential=st.booleans(),
)
def test_invariants_over_random_parameters(b1, b2, j1, j2, km, m, b, amplitude, exponential):
    p0 = PAPER
    params = DriveParams(B1=p0.B1 * b1, B2=p0.B2 * b2, J1=p0.J1 * j1, J2=p0.J2 * j2, Km=p0.Km * km)
    params = (
        params.with_values(m=m, b=b)
        if not exponential
        else DriveParams(
            B1=params.B1,
            B2=params.B2,
            J1=params.J1,
            J2=params.J2,
            Km=params.Km,
            wear=ExponentialWear(b=b, d_max=b / m, k=2.0),
        )
    )
    # a short, heavily-switched duty cycle and enough wear to approach Dmax
    params = params.with_values(c=200.0)
    res = simulate(
        inputs.square(amplitude, 300.0, 5.0), params, t_end=30 * 305.0, stop_at_failure=False
    )
    d = res.deterioration
    assert np.all(d >= 0.0) and np.all(d <= params.d_max)
    assert np.all(np.diff(d) >= 0.0)
    s = res.signals()
    assert np.all(s["alpha"] >= 0.0)
    assert np.all(model.rhs(res.states.T, res.current, params)[2] >= 0.0)
    # no motion reversal: at rest the speeds decay to 0, and the solver may cross it by its
    # absolute tolerance (atol = 1e-6 rad/s on ω1), never by more than a few times that
    assert np.all(res.states[:, :2] >= -1e-5)


def test_running_past_failure_keeps_the_grid_and_the_failure_instant():
    grid = np.linspace(0, 320 * HOUR, 321)
    res = simulate(inputs.step(20.0), t_eval=grid, stop_at_failure=False, t_end=320 * HOUR)
    assert res.failure_time_h == pytest.approx(300.0, rel=0.01)
    assert res.t.size == grid.size + 1 and np.all(np.diff(res.t) > 0)
    assert res.final_dbar > 0.99


def test_electrical_energy_from_saved_points_across_switches():
    """A trapezoid over the saved Pmotor must not smear a switch over a long smooth step."""
    sq = inputs.square(20.0, 10000.0, 10.0)
    res = simulate(sq, t_end=5 * 10010.0, stop_at_failure=False)
    s = res.signals()
    e_trap = np.trapezoid(s["power_motor"], res.t)
    # independent: augmented ODE per piece, the energy integrated as a state
    e_ref, x = 0.0, np.zeros(5)
    edges = np.concatenate(([0.0], sq.breakpoints(0.0, 5 * 10010.0), [5 * 10010.0]))
    for ta, tb in zip(edges[:-1], edges[1:], strict=True):
        cur = sq.piece(ta, tb)[0]
        sol = solve_ivp(
            _augmented(PAPER, cur),
            (ta, tb),
            x,
            method="LSODA",
            rtol=1e-9,
            atol=[1e-8, 1e-9, 1e-8, 1e-6, 1e-6],
        )
        x = sol.y[:, -1]
    e_ref = x[3]
    assert abs(e_trap - e_ref) / e_ref < 2e-3

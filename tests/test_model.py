import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from fdlab import model
from fdlab.params import PAPER, ExponentialWear


def _fd_jacobian(state, current, params, rel=1e-6):
    f0 = model.rhs(state, current, params)
    jac = np.empty((3, 3))
    for k in range(3):
        h = rel * max(abs(state[k]), 1.0)
        xp, xm = np.array(state, float), np.array(state, float)
        xp[k] += h
        xm[k] -= h
        jac[:, k] = (model.rhs(xp, current, params) - model.rhs(xm, current, params)) / (2 * h)
    assert f0.shape == (3,)
    return jac


@settings(max_examples=60, deadline=None)
@given(
    w1=st.floats(0.0, 200.0),
    w2=st.floats(0.0, 15.0),
    dbar=st.floats(0.01, 0.98),
    current=st.floats(0.0, 30.0),
    exponential=st.booleans(),
)
def test_jacobian_matches_finite_differences(w1, w2, dbar, current, exponential):
    params = PAPER if not exponential else PAPER.__class__(wear=ExponentialWear(k=2.5))
    state = np.array([w1, w2, dbar * params.d_max])
    np.testing.assert_allclose(
        model.jacobian(state, params), _fd_jacobian(state, current, params), rtol=1e-5, atol=1e-8
    )


def test_fast_closures_match_vectorised_rhs_and_jacobian():
    rng = np.random.default_rng(1)
    f, jac = model.make_rhs(PAPER, 12.0, 0.5, 3.0)
    for _ in range(20):
        x = rng.uniform([0, 0, 0], [150, 13, 990])
        t = rng.uniform(3.0, 10.0)
        np.testing.assert_allclose(f(t, x), model.rhs(x, 12.0 + 0.5 * (t - 3.0), PAPER), rtol=1e-12)
        np.testing.assert_allclose(jac(t, x), model.jacobian(x, PAPER), rtol=1e-12)


def test_power_identity_table2():
    """Pmotor = d/dt(kinetic energy) + PB1 + PB2 + Pc at any state (eqs. 6–9)."""
    rng = np.random.default_rng(2)
    x = rng.uniform([0, 0, 0], [150, 13, 999], size=(50, 3)).T
    current = rng.uniform(0, 30, size=50)
    dx = model.rhs(x, current, PAPER)
    dke = PAPER.J1 * x[0] * dx[0] + PAPER.J2 * x[1] * dx[1]
    w1, w2, d = x
    losses = (
        model.power_damping_motor(w1, PAPER)
        + model.power_damping_wheel(w2, PAPER)
        + model.power_contact(w1, w2, d, PAPER)
    )
    np.testing.assert_allclose(
        model.power_motor(current, w1, PAPER), dke + losses, rtol=1e-10, atol=1e-9
    )
    # Pc = PL − PL* (eq. 8) and η = PL*/PL = v2/v1 (eqs. 10–11)
    pl, pls = model.power_load(w1, w2, d, PAPER), model.power_load_wheel(w1, w2, d, PAPER)
    np.testing.assert_allclose(
        pl - pls, model.power_contact(w1, w2, d, PAPER), rtol=1e-9, atol=1e-12
    )
    np.testing.assert_allclose(model.efficiency(w1, w2, PAPER), pls / pl, rtol=1e-9)


def test_efficiency_is_nan_at_rest():
    assert np.isnan(model.efficiency(0.0, 0.0, PAPER))


@pytest.mark.parametrize("alpha", [0.1, 1.0, 5.25, 10.0, 100.0])
def test_steady_state_solves_the_linear_equations(alpha):
    current = 17.0
    w1, w2 = model.steady_state(current, alpha, PAPER)
    p = PAPER
    a = np.array(
        [
            [p.B1 + alpha * p.r1**2, -alpha * p.r1 * p.r2],
            [-alpha * p.r1 * p.r2, p.B2 + alpha * p.r2**2],
        ]
    )
    np.testing.assert_allclose([w1, w2], np.linalg.solve(a, [p.Km * current, 0.0]), rtol=1e-12)
    frozen = p.with_values(b=alpha, m=alpha * 1e-12)
    np.testing.assert_allclose(model.rhs([w1, w2, 0.0], current, frozen)[:2], 0.0, atol=1e-9)


def test_steady_state_is_where_a_frozen_alpha_simulation_settles():
    alpha = 4.0
    p = PAPER.with_values(b=alpha, m=alpha * 1e-12)  # α frozen
    sol = solve_ivp(
        lambda _t, x: model.rhs(x, 20.0, p),
        (0, 60),
        [0, 0, 0],
        method="Radau",
        rtol=1e-10,
        atol=1e-12,
    )
    np.testing.assert_allclose(sol.y[:2, -1], model.steady_state(20.0, alpha, p), rtol=1e-7)


def test_smooth_stage_slip_is_about_7_mm_per_s():
    """The paper: a smooth stage "with slip near 7 mm/s" (new drive, 20 A), to its one digit."""
    w1, w2 = model.steady_state(20.0, 10.0, PAPER)
    assert round(1e3 * float(model.slip_speed(w1, w2, PAPER))) == 7

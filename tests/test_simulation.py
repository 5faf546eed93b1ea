import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from quoted import assert_quoted
from scipy.integrate import cumulative_simpson, quad, solve_ivp

from fdlab import analysis, inputs, model, paper
from fdlab.params import PAPER, DriveParams, ExponentialWear
from fdlab.simulation import DEFAULT_ATOL, DEFAULT_RTOL, keep_deterioration_physical, simulate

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


@pytest.mark.slow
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


LIVES = {"fig08": inputs.step(20.0), "fig10": inputs.FIG10}
"""The paper's two lives: a 20 A step (Fig. 8) and the duty cycle of Fig. 10."""
REFERENCE = {"rtol": 1e-10, "atol": (1e-9, 1e-10, 1e-9)}
"""Tolerances of the tight reference (benchmarks/bench_core.py uses the same)."""


@pytest.mark.parametrize("name", LIVES)
def test_paper_lives_at_the_quoted_precision(name):
    """300.00 h and 96.51 h as the README prints them; the paper's ≈ 300 h and 96.7 h to 1 %."""
    res = simulate(LIVES[name])
    assert_quoted(res.failure_time_h, "core", f"{name}.failure_time_h")
    paper_h = {"fig08": 300.0, "fig10": 96.7}[name]  # the paper's text (Figs. 8 and 10)
    assert res.failure_time_h == pytest.approx(paper_h, rel=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("name", LIVES)
def test_failure_time_is_converged_against_a_tight_reference(name):
    """The default tolerances against rtol = 1e-10: the error the README quotes."""
    default = simulate(LIVES[name]).failure_time
    reference = simulate(LIVES[name], **REFERENCE).failure_time
    error = abs(default / reference - 1.0)
    assert error < 5e-4  # the accuracy the simulator promises (0.05 %)
    assert_quoted(error, "core", f"{name}.rel_error_vs_reference")


def test_methods_agree():
    """LSODA, BDF and Radau give the same wear over four cycles (four starts, four stops).

    Relative to D̄ they agree to a few 1e-6 (the default rtol is 1e-7, and the error
    accumulates over the sharp stages); BDF and Radau cost ten times LSODA, hence few cycles.
    """
    sq = inputs.square(20.0, 2000.0, 10.0)
    dbars = [
        simulate(sq, t_end=4 * 2010.0, stop_at_failure=False, method=m).final_dbar
        for m in ("LSODA", "BDF", "Radau")
    ]
    assert max(dbars) - min(dbars) < 1e-5 * max(dbars)


def test_quasi_steady_quadrature_against_the_full_simulation():
    """The slow-manifold life ∫ dD / (c·α·Δv*(α)²) of a new drive: 303.8 h against 300.0 h.

    They differ because the quadrature ignores the start-up sharp stage: the transient
    slip of the first second deposits ≈ 6.3 units of D (0.6 % of Dmax) that the
    quasi-steady slip takes ~4 h to deposit. The exercise 02 statement quotes both lives
    to one decimal (from benchmarks/results/core.json).
    """
    p = PAPER

    def dt_dd(d):
        alpha = float(p.alpha(d))
        w1, w2 = model.steady_state(20.0, alpha, p)
        dv = p.r1 * w1 - p.r2 * w2
        return 1.0 / (p.c * alpha * dv * dv)

    t_qs, _ = quad(dt_dd, 0.0, 0.99 * p.d_max, limit=200)
    t_full = simulate(inputs.step(20.0)).failure_time
    assert t_qs == pytest.approx(analysis.quasi_steady_life(), rel=1e-9)
    assert_quoted(t_qs / HOUR, "core", "quasi_steady.life_new_h", ".1f")
    assert_quoted(t_full / HOUR, "core", "quasi_steady.step_life_h", ".1f")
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
    """A half-worn drive started from rest: its start-up deposit, then the slow manifold.

    The life left is the quasi-steady quadrature from D0 plus what the start-up at
    α(D0) = 5 deposits (≈ 9.4 units of D), to 1e-4; shorter than what the new drive had
    left when it passed D0 (it passed without a start-up).
    """
    d0 = 0.5 * PAPER.d_max
    res = simulate(inputs.step(20.0), initial_state=(0.0, 0.0, d0))
    deposit = float(paper.sharp_stage(float(PAPER.alpha(d0))).deterioration[-1])
    left = analysis.quasi_steady_life(initial_deterioration=d0 + deposit)
    assert res.failure_time == pytest.approx(left, rel=1e-4)
    full = simulate(inputs.step(20.0))
    assert res.failure_time < full.failure_time - np.interp(d0, full.deterioration, full.t)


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


def test_the_model_keeps_alpha_and_the_wear_rate_non_negative_outside_the_range():
    """α ≥ 0 and Ḋ ≥ 0 by construction: D is clipped to [0, Dmax] before α is evaluated.

    At D < 0 or D > Dmax (where a solver may wander by its error) the vectorised model and
    the simulator's fast closures both see α(0) or α(Dmax) = 0. The exponential law
    itself turns negative past Dmax, so without the clip this fails.
    """
    convex = DriveParams(wear=ExponentialWear(b=10.0, d_max=1000.0, k=2.0))
    assert np.all(np.asarray(convex.wear.alpha([1000.1, 1500.0])) < 0.0)  # the raw law
    for params in (PAPER, convex):
        d = np.array([-5.0, 0.0, 0.5, 1.0, 1.0001, 1.5]) * params.d_max
        states = np.vstack([np.full(d.size, 150.0), np.full(d.size, 10.0), d])
        rate = model.rhs(states, 20.0, params)[2]
        assert np.all(model.contact_alpha(d, params) >= 0.0) and np.all(rate >= 0.0)
        assert rate[-1] == rate[-2] == 0.0 and rate[0] == rate[1] > 0.0
        f, _ = model.make_rhs(params, 20.0, 0.0, 0.0)
        np.testing.assert_allclose([f(0.0, x)[2] for x in states.T], rate, rtol=1e-12)


def test_the_correction_of_the_saved_deterioration_is_measured():
    d, moved = keep_deterioration_physical([-1e-3, 5.0, 4.9, 6.0, 1000.0 + 2e-4], 1000.0)
    np.testing.assert_array_equal(d, [0.0, 5.0, 5.0, 6.0, 1000.0])
    assert moved == pytest.approx(0.1)
    assert keep_deterioration_physical([], 1000.0)[1] == 0.0


@pytest.mark.parametrize("name", LIVES)
def test_the_solver_keeps_the_invariants_itself_on_the_paper_lives(name):
    """The raw D needs (almost) no correction: what the README says, and past failure ≤ tol.

    The corrections are round-off (the solver's path differs across CPUs and numpy/scipy
    builds: 2e-6 and 1e-8 seen past failure), so the README states bounds, held here.
    """
    res = simulate(LIVES[name])
    tolerance = DEFAULT_RTOL * PAPER.d_max + DEFAULT_ATOL[2]  # the solver's error bound on D
    assert format(tolerance, ".0e") == "1e-04"  # as the README quotes it
    assert 0.0 <= res.stats.max_clip_correction < 1e-3 * tolerance
    if name == "fig08":
        past = simulate(LIVES[name], t_end=310 * HOUR, stop_at_failure=False)
        assert 0.0 < past.stats.max_clip_correction <= tolerance


param_factor = st.floats(0.5, 2.0)


@pytest.mark.slow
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
    """The solver's raw states keep 0 ≤ D ≤ Dmax and D non-decreasing up to its error.

    ``stats.max_clip_correction`` is how far simulate() had to move the raw D to make the
    saved D satisfy them. It is a global error (D overshooting Dmax after many steps of a
    fast approach), so the bound is ten times the local tolerance ``rtol·Dmax + atol``:
    the worst drive drawn here needs under twice it, the paper's lives far less.
    """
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
    assert res.stats.max_clip_correction <= 10 * (DEFAULT_RTOL * params.d_max + DEFAULT_ATOL[2])
    # no motion reversal: at rest the speeds decay to 0, and the solver may cross it by its
    # absolute tolerance (atol = 1e-6 rad/s on ω1), never by more than a few times that
    assert np.all(res.states[:, :2] >= -1e-5)


def test_running_past_failure_keeps_the_grid_and_the_failure_instant():
    grid = np.linspace(0, 320 * HOUR, 321)
    res = simulate(inputs.step(20.0), t_eval=grid, stop_at_failure=False, t_end=320 * HOUR)
    assert_quoted(res.failure_time_h, "core", "fig08.failure_time_h")  # the same event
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

import numpy as np
import pytest

from fdlab import inputs, model
from fdlab.estimation import process as discrete
from fdlab.estimation.baseline import direct_alpha
from fdlab.estimation.filters import DriveEstimator, FilterConfig, check_covariance, make_prior
from fdlab.estimation.sensors import DEFAULT_SENSORS, corrupt, sample_times
from fdlab.estimation.startup import STARTUP, run_startup, startup_truth
from fdlab.params import PAPER
from fdlab.simulation import simulate

RNG_STATES = np.random.default_rng(0)


def _states(n=8):
    rng = np.random.default_rng(0)
    return np.c_[rng.uniform(0, 160, n), rng.uniform(0, 14, n), rng.uniform(0, 990, n)]


def test_rhs_and_jacobian_equal_the_model_inside_the_physical_range():
    for x in _states():
        assert np.allclose(discrete.rhs(x, 20.0), model.rhs(x, 20.0, PAPER), rtol=1e-13)
        assert np.allclose(discrete.jacobian(x), model.jacobian(x, PAPER), rtol=1e-13)


def test_unknown_formulation_is_the_model_at_frozen_alpha():
    for x in _states():
        alpha = PAPER.alpha(x[2])
        f = discrete.rhs([x[0], x[1], alpha], 20.0, "unknown")
        assert np.allclose(f[:2], model.rhs(x, 20.0, PAPER)[:2], rtol=1e-13) and f[2] == 0.0


@pytest.mark.parametrize("formulation", ["known", "unknown"])
@pytest.mark.parametrize("dt", [1e-3, 5e-3])
def test_transition_jacobian_matches_finite_differences(formulation, dt):
    for x in _states(4):
        if formulation == "unknown":
            x = np.array([x[0], x[1], PAPER.alpha(x[2])])
        xn, F = discrete.transition_jacobian(x, 20.0, dt, formulation)
        fd = np.zeros((3, 3))
        for j in range(3):
            h = 1e-6 * max(1.0, abs(x[j]))
            e = np.zeros(3)
            e[j] = h
            fd[:, j] = (
                discrete.transition(x + e, 20.0, dt, formulation)
                - discrete.transition(x - e, 20.0, dt, formulation)
            ) / (2 * h)
        assert np.allclose(F, fd, rtol=1e-6, atol=1e-8)
        assert np.allclose(xn, discrete.transition(x, 20.0, dt, formulation))


def test_transition_is_vectorised_row_by_row():
    xs = _states(5)
    many = discrete.transition(xs, 20.0, 1e-3)
    one = np.array([discrete.transition(x, 20.0, 1e-3) for x in xs])
    assert np.allclose(many, one, rtol=1e-14)


def test_one_ms_transition_agrees_with_the_adaptive_simulator():
    # a start-up from rest: the sharpest transient of the model
    x = np.array([0.0, 0.0, 500.0])
    t = sample_times(0.0, 0.2)
    res = simulate(
        inputs.step(20.0), PAPER, t_end=0.2, initial_state=x, t_eval=t, rtol=1e-10, atol=1e-10
    )
    ref = res.states[np.searchsorted(res.t, t)]
    y = x
    out = []
    for _ in t:
        y = discrete.transition(y, 20.0, 1e-3)
        out.append(y)
    err = np.abs(np.array(out) - ref).max(axis=0)
    assert err[0] < 0.05 and err[1] < 1e-3 and err[2] < 1e-3  # ≪ σ = 0.5, 0.05 rad/s


def test_steady_state_is_a_fixed_point_of_the_transition():
    w1, w2 = model.steady_state(20.0, 7.0, PAPER)
    x = discrete.transition([w1, w2, 7.0], 20.0, 1e-3, "unknown")
    assert np.allclose(x, [w1, w2, 7.0], rtol=1e-12)


def test_long_propagation_matches_the_simulator_and_its_jacobian_fd():
    w1, w2 = model.steady_state(20.0, 7.0, PAPER)
    x0 = np.array([w1 + 1.0, w2 - 0.1, 300.0])
    res = simulate(inputs.step(20.0), PAPER, t_end=500.0, initial_state=x0, rtol=1e-10)
    x1, F = discrete.propagate(x0, 20.0, 500.0, with_jacobian=True, rtol=1e-10)
    assert np.allclose(x1, res.states[-1], rtol=1e-6)
    for j, h in ((1, 1e-3), (2, 1e-2)):
        e = np.zeros(3)
        e[j] = h
        fd = (
            discrete.propagate(x0 + e, 20.0, 500.0, rtol=1e-11)[0]
            - discrete.propagate(x0 - e, 20.0, 500.0, rtol=1e-11)[0]
        ) / (2 * h)
        assert np.allclose(F[:, j], fd, rtol=1e-4, atol=1e-6)


@pytest.mark.parametrize(
    "P0, word",
    [
        (np.diag([1.0, 1.0, -1.0]), "positive definite"),
        (np.array([[1.0, 2.0, 0], [2.0, 1.0, 0], [0, 0, 1.0]]), "positive definite"),
        (np.eye(2), "shape"),
        (np.array([[1.0, 0.5, 0], [0, 1.0, 0], [0, 0, 1.0]]), "symmetric"),
        (np.diag([1.0, np.nan, 1.0]), "finite"),
    ],
)
def test_bad_initial_covariance_is_a_clear_error(P0, word):
    with pytest.raises(ValueError, match=word):
        DriveEstimator(FilterConfig("ukf"), np.zeros(3), P0)


def test_bad_shapes_and_options_are_clear_errors():
    with pytest.raises(ValueError, match="x0"):
        DriveEstimator(FilterConfig("ekf"), np.zeros(4), np.eye(3))
    est = DriveEstimator(FilterConfig("ekf"))
    est.predict(20.0)
    with pytest.raises(ValueError, match="shape"):
        est.update(np.zeros(3))
    with pytest.raises(ValueError, match="kind"):
        FilterConfig("pf")
    with pytest.raises(ValueError, match="formulation"):
        FilterConfig("ekf", "partly")
    with pytest.raises(ValueError, match="dt"):
        discrete.transition(np.zeros(3), 20.0, 0.0)
    with pytest.raises(ValueError, match="R"):
        DriveEstimator(R=np.eye(3))


def test_random_walk_variance_grows_with_time_not_with_the_number_of_steps():
    # α is decoupled from the speeds in the prediction, so its variance after T seconds
    # must not depend on how T is cut: q·T whether in 1000 steps or one
    w1, w2 = model.steady_state(20.0, 7.0, PAPER)
    x0, P0 = np.array([w1, w2, 7.0]), np.diag([1e-4, 1e-4, 0.01])
    cfg = FilterConfig("ekf", "unknown", q_third=1e-3, drift_gain=0.0)
    fine = DriveEstimator(cfg, x0, P0)
    for _ in range(1000):
        fine.predict(20.0, 1e-3)
    coarse = DriveEstimator(cfg, x0, P0)
    coarse.predict(20.0, 1.0)
    assert fine.P[2, 2] == pytest.approx(0.01 + 1e-3 * 1.0, rel=1e-9)
    assert coarse.P[2, 2] == pytest.approx(fine.P[2, 2], rel=1e-9)


@pytest.mark.parametrize("kind", ["ekf", "ukf"])
@pytest.mark.parametrize("formulation", ["known", "unknown"])
def test_startup_floor_alpha_within_one_percent_after_one_second(kind, formulation):
    truth = startup_truth(STARTUP, 2, rng=7)
    for i in range(2):
        r = run_startup(
            FilterConfig(kind, formulation),
            STARTUP,
            np.random.default_rng(i),
            truth=(truth[0], truth[1][i], truth[2]),
        )
        assert abs(r.alpha_hat[-1] / r.alpha_true[-1] - 1.0) < 0.01
        # the prior believed α = 10: the filter really moved
        assert r.alpha_hat[0] > 7.0 or r.t[0] > 0
        assert abs(r.dbar_hat[-1] - r.dbar_true[-1]) < 0.005


def _steady_run(kind, n, z_fn, gate=0.9999):
    w1, w2 = model.steady_state(20.0, 5.0, PAPER)
    x0, P0 = make_prior(0.5, 0.05, formulation="unknown", omega=(w1, w2), sigma_omega=(0.5, 0.05))
    est = DriveEstimator(FilterConfig(kind, "unknown", gate_probability=gate), x0, P0)
    rng = np.random.default_rng(11)
    for k in range(n):
        est.predict(20.0)
        est.update(z_fn(k, np.array([w1, w2]) + rng.normal(0, [0.5, 0.05])))
        P = est.P
        assert np.array_equal(P, P.T)
        assert np.linalg.eigvalsh(P).min() > 0
    return est


@pytest.mark.parametrize("kind", ["ekf", "ukf"])
def test_covariance_stays_symmetric_positive_definite_over_a_long_run(kind):
    est = _steady_run(kind, 3000, lambda _k, z: z)
    assert est.estimate().alpha == pytest.approx(5.0, abs=1.0)


@pytest.mark.parametrize("kind", ["ekf", "ukf"])
def test_outlier_is_gated_and_does_not_derail_the_filter(kind):
    def spike(k, z):
        return z + (np.array([80.0, 5.0]) if k == 500 else 0.0)

    clean = _steady_run(kind, 800, lambda _k, z: z)
    gated = _steady_run(kind, 800, spike)
    assert gated.n_gated >= 1
    assert gated.estimate().alpha == pytest.approx(clean.estimate().alpha, abs=0.05)
    ungated = _steady_run(kind, 800, spike, gate=None)
    assert ungated.n_gated == 0
    # without the gate, the spike moves α visibly more than the gated run
    assert abs(ungated.estimate().alpha - clean.estimate().alpha) > abs(
        gated.estimate().alpha - clean.estimate().alpha
    )


def test_eq24_direct_estimator_recovers_a_frozen_alpha_from_clean_data():
    p = PAPER.with_values(m=1e-9, b=6.0)  # α frozen at 6 during the start-up
    t = sample_times(0.0, 0.5)
    res = simulate(inputs.step(20.0), p, t_end=0.5, t_eval=t, rtol=1e-10, atol=1e-10)
    x = res.states[np.searchsorted(res.t, t)]
    _, a = direct_alpha(t, x[:, :2], np.full(t.size, 20.0), t0=0.0, omega0=(0.0, 0.0), params=p)
    assert a[-1] == pytest.approx(6.0, rel=2e-3)
    z = corrupt(x[:, :2], DEFAULT_SENSORS, np.random.default_rng(0))
    tw, aw = direct_alpha(t, z, np.full(t.size, 20.0), window=0.1, t0=0.0, params=p)
    assert tw.size == 5 and np.all(np.abs(aw / 6.0 - 1.0) < 0.2)


def test_check_covariance_accepts_a_covariance():
    A = np.random.default_rng(0).normal(size=(3, 3))
    assert check_covariance(A @ A.T + np.eye(3)).shape == (3, 3)


@pytest.mark.parametrize("kind", ["ekf", "ukf"])
def test_life_tracking_over_five_duty_cycles(kind):
    from dataclasses import replace

    from fdlab.estimation.life import LIFE, run_life

    sc = replace(LIFE, t_end=5 * 10010.0 + 5.0)
    tr = run_life(FilterConfig(kind, "known"), sc, np.random.default_rng(1))
    assert tr.startup_ends.size == 6  # one full-rate window per switch-on
    assert tr.dbar_rmse() < 0.01
    after = slice(int(tr.startup_ends[0]), None)
    assert np.abs(tr.dbar_hat - tr.dbar_true)[after].max() < 0.005
    # the design: full-rate samples only in the windows, a handful of decimated ones
    assert (tr.kind == 2).sum() < 60 and (tr.kind == 1).sum() < 6 * 1100 + 5 * 600


def test_life_block_means_average_raw_readings_through_the_sensor_model(monkeypatch):
    # a decimated measurement is the mean of block_samples raw 1 kHz readings of the
    # simulated speeds ending at its instant, each read through corrupt() - not the true
    # speed at one instant plus N(0, R/block_samples)
    from dataclasses import replace

    from fdlab.estimation import life

    sc = replace(life.LIFE, t_end=10010.0, coarse_interval=2000.0, block_samples=50)
    grid, kind, blocks = life._segment_grid(0.0, 10000.0, True, 1.0, sc)
    coarse = grid[kind == life.BLOCK]
    assert coarse.tolist() == [2001.0, 4001.0, 6001.0, 8001.0]
    b = blocks.reshape(coarse.size, 50)
    assert b[:, -1] == pytest.approx(coarse) and np.diff(b, axis=1) == pytest.approx(1e-3)
    calls = []
    real = life.corrupt

    def spy(omega, spec, rng):
        calls.append(np.array(omega))
        return real(omega, spec, rng)

    monkeypatch.setattr(life, "corrupt", spy)
    tr = life.run_life(FilterConfig("ekf", "known"), sc, 3)
    # per switch-on segment: the measurement grid, then the 4 x 50 raw block readings
    raw_blocks = [c for c in calls if c.shape[0] == 4 * 50]
    assert len(raw_blocks) == 1
    speeds = raw_blocks[0].reshape(4, 50, 2)
    assert np.all(np.ptp(speeds[:, :, 0], axis=1) > 0)  # 50 distinct simulated instants
    assert (tr.kind == life.BLOCK).sum() == 4


def test_startup_truth_takes_one_generator_per_run():
    from dataclasses import replace

    sc = replace(STARTUP, duration=0.05)
    gens = np.random.default_rng(3).spawn(2)
    _, given, _ = startup_truth(sc, generators=gens)
    _, seeded, _ = startup_truth(sc, 2, rng=3)
    np.testing.assert_array_equal(given, seeded)
    with pytest.raises(ValueError, match="rng or generators"):
        startup_truth(sc, rng=1, generators=np.random.default_rng(3).spawn(2))
    with pytest.raises(ValueError, match="runs must equal"):
        startup_truth(sc, 3, generators=np.random.default_rng(3).spawn(2))

import numpy as np
import pytest

from fdlab import inputs


def test_square_values_and_breakpoints():
    sq = inputs.square(20.0, 100.0, 10.0)
    np.testing.assert_array_equal(
        sq.current([0.0, 50.0, 99.999, 100.0, 105.0, 110.0]), [20, 20, 20, 0, 0, 20]
    )
    np.testing.assert_allclose(sq.breakpoints(0.0, 250.0), [100, 110, 210, 220])
    assert sq.piece(110.0, 210.0) == (20.0, 0.0)


def test_breakpoints_strictly_inside_window():
    sq = inputs.square(5.0, 3.0, 2.0)
    bp = sq.breakpoints(3.0, 10.0)
    np.testing.assert_allclose(bp, [5.0, 8.0])


def test_ramped_square_is_continuous_with_right_slopes():
    sq = inputs.square(20.0, 100.0, 10.0, ramp_time=2.0)
    t = np.linspace(0, 220, 22001)
    i = sq.current(t)
    assert np.max(np.abs(np.diff(i))) <= 20.0 / 2.0 * 0.01 + 1e-9  # no jumps
    assert sq.piece(0.0, 2.0) == pytest.approx((0.0, 10.0))
    assert sq.piece(100.0, 102.0) == pytest.approx((20.0, -10.0))
    np.testing.assert_allclose(sq.breakpoints(0.0, 111.0), [2.0, 100.0, 102.0, 110.0])


def test_ramp_and_step():
    r = inputs.ramp(10.0, 4.0, t_start=1.0)
    assert r.current(0.5) == 0.0 and r.current(3.0) == pytest.approx(5.0) and r.current(99) == 10.0
    s = inputs.step(20.0, t_on=2.0)
    assert s.current(1.9) == 0.0 and s.current(2.0) == 20.0
    np.testing.assert_allclose(s.breakpoints(0, 10), [2.0])


def test_from_arrays_linear_periodic_wraps_to_first_value():
    sch = inputs.from_arrays([0.0, 1.0], [0.0, 10.0], "linear", period=2.0)
    assert sch.current(1.5) == pytest.approx(5.0)
    assert sch.current(2.5) == pytest.approx(5.0)


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: inputs.step(-1.0), "amplitude"),
        (lambda: inputs.step(float("nan")), "amplitude"),
        (lambda: inputs.square(20.0, 0.0, 10.0), "t_high"),
        (lambda: inputs.square(20.0, 10.0, -1.0), "t_low"),
        (lambda: inputs.square(20.0, 10.0, 5.0, ramp_time=6.0), "ramp_time"),
        (lambda: inputs.from_arrays([0, 1], [1, -2]), r"values\[1\]"),
        (lambda: inputs.from_arrays([0, 0], [1, 2]), "increasing"),
        (lambda: inputs.from_arrays([1, 2], [1, 2]), "start at 0"),
        (lambda: inputs.from_arrays([0, 1], [1, 2], "cubic"), "interpolation"),
    ],
)
def test_bad_schedules_are_clear_errors(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def test_piece_is_robust_to_round_off_at_switches():
    """Far down a periodic schedule, ``t mod period`` at a breakpoint can land a hair before it."""
    sq = inputs.square(20.0, 0.1, 0.7)
    edges = sq.breakpoints(0.0, 1e6)
    for ta, tb in zip(edges[-200:-1], edges[-199:], strict=True):
        i_mid = sq.current(0.5 * (ta + tb))
        assert sq.piece(ta, tb) == (i_mid, 0.0)
    ramped = inputs.square(20.0, 3.3, 1.1, ramp_time=0.7)
    edges = ramped.breakpoints(0.0, 1e5)
    for ta, tb in zip(edges[-50:-1], edges[-49:], strict=True):
        i0, slope = ramped.piece(ta, tb)
        assert i0 + slope * (tb - ta) == pytest.approx(
            ramped.current(0.5 * (ta + tb)) + slope * 0.5 * (tb - ta), abs=1e-9
        )
        assert abs(slope) in (0.0, pytest.approx(20.0 / 0.7))


# --- the one usage protocol -----------------------------------------------------------
def test_fig10_is_a_duty_cycle_that_simulates_exactly_like_the_square():
    from fdlab.simulation import simulate

    sq = inputs.square(20.0, 10000.0, 10.0)
    assert inputs.FIG10 == inputs.DutyCycle(20.0, 10000.0, 10.0)
    assert isinstance(inputs.FIG10, inputs.Schedule)
    assert isinstance(inputs.FIG10, inputs.CycleSource)
    t = np.array([0.0, 5.0, 10000.0, 10005.0, 10010.0])
    np.testing.assert_array_equal(inputs.FIG10.current(t), sq.current(t))
    a = simulate(inputs.FIG10, t_end=3 * 10010.0)
    b = simulate(sq, t_end=3 * 10010.0)
    np.testing.assert_array_equal(a.states, b.states)


def test_every_cycle_source_has_one_cycles_signature():
    from fdlab.reliability import random_square

    rng = np.random.default_rng(3)
    for src in (inputs.FIG10, inputs.usage("step"), random_square(4), inputs.usage("stochastic")):
        th, tl = src.cycles(2, 5, rng)
        assert th.shape == tl.shape == (3,)
        th, tl = src.cycles(0, 4, rng, units=2)
        assert th.shape == tl.shape == (2, 4)
        assert np.all(th > 0) and np.all(tl > 0)
    np.testing.assert_array_equal(inputs.FIG10.cycles(0, 2)[0], [10000.0, 10000.0])
    assert inputs.usage("step").mean_period == np.inf


def test_random_law_draws_only_from_its_rng():
    law = inputs.ExponentialSquare(20.0, 100.0, 5.0)
    a = law.cycles(0, 50, np.random.default_rng(1), units=3)
    b = law.cycles(0, 50, np.random.default_rng(1), units=3)
    np.testing.assert_array_equal(a[0], b[0])
    assert not np.array_equal(a[0][0], a[0][1])  # independent rows
    with pytest.raises(ValueError, match="rng"):
        law.cycles(0, 5)


def test_as_cycle_source_reads_hard_squares_and_steps_only():
    assert inputs.as_cycle_source(inputs.square(5.0, 3.0, 2.0)) == inputs.DutyCycle(5.0, 3.0, 2.0)
    assert inputs.as_cycle_source(inputs.step(7.0)).t_high == np.inf
    assert inputs.as_cycle_source(inputs.square(5.0, 3.0, 2.0, ramp_time=1.0)) is None
    assert inputs.as_cycle_source(inputs.step(7.0, t_on=1.0)) is None
    assert inputs.as_cycle_source(inputs.FIG10) is inputs.FIG10


@pytest.mark.parametrize(
    ("make", "word"),
    [
        (lambda: inputs.usage("weekly"), "usage kind"),
        (lambda: inputs.DutyCycle(20.0, 0.0, 10.0), "t_high"),
        (lambda: inputs.DutyCycle(20.0, float("nan"), 10.0), "t_high"),
        (lambda: inputs.DutyCycle(-1.0, 10.0, 10.0), "amplitude"),
        (lambda: inputs.ExponentialSquare(20.0, 10.0, 0.0), "mean_low"),
        (lambda: inputs.FIG10.cycles(3, 1), "k0"),
    ],
)
def test_usage_bad_input(make, word):
    with pytest.raises(ValueError, match=word):
        make()

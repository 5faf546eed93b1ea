"""Validation of the two-time-scale model against the full model."""

import numpy as np
import pytest

from fdlab import inputs
from fdlab.fleet import reduced
from fdlab.model import quasi_steady_wear_rate
from fdlab.params import PAPER
from fdlab.reliability.montecarlo import run_study
from fdlab.reliability.sampling import paper_study
from fdlab.simulation import simulate


def test_quasi_steady_slip_is_the_paper_value_and_solves_the_mechanics():
    rate = quasi_steady_wear_rate(20.0, 10.0, PAPER)
    assert np.sqrt(rate / 10.0) == pytest.approx(7e-3, rel=0.05)  # "slip ≈ 7 mm/s"
    # over 9980 s of smooth running: ≈ 4.7 of D (the model page, docs/model.md)
    assert rate * 9980 == pytest.approx(4.7, rel=0.05)


def test_closed_form_time_matches_quadrature_of_the_rate():
    from scipy.integrate import quad

    a_hi, a_lo = 9.0, 2.0
    t_quad = quad(
        lambda a: 1.0 / (PAPER.wear.m * quasi_steady_wear_rate(20.0, a, PAPER)), a_lo, a_hi
    )[0]
    assert reduced.smooth_time(a_hi, a_lo, 20.0, PAPER) == pytest.approx(t_quad, rel=1e-9)
    assert reduced.alpha_after(a_hi, t_quad, 20.0, PAPER) == pytest.approx(a_lo, rel=1e-9)


def test_sharp_stage_increments_are_the_papers():
    tab = reduced.sharp_stage_table(PAPER, 20.0)
    # start of a new drive ≈ 6.4; stop + 10 s rest + restart ≈ 6.3 + 6.4 at α = 10
    assert tab.start_increment(10.0) == pytest.approx(6.4, rel=0.05)
    assert tab.cycle_increment(10.0, 10.0) == pytest.approx(12.7, rel=0.05)
    # a rest too short for the wheel to stop deposits less
    assert tab.cycle_increment(10.0, 0.2) < 0.5 * tab.cycle_increment(10.0, 10.0)


@pytest.mark.parametrize(
    "schedule, rel_error",
    [
        (inputs.step(20.0), -4.99e-5),
        (inputs.square(20.0, 1e4, 10.0), -5.09e-4),
        (inputs.square(20.0, 5.0, 10.0), -1.909e-2),  # the README's "th = 5 s: −1.9 %"
    ],
)
def test_deterministic_failure_times_against_the_simulator(schedule, rel_error):
    full = simulate(schedule, PAPER).failure_time
    red, _ = reduced.reduced_lives([PAPER], [schedule])
    assert red[0] / full - 1.0 == pytest.approx(rel_error, rel=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("mode, rtol", [("internal", 0.0025), ("external", 0.01), ("both", 0.01)])
def test_200_random_units_per_life_error(mode, rtol):
    # internal: the README's "at most 0.25 %" per life (max here 0.22 %); random usage
    # costs more (external 0.39 %, both 0.59 %)
    full = run_study(paper_study(mode), 200, 21, jobs=2)
    red = run_study(paper_study(mode), 200, 21, model="reduced", jobs=1)
    np.testing.assert_allclose(red.failure_time, full.failure_time, rtol=rtol)


def test_rejects_ramps():
    with pytest.raises(ValueError, match="square"):
        reduced.reduced_lives([PAPER], [inputs.square(20.0, 1e4, 10.0, ramp_time=5.0)])

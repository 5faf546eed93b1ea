"""The fast filter path (SampleStep, filterpy hooks) against the plain numpy path."""

from types import SimpleNamespace

import numpy as np
import pytest

from fdlab.estimation import process
from fdlab.estimation.filters import FilterConfig
from fdlab.estimation.startup import STARTUP, run_startup, startup_truth
from fdlab.params import PAPER


def _rows(formulation, n=7):
    rng = np.random.default_rng(4)
    third = rng.uniform(1, 10, n) if formulation == "unknown" else rng.uniform(0, 900, n)
    return np.c_[rng.uniform(0, 160, n), rng.uniform(0, 14, n), third]


@pytest.mark.parametrize("formulation", ["known", "unknown"])
@pytest.mark.parametrize("dt", [1e-3, 5e-3])
def test_sample_step_is_the_numpy_transition_to_round_off(formulation, dt):
    step = process.SampleStep(formulation, params=PAPER)
    assert step.supported
    xs = _rows(formulation)
    many = step.states(xs.tolist(), 20.0, dt)
    assert many == pytest.approx(process.transition(xs, 20.0, dt, formulation), rel=1e-12)
    for x in xs:
        x1, F = step.state_jacobian(x.tolist(), 20.0, dt)
        ref_x, ref_F = process.transition_jacobian(x, 20.0, dt, formulation)
        assert x1 == pytest.approx(ref_x, rel=1e-12)
        assert F == pytest.approx(ref_F, rel=1e-10, abs=1e-14)


@pytest.mark.parametrize("kind", ["ekf", "ukf"])
def test_fast_filters_equal_the_plain_filterpy_path(kind):
    from dataclasses import replace

    sc = replace(STARTUP, duration=0.2)
    ts, states, cur = startup_truth(sc, 1, rng=5)
    runs = [
        run_startup(FilterConfig(kind, plain=plain), sc, 6, truth=(ts, states[0], cur))
        for plain in (False, True)
    ]
    fast, plain = runs
    assert fast.x == pytest.approx(plain.x, rel=1e-9)
    assert fast.P == pytest.approx(plain.P, rel=1e-7, abs=1e-15)
    assert fast.nis == pytest.approx(plain.nis, rel=1e-7)


@pytest.mark.parametrize("formulation", ["known", "unknown"])
@pytest.mark.parametrize(("rows", "with_jacobian"), [(1, True), (7, False), (2, True)])
def test_propagate_float_system_is_the_numpy_system_bit_for_bit(formulation, rows, with_jacobian):
    from fdlab.estimation import _kernels

    raw = _kernels.raw_constants(PAPER, formulation == "known")
    f, jac = _kernels.ode_system(raw, 20.0, rows, with_jacobian)
    f_np, jac_np = process._numpy_system(formulation, PAPER, 20.0, rows, with_jacobian)
    rng = np.random.default_rng(8)
    m = 12 if with_jacobian else 3
    for _ in range(20):
        y = rng.normal(0.0, 50.0, (rows, m))
        y[:, 2] = _rows(formulation, rows)[:, 2]
        y = y.ravel()
        np.testing.assert_array_equal(np.asarray(f(0.0, y)), f_np(0.0, y))
        np.testing.assert_array_equal(jac(0.0, y), jac_np(0.0, y))


def test_fast_life_coast_equals_the_numpy_coast_bit_for_bit(monkeypatch):
    x0 = np.array([150.0, 13.0, 300.0])
    fast = process.propagate(x0, 20.0, 1000.0, with_jacobian=True)
    # the numpy system: as for a wear law the float path does not cover
    monkeypatch.setattr(process, "SampleStep", lambda *_a, **_k: SimpleNamespace(supported=False))
    slow = process.propagate(x0, 20.0, 1000.0, with_jacobian=True)
    np.testing.assert_array_equal(fast[0], slow[0])
    np.testing.assert_array_equal(fast[1], slow[1])

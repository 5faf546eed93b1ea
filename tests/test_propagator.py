"""The one exact frozen-α propagator, against scipy's matrix exponential and quadrature."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.linalg import expm

from fdlab import PAPER
from fdlab.fleet.propagator import FrozenAlphaPropagator, ZeroOrderHold, phi_integral

FIELDS = {k: getattr(PAPER, k) for k in ("B1", "B2", "J1", "J2", "r1", "r2", "Km", "c")}


def _reference(alpha: float, z0: np.ndarray, h: float) -> tuple[np.ndarray, float, np.ndarray]:
    """Speeds at h, ∫Δv² and ∫ω over [0, h] for z = (ω1, ω2, I) with İ = 0: expm + quad."""
    F = ZeroOrderHold(PAPER, h).matrix(alpha)
    q = np.array([PAPER.r1, -PAPER.r2, 0.0])

    def z(s: float) -> np.ndarray:
        return expm(F * s) @ z0

    kw = {"epsabs": 0.0, "epsrel": 1e-12, "limit": 200}
    quad_dv2 = quad(lambda s: float(q @ z(s)) ** 2, 0.0, h, **kw)[0]
    integrals = np.array([quad(lambda s, i=i: z(s)[i], 0.0, h, **kw)[0] for i in (0, 1)])
    return z(h)[:2], quad_dv2, integrals


@pytest.mark.parametrize(
    ("alpha", "z0", "h"),
    [
        (10.0, (0.0, 0.0, 20.0), 0.01),
        (5.0, (400.0, 30.0, 20.0), 2.0),
        (0.1, (10.0, 13.0, 0.0), 50.0),
        (1.0, (300.0, 20.0, 12.5), 1e-4),
    ],
)
def test_propagator_matches_the_matrix_exponential(alpha, z0, h):
    z0 = np.asarray(z0, dtype=float)
    prop = FrozenAlphaPropagator(FIELDS, np.array([alpha]), z0[2:], z0[:1], z0[1:2])
    speeds, dv2, integrals = _reference(alpha, z0, h)
    np.testing.assert_allclose(np.ravel(prop.speeds(h)), speeds, rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(np.ravel(prop.speed_integrals(h)), integrals, rtol=1e-11)
    assert prop.deterioration(h)[0] == pytest.approx(PAPER.c * alpha * dv2, rel=1e-9)
    assert prop.slip(h)[0] == pytest.approx(PAPER.r1 * speeds[0] - PAPER.r2 * speeds[1], abs=1e-12)


def test_zero_order_hold_is_the_propagator_as_linear_maps():
    rng = np.random.default_rng(7)
    zoh = ZeroOrderHold(PAPER, 0.01)
    for alpha in (9.0, 2.0, 0.05):
        phi0, phi1, W, s0, s1 = zoh.get(alpha)
        for z in rng.uniform(0.0, [500.0, 15.0, 25.0], size=(3, 3)):
            prop = FrozenAlphaPropagator(FIELDS, np.array([alpha]), z[2:], z[:1], z[1:2])
            w1, w2 = prop.speeds(0.01)
            i1, i2 = prop.speed_integrals(0.01)
            assert np.dot(phi0, z) == pytest.approx(w1[0], rel=1e-12)
            assert np.dot(phi1, z) == pytest.approx(w2[0], rel=1e-12)
            assert np.dot(s0, z) == pytest.approx(i1[0], rel=1e-12)
            assert np.dot(s1, z) == pytest.approx(i2[0], rel=1e-12)
            quad = z @ np.reshape(W, (3, 3)) @ z
            assert PAPER.c * alpha * quad == pytest.approx(prop.deterioration(0.01)[0], rel=1e-9)


def test_zero_order_hold_rebuilds_only_when_alpha_moves():
    zoh = ZeroOrderHold(PAPER, 0.01, rel_tol=1e-4)
    zoh.get(10.0)
    zoh.get(10.0 * (1 - 5e-5))
    assert zoh.n_builds == 1
    zoh.get(10.0 * (1 - 2e-4))
    assert zoh.n_builds == 2


def test_phi_integral_limits():
    assert phi_integral(0.0, 3.0) == 3.0
    assert phi_integral(-1e-14, 2.0) == 2.0
    assert phi_integral(-2.0, 1.0) == pytest.approx((1 - np.exp(-2.0)) / 2.0, rel=1e-15)

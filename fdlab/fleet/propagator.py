"""The one exact propagator of the drive's mechanics at frozen α (eqs. 4, 5, 13, 14).

With α frozen and the current I held, the speeds ``x = (ω1, ω2)`` obey the linear system
``ẋ = A(α)·x + B·I``. A is 2×2 with real, negative, distinct eigenvalues λ1 (slow) and
λ2 (fast), so ``e^{As} = e^{λ1 s}P1 + e^{λ2 s}P2`` with spectral projectors and the speeds
are exact, ``x(s) = x* + e^{As}(x0 − x*)``. The slip ``Δv(s) = Δv* + g1·e^{λ1 s} +
g2·e^{λ2 s}`` then gives ``∫Δv² ds`` in closed form, hence the deterioration gained,
``ΔD = c·α·∫Δv² ds`` (eqs. 13–14), and the speeds' integrals (distance, energy).

Two users, one formula:

* :class:`FrozenAlphaPropagator` — arrays of units, each with its own α, current and
  initial speeds (the vectorised fleet integrator :func:`fdlab.fleet.full_lives`);
* :class:`ZeroOrderHold` — the same propagator written as linear maps of
  ``z = (ω1, ω2, I)`` over one controller sample, cached by α (the sampled closed loop of
  :mod:`fdlab.loop.stages`): it propagates the three unit vectors of z.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..params import DriveParams

__all__ = ["phi_integral", "FrozenAlphaPropagator", "ZeroOrderHold"]

Array = NDArray[np.float64]
_FIELDS = ("w1s", "w2s", "u11", "u12", "u21", "u22", "lam1", "lam2", "dvs", "g1", "g2", "ca")


def phi_integral(lam: ArrayLike, h: ArrayLike) -> Array:
    """``∫_0^h e^{λs} ds = expm1(λh)/λ`` (→ h as λ → 0).

    Parameters
    ----------
    lam : array_like
        Rate λ [1/s].
    h : array_like
        Interval length [s].

    Returns
    -------
    ndarray
        The integral [s].
    """
    lam = np.asarray(lam, dtype=float)
    h = np.asarray(h, dtype=float)
    x = lam * h
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(np.abs(x) < 1e-12, h, np.expm1(x) / np.where(lam == 0, 1.0, lam))
    return out


class FrozenAlphaPropagator:
    """Exact propagation over ``[0, h]`` at frozen α and constant current, for many units.

    Parameters
    ----------
    p : mapping
        Drive fields ``B1, B2, J1, J2, r1, r2, Km, c`` (floats or arrays of the units).
    alpha : array_like
        Frozen contact coefficient α of each unit [N·s/m].
    current : array_like
        Held current I [A].
    w1, w2 : array_like
        Speeds ω1, ω2 at the start [rad/s].
    """

    def __init__(
        self,
        p: Mapping[str, Any],
        alpha: ArrayLike,
        current: ArrayLike,
        w1: ArrayLike,
        w2: ArrayLike,
    ) -> None:
        r1, r2, J1, J2 = p["r1"], p["r2"], p["J1"], p["J2"]
        alpha = np.asarray(alpha, dtype=float)
        current = np.asarray(current, dtype=float)
        w1, w2 = np.asarray(w1, dtype=float), np.asarray(w2, dtype=float)
        k1 = p["B1"] + alpha * r1 * r1
        k2 = p["B2"] + alpha * r2 * r2
        k12 = alpha * r1 * r2
        det_s = k1 * k2 - k12 * k12
        self.w1s = k2 * p["Km"] * current / det_s
        self.w2s = k12 * p["Km"] * current / det_s
        a11, a12, a21, a22 = -k1 / J1, k12 / J1, k12 / J2, -k2 / J2
        tr = a11 + a22
        det = a11 * a22 - a12 * a21
        disc = np.sqrt(np.maximum(0.25 * tr * tr - det, 0.0))
        lam2 = 0.5 * tr - disc  # fast mode (most negative)
        lam1 = det / lam2  # slow mode, without cancellation
        y1, y2 = w1 - self.w1s, w2 - self.w2s
        gap = lam1 - lam2
        u11 = ((a11 - lam2) * y1 + a12 * y2) / gap
        u12 = (a21 * y1 + (a22 - lam2) * y2) / gap
        self.u11, self.u12, self.u21, self.u22 = u11, u12, y1 - u11, y2 - u12
        self.lam1, self.lam2 = lam1, lam2
        self.dvs = r1 * self.w1s - r2 * self.w2s
        self.g1 = r1 * u11 - r2 * u12
        self.g2 = r1 * self.u21 - r2 * self.u22
        self.ca = p["c"] * alpha

    def take(self, index: NDArray[np.intp]) -> FrozenAlphaPropagator:
        """Restrict the propagator to the units ``index``.

        Parameters
        ----------
        index : ndarray of int
            Positions of the units to keep [–].

        Returns
        -------
        FrozenAlphaPropagator
        """
        sub = FrozenAlphaPropagator.__new__(FrozenAlphaPropagator)
        for name in _FIELDS:
            setattr(sub, name, getattr(self, name)[index])
        return sub

    def slip_square_integral(self, h: ArrayLike) -> Array:
        """``∫_0^h Δv² ds`` [m²/s] (exact at frozen α).

        Parameters
        ----------
        h : array_like
            Interval length [s] (per unit or one for all).

        Returns
        -------
        ndarray
            The integral of the squared slip speed [m²/s].
        """
        l1, l2, g1, g2, dvs = self.lam1, self.lam2, self.g1, self.g2, self.dvs
        h = np.asarray(h, dtype=float)
        # two expm1 give all five ∫e^{λs}ds: e^{2x} − 1 = E(E + 2), e^{x+y} − 1 = Ex + Ey + ExEy
        # (λ1, λ2 < 0 always: the mechanics are strictly stable)
        e1, e2 = np.expm1(l1 * h), np.expm1(l2 * h)
        f1, f2 = e1 / l1, e2 / l2
        f11 = e1 * (e1 + 2.0) / (2.0 * l1)
        f12 = (e1 + e2 + e1 * e2) / (l1 + l2)
        f22 = e2 * (e2 + 2.0) / (2.0 * l2)
        return (
            dvs * dvs * h
            + 2.0 * dvs * (g1 * f1 + g2 * f2)
            + g1 * g1 * f11
            + 2.0 * g1 * g2 * f12
            + g2 * g2 * f22
        )

    def deterioration(self, h: ArrayLike) -> Array:
        """Deterioration gained over ``[0, h]``, ``c·α·∫Δv² ds`` (eq. 14 at frozen α).

        Parameters
        ----------
        h : array_like
            Interval length [s].

        Returns
        -------
        ndarray
            Increment of D [–].
        """
        return self.ca * np.maximum(self.slip_square_integral(h), 0.0)

    def slip(self, h: ArrayLike) -> Array:
        """Slip speed ``Δv(h) = r1·ω1 − r2·ω2`` (eq. 13).

        Parameters
        ----------
        h : array_like
            Time since the start of the interval [s].

        Returns
        -------
        ndarray
            Slip speed [m/s].
        """
        return self.dvs + self.g1 * np.exp(self.lam1 * h) + self.g2 * np.exp(self.lam2 * h)

    def speeds(self, h: ArrayLike) -> tuple[Array, Array]:
        """Speeds ``(ω1(h), ω2(h))``, exact at frozen α (eqs. 4–5).

        Parameters
        ----------
        h : array_like
            Time since the start of the interval [s].

        Returns
        -------
        (ndarray, ndarray)
            Motor and wheel speeds [rad/s].
        """
        e1, e2 = np.exp(self.lam1 * h), np.exp(self.lam2 * h)
        return self.w1s + e1 * self.u11 + e2 * self.u21, self.w2s + e1 * self.u12 + e2 * self.u22

    def speed_integrals(self, h: ArrayLike) -> tuple[Array, Array]:
        """Angles turned ``(∫_0^h ω1 ds, ∫_0^h ω2 ds)``.

        Parameters
        ----------
        h : array_like
            Interval length [s].

        Returns
        -------
        (ndarray, ndarray)
            Motor and wheel angles [rad].
        """
        f1, f2 = phi_integral(self.lam1, h), phi_integral(self.lam2, h)
        return (
            self.w1s * h + f1 * self.u11 + f2 * self.u21,
            self.w2s * h + f1 * self.u12 + f2 * self.u22,
        )


def _drive_fields(params: DriveParams) -> dict[str, float]:
    """Pick the fields of ``params`` a :class:`FrozenAlphaPropagator` reads."""
    return {k: float(getattr(params, k)) for k in ("B1", "B2", "J1", "J2", "r1", "r2", "Km", "c")}


class ZeroOrderHold:
    """One controller sample at frozen α as linear maps of ``z = (ω1, ω2, I)``, cached by α.

    :meth:`get` returns ``(Φ₀, Φ₁, W, S₀, S₁)``: the rows of ``ω(t+dt) = Φ·z``, the
    quadratic form ``∫Δv² ds = zᵀ·W·z`` (row-major 3×3) and the rows of ``∫ω ds = S·z``.
    They are :class:`FrozenAlphaPropagator` applied to the unit vectors of z, so the
    closed loop and the fleet integrator share one formula. The maps are rebuilt when α
    moved by more than ``rel_tol`` (relative) since the last build.

    Parameters
    ----------
    params : DriveParams
        Drive parameters (Table 3).
    dt : float
        Sample interval [s].
    rel_tol : float
        Relative change of α that triggers a rebuild [–].
    """

    def __init__(self, params: DriveParams, dt: float, rel_tol: float = 1e-4) -> None:
        self.p, self.dt, self.rel_tol = params, dt, rel_tol
        self.alpha = math.nan
        self.n_builds = 0
        self._fields = _drive_fields(params)

    def get(self, alpha: float) -> tuple[tuple[float, ...], ...]:
        """Return the coefficients at ``alpha`` (rebuilt if α moved by more than rel_tol).

        Parameters
        ----------
        alpha : float
            Contact coefficient [N·s/m].

        Returns
        -------
        tuple of tuple of float
            ``(Φ₀, Φ₁, W, S₀, S₁)`` (see the class docstring).
        """
        if not abs(alpha - self.alpha) <= self.rel_tol * max(self.alpha, 1e-12):
            self._build(alpha)
        return self.coeffs

    def matrix(self, alpha: float) -> Array:
        """``F`` of ``ż = F·z`` for ``z = (ω1, ω2, I)`` with the current held (İ = 0).

        Parameters
        ----------
        alpha : float
            Contact coefficient [N·s/m].

        Returns
        -------
        ndarray (3, 3)
            Rows of eqs. 4–5 and İ = 0 [1/s; the current column in rad/(s²·A)].
        """
        p = self.p
        F = np.zeros((3, 3))
        F[0, 0] = -(p.B1 + alpha * p.r1**2) / p.J1
        F[0, 1] = alpha * p.r1 * p.r2 / p.J1
        F[1, 0] = alpha * p.r1 * p.r2 / p.J2
        F[1, 1] = -(p.B2 + alpha * p.r2**2) / p.J2
        F[0, 2] = p.Km / p.J1
        return F

    def _build(self, alpha: float) -> None:
        h = self.dt
        eye = np.eye(3)
        prop = FrozenAlphaPropagator(self._fields, np.full(3, alpha), eye[2], eye[0], eye[1])
        w1, w2 = prop.speeds(h)
        s1, s2 = prop.speed_integrals(h)
        # Δv(s) = a0·z + (a1·z)·e^{λ1 s} + (a2·z)·e^{λ2 s}: ∫Δv² is a quadratic form in z
        a0, a1, a2 = prop.dvs, prop.g1, prop.g2
        l1, l2 = float(prop.lam1[0]), float(prop.lam2[0])
        f1, f2 = phi_integral(l1, h), phi_integral(l2, h)
        f11, f12, f22 = phi_integral(2 * l1, h), phi_integral(l1 + l2, h), phi_integral(2 * l2, h)

        def sym(u: Array, v: Array) -> Array:
            return np.outer(u, v) + np.outer(v, u)

        W = (
            h * np.outer(a0, a0)
            + f1 * sym(a0, a1)
            + f2 * sym(a0, a2)
            + f11 * np.outer(a1, a1)
            + f12 * sym(a1, a2)
            + f22 * np.outer(a2, a2)
        )
        self.alpha = alpha
        self.n_builds += 1
        self.coeffs = (tuple(w1), tuple(w2), tuple(W.ravel()), tuple(s1), tuple(s2))

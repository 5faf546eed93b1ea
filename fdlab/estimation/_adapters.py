"""The two adapters of :class:`fdlab.estimation.DriveEstimator`: one interface, two filters.

Each adapter plugs the drive's process model into filterpy's own hooks: ``predict_x``
(:class:`~filterpy.kalman.ExtendedKalmanFilter`) and ``compute_process_sigmas``,
``cross_variance``, the unscented transform, the inverse and the sigma-point object
(:class:`~filterpy.kalman.UnscentedKalmanFilter`, all sigma points propagated in one call
of :class:`fdlab.estimation.SampleStep`). With ``plain`` the UKF adapter uses filterpy's
stock methods and the numpy :func:`fdlab.estimation.transition` per sigma point instead.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter, MerweScaledSigmaPoints, UnscentedKalmanFilter
from numpy.typing import ArrayLike, NDArray

from .._choices import Formulation
from ..params import DriveParams
from . import process

Array = NDArray[np.float64]
_H = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


class _Adapter(Protocol):
    """What :class:`DriveEstimator` needs from a filter (both adapters implement it)."""

    filter: Any

    def state(self) -> tuple[Array, Array]: ...

    def predict(self, current: float, dt: float, Q: Array) -> None: ...

    def update(self, z: Array, R: Array) -> float: ...

    def undo(self) -> None: ...


class _Transition:
    """The prediction of either adapter: fast :class:`SampleStep` or the numpy functions."""

    def __init__(self, params: DriveParams, formulation: Formulation, plain: bool) -> None:
        self.params = params
        self.formulation = formulation
        step = process.SampleStep(formulation, params=params)
        self.step = None if plain or not step.supported else step

    def one(self, x: Array, current: float, dt: float) -> tuple[Array, Array]:
        """One state and its Jacobian (EKF)."""
        if dt > process.LONG_STEP:
            x1, F = process.propagate(
                x, current, dt, self.formulation, params=self.params, with_jacobian=True
            )
            assert F is not None
            return x1, F
        if self.step is not None:
            return self.step.state_jacobian(x.tolist(), current, dt)
        return process.transition_jacobian(x, current, dt, self.formulation, params=self.params)

    def many(self, sigmas: Array, dt: float, current: float = 0.0) -> Array:
        """All sigma points at once (UKF; filterpy's ``fx(x, dt, **fx_args)`` signature)."""
        if dt > process.LONG_STEP:
            return process.propagate(sigmas, current, dt, self.formulation, params=self.params)[0]
        if self.step is not None:
            return self.step.states(sigmas.tolist(), current, dt)
        return process.transition(sigmas, current, dt, self.formulation, params=self.params)


def _symmetrise(P: Array) -> None:
    """``P ← (P + Pᵀ)/2`` in place."""
    P += P.T
    P *= 0.5


class _DriveEKF(ExtendedKalmanFilter):
    """filterpy EKF whose ``predict_x`` hook is the RK4 transition and its exact Jacobian."""

    x: Array
    F: Array

    def __init__(self, transition: _Transition) -> None:
        super().__init__(dim_x=3, dim_z=2)
        self._transition = transition

    def predict_x(self, u: tuple[float, float] = (0.0, 0.0)) -> None:
        """Filterpy's hook: ``x ← F(x, I)`` over ``dt``, with ``F = ∂F/∂x``; ``u = (I, dt)``."""
        current, dt = u
        x, self.F = self._transition.one(self.x[:, 0], current, dt)
        self.x = x.reshape(3, 1)


def _h_jacobian(_x: Array) -> Array:
    return _H


def _h(x: Array) -> Array:
    return x[:2]


class _EKF:
    """Adapter over :class:`_DriveEKF` (state kept as filterpy's (3, 1) column).

    filterpy's ``predict`` and ``update`` build new ``x`` and ``P`` arrays, so the state
    before an update is kept by reference and :meth:`undo` restores it without a copy.
    """

    def __init__(self, transition: _Transition, x0: Array, P0: Array, R: Array) -> None:
        f = _DriveEKF(transition)
        f.x, f.P, f.R = x0.reshape(3, 1).copy(), P0.copy(), R.copy()
        self.filter = f
        self._before = (f.x, f.P)

    def state(self) -> tuple[Array, Array]:
        return self.filter.x[:, 0], self.filter.P

    def predict(self, current: float, dt: float, Q: Array) -> None:
        f = self.filter
        f.Q = Q
        f.predict(u=(current, dt))
        _symmetrise(f.P)

    def update(self, z: Array, R: Array) -> float:
        f = self.filter
        self._before = (f.x, f.P)
        f.update(z.reshape(2, 1), HJacobian=_h_jacobian, Hx=_h, R=R)
        _symmetrise(f.P)
        y = f.y[:, 0]
        return float(y @ f.SI @ y)

    def undo(self) -> None:
        self.filter.x, self.filter.P = self._before


def _cholesky_upper(A: Array) -> Array:
    """Upper ``U`` with ``UᵀU = A`` for an SPD 3×3 ``A`` (numpy's for other sizes or a bad A).

    The square root of the sigma points (filterpy's ``sqrt_method`` hook), written out:
    numpy's Cholesky costs more in call overhead than the nine entries of a 3×3 do.
    """
    if A.shape == (3, 3):
        (a00, _, _), (a10, a11, _), (a20, a21, a22) = A.tolist()
        if a00 > 0.0:
            l00 = math.sqrt(a00)
            l10, l20 = a10 / l00, a20 / l00
            d1 = a11 - l10 * l10
            if d1 > 0.0:
                l11 = math.sqrt(d1)
                l21 = (a21 - l20 * l10) / l11
                d2 = a22 - l20 * l20 - l21 * l21
                if d2 > 0.0:
                    return np.array(((l00, l10, l20), (0.0, l11, l21), (0.0, 0.0, math.sqrt(d2))))
    return np.asarray(np.linalg.cholesky(A).T, dtype=float)


class _SigmaPoints(MerweScaledSigmaPoints):
    """Merwe's scaled sigma points built in one array expression."""

    def sigma_points(self, x: ArrayLike, P: ArrayLike) -> Array:
        """``x``, ``x ± rows of √((n+λ)P)`` (filterpy's order and square root convention)."""
        n = self.n
        x = np.asarray(x, dtype=float)
        lam = self.alpha**2 * (n + self.kappa) - n
        U = self.sqrt((lam + n) * np.asarray(P, dtype=float))
        out = np.empty((2 * n + 1, n))
        out[0] = x
        out[1 : n + 1] = x + U
        out[n + 1 :] = x - U
        return out


def _unscented_transform(
    sigmas: Array,
    Wm: Array,
    Wc: Array,
    noise_cov: Array | None = None,
    mean_fn: Any = None,  # noqa: ARG001 - filterpy's UT signature
    residual_fn: Any = None,  # noqa: ARG001 - filterpy's UT signature
) -> tuple[Array, Array]:
    """Filterpy's ``UT`` hook: mean ``Σ Wm·χ`` and covariance ``Σ Wc·(χ − x)(χ − x)ᵀ + noise``."""
    x = Wm @ sigmas
    y = sigmas - x
    P = (y.T * Wc) @ y
    if noise_cov is not None:
        P += noise_cov
    return x, P


def _inverse_2x2(S: Array) -> Array:
    """Filterpy's ``inv`` hook for the 2×2 innovation covariance (closed form)."""
    (a, b), (c, d) = S.tolist()
    det = a * d - b * c
    return np.array(((d / det, -b / det), (-c / det, a / det)))


class _DriveUKF(UnscentedKalmanFilter):
    """filterpy UKF with all sigma points propagated in one call (filterpy's hooks)."""

    def compute_process_sigmas(self, dt: float, fx: Any = None, **fx_args: Any) -> None:
        """Filterpy's hook: propagate every sigma point with one call of ``fx``."""
        sigmas = self.points_fn.sigma_points(self.x, self.P)
        self.sigmas_f = (fx or self.fx)(sigmas, dt, **fx_args)

    def cross_variance(self, x: Array, z: Array, sigmas_f: Array, sigmas_h: Array) -> Array:
        """Filterpy's hook: ``Σ Wc·(χ − x)(γ − z)ᵀ`` as one matrix product."""
        return ((sigmas_f - x).T * self.Wc) @ (sigmas_h - z)


class _UKF:
    """Adapter over filterpy's UKF (vectorised hooks, or the stock methods if ``plain``).

    As for :class:`_EKF`, :meth:`undo` restores the state before the last update by
    reference (filterpy's ``update`` builds new ``x`` and ``P``).
    """

    def __init__(
        self,
        transition: _Transition,
        x0: Array,
        P0: Array,
        R: Array,
        merwe: tuple[float, float, float],
        plain: bool,
    ) -> None:
        a, b, k = merwe
        self._ut: Any = None
        if plain:
            points = MerweScaledSigmaPoints(3, alpha=a, beta=b, kappa=k)
            f: UnscentedKalmanFilter = UnscentedKalmanFilter(
                3, 2, 1e-3, _h, transition.many, points
            )
        else:
            points = _SigmaPoints(3, alpha=a, beta=b, kappa=k, sqrt_method=_cholesky_upper)
            f = _DriveUKF(3, 2, 1e-3, _h, transition.many, points)
            f.inv = _inverse_2x2
            self._ut = _unscented_transform
        f.x, f.P, f.R = x0.copy(), P0.copy(), R.copy()
        self.filter = f
        self._before = (f.x, f.P)

    def state(self) -> tuple[Array, Array]:
        return self.filter.x, self.filter.P

    def predict(self, current: float, dt: float, Q: Array) -> None:
        f = self.filter
        f.Q = Q
        f.predict(dt=dt, UT=self._ut, current=current)
        _symmetrise(f.P)

    def update(self, z: Array, R: Array) -> float:
        f = self.filter
        self._before = (f.x, f.P)
        f.update(z, R=R, UT=self._ut)
        _symmetrise(f.P)
        y = f.y
        return float(y @ f.SI @ y)

    def undo(self) -> None:
        self.filter.x, self.filter.P = self._before

"""The two adapters of :class:`fdlab.estimation.DriveEstimator`: one interface, two filters.

Each adapter plugs the drive's process model into filterpy's own hooks: ``predict_x``
(:class:`~filterpy.kalman.ExtendedKalmanFilter`) and ``compute_process_sigmas``,
``cross_variance``, the unscented transform, the inverse and the sigma-point object
(:class:`~filterpy.kalman.UnscentedKalmanFilter`, all sigma points propagated in one call
of :class:`fdlab.estimation.SampleStep`, the sigma points built as float rows). The fast
filters also override filterpy's ``predict`` and ``update`` with the same operations in
the same order (the same values to the last bit) minus filterpy's per-step copies, its
deep copy of z and, in the UKF, the per-sigma-point call of h. With ``plain`` the
adapters use filterpy's stock methods and the numpy :func:`fdlab.estimation.transition`
(UKF, per sigma point) or :func:`fdlab.estimation.transition_jacobian` (EKF) instead.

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
from scipy import linalg

from .._choices import Formulation
from ..params import DriveParams
from . import process

Array = NDArray[np.float64]
Row = tuple[float, float, float]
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

    def many(self, sigmas: Array | list[Row], dt: float, current: float = 0.0) -> Array:
        """All sigma points at once (UKF; filterpy's ``fx(x, dt, **fx_args)`` signature).

        ``sigmas`` is an (n, 3) array or a list of float rows (:meth:`_SigmaPoints.rows`).
        """
        if dt > process.LONG_STEP:
            x = np.asarray(sigmas, dtype=float)
            return process.propagate(x, current, dt, self.formulation, params=self.params)[0]
        if self.step is not None:
            rows = sigmas.tolist() if isinstance(sigmas, np.ndarray) else sigmas
            return self.step.states(rows, current, dt)
        return process.transition(sigmas, current, dt, self.formulation, params=self.params)


def _nis(y: Array, SI: Array) -> float:
    """``yᵀ·SI·y`` of the 2-vector y on floats (numpy's ``y @ SI @ y``, the same bits)."""
    y0, y1 = y.ravel().tolist()
    (s00, s01), (s10, s11) = SI.tolist()
    return (y0 * s00 + y1 * s10) * y0 + (y0 * s01 + y1 * s11) * y1


def _symmetrise(P: Array) -> None:
    """``P ← (P + Pᵀ)/2`` in place."""
    P += P.T
    P *= 0.5


class _DriveEKF(ExtendedKalmanFilter):
    """filterpy EKF whose ``predict_x`` hook is the RK4 transition and its exact Jacobian."""

    x: Array
    P: Array
    Q: Array
    F: Array

    def __init__(self, transition: _Transition) -> None:
        super().__init__(dim_x=3, dim_z=2)
        self._transition = transition

    def predict_x(self, u: tuple[float, float] = (0.0, 0.0)) -> None:
        """Filterpy's hook: ``x ← F(x, I)`` over ``dt``, with ``F = ∂F/∂x``; ``u = (I, dt)``."""
        current, dt = u
        x, self.F = self._transition.one(self.x[:, 0], current, dt)
        self.x = x.reshape(3, 1)


class _FastEKF(_DriveEKF):
    """:class:`_DriveEKF` whose ``predict`` and ``update`` skip filterpy's per-step churn.

    The operations of filterpy's ``predict`` and ``update`` for the encoders' linear
    ``h(x) = (ω1, ω2)``, in the same order, so the values are the same to the last bit:
    ``P·Hᵀ`` and ``H·P·Hᵀ`` are the first two columns and the leading block of P (H selects
    ω1, ω2), ``I − K·H`` is I minus K in its first two columns. What it skips:
    the copies of ``x_prior``, ``P_prior``, ``x_post`` and ``P_post`` (they are the
    arrays ``x`` and ``P`` themselves: filterpy rebuilds both on every step, and
    :class:`_EKF` symmetrises P in place right after) and the deep copy of z, the
    argument checks and the Jacobian call.
    """

    def predict(self, u: tuple[float, float] = (0.0, 0.0)) -> None:
        """Filterpy's ``predict``: ``x ← F(x, I)``, ``P ← F·P·Fᵀ + Q``; ``u = (I, dt)``."""
        self.predict_x(u)
        self.P = np.dot(self.F, self.P).dot(self.F.T) + self.Q
        self.x_prior, self.P_prior = self.x, self.P

    def update(self, z: Array, HJacobian: Any = None, Hx: Any = None, R: Any = None) -> None:  # noqa: ARG002 - filterpy's signature
        """Filterpy's ``update`` with ``H = [I2 0]`` (``HJacobian`` and ``Hx`` are fixed)."""
        P = self.P
        R = self.R if R is None else R
        PHT = P[:, :2]
        self.S = P[:2, :2] + R
        self.SI = linalg.inv(self.S, check_finite=False)
        self.K = PHT.dot(self.SI)
        self.y = z - self.x[:2]
        self.x = self.x + np.dot(self.K, self.y)
        (k0, k1), (k2, k3), (k4, k5) = self.K.tolist()
        I_KH = np.array(
            ((1.0 - k0, 0.0 - k1, 0.0), (0.0 - k2, 1.0 - k3, 0.0), (0.0 - k4, 0.0 - k5, 1.0))
        )
        self.P = np.dot(I_KH, P).dot(I_KH.T) + np.dot(self.K, R).dot(self.K.T)
        self._log_likelihood = self._likelihood = self._mahalanobis = None
        self.z = z.copy()
        self.x_post, self.P_post = self.x, self.P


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
        f = _DriveEKF(transition) if transition.step is None else _FastEKF(transition)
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
        return _nis(f.y, f.SI)

    def undo(self) -> None:
        self.filter.x, self.filter.P = self._before


def _upper_rows(A: Array) -> tuple[Row, Row, Row] | None:
    """Rows of the upper ``U`` with ``UᵀU = A`` for an SPD 3×3 ``A`` (None if it is not).

    Written out on floats (numpy's Cholesky costs more in call overhead than the nine
    entries of a 3×3 do); only the lower triangle of ``A`` is read, as LAPACK does.
    """
    if A.shape != (3, 3):
        return None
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
                return (l00, l10, l20), (0.0, l11, l21), (0.0, 0.0, math.sqrt(d2))
    return None


def _cholesky_upper(A: Array) -> Array:
    """Upper ``U`` with ``UᵀU = A`` (filterpy's ``sqrt_method`` hook; numpy's for a bad A)."""
    rows = _upper_rows(A)
    if rows is not None:
        return np.array(rows)
    return np.asarray(np.linalg.cholesky(A).T, dtype=float)


class _SigmaPoints(MerweScaledSigmaPoints):
    """Merwe's scaled sigma points, built on floats for the 3-state filter."""

    def _float_rows(self, x: Array, P: Array) -> list[Row] | None:
        """``x``, ``x ± u_i`` for the rows ``u_i`` of ``√((n+λ)P)`` (None if P is not SPD)."""
        n = self.n
        lam = self.alpha**2 * (n + self.kappa) - n
        U = _upper_rows((lam + n) * P) if n == 3 else None
        if U is None:
            return None
        x0, x1, x2 = x.tolist()
        out = [(x0, x1, x2)]
        out += [(x0 + u0, x1 + u1, x2 + u2) for u0, u1, u2 in U]
        out += [(x0 - u0, x1 - u1, x2 - u2) for u0, u1, u2 in U]
        return out

    def rows(self, x: Array, P: Array) -> list[Row] | Array:
        """Return the sigma points as float rows (:meth:`sigma_points`' array if P is not SPD).

        Filterpy's order and square-root convention, the same values as
        :meth:`sigma_points`.
        """
        out = self._float_rows(x, P)
        return self.sigma_points(x, P) if out is None else out

    def sigma_points(self, x: ArrayLike, P: ArrayLike) -> Array:
        """``x``, ``x ± rows of √((n+λ)P)`` (filterpy's order and square root convention)."""
        n = self.n
        x = np.asarray(x, dtype=float)
        P = np.asarray(P, dtype=float)
        rows = self._float_rows(x, P)
        if rows is not None:  # the same values as the array expression below
            return np.array(rows)
        lam = self.alpha**2 * (n + self.kappa) - n
        U = self.sqrt((lam + n) * P)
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
    """filterpy UKF with all sigma points propagated in one call (filterpy's hooks).

    ``predict`` and ``update`` are filterpy's operations in filterpy's order (the same
    values to the last bit) without its per-step churn: the sigma points go to the
    transition as float rows, ``h(x) = (ω1, ω2)`` is taken from all sigma points at once,
    and ``x_prior``, ``P_prior``, ``x_post``, ``P_post`` are the arrays ``x`` and ``P``
    themselves, not copies (filterpy rebuilds both on every step; :class:`_UKF`
    symmetrises P in place right after).
    """

    points_fn: _SigmaPoints
    x: Array
    P: Array
    S: Array

    def compute_process_sigmas(self, dt: float, fx: Any = None, **fx_args: Any) -> None:
        """Filterpy's hook: propagate every sigma point with one call of ``fx``."""
        sigmas = self.points_fn.rows(self.x, self.P)
        self.sigmas_f = (fx or self.fx)(sigmas, dt, **fx_args)

    def cross_variance(self, x: Array, z: Array, sigmas_f: Array, sigmas_h: Array) -> Array:
        """Filterpy's hook: ``Σ Wc·(χ − x)(γ − z)ᵀ`` as one matrix product."""
        return ((sigmas_f - x).T * self.Wc) @ (sigmas_h - z)

    def predict(
        self, dt: float | None = None, UT: Any = None, fx: Any = None, **fx_args: Any
    ) -> None:
        """Filterpy's ``predict``: sigma points through ``fx``, their mean and covariance."""
        self.compute_process_sigmas(self._dt if dt is None else dt, fx, **fx_args)
        ut = UT or _unscented_transform
        self.x, self.P = ut(self.sigmas_f, self.Wm, self.Wc, self.Q, self.x_mean, self.residual_x)
        self.sigmas_f = self.points_fn.sigma_points(self.x, self.P)
        self.x_prior, self.P_prior = self.x, self.P

    def update(
        self,
        z: Array,
        R: Array | None = None,
        UT: Any = None,
        hx: Any = None,  # noqa: ARG002 - filterpy's signature; h is fixed
        **hx_args: Any,  # noqa: ARG002
    ) -> None:
        """Filterpy's ``update`` for ``h(x) = (ω1, ω2)``."""
        R = self.R if R is None else R
        ut = UT or _unscented_transform
        self.sigmas_h = self.sigmas_f[:, :2].copy()
        zp, self.S = ut(self.sigmas_h, self.Wm, self.Wc, R, self.z_mean, self.residual_z)
        self.SI = self.inv(self.S)
        Pxz = self.cross_variance(self.x, zp, self.sigmas_f, self.sigmas_h)
        self.K = np.dot(Pxz, self.SI)
        self.y = z - zp
        self.x = self.x + np.dot(self.K, self.y)
        self.P = self.P - np.dot(self.K, np.dot(self.S, self.K.T))
        self.z = z.copy()
        self.x_post, self.P_post = self.x, self.P
        self._log_likelihood = self._likelihood = self._mahalanobis = None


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
        return _nis(f.y, f.SI)

    def undo(self) -> None:
        self.filter.x, self.filter.P = self._before

"""State estimation of the contact: filterpy EKF and UKF for α, D and D̄.

The filters are filterpy's :class:`~filterpy.kalman.ExtendedKalmanFilter` and
:class:`~filterpy.kalman.UnscentedKalmanFilter` (sigma points:
:class:`~filterpy.kalman.MerweScaledSigmaPoints`); the transition and its Jacobian come
from :mod:`fdlab.estimation.process` (the model's eqs. 4, 5, 14 discretised), the measurement is the
two encoder speeds ``z = (ω1, ω2)`` (:mod:`fdlab.estimation.sensors`).

Two formulations (:data:`fdlab.estimation.FORMULATIONS`):

* ``"known"`` wear law: ``x = (ω1, ω2, D)``, ``D̄̂ = D̂/Dmax`` (eq. 22).
* ``"unknown"`` wear law: ``x = (ω1, ω2, α)``, α a random walk whose increment over ``dt``
  has standard deviation ``√(q_third·dt)`` (√dt scaling, so the answer does not depend on
  the sample rate); ``D̂ = (α(0) − α̂)/m`` and ``D̄̂ = (α(0) − α̂)/α(0)`` (eqs. 25–26) with the
  estimator's nominal ``b = α(0)`` and ``m``.

The simple API for a control loop is :class:`DriveEstimator`::

    est = DriveEstimator(PAPER, FilterConfig("ukf"), prior_dbar=0.0, prior_sigma_dbar=0.3)
    for z, current in stream:                   # z = (ω1, ω2) [rad/s], current [A]
        e = est.step(z, current)                # predict over one sample, then update
        e.dbar, e.dbar_sigma, e.alpha, e.alpha_sigma
    est.predict(current, 500.0)                 # coast over a long smooth stage (LSODA)

Robustness: P is symmetrised after every predict and update; a measurement whose
normalised innovation squared (NIS) exceeds the χ²₂ quantile ``gate_probability`` is
rejected (the prediction is kept). A bad prior (wrong shape, non-finite, non-symmetric or
not positive definite covariance) raises :class:`ValueError`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter, MerweScaledSigmaPoints, UnscentedKalmanFilter
from numpy.typing import ArrayLike, NDArray
from scipy.stats import chi2

from .._choices import FILTERS
from ..params import DriveParams, alpha_from_dbar, dbar_from_alpha
from . import process as discrete
from .sensors import DEFAULT_SENSORS, EncoderSpec

__all__ = [
    "FILTERS",
    "FilterConfig",
    "Estimate",
    "DriveEstimator",
    "make_prior",
    "check_covariance",
]

Array = NDArray[np.float64]
_H = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def _check_choice(name: str, value: str, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise ValueError(f"{name} must be one of {allowed}, got {value!r}")
    return value


@dataclass(frozen=True)
class FilterConfig:
    """Which filter, which formulation, and its tuning.

    Parameters
    ----------
    kind : {"ekf", "ukf"}
    formulation : {"known", "unknown"}
        Known wear law (state D) or unknown (state α, random walk).
    q_motor, q_wheel : float
        Process-noise spectral densities on ω1, ω2 [(rad/s)²/s]; the per-step variance is
        ``q·dt``. Defaults match the torque disturbances of the start-up scenario's truth
        (:class:`fdlab.estimation.StartupScenario`) and absorb the RK4 modelling error.
    q_third : float or None
        Spectral density of the third state's random walk: D [1/s] (known law) or α
        [(N·s/m)²/s] (unknown law). ``None``: 1e-6 for D (the law is exact, a little noise
        keeps P regular), 1e-4 for α (the floor of the random walk; the wear-driven part
        is ``drift_time``'s).
    gate_probability : float or None
        NIS gate: reject a measurement whose NIS exceeds ``chi2.ppf(gate_probability, 2)``;
        ``None`` disables gating. Default 0.9999 (threshold 18.4).
    merwe : (alpha, beta, kappa)
        :class:`~filterpy.kalman.MerweScaledSigmaPoints` parameters (UKF only).
    drift_time : float
        Unknown law only: let the α random walk's density follow the estimated wear,
        ``q_α = q_third + drift_time·(m·c·P̂c)²`` with ``P̂c = α̂·Δv̂²`` (eqs. 9, 14, 15 with
        the nominal m): α moves only while the contact dissipates power, fast in a sharp
        stage and hardly at all in the smooth stage. ``drift_time`` [s] is the memory over
        which the drift must be absorbed; 0 disables it (a plain random walk). ``None``:
        0.2 s for the unknown law (tuned on the start-up: it absorbs the ≈ 2 % drop of α
        in the first second of a half-worn drive with ANEES inside the χ² interval).
    """

    kind: str = "ukf"
    formulation: str = "unknown"
    q_motor: float = 1e-2
    q_wheel: float = 1e-4
    q_third: float | None = None
    gate_probability: float | None = 0.9999
    merwe: tuple[float, float, float] = (0.1, 2.0, 0.0)
    drift_time: float | None = None

    def __post_init__(self) -> None:
        _check_choice("kind", self.kind, FILTERS)
        discrete.check_formulation(self.formulation)
        for name in ("q_motor", "q_wheel"):
            v = float(getattr(self, name))
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be finite and in [0, inf), got {v!r}")
        if self.q_third is not None and not (math.isfinite(self.q_third) and self.q_third >= 0):
            raise ValueError(f"q_third must be finite and in [0, inf), got {self.q_third!r}")
        if self.drift_time is not None and not (
            math.isfinite(self.drift_time) and self.drift_time >= 0
        ):
            raise ValueError(f"drift_time must be finite and >= 0 s, got {self.drift_time!r}")
        g = self.gate_probability
        if g is not None and not (0.0 < g < 1.0):
            raise ValueError(f"gate_probability must be in (0, 1) or None, got {g!r}")

    @property
    def q_third_value(self) -> float:
        if self.q_third is not None:
            return float(self.q_third)
        return 1e-6 if self.formulation == "known" else 1e-4

    @property
    def drift_time_value(self) -> float:
        if self.drift_time is not None:
            return float(self.drift_time)
        return 0.2 if self.formulation == "unknown" else 0.0

    def Q(self, dt: float) -> Array:
        """Process-noise covariance over ``dt`` [s]: ``diag(q)·dt`` (std ∝ √dt)."""
        return np.diag([self.q_motor, self.q_wheel, self.q_third_value]) * dt


@dataclass(frozen=True)
class Estimate:
    """Filter output at one instant.

    Attributes
    ----------
    t : float
        Time [s].
    x : ndarray (3,)
        State estimate (see :data:`fdlab.estimation.process.STATE_NAMES`).
    P : ndarray (3, 3)
        Its covariance.
    alpha, alpha_sigma : float
        α̂ [N·s/m] and its standard deviation.
    dbar, dbar_sigma : float
        D̄̂ [–] (eq. 22 or 26) and its standard deviation.
    nis : float or None
        NIS of the last measurement (None after a prediction only).
    gated : bool
        True if the last measurement was rejected by the NIS gate.
    """

    t: float
    x: Array
    P: Array
    alpha: float
    alpha_sigma: float
    dbar: float
    dbar_sigma: float
    nis: float | None = None
    gated: bool = False


def check_covariance(P: ArrayLike, n: int = 3, name: str = "P0") -> Array:
    """Return ``P`` as an (n, n) float array if symmetric positive definite, else ValueError."""
    P = np.asarray(P, dtype=float)
    if P.shape != (n, n):
        raise ValueError(f"{name} must have shape ({n}, {n}), got {P.shape}")
    if not np.all(np.isfinite(P)):
        raise ValueError(f"{name} must be finite")
    if not np.allclose(P, P.T, rtol=1e-10, atol=1e-14 * max(1.0, float(np.abs(P).max()))):
        raise ValueError(f"{name} must be symmetric")
    eig = np.linalg.eigvalsh(P)
    if eig.min() <= 0.0:
        raise ValueError(
            f"{name} must be positive definite (a covariance), smallest eigenvalue {eig.min():.3g}"
        )
    return P


def make_prior(
    params: DriveParams,
    formulation: str,
    dbar: float,
    sigma_dbar: float,
    omega: tuple[float, float] = (0.0, 0.0),
    sigma_omega: tuple[float, float] = (0.01, 0.01),
) -> tuple[Array, Array]:
    """Prior mean and covariance for a drive believed at normalised deterioration ``dbar``.

    For the unknown law the third state is ``α = α(0)·(1 − D̄)`` (eq. 26 inverted) with
    standard deviation ``α(0)·sigma_dbar``; for the known law ``D = D̄·Dmax``.
    """
    discrete.check_formulation(formulation)
    if not (math.isfinite(sigma_dbar) and sigma_dbar > 0):
        raise ValueError(f"sigma_dbar must be finite and > 0, got {sigma_dbar!r}")
    if formulation == "known":
        third, s3 = dbar * params.d_max, sigma_dbar * params.d_max
    else:
        third, s3 = float(alpha_from_dbar(dbar, params.alpha0)), sigma_dbar * params.alpha0
    x0 = np.array([omega[0], omega[1], third], dtype=float)
    P0 = np.diag([sigma_omega[0] ** 2, sigma_omega[1] ** 2, s3**2])
    return x0, P0


class _DriveEKF(ExtendedKalmanFilter):
    """filterpy EKF whose prediction is the discrete transition of :mod:`.process`."""

    def __init__(self, params: DriveParams, formulation: str) -> None:
        super().__init__(dim_x=3, dim_z=2)
        self._params = params
        self._formulation = formulation

    def predict_x(self, u: tuple[float, float] = (0.0, 0.0)) -> None:  # type: ignore[override]
        current, dt = u
        x, F = discrete.propagate(
            self.x[:, 0], current, dt, self._params, self._formulation, with_jacobian=True
        )
        self.F = F
        self.x = x.reshape(3, 1)


class _DriveUKF(UnscentedKalmanFilter):
    """filterpy UKF with all sigma points propagated in one vectorised model call."""

    def compute_process_sigmas(self, dt, fx=None, **fx_args):
        sigmas = self.points_fn.sigma_points(self.x, self.P)
        self.sigmas_f = (fx or self.fx)(sigmas, dt, **fx_args)


def _symmetrise(P: Array) -> Array:
    return 0.5 * (P + P.T)


class DriveEstimator:
    """A filterpy EKF or UKF tracking ``(ω1, ω2, D)`` or ``(ω1, ω2, α)`` from encoder speeds.

    Parameters
    ----------
    params : DriveParams
        The estimator's model (for the unknown law only its drive fields and its nominal
        ``b``, ``m`` are used, to convert α̂ into D̂ and D̄̂ with eqs. 25–26).
    config : FilterConfig
    x0, P0 : array_like, optional
        Prior mean (3,) and covariance (3, 3). Default: :func:`make_prior` with
        ``prior_dbar`` and ``prior_sigma_dbar``, at rest.
    prior_dbar, prior_sigma_dbar : float
        Believed D̄ and its standard deviation when x0/P0 are not given (default: new,
        σ = 0.3).
    sensors : EncoderSpec
        Sample interval and measurement noise R (default 1 kHz, 0.5 and 0.05 rad/s).
    R : array_like (2, 2), optional
        Override the measurement-noise covariance.
    t0 : float
        Time of the prior [s].
    """

    def __init__(
        self,
        params: DriveParams,
        config: FilterConfig = FilterConfig(),
        x0: ArrayLike | None = None,
        P0: ArrayLike | None = None,
        *,
        prior_dbar: float = 0.0,
        prior_sigma_dbar: float = 0.3,
        sensors: EncoderSpec = DEFAULT_SENSORS,
        R: ArrayLike | None = None,
        t0: float = 0.0,
    ) -> None:
        self.params = params
        self.config = config
        self.sensors = sensors
        mx, mP = make_prior(params, config.formulation, prior_dbar, prior_sigma_dbar)
        x0 = mx if x0 is None else np.asarray(x0, dtype=float)
        if x0.shape != (3,) or not np.all(np.isfinite(x0)):
            raise ValueError(f"x0 must be a finite vector of shape (3,), got shape {x0.shape}")
        P0 = check_covariance(mP if P0 is None else P0, 3, "P0")
        self.R = check_covariance(sensors.R if R is None else R, 2, "R")
        self.t = float(t0)
        self.dt = sensors.dt
        self.gate = (
            None if config.gate_probability is None else float(chi2.ppf(config.gate_probability, 2))
        )
        self.n_gated = 0
        self.last_nis: float | None = None
        self.last_gated = False
        form = config.formulation
        if config.kind == "ekf":
            f = _DriveEKF(params, form)
            f.x = x0.reshape(3, 1).copy()
            f.P = P0.copy()
            f.R = self.R.copy()
        else:
            a, b, k = config.merwe
            points = MerweScaledSigmaPoints(3, alpha=a, beta=b, kappa=k)

            def fx(sigmas: Array, dt: float, current: float = 0.0) -> Array:
                return discrete.propagate(sigmas, current, dt, params, form)[0]

            def hx(x: Array) -> Array:
                return x[:2]

            f = _DriveUKF(dim_x=3, dim_z=2, dt=self.dt, hx=hx, fx=fx, points=points)
            f.x = x0.copy()
            f.P = P0.copy()
            f.R = self.R.copy()
        self.filter = f

    # --- state access -------------------------------------------------------------
    @property
    def x(self) -> Array:
        return np.asarray(self.filter.x, dtype=float).reshape(3).copy()

    @property
    def P(self) -> Array:
        return np.asarray(self.filter.P, dtype=float).copy()

    def _set(self, x: Array, P: Array) -> None:
        if self.config.kind == "ekf":
            self.filter.x = x.reshape(3, 1).copy()
        else:
            self.filter.x = x.reshape(3).copy()
        self.filter.P = _symmetrise(P)

    def estimate(self) -> Estimate:
        """The current estimate with α̂, D̄̂ and their standard deviations."""
        x, P = self.x, self.P
        p = self.params
        s3 = math.sqrt(max(P[2, 2], 0.0))
        if self.config.formulation == "known":
            alpha = float(p.wear.alpha(x[2]))
            alpha_sigma = abs(float(p.wear.dalpha_dD(x[2]))) * s3
            dbar, dbar_sigma = x[2] / p.d_max, s3 / p.d_max
        else:
            alpha, alpha_sigma = float(x[2]), s3
            dbar, dbar_sigma = dbar_from_alpha(x[2], p.alpha0), s3 / p.alpha0
        return Estimate(
            self.t,
            x,
            P,
            alpha,
            alpha_sigma,
            float(dbar),
            float(dbar_sigma),
            self.last_nis,
            self.last_gated,
        )

    # --- filtering ----------------------------------------------------------------
    def predict(
        self, current: float, dt: float | None = None, q_third: float | None = None
    ) -> None:
        """Propagate over ``dt`` [s] (default one sample) with the current held [A].

        Long intervals (> 20 ms) use the implicit integrator of
        :func:`fdlab.estimation.propagate`, so coasting through a smooth stage is cheap.
        ``q_third`` overrides the third state's random-walk density for this prediction.
        """
        dt = self.dt if dt is None else float(dt)
        Q = self.config.Q(dt)
        if q_third is not None:
            Q[2, 2] = float(q_third) * dt
        if self.config.formulation == "unknown" and self.config.drift_time_value > 0.0:
            x = self.x
            p = self.params
            dv = p.r1 * x[0] - p.r2 * x[1]
            rate = p.wear.m * p.c * max(x[2], 0.0) * dv * dv
            Q[2, 2] += self.config.drift_time_value * rate * rate * dt
        f = self.filter
        f.Q = Q
        if self.config.kind == "ekf":
            f.predict(u=(float(current), dt))
        else:
            f.predict(dt=dt, current=float(current))
        f.P = _symmetrise(f.P)
        self.t += dt
        self.last_nis, self.last_gated = None, False

    def update(self, z: ArrayLike, R: ArrayLike | None = None) -> float:
        """Update with one measurement ``z = (ω1, ω2)`` [rad/s]; return its NIS.

        If the NIS exceeds the gate the update is undone (outlier rejected).
        """
        z = np.asarray(z, dtype=float)
        if z.shape != (2,):
            raise ValueError(f"z must be (omega_motor, omega_wheel) of shape (2,), got {z.shape}")
        f = self.filter
        x_prior, P_prior = self.x, self.P
        R = self.R if R is None else np.asarray(R, dtype=float)
        if self.config.kind == "ekf":
            f.update(z.reshape(2, 1), HJacobian=lambda _x: _H, Hx=lambda x: _H @ x, R=R)
            y = np.asarray(f.y, dtype=float).reshape(2)
        else:
            f.update(z, R=R)
            y = np.asarray(f.y, dtype=float)
        nis = float(y @ np.asarray(f.SI) @ y)
        gated = self.gate is not None and nis > self.gate
        if gated:
            self._set(x_prior, P_prior)
            self.n_gated += 1
        else:
            f.P = _symmetrise(f.P)
        self.last_nis, self.last_gated = nis, gated
        return nis

    def step(self, z: ArrayLike, current: float, dt: float | None = None) -> Estimate:
        """Predict over one sample with ``current`` [A], update with ``z`` = (ω1, ω2) [rad/s]."""
        self.predict(current, dt)
        self.update(z)
        return self.estimate()

"""State estimation of the contact: filterpy EKF and UKF for α, D and D̄.

The filters are filterpy's :class:`~filterpy.kalman.ExtendedKalmanFilter` and
:class:`~filterpy.kalman.UnscentedKalmanFilter` (sigma points:
:class:`~filterpy.kalman.MerweScaledSigmaPoints`); the transition and its Jacobian come
from :mod:`fdlab.estimation.process` (the model's eqs. 4, 5, 14 discretised), the
measurement is the two encoder speeds ``z = (ω1, ω2)`` (:mod:`fdlab.estimation.sensors`).

Two formulations (:data:`fdlab.estimation.FORMULATIONS`):

* ``"known"`` wear law: ``x = (ω1, ω2, D)``, ``D̄̂ = D̂/Dmax`` (eq. 22).
* ``"unknown"`` wear law: ``x = (ω1, ω2, α)``, α a random walk whose increment over ``dt``
  has standard deviation ``√(q_third·dt)`` (√dt scaling, so the answer does not depend on
  the sample rate); ``D̂ = (α(0) − α̂)/m`` and ``D̄̂ = (α(0) − α̂)/α(0)`` (eqs. 25–26) with the
  estimator's nominal ``b = α(0)`` and ``m``.

:class:`DriveEstimator` drives either filter through one small adapter interface
(predict over an interval, update with one reading); the adapters plug the model into
filterpy's own hooks: ``predict_x`` (EKF) and ``compute_process_sigmas``,
``cross_variance`` and the sigma-point object (UKF, all sigma points propagated in one
call of :class:`fdlab.estimation.SampleStep`). ``FilterConfig(plain=True)`` selects
filterpy's stock methods with the numpy :func:`fdlab.estimation.transition` per sigma
point instead: the same estimates to round-off, the reference the fast path is tested
against.

Robustness: P is symmetrised after every predict and update; a measurement whose
normalised innovation squared (NIS) exceeds the χ²₂ quantile ``gate_probability`` is
rejected (the prediction is kept). A bad prior (wrong shape, non-finite, non-symmetric or
not positive definite covariance) raises :class:`ValueError`.

Examples
--------
>>> import numpy as np
>>> from fdlab.estimation import DriveEstimator, FilterConfig
>>> est = DriveEstimator(FilterConfig("ukf"), prior_dbar=0.0, prior_sigma_dbar=0.3)
>>> e = est.step(np.array([0.9, 0.01]), 20.0)     # z = (ω1, ω2) [rad/s], current [A]
>>> round(e.alpha, 3), e.dbar_sigma < 0.3
(10.247, True)

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.stats import chi2

from .._choices import FILTERS, Filter, Formulation
from ..params import PAPER, DriveParams, LinearWear, alpha_from_dbar, dbar_from_alpha
from . import process
from ._adapters import _EKF, _UKF, _Adapter, _Transition
from .sensors import DEFAULT_SENSORS, EncoderSpec

__all__ = [
    "FILTERS",
    "FilterConfig",
    "Estimate",
    "DriveEstimator",
    "make_prior",
    "check_covariance",
    "read_contact",
]

Array = NDArray[np.float64]

DRIFT_GAIN = 0.002
"""Default ``FilterConfig.drift_gain`` of the unknown law [–]."""


@dataclass(frozen=True)
class FilterConfig:
    """Which filter, which formulation, and its tuning.

    Parameters
    ----------
    kind : {"ekf", "ukf"}
        filterpy's extended or unscented Kalman filter.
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
        is ``drift_gain``'s).
    gate_probability : float or None
        NIS gate [–]: reject a measurement whose NIS exceeds
        ``chi2.ppf(gate_probability, 2)``; ``None`` disables gating. Default 0.9999
        (threshold 18.4).
    merwe : (alpha, beta, kappa)
        :class:`~filterpy.kalman.MerweScaledSigmaPoints` parameters (UKF only).
    drift_gain : float or None
        Unknown law only: let the α random walk's density follow the estimated wear rate,
        ``q_α = q_third + drift_gain·α̂·|α̇̂|`` with ``|α̇̂| = m·c·α̂·Δv̂²`` (eqs. 9, 14, 15
        with the nominal m; ``Δv̂ = r1·ω̂1 − r2·ω̂2``) [–]: α moves only while the contact
        dissipates power, fast in a sharp stage and hardly at all in the smooth stage. The
        filter's model of α is a random walk while the true α falls steadily; the density
        sets the balance between the lag this leaves and the variance the filter reports.
        ``∝ |α̇̂|²`` (a fixed memory) left the start-up's ANEES below its band early and
        above it late; ``∝ |α̇̂|`` fitted one α only. 0 disables it (a plain random walk).
        ``None``: :data:`DRIFT_GAIN` for the unknown law (chosen on the start-up, seed 0;
        judged on a fresh seed and on :data:`fdlab.estimation.STARTUP_WORN` in the tests),
        0 for the known law.
    plain : bool
        Use filterpy's stock ``predict``/``update`` with the numpy
        :func:`fdlab.estimation.transition` per sigma point (the unoptimised reference
        path; same estimates to round-off, several times slower).
    """

    kind: Filter = "ukf"
    formulation: Formulation = "unknown"
    q_motor: float = 1e-2
    q_wheel: float = 1e-4
    q_third: float | None = None
    gate_probability: float | None = 0.9999
    merwe: tuple[float, float, float] = (0.1, 2.0, 0.0)
    drift_gain: float | None = None
    plain: bool = False

    def __post_init__(self) -> None:
        if self.kind not in FILTERS:
            raise ValueError(f"kind must be one of {FILTERS}, got {self.kind!r}")
        process.check_formulation(self.formulation)
        for name in ("q_motor", "q_wheel"):
            v = float(getattr(self, name))
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be finite and in [0, inf), got {v!r}")
        if self.q_third is not None and not (math.isfinite(self.q_third) and self.q_third >= 0):
            raise ValueError(f"q_third must be finite and in [0, inf), got {self.q_third!r}")
        if self.drift_gain is not None and not (
            math.isfinite(self.drift_gain) and self.drift_gain >= 0
        ):
            raise ValueError(f"drift_gain must be finite and >= 0, got {self.drift_gain!r}")
        g = self.gate_probability
        if g is not None and not (0.0 < g < 1.0):
            raise ValueError(f"gate_probability must be in (0, 1) or None, got {g!r}")

    @property
    def q_third_value(self) -> float:
        """The third state's random-walk density in use (``q_third`` or its default)."""
        if self.q_third is not None:
            return float(self.q_third)
        return 1e-6 if self.formulation == "known" else 1e-4

    @property
    def drift_gain_value(self) -> float:
        """The drift gain in use [–] (``drift_gain`` or its default)."""
        if self.drift_gain is not None:
            return float(self.drift_gain)
        return DRIFT_GAIN if self.formulation == "unknown" else 0.0

    def Q(self, dt: float) -> Array:
        """Process-noise covariance over ``dt`` [s]: ``diag(q)·dt`` (std ∝ √dt).

        Parameters
        ----------
        dt : float
            Interval [s].

        Returns
        -------
        ndarray, shape (3, 3)
            The covariance, before the state-dependent drift of ``drift_gain``.
        """
        return np.diag([self.q_motor, self.q_wheel, self.q_third_value]) * dt

    def to_dict(self) -> dict[str, object]:
        """Return the configuration, defaults resolved, for JSON."""
        d = asdict(self)
        d["merwe"] = list(self.merwe)
        d["q_third"] = self.q_third_value
        d["drift_gain"] = self.drift_gain_value
        return d


@dataclass(frozen=True)
class Estimate:
    """Filter output at one instant.

    Attributes
    ----------
    t : float
        Time [s].
    x : ndarray (3,)
        State estimate [rad/s, rad/s, – (D) or N·s/m (α)] (see
        :data:`fdlab.estimation.process.STATE_NAMES`).
    P : ndarray (3, 3)
        Its covariance [products of the state's units].
    alpha, alpha_sigma : float
        α̂ [N·s/m] and its standard deviation.
    dbar, dbar_sigma : float
        D̄̂ [–] (eq. 22 or 26) and its standard deviation.
    nis : float or None
        NIS of the last measurement [–] (None after a prediction only).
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

    def to_dict(self) -> dict[str, object]:
        """Return the estimate with lists for the arrays (``t_s`` in seconds)."""
        return {
            "t_s": self.t,
            "x": self.x.tolist(),
            "P": self.P.tolist(),
            "alpha": self.alpha,
            "alpha_sigma": self.alpha_sigma,
            "dbar": self.dbar,
            "dbar_sigma": self.dbar_sigma,
            "nis": self.nis,
            "gated": self.gated,
        }


def read_contact(
    third: ArrayLike, sigma_third: ArrayLike, formulation: Formulation, *, params: DriveParams
) -> tuple[Any, Any, Any, Any]:
    """α̂, σ(α̂), D̄̂, σ(D̄̂) from the filter's third state and its standard deviation.

    Known law: ``α = α(D)`` (eq. 15, unclipped), ``D̄ = D/Dmax`` (eq. 22); unknown law:
    ``D̄ = (α(0) − α)/α(0)`` (eq. 26, :func:`fdlab.params.dbar_from_alpha`). Standard
    deviations to first order.

    Parameters
    ----------
    third : array_like
        D [–] or α [N·s/m].
    sigma_third : array_like
        Its standard deviation [the unit of the third state: – for D, N·s/m for α].
    formulation : {"known", "unknown"}
        Meaning of the third state.
    params : DriveParams
        The estimator's model (wear law, or nominal α(0) for the unknown law).

    Returns
    -------
    alpha, alpha_sigma, dbar, dbar_sigma : float or ndarray
        Shaped like ``third``.
    """
    x3 = np.asarray(third, dtype=float)
    s3 = np.asarray(sigma_third, dtype=float)
    if formulation == "known":
        wear = params.wear
        alpha = np.asarray(wear.alpha(x3), dtype=float)
        alpha_sigma = np.abs(np.asarray(wear.dalpha_dD(x3), dtype=float)) * s3
        dbar, dbar_sigma = params.dbar(x3), s3 / params.d_max
    else:
        alpha, alpha_sigma = x3, s3
        dbar, dbar_sigma = dbar_from_alpha(x3, params.alpha0), s3 / params.alpha0
    if x3.ndim == 0:
        return float(alpha), float(alpha_sigma), float(dbar), float(dbar_sigma)
    return alpha, alpha_sigma, np.asarray(dbar), np.asarray(dbar_sigma)


def check_covariance(P: ArrayLike, n: int = 3, name: str = "P0") -> Array:
    """Return ``P`` as an (n, n) float array if symmetric positive definite, else ValueError.

    Parameters
    ----------
    P : array_like
        Candidate covariance [products of the units of the vector it describes].
    n : int
        Required size.
    name : str
        Name used in the error message.

    Returns
    -------
    ndarray, shape (n, n)
        ``P`` as floats.
    """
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
    dbar: float,
    sigma_dbar: float,
    *,
    formulation: Formulation = "unknown",
    omega: tuple[float, float] = (0.0, 0.0),
    sigma_omega: tuple[float, float] = (0.01, 0.01),
    params: DriveParams = PAPER,
) -> tuple[Array, Array]:
    """Prior mean and covariance for a drive believed at normalised deterioration ``dbar``.

    For the unknown law the third state is ``α = α(0)·(1 − D̄)`` (eq. 26 inverted,
    :func:`fdlab.params.alpha_from_dbar`) with standard deviation ``α(0)·sigma_dbar``; for
    the known law ``D = D̄·Dmax`` (eq. 22).

    Parameters
    ----------
    dbar : float
        Believed D̄ [–].
    sigma_dbar : float
        Its standard deviation [–]; > 0.
    formulation : {"known", "unknown"}
        Meaning of the third state.
    omega : (float, float)
        Believed speeds (ω1, ω2) [rad/s] (default at rest).
    sigma_omega : (float, float)
        Their standard deviations [rad/s].
    params : DriveParams
        The estimator's model.

    Returns
    -------
    x0 : ndarray, shape (3,)
        Prior mean.
    P0 : ndarray, shape (3, 3)
        Prior covariance (diagonal).
    """
    process.check_formulation(formulation)
    if not (math.isfinite(sigma_dbar) and sigma_dbar > 0):
        raise ValueError(f"sigma_dbar must be finite and > 0, got {sigma_dbar!r}")
    if formulation == "known":
        third, s3 = dbar * params.d_max, sigma_dbar * params.d_max
    else:
        third, s3 = float(alpha_from_dbar(dbar, params.alpha0)), sigma_dbar * params.alpha0
    x0 = np.array([omega[0], omega[1], third], dtype=float)
    P0 = np.diag([sigma_omega[0] ** 2, sigma_omega[1] ** 2, s3**2])
    return x0, P0


class DriveEstimator:
    """A filterpy EKF or UKF tracking ``(ω1, ω2, D)`` or ``(ω1, ω2, α)`` from encoder speeds.

    Parameters
    ----------
    config : FilterConfig
        Filter, formulation and tuning.
    x0, P0 : array_like, optional
        Prior mean (3,) [rad/s, rad/s, – (D) or N·s/m (α)] and covariance (3, 3) [their
        products]. Default: :func:`make_prior` with ``prior_dbar`` and
        ``prior_sigma_dbar``, at rest.
    params : DriveParams
        The estimator's model (for the unknown law only its drive fields and its nominal
        ``b``, ``m`` are used, to convert α̂ into D̂ and D̄̂ with eqs. 25–26).
    prior_dbar, prior_sigma_dbar : float
        Believed D̄ and its standard deviation [–] when x0/P0 are not given (default:
        new, σ = 0.3).
    sensors : EncoderSpec
        Sample interval and measurement noise R (default 1 kHz, 0.5 and 0.05 rad/s).
    R : array_like (2, 2), optional
        Override the measurement-noise covariance [(rad/s)²].
    t0 : float
        Time of the prior [s].

    Attributes
    ----------
    filter : filterpy.kalman.ExtendedKalmanFilter or UnscentedKalmanFilter
        The filterpy object (its ``x``, ``P``, ``F`` (EKF), ``Q``, ``R``, ``y``, ``SI``).
    n_gated : int
        Measurements rejected by the NIS gate so far.
    """

    def __init__(
        self,
        config: FilterConfig = FilterConfig(),
        x0: ArrayLike | None = None,
        P0: ArrayLike | None = None,
        *,
        params: DriveParams = PAPER,
        prior_dbar: float = 0.0,
        prior_sigma_dbar: float = 0.3,
        sensors: EncoderSpec = DEFAULT_SENSORS,
        R: ArrayLike | None = None,
        t0: float = 0.0,
    ) -> None:
        if not isinstance(config, FilterConfig):
            raise ValueError(f"config must be a FilterConfig, got {type(config).__name__}")
        self.params = params
        self.config = config
        self.sensors = sensors
        form = config.formulation
        mx, mP = make_prior(prior_dbar, prior_sigma_dbar, formulation=form, params=params)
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
        self._q = (config.q_motor, config.q_wheel, config.q_third_value)
        self._q_diag = np.diag(self._q)
        self._Q_cache: tuple[float, float, Array] = (math.nan, math.nan, self._q_diag)
        # the drift of α (unknown law): q_α += drift_gain·α̂·m·c·α̂·Δv̂² (eqs. 9, 14, 15)
        drift = config.drift_gain_value if form == "unknown" else 0.0
        wear = params.wear
        slope = wear.m if isinstance(wear, LinearWear) else -float(wear.dalpha_dD(0.0))
        self._drift = (drift, slope * params.c, params.r1, params.r2)
        transition = _Transition(params, form, config.plain)
        self._adapter: _Adapter
        if config.kind == "ekf":
            self._adapter = _EKF(transition, x0, P0, self.R)
        else:
            self._adapter = _UKF(transition, x0, P0, self.R, config.merwe, config.plain)

    # --- state access -------------------------------------------------------------
    @property
    def filter(self) -> Any:
        """The filterpy filter object."""
        return self._adapter.filter

    @property
    def x(self) -> Array:
        """State estimate (3,) (a copy)."""
        return np.array(self._adapter.state()[0], dtype=float)

    @property
    def P(self) -> Array:
        """Its covariance (3, 3) (a copy)."""
        return np.array(self._adapter.state()[1], dtype=float)

    def _state_view(self) -> tuple[Array, Array]:
        """Return the filter's own x (3,) and P (3, 3), not copies (read before the next step)."""
        return self._adapter.state()

    def estimate(self) -> Estimate:
        """Return the current estimate with α̂, D̄̂ and their standard deviations.

        Returns
        -------
        Estimate
            At time :attr:`t`.
        """
        x, P = self.x, self.P
        s3 = math.sqrt(max(P[2, 2], 0.0))
        alpha, alpha_sigma, dbar, dbar_sigma = read_contact(
            x[2], s3, self.config.formulation, params=self.params
        )
        return Estimate(
            self.t, x, P, alpha, alpha_sigma, dbar, dbar_sigma, self.last_nis, self.last_gated
        )

    # --- filtering ----------------------------------------------------------------
    def predict(
        self, current: float, dt: float | None = None, q_third: float | None = None
    ) -> None:
        """Propagate over ``dt`` [s] (default one sample) with the current held [A].

        Long intervals (> 20 ms) use the implicit integrator of
        :func:`fdlab.estimation.propagate`, so coasting through a smooth stage is cheap.

        Parameters
        ----------
        current : float
            Motor current held over the interval [A].
        dt : float, optional
            Interval [s]; default one sample of the sensors.
        q_third : float, optional
            The third state's random-walk density for this prediction [1/s for D,
            (N·s/m)²/s for α] (overrides the configuration's).
        """
        dt = self.dt if dt is None else float(dt)
        q3 = self._q[2]
        if q_third is not None:
            q3 = float(q_third)
        drift, mc, r1, r2 = self._drift
        if drift > 0.0:
            w1, w2, a = self._adapter.state()[0].tolist()
            dv = r1 * w1 - r2 * w2
            a = max(a, 0.0)
            q3 += drift * a * (mc * a * dv * dv)
        dt_c, q3_c, Q = self._Q_cache
        if dt != dt_c or q3 != q3_c:  # the filters read Q, never write it: reuse it
            Q = self._q_diag * dt
            Q[2, 2] = q3 * dt
            self._Q_cache = (dt, q3, Q)
        self._adapter.predict(float(current), dt, Q)
        self.t += dt
        self.last_nis, self.last_gated = None, False

    def update(self, z: ArrayLike, R: ArrayLike | None = None) -> float:
        """Update with one measurement ``z = (ω1, ω2)`` [rad/s]; return its NIS.

        If the NIS exceeds the gate the update is undone (outlier rejected).

        Parameters
        ----------
        z : array_like, shape (2,)
            Measured speeds [rad/s].
        R : array_like (2, 2), optional
            Measurement-noise covariance of this reading [(rad/s)²] (default :attr:`R`).

        Returns
        -------
        float
            The NIS ``yᵀ S⁻¹ y`` of the innovation y.
        """
        z = np.asarray(z, dtype=float)
        if z.shape != (2,):
            raise ValueError(f"z must be (omega_motor, omega_wheel) of shape (2,), got {z.shape}")
        ad = self._adapter
        nis = ad.update(z, self.R if R is None else np.asarray(R, dtype=float))
        gated = self.gate is not None and nis > self.gate
        if gated:
            ad.undo()
            self.n_gated += 1
        self.last_nis, self.last_gated = nis, gated
        return nis

    def step(self, z: ArrayLike, current: float, dt: float | None = None) -> Estimate:
        """Predict over one sample with ``current`` [A], update with ``z`` = (ω1, ω2) [rad/s].

        Parameters
        ----------
        z : array_like, shape (2,)
            Measured speeds at the end of the sample [rad/s].
        current : float
            Current held over the sample [A].
        dt : float, optional
            Sample interval [s] (default the sensors').

        Returns
        -------
        Estimate
            After the update.
        """
        self.predict(current, dt)
        self.update(z)
        return self.estimate()

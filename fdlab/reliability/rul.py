"""Remaining useful life (RUL) as a distribution, and learning the wear law on the way.

**Propagation.** From the filter's estimate at time t (α̂ or D̂ and its variance) the RUL
is a distribution: samples of the state (and of the wear law, when it is unknown) are
propagated through the two-time-scale reduced model of :mod:`fdlab.fleet.reduced` under
an assumed future usage (a :class:`fdlab.inputs.CycleSource`, e.g. :func:`fdlab.inputs.usage`:
a step, the Fig. 10 square or the stochastic square of Section 2.4) until D̄ = 0.99. Each
smooth stage uses the closed-form quasi-steady flow (:func:`fdlab.fleet.alpha_after`,
:func:`fdlab.fleet.smooth_time`), each stop + rest + restart the tabulated sharp-stage
increment (:meth:`fdlab.fleet.SharpStageTable.cycle_increment`). The wear slope m only scales time
in the quasi-steady flow (``dΦ/dt = m·c·K²``), so different m per sample are handled by
scaling durations. Point estimate: the median; interval: the 5–95 % quantiles.

**Unknown wear law.** With the α-state filter the unit's b and m are unknown.
:class:`WearLawEstimator` learns them jointly, the wear-rate-as-state pattern of ProgPy:
a filterpy :class:`~filterpy.kalman.KalmanFilter` with state ``(b, m)`` (a random walk,
prior = the population's internal distribution ``b ~ N(10, 1²)``, ``m ~ N(0.01, 0.001²)``)
and, after each start-up, the measurement ``α̂ = b − m·c·Êc`` (eq. 15 with D = c·Ec,
eq. 13), where Êc is the contact energy integrated along the filter's own estimates
(:func:`contact_energy`).

The prognostic metrics are in :mod:`fdlab.reliability.metrics`.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from filterpy.kalman import KalmanFilter
from numpy.typing import ArrayLike, NDArray

from ..fleet import reduced
from ..inputs import FIG10, CycleSource, DutyCycle, ExponentialSquare
from ..params import DRIVE_FIELDS, PAPER, DriveParams, LinearWear

__all__ = [
    "SHARP_STAGE_S",
    "RULPrediction",
    "predict_rul",
    "rul_samples",
    "settle_sharp_stage",
    "reduced_model_error",
    "contact_energy",
    "WearLawEstimator",
]

Array = NDArray[np.float64]

SHARP_STAGE_S = 20.0
"""Time after a switch-on [s] from which the reduced model takes over (at most half the on
time): by then the sharp stage's transient has died out (τ2 ≤ 16 s up to D̄ = 0.99) and the
quasi-steady flow holds. :func:`settle_sharp_stage` runs the full model up to it,
:func:`reduced_model_error` measures the reduced model's error from it."""


@dataclass(frozen=True)
class RULPrediction:
    """RUL distribution predicted at time ``t``.

    Attributes
    ----------
    t : float
        Prediction time [s].
    samples : ndarray
        RUL samples [s] (inf where no failure within the horizon).
    median, lo, hi : float
        Point estimate and the 5 % / 95 % quantiles [s].
    """

    t: float
    samples: Array = field(repr=False)
    median: float
    lo: float
    hi: float

    @classmethod
    def from_samples(cls, t: float, samples: ArrayLike) -> RULPrediction:
        """Median and 5–95 % quantiles of RUL ``samples`` [s] (inf: no failure) at ``t`` [s]."""
        s = np.asarray(samples, dtype=float)
        finite = s[np.isfinite(s)]
        if finite.size == 0:
            return cls(float(t), s, math.inf, math.inf, math.inf)
        q = (
            np.quantile(s, [0.5, 0.05, 0.95])
            if finite.size == s.size
            else np.quantile(np.where(np.isfinite(s), s, 1e30), [0.5, 0.05, 0.95])
        )
        q = np.where(q >= 1e30, np.inf, q)
        return cls(float(t), s, float(q[0]), float(q[1]), float(q[2]))

    def with_model_error(self, rel_sigma: float, rng: np.random.Generator) -> RULPrediction:
        """Return the prediction with the model's own error added to every sample.

        Each RUL sample is multiplied by ``1 + rel_sigma·z``, ``z ~ N(0, 1)`` (truncated
        at ±3): the reduced model's relative error on a remaining life, independent of
        the state and wear-law uncertainty the samples already carry.

        Parameters
        ----------
        rel_sigma : float
            Standard deviation of the model's relative error on the RUL [–], ≥ 0.
        rng : numpy.random.Generator
            Source of the ``z``.
        """
        if not (math.isfinite(rel_sigma) and rel_sigma >= 0):
            raise ValueError(f"rel_sigma must be finite and >= 0, got {rel_sigma!r}")
        z = np.clip(rng.standard_normal(self.samples.size), -3.0, 3.0)
        return RULPrediction.from_samples(self.t, self.samples * (1.0 + rel_sigma * z))

    def scaled(self, factor: float) -> RULPrediction:
        """Return the prediction with its spread about the median scaled by ``factor``.

        Every sample ``s`` becomes ``median + factor·(s − median)``, so the median stays
        and each quantile's distance to it scales by ``factor`` (the interval's asymmetry
        is kept). This is how a calibrated spread is applied
        (:data:`fdlab.reliability.SPREAD_SCALE`).

        Parameters
        ----------
        factor : float
            Scale of the spread [–], > 0.
        """
        if not (math.isfinite(factor) and factor > 0):
            raise ValueError(f"factor must be finite and > 0, got {factor!r}")
        if factor == 1.0 or not math.isfinite(self.median):
            return self
        s = np.where(
            np.isfinite(self.samples), self.median + factor * (self.samples - self.median), np.inf
        )
        return RULPrediction.from_samples(self.t, s)

    @property
    def as_hours(self) -> dict[str, float]:
        """Prediction time and RUL quantiles in hours (keys ending ``_h``)."""
        return {
            "t_h": self.t / 3600.0,
            "rul_h": self.median / 3600.0,
            "rul_lo_h": self.lo / 3600.0,
            "rul_hi_h": self.hi / 3600.0,
        }


def _linear_law(params: DriveParams) -> tuple[float, float]:
    """``(b, m)`` of the drive's wear law, which must be linear (eq. 15)."""
    if not isinstance(params.wear, LinearWear):
        raise ValueError(f"params.wear must be a LinearWear (eq. 15), got {params.wear!r}")
    return params.wear.b, params.wear.m


def rul_samples(
    alpha: ArrayLike,
    b: ArrayLike,
    m: ArrayLike,
    usage: CycleSource = FIG10,
    params: DriveParams = PAPER,
    on_remaining: float | None = None,
    rng: np.random.Generator | None = None,
    threshold: float = 0.99,
    horizon: float = 2e7,
) -> Array:
    """Time to failure [s] of units at contact coefficient ``alpha`` with wear laws (b, m).

    Parameters
    ----------
    alpha, b, m : array_like (n,)
        Current α [N·s/m] and the linear law's b [N·s/m] and m of each sample.
    usage : CycleSource
        Assumed future usage (:func:`fdlab.inputs.usage`; default :data:`~fdlab.inputs.FIG10`).
    params : DriveParams
        Drive fields (B1 … c) of the reduced model.
    on_remaining : float, optional
        Remaining on-time of the current cycle [s] (the prediction is made just after a
        start-up); default a full ``usage`` cycle starts now, sharp stage already passed.
    rng : numpy.random.Generator, optional
        For the stochastic usage.
    threshold : float
        Failure at D̄ = threshold [–], i.e. ``α = (1 − threshold)·b``.
    horizon : float
        Give up after this time [s] (inf returned).

    Returns
    -------
    ndarray (n,)
        Time to failure of each sample [s] (inf: not within ``horizon``).
    """
    a = np.array(alpha, dtype=float, ndmin=1)
    b = np.broadcast_to(np.asarray(b, dtype=float), a.shape)
    m = np.broadcast_to(np.asarray(m, dtype=float), a.shape)
    if np.any(m <= 0) or np.any(b <= 0):
        raise ValueError("b and m samples must be > 0")
    current = usage.amplitude
    b_ref, m_ref = _linear_law(PAPER)
    p_ref = params.with_values(m=m_ref, b=b_ref)
    scale = m / m_ref  # time runs m/m_ref faster for slope m
    a_fail = (1.0 - threshold) * b
    n = a.size
    t = np.zeros(n)
    ttf = np.full(n, np.inf)
    done = a <= a_fail
    ttf[done] = 0.0
    constant = math.isinf(usage.mean_period)  # one on phase that never ends
    table = None if constant else reduced.sharp_stage_table(params, current)
    memoryless = isinstance(usage, ExponentialSquare)  # exponential on-times
    block = 64
    th = tl = np.zeros((n, 0))
    k = 0
    first = True
    while not done.all():
        if k >= th.shape[1]:
            h, low = usage.cycles(k, k + block, rng, units=n)
            th, tl = np.hstack([th, h]), np.hstack([tl, low])
        live = ~done
        on = th[:, k].copy()
        if first and on_remaining is not None and not (constant or memoryless):
            on[:] = on_remaining
        first = False
        aa = a[live]
        t_fail = reduced.smooth_time(aa, a_fail[live], current, p_ref) / scale[live]
        hit = t_fail <= on[live]
        idx = np.nonzero(live)[0]
        ttf[idx[hit]] = t[idx[hit]] + t_fail[hit]
        done[idx[hit]] = True
        go = idx[~hit]
        if go.size:
            a[go] = reduced.alpha_after(a[go], on[go] * scale[go], current, p_ref)
            t[go] += on[go] + tl[go, k]
            assert table is not None  # a constant current always fails in its single on-stage
            inc = table.cycle_increment(a[go], np.maximum(tl[go, k], 1e-3))
            a[go] = a[go] - m[go] * inc
            fail_now = a[go] <= a_fail[go]
            ttf[go[fail_now]] = t[go[fail_now]]
            done[go[fail_now]] = True
            over = t[go] > horizon
            done[go[over]] = True
        k += 1
    return ttf


def settle_sharp_stage(
    duration: float,
    speeds: ArrayLike,
    alpha: ArrayLike,
    b: ArrayLike,
    m: ArrayLike,
    current: float,
    params: DriveParams = PAPER,
) -> Array:
    """α [N·s/m] after the rest of a sharp stage, run with the full model (eqs. 1–2, 14–15).

    A prediction made a few seconds after a switch-on (at the end of the filter's
    full-rate window) finds the sharp stage unfinished: the slip is still large and
    wears the contact for a while. The reduced model assumes the stage has passed, so
    without this step the predicted RUL is too long by the wear of the rest of the
    stage. Each sample starts from the estimated speeds and its own ``D = (b − α)/m``
    and is integrated at ``current`` for ``duration`` seconds (:func:`fdlab.fleet.full_lives`).

    Parameters
    ----------
    duration : float
        Time left until the reduced model takes over [s], ≥ 0.
    speeds : array_like (2,)
        Roller and wheel speeds at the start ``(ω1, ω2)`` [rad/s] (the filter's estimate;
        their uncertainty is neglected: it only shapes the short transient).
    alpha, b, m : array_like (n,)
        Samples of α and of the linear law's b [N·s/m] and m [–].
    current : float
        Motor current through the interval [A].
    params : DriveParams
        Drive fields (B1 … c) of the model.

    Returns
    -------
    ndarray (n,)
        α at the end of the interval [N·s/m].
    """
    from ..fleet import full_lives

    a = np.array(alpha, dtype=float, ndmin=1)
    b = np.broadcast_to(np.asarray(b, dtype=float), a.shape)
    m = np.broadcast_to(np.asarray(m, dtype=float), a.shape)
    if not (math.isfinite(duration) and duration >= 0):
        raise ValueError(f"duration must be finite and >= 0 [s], got {duration!r}")
    if duration == 0 or a.size == 0:
        return a
    w = np.asarray(speeds, dtype=float)
    state0 = np.column_stack([np.full(a.size, w[0]), np.full(a.size, w[1]), (b - a) / m])
    final: dict[str, Array] = {}
    full_lives(
        [params] * a.size,
        [DutyCycle(current, math.inf, 1.0)] * a.size,
        wear=(b, m),
        horizon=np.full(a.size, float(duration)),
        initial_state=state0,
        final_state=final,
        threshold=1.0 - 1e-9,
    )
    return np.asarray(b - m * final["deterioration"], dtype=float)


def predict_rul(
    t: float,
    alpha: ArrayLike,
    b: ArrayLike,
    m: ArrayLike,
    usage: CycleSource = FIG10,
    params: DriveParams = PAPER,
    on_remaining: float | None = None,
    rng: np.random.Generator | None = None,
    threshold: float = 0.99,
    *,
    speeds: ArrayLike | None = None,
    settle: float = 0.0,
) -> RULPrediction:
    """RUL distribution at time ``t`` from samples of (α, b, m) (see :func:`rul_samples`).

    With ``speeds`` and ``settle`` > 0 the rest of an unfinished sharp stage is run first
    with the full model (:func:`settle_sharp_stage`, at the usage's current) and the
    reduced model takes over from there.

    Parameters
    ----------
    t : float
        Prediction time [s].
    alpha, b, m : array_like (n,)
        Samples of the current α [N·s/m] and of the linear law's b [N·s/m] and m [–].
    usage : CycleSource
        Assumed future usage.
    params : DriveParams
        Drive fields (B1 … c) of the reduced model.
    on_remaining : float, optional
        Remaining on-time of the current cycle, counted from ``t`` [s].
    rng : numpy.random.Generator, optional
        For the stochastic usage.
    threshold : float
        Failure at D̄ = threshold [–].
    speeds : array_like (2,), optional
        Estimated ``(ω1, ω2)`` at ``t`` [rad/s].
    settle : float
        Time until the sharp stage is over, counted from ``t`` [s] (0: it is).

    Returns
    -------
    RULPrediction
        Median and 5–95 % interval of the samples.
    """
    if speeds is not None and settle > 0.0:
        if on_remaining is not None:
            settle = min(settle, on_remaining)
        alpha = settle_sharp_stage(settle, speeds, alpha, b, m, usage.amplitude, params)
        left = None if on_remaining is None else on_remaining - settle
        s = settle + rul_samples(alpha, b, m, usage, params, left, rng, threshold)
    else:
        s = rul_samples(alpha, b, m, usage, params, on_remaining, rng, threshold)
    return RULPrediction.from_samples(t, s)


def reduced_model_error(
    *,
    usage: CycleSource = FIG10,
    params: DriveParams = PAPER,
    threshold: float = 0.99,
    points: int = 12,
) -> float:
    """RMS relative error [–] of the reduced model's RUL against the full model's.

    Along one full-model life of the unit ``params`` under the duty cycle of ``usage`` (an
    :class:`~fdlab.inputs.ExponentialSquare`: the square of its mean durations), at
    ``points`` instants spread over the life, each just after a start-up (as the
    predictions are made), the remaining life of the full model (its failure time minus
    the instant) is compared with :func:`rul_samples` from the full model's α there. The
    result is the model's own error that :meth:`RULPrediction.with_model_error` adds to
    a prediction; computed once per drive and usage (cached).

    Parameters
    ----------
    usage : CycleSource
        Assumed usage (default :data:`~fdlab.inputs.FIG10`).
    params : DriveParams
        The drive, its linear wear law included.
    threshold : float
        Failure at D̄ = threshold [–].
    points : int
        Instants compared, ≥ 2.
    """
    if int(points) < 2:
        raise ValueError(f"points must be an int >= 2, got {points!r}")
    high = getattr(usage, "t_high", getattr(usage, "mean_high", None))
    low = getattr(usage, "t_low", getattr(usage, "mean_low", None))
    if high is None or low is None:
        raise ValueError(f"usage must be a DutyCycle or an ExponentialSquare, got {usage!r}")
    key = tuple(getattr(params, k) for k in DRIVE_FIELDS) + _linear_law(params)
    return _model_error(
        key, float(usage.amplitude), float(high), float(low), float(threshold), int(points)
    )


@lru_cache(maxsize=16)
def _model_error(
    key: tuple[float, ...], amplitude: float, high: float, low: float, threshold: float, n: int
) -> float:
    from ..fleet import full_lives

    b, m = key[-2:]
    p = PAPER.with_values(**dict(zip(DRIVE_FIELDS, key[:-2], strict=True)), b=b, m=m)
    duty = DutyCycle(amplitude, high, low)
    life = float(full_lives([p], [duty], threshold=threshold)[0][0])
    if not math.isfinite(life):
        raise ValueError("the unit does not fail within the horizon: no model error to measure")
    constant = math.isinf(high)
    settle = 0.0 if constant else min(SHARP_STAGE_S, 0.5 * high)
    if constant:
        at = life * np.linspace(0.05, 0.95, n)
    else:
        period = high + low
        cycles = np.unique(np.linspace(0, max(int(life // period) - 1, 0), n).astype(int))
        at = cycles * period + settle
        at = at[at < life]
    state: dict[str, Array] = {}
    full_lives([p] * at.size, [duty] * at.size, threshold=threshold, horizon=at, final_state=state)
    alpha = b - m * state["deterioration"]
    red = rul_samples(
        alpha, b, m, duty, p, None if constant else high - settle, threshold=threshold
    )
    err = red / (life - at) - 1.0
    return float(np.sqrt(np.mean(err * err)))


def contact_energy(
    t: ArrayLike,
    x: ArrayLike,
    alpha: ArrayLike,
    current: ArrayLike,
    params: DriveParams = PAPER,
    coast: float = 0.02,
) -> Array:
    """Contact energy Êc(t) [J] (eq. 12) integrated along a filter's estimates.

    On a sample interval (≤ ``coast`` seconds) ``Pc = α̂·Δv̂²`` with ``Δv̂ = r1·ω̂1 − r2·ω̂2``
    from the filter's speeds. Over a longer (coasting) interval the model is run from the
    filter's state at its start: eq. 14 integrated with the law ``α = α̂ − m·D`` (``m``:
    the nominal slope of ``params``; it only bends α within the interval) by
    :func:`fdlab.estimation.propagate`. This matters after a switch-off: the wheel runs
    down for tens of seconds with the roller stopped, dissipating its kinetic energy in
    the contact (≈ 2 J per 10 s rest that a 0.5 s full-rate window does not see), and in
    the smooth stage, where the estimated speeds are too noisy to square (0.1 rad/s on
    ω̂1 is 3 mm/s of slip against 7 mm/s of true slip).

    Parameters
    ----------
    t : array_like (n,)
        Instants of the estimates [s].
    x : array_like (n, 3)
        The filter's states; the speeds ``(ω̂1, ω̂2)`` [rad/s] are the first two columns.
    alpha : array_like (n,)
        α̂ [N·s/m].
    current : array_like (n,)
        Current on the interval ending at ``t[k]`` [A].
    params : DriveParams
        The drive (its nominal slope m bends α within a coast).
    coast : float
        Intervals longer than this are integrated with the model [s].

    Returns
    -------
    ndarray (n,)
        Êc at every instant [J], 0 at ``t[0]``.
    """
    from ..estimation import process as discrete

    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    a = np.maximum(np.asarray(alpha, dtype=float), 1e-9)
    cur = np.asarray(current, dtype=float)
    dt = np.diff(t)
    dv = params.r1 * x[:-1, 0] - params.r2 * x[:-1, 1]
    inc = a[:-1] * dv * dv * dt
    for i in np.nonzero(dt > coast)[0]:
        p_i = params.with_values(b=float(a[i]))
        x1, _ = discrete.propagate(
            np.array([x[i, 0], x[i, 1], 0.0]), float(cur[i + 1]), float(dt[i]), "known", params=p_i
        )
        inc[i] = max(float(x1[2]), 0.0) / params.c
    return np.r_[0.0, np.cumsum(inc)]


class WearLawEstimator:
    """Joint estimate of the linear wear law ``α = b − m·c·Ec`` from (Êc, α̂) pairs.

    A filterpy :class:`~filterpy.kalman.KalmanFilter` on ``x = (b, m)`` with ``F = I``,
    optional random-walk noise ``Q``, and one scalar measurement per start-up:
    ``z = α̂`` with ``H = [1, −c·Êc]`` and ``R = σ²(α̂) + (m̂·c·σ(Êc))²``.

    Parameters
    ----------
    prior_mean : (b [N·s/m], m [–])
        Default: the population means of the internal randomness (10, 0.01).
    prior_std : (σ_b, σ_m)
        Default: the population standard deviations (1, 0.001).
    c : float
        Deterioration per joule (eq. 13) [1/J].
    energy_rel_sigma : float
        Relative uncertainty of Êc (from the α̂ and speed errors it is integrated from) [–].
    q : (float, float)
        Random-walk variances of (b, m) per update [(N·s/m)², –].
    """

    def __init__(
        self,
        prior_mean: tuple[float, float] = (10.0, 0.01),
        prior_std: tuple[float, float] = (1.0, 0.001),
        c: float = 1.0,
        energy_rel_sigma: float = 0.01,
        q: tuple[float, float] = (0.0, 0.0),
    ) -> None:
        if min(prior_std) <= 0:
            raise ValueError(f"prior_std must be > 0, got {prior_std!r}")
        kf = KalmanFilter(dim_x=2, dim_z=1)
        kf.x = np.array([[prior_mean[0]], [prior_mean[1]]], dtype=float)
        kf.P = np.diag(np.square(np.asarray(prior_std, dtype=float)))
        kf.F = np.eye(2)
        kf.Q = np.diag(np.asarray(q, dtype=float))
        self.kf = kf
        self.c = float(c)
        self.energy_rel_sigma = float(energy_rel_sigma)

    def update(self, energy: float, alpha_hat: float, alpha_sigma: float) -> None:
        """Add one start-up's measurement.

        Parameters
        ----------
        energy : float
            Contact energy Êc at the start-up [J].
        alpha_hat : float
            The filter's α̂ there [N·s/m].
        alpha_sigma : float
            Its standard deviation [N·s/m].
        """
        kf = self.kf
        kf.predict()
        m_hat = float(kf.x[1, 0])
        H = np.array([[1.0, -self.c * energy]])
        R = alpha_sigma**2 + (m_hat * self.c * self.energy_rel_sigma * energy) ** 2
        kf.update(np.array([[alpha_hat]]), R=np.array([[R]]), H=H)
        kf.P = 0.5 * (kf.P + kf.P.T)

    @property
    def mean(self) -> Array:
        """``(b̂, m̂)``."""
        return self.kf.x[:, 0].copy()

    @property
    def cov(self) -> Array:
        """Covariance of ``(b̂, m̂)``."""
        return self.kf.P.copy()

    def sample(self, n: int, rng: np.random.Generator) -> tuple[Array, Array]:
        """Draw samples of (b, m) from the posterior, truncated to positive values.

        Parameters
        ----------
        n : int
            Number of samples.
        rng : numpy.random.Generator
            Source of the samples.

        Returns
        -------
        b, m : ndarray (n,)
            Samples of b [N·s/m] and m [–].
        """
        s = rng.multivariate_normal(self.mean, self.cov, size=n)
        s[:, 0] = np.maximum(s[:, 0], 1e-3)
        s[:, 1] = np.maximum(s[:, 1], 1e-6)
        return s[:, 0], s[:, 1]

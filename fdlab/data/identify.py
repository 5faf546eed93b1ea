"""Identification of the wear law from a drive log: what the speeds can tell, with uncertainty.

**What is identifiable.** The speeds obey eqs. 4 and 5, in which the contact enters only
through α. With the linear law (eq. 15) and eq. 13,

    α(t) = b − m·D(t),   D(t) = c·Ec(t)   ⇒   α(t) = b − (m·c)·Ec(t),

where the contact energy ``Ec = ∫α·Δv² dt`` (eq. 12) is itself fixed by α and the
speeds. So the speeds depend on (b, m, c) only through ``b`` and the product ``m·c``:
the drives ``(b, k·m, c/k)`` produce identical speeds for every k > 0, with D and
``Dmax = b/m`` scaled by 1/k. Identifiable are b, m·c, α(t), ``D̄ = D/Dmax =
(b − α)/b`` (eq. 22, eq. 26) and everything that follows from α(t), the RUL included;
not identifiable from speeds are m, c, D and Dmax separately (they need a wear
measurement, e.g. a profile of the worn surface).

**How (the contact-energy regression).**

1. *α̂ after every start-up.* After each switch-on the slip is large and both speeds
   respond to α. The filterpy EKF or UKF of :class:`fdlab.estimation.DriveEstimator`
   with the unknown-law state ``(ω1, ω2, α)`` runs over each start-up window of the log
   from a fresh, wide prior, so each window gives an independent ``α̂_k ± σ_k`` at the
   window's end. The encoder noise R is measured from the log
   (:func:`fdlab.data.segments.noise_sigma`); a missing speed column is a measurement of
   infinite variance.
2. *Model α along the logged current.* For candidate (b, m·c) the full model is
   integrated along the log's own on/off current (the exact frozen-α exponential
   integrator :func:`fdlab.fleet.full_lives`, vectorised over candidates), giving
   ``α(t_k; b, m·c) = b·(1 − D̄(t_k))``: the contact energy of every sharp and smooth
   stage the unit went through, at the slip the model predicts for that α.
3. *Fit.* :func:`scipy.optimize.least_squares` minimises ``Σ ((α̂_k − α(t_k))/σ_k)²``.

**Uncertainty (Laplace).** The covariance of (b, m·c) is the inverse Gauss-Newton
Hessian ``(JᵀJ)⁻¹`` of the whitened residuals at the optimum, scaled by the reduced χ²
when that exceeds 1 (so an over-confident σ_k cannot make the interval too narrow).
α now and D̄ now carry it by the delta method. A test checks the coverage of the 90 %
intervals over seeded replicate logs.

The log must begin with the unit new (D = 0): that is what makes b = α(0) identifiable.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import least_squares

from .._cycles import GivenCycles
from ..estimation.filters import FILTERS, DriveEstimator, FilterConfig
from ..fleet.lives import full_lives
from ..inputs import Schedule
from ..params import PAPER, DriveParams, check_positive
from . import segments
from .schema import DriveLog, fail

__all__ = [
    "IDENTIFIABILITY",
    "AlphaTrack",
    "WearLawFit",
    "alpha_track",
    "model_alpha",
    "fit_log",
]

Array = NDArray[np.float64]

IDENTIFIABILITY = (
    "The speeds depend on the wear law only through b and the product m*c "
    "(alpha = b - (m*c)*Ec, eqs. 12, 13, 15): (b, k*m, c/k) give identical speeds for any "
    "k > 0, so m and c separately (and D, Dmax = b/m) are not identifiable from speeds; "
    "alpha, Dbar = (b - alpha)/b and the RUL are."
)
"""One-paragraph statement of what the speeds can identify (printed by ``fdlab fit``)."""

_UNOBSERVED = 1e12
"""Variance [(rad/s)²] given to a speed the log does not hold: no information."""
MIN_WINDOW = 0.3
"""Shortest start-up window the filter uses [s]."""


@dataclass(frozen=True, eq=False)
class AlphaTrack:
    """The filter's α̂ at the end of every start-up window of a log.

    Attributes
    ----------
    t : ndarray (k,)
        End of each window [s].
    alpha, sigma : ndarray (k,)
        α̂ [N·s/m] and its standard deviation from the filter.
    t_switch : ndarray (k,)
        The switch-on instant of each window [s].
    rows : int
        Rows the filter processed.
    noise : (float, float)
        Encoder noise used for R, ``(σ(ω1), σ(ω2))`` [rad/s] (NaN if absent).
    gated : int
        Measurements the filter's NIS gate rejected (outliers).
    """

    t: Array
    alpha: Array
    sigma: Array
    t_switch: Array
    rows: int
    noise: tuple[float, float]
    gated: int


def _nominal_mc(p: DriveParams) -> float:
    """Slope m·c of ``p``'s wear law at D = 0 [N·s/m per J] (exactly m·c for eq. 15)."""
    return -float(p.wear.dalpha_dD(0.0)) * p.c


def _tau_wheel(alpha: float, p: DriveParams) -> float:
    """Wheel time constant ``J2/(r2²·α + B2)`` [s] (the slow mode of a start-up)."""
    return p.J2 / (p.r2**2 * max(alpha, 1e-3) + p.B2)


def _measurements(
    t: Array, z: Array, idx: NDArray[np.intp], raw_s: float, block: int
) -> tuple[Array, Array, Array]:
    """Window rows → (times, mean speeds, row counts): raw first, then blocks of rows.

    After ``raw_s`` seconds the motion is smooth on the scale of a few rows, so ``block``
    consecutive rows are averaged into one measurement at their mean time (noise
    covariance R/count; exact for speeds linear in time across the block).
    """
    t_w, z_w = t[idx], z[idx]
    n_raw = int(np.searchsorted(t_w, t_w[0] + raw_s, side="right"))
    groups = np.r_[np.arange(n_raw), n_raw + (np.arange(idx.size - n_raw) // block)]
    edges = np.flatnonzero(np.r_[True, np.diff(groups) > 0, True])
    counts = np.diff(edges).astype(float)
    tm = np.add.reduceat(t_w, edges[:-1]) / counts
    zm = np.add.reduceat(z_w, edges[:-1], axis=0) / counts[:, None]
    return tm, zm, counts


def alpha_track(
    log: DriveLog,
    *,
    params: DriveParams = PAPER,
    mc: float | None = None,
    kind: str = "ekf",
    max_window: float = 2.0,
    prior_rel_sigma: float = 0.5,
    every: int = 1,
    raw_s: float = 0.1,
    block: int = 10,
) -> AlphaTrack:
    """Estimate α̂ at the end of each start-up window of ``log`` (step 1 above).

    Within a window the filter runs with the known-law state ``(ω1, ω2, D)`` of a local
    linear law ``α = α_prior − (m·c)·D`` (``c = 1``, D in joules since the switch), so α
    drifts as the contact actually wears it (eqs. 13–15) instead of lagging behind as a
    random walk would; ``mc`` is the slope it assumes (a guess: :func:`fit_log`
    iterates). The prior on D is wide (α ± ``prior_rel_sigma``·α_prior), so each window
    gives an independent α̂.

    Parameters
    ----------
    log : DriveLog
        A log from new under an on/off current, with a burst of rows after every
        switch-on.
    params : DriveParams
        Drive fields (Table 3) of the filter's model.
    mc : float, optional
        Slope m·c of the local law [N·s/m per J]; default ``params``' m·c.
    kind : {"ekf", "ukf"}
        The filter.
    max_window : float
        Longest window [s]; the window is ``3·τ2(α_prior)`` (τ2 the wheel's time
        constant at the prior α) clipped to ``[MIN_WINDOW, max_window]``.
    prior_rel_sigma : float
        Prior standard deviation of α relative to its mean [–] (the previous window's α̂,
        ``params.alpha0`` for the first).
    every : int
        Use every ``every``-th switch-on only (a quick first pass).
    raw_s : float
        Rows of the first ``raw_s`` seconds [s] of a window are used one by one.
    block : int
        Later rows are averaged in blocks of ``block`` rows.

    Returns
    -------
    AlphaTrack
        α̂ and its standard deviation at the end of every window used.
    """
    if kind not in FILTERS:
        raise ValueError(f"filter must be one of {FILTERS}, got {kind!r}")
    max_window = check_positive("max_window", max_window)
    mc = _nominal_mc(params) if mc is None else check_positive("mc", mc)
    ph = segments.phases(log)
    sig = segments.noise_sigma(log)
    R = np.diag([s * s if math.isfinite(s) else _UNOBSERVED for s in sig])
    z_all = log.speeds()
    have = np.isfinite(z_all[0])
    z_all = np.where(have, z_all, 0.0)
    t = log.t
    cfg = FilterConfig(kind, "known")
    alpha_prior = params.alpha0
    ts, al, sd, tsw = [], [], [], []
    rows = gated = 0
    for j, k0 in enumerate(ph.starts):
        w = min(max(3.0 * _tau_wheel(alpha_prior, params), MIN_WINDOW), max_window)
        win = segments.startup_windows(log, _single(ph, k0), w)
        if not win or j % every:
            continue
        idx = win[0]
        tm, zm, counts = _measurements(t, z_all, idx, raw_s, block)
        local = params.with_values(b=alpha_prior, m=mc, c=1.0)
        s0 = np.where(have, np.array(sig), 1e3)
        x0 = np.array([zm[0, 0], zm[0, 1], 0.0])
        P0 = np.diag([s0[0] ** 2, s0[1] ** 2, (prior_rel_sigma * alpha_prior / mc) ** 2])
        est = DriveEstimator(cfg, x0, P0, params=local, R=R, t0=float(tm[0]))
        current = float(log.current[k0])
        for i in range(1, tm.size):
            est.predict(current, float(tm[i] - tm[i - 1]))
            z = np.where(have, zm[i], est.x[:2])
            est.update(z, R / counts[i])
        e = est.estimate()
        rows += idx.size
        gated += est.n_gated
        ts.append(float(tm[-1]))
        al.append(e.alpha)
        sd.append(e.alpha_sigma)
        tsw.append(float(t[idx[0]]))
        alpha_prior = max(e.alpha, 0.05 * params.alpha0)
    if len(ts) < 3:
        raise fail(
            f"only {len(ts)} start-up windows with >= 10 high-rate rows; identification "
            "needs at least 3 (log a burst after every switch-on)"
        )
    return AlphaTrack(np.array(ts), np.array(al), np.array(sd), np.array(tsw), rows, sig, gated)


def _single(ph: segments.Phases, k0: int) -> segments.Phases:
    """``ph`` restricted to the one switch-on at row ``k0``."""
    return segments.Phases(
        ph.amplitude, ph.on, np.array([k0]), ph.stops, ph.t_high, ph.t_low, ph.first_off
    )


@dataclass(frozen=True)
class _LoggedCycles(GivenCycles):
    """The log's on/off durations as a :class:`fdlab.inputs.CycleSource`.

    For :func:`fdlab.fleet.full_lives`; the on phase after the last logged one never ends.
    """

    amplitude: float
    t_high: tuple[float, ...]
    t_low: tuple[float, ...]

    @property
    def mean_period(self) -> float:
        """``inf`` [s]: the last on phase never ends."""
        return math.inf

    def durations(self, k0: int, k1: int) -> tuple[Array, Array]:
        """On and off durations ``(th, tl)`` [s] of cycles ``k0 .. k1-1`` (as logged)."""
        th = np.full(k1 - k0, math.inf)
        tl = np.ones(k1 - k0)
        n = len(self.t_high)
        lo, hi = min(k0, n), min(k1, n)
        th[: hi - lo] = self.t_high[lo:hi]
        tl[: hi - lo] = self.t_low[lo:hi]
        return th, np.maximum(tl, 1e-9)


def model_alpha(
    log_phases: segments.Phases,
    t0: float,
    times: ArrayLike,
    b: ArrayLike,
    mc: ArrayLike,
    params: DriveParams = PAPER,
    eps: float = 1e-2,
) -> Array:
    """α [N·s/m] of units ``(b, m·c)`` (vectorised) at ``times`` along the logged current.

    The unit starts new and at rest at ``t0`` (the log's first row) and follows the
    log's on/off phases (the exact frozen-α integrator, eqs. 4, 5, 12–15).

    Parameters
    ----------
    log_phases : fdlab.data.segments.Phases
        The log's on/off phases (:func:`fdlab.data.segments.phases`).
    t0 : float
        Time of the log's first row [s].
    times : array_like (T,)
        Instants [s], ≥ ``t0``.
    b : array_like (U,)
        α(0) of each unit [N·s/m], > 0.
    mc : array_like (U,)
        m·c of each unit [N·s/m per J], > 0.
    params : DriveParams
        The drive fields (Table 3).
    eps : float
        Step control of the integration: relative change of α per step [–].

    Returns
    -------
    ndarray (U, T)
        α [N·s/m] of every unit at every instant.
    """
    b = np.atleast_1d(np.asarray(b, dtype=float))
    mc = np.atleast_1d(np.asarray(mc, dtype=float))
    if np.any(b <= 0) or np.any(mc <= 0):
        raise ValueError("b and m*c must be > 0")
    ph = log_phases
    # full_lives reads every usage as a CycleSource (fdlab.inputs.as_cycle_source returns
    # one as is); its annotation names only the schedules it also accepts
    src = cast(Schedule, _LoggedCycles(ph.amplitude, tuple(ph.t_high), tuple(ph.t_low)))
    units = [
        params.with_values(b=float(bi), m=float(mi), c=1.0) for bi, mi in zip(b, mc, strict=True)
    ]
    rel = np.asarray(times, dtype=float) - t0
    n = b.size
    _, dbar = full_lives(
        units,
        [src] * n,
        threshold=0.99,
        horizon=float(rel.max()) + 1e-6,
        grid=rel,
        eps=eps,
        first_off=np.full(n, ph.first_off),
    )
    return b[:, None] * (1.0 - np.nan_to_num(dbar, nan=1.0))


@dataclass(frozen=True, eq=False)
class WearLawFit:
    """The identified wear law of a logged unit.

    Attributes
    ----------
    b, b_sigma : float
        α(0) [N·s/m] and its standard deviation.
    mc, mc_sigma : float
        The product m·c (α lost per joule of contact energy) [N·s/m per J] and its
        standard deviation.
    cov : ndarray (2, 2)
        Covariance of (b, m·c) [(N·s/m)², N·s/m · N·s/m per J, (N·s/m per J)²].
    alpha_now, alpha_now_sigma : float
        α at the log's last row [N·s/m].
    dbar_now, dbar_now_sigma : float
        D̄ = (b − α)/b at the log's last row (eq. 26) [–].
    t_end : float
        Time of the last row [s].
    track : AlphaTrack
        The filter's α̂ per start-up window.
    alpha_fit : ndarray (k,)
        The fitted law's α at the track's instants [N·s/m].
    chi2 : float
        Sum of squared whitened residuals [–].
    dof : int
        Its degrees of freedom (start-ups − 2, at least 1).
    amplitude : float
        The log's on current [A].
    params : DriveParams
        The drive fields the fit used.
    grad_now : ndarray (2,)
        ∂α_now/∂(b, m·c) [–, N·s/m per (N·s/m per J)], for the delta method.
    method : str
        How the uncertainty was obtained.
    filter_kind : str
        The filter of step 1, ``"ekf"`` or ``"ukf"``.
    wall_s : float
        Time the fit took [s].
    """

    b: float
    b_sigma: float
    mc: float
    mc_sigma: float
    cov: Array = field(repr=False)
    alpha_now: float
    alpha_now_sigma: float
    dbar_now: float
    dbar_now_sigma: float
    t_end: float
    track: AlphaTrack = field(repr=False)
    alpha_fit: Array = field(repr=False)
    chi2: float
    dof: int
    amplitude: float
    params: DriveParams = field(repr=False)
    grad_now: Array = field(repr=False)
    method: str = "laplace"
    filter_kind: str = "ekf"
    wall_s: float = 0.0

    @property
    def correlation(self) -> float:
        """Correlation of b and m·c."""
        return float(self.cov[0, 1] / math.sqrt(self.cov[0, 0] * self.cov[1, 1]))

    def to_dict(self) -> dict[str, object]:
        """Return the fit as JSON-ready values (what ``fdlab fit --json`` prints)."""
        tr = self.track
        return {
            "b": self.b,
            "b_sigma": self.b_sigma,
            "mc": self.mc,
            "mc_sigma": self.mc_sigma,
            "b_mc_correlation": self.correlation,
            "dbar_now": self.dbar_now,
            "dbar_now_sigma": self.dbar_now_sigma,
            "alpha_now": self.alpha_now,
            "alpha_now_sigma": self.alpha_now_sigma,
            "t_end_h": self.t_end / 3600.0,
            "uncertainty_method": (
                "Laplace: inverse Gauss-Newton Hessian of the whitened residuals at the "
                "optimum, scaled by max(1, reduced chi2); delta method for alpha and Dbar now"
            ),
            "chi2": self.chi2,
            "dof": self.dof,
            "identifiable": ["b", "mc", "alpha", "dbar", "rul"],
            "not_identifiable": ["m", "c", "D", "d_max"],
            "identifiability": IDENTIFIABILITY,
            "filter": self.filter_kind,
            "startup_windows": int(tr.t.size),
            "filter_rows": tr.rows,
            "gated": tr.gated,
            "noise_sigma_motor": tr.noise[0],
            "noise_sigma_wheel": tr.noise[1],
            "on_current_A": self.amplitude,
            "wall_s": self.wall_s,
        }


def _fit_track(
    tr: AlphaTrack,
    ph: segments.Phases,
    t0: float,
    t_end: float,
    params: DriveParams,
    guess: tuple[float, float],
    eps: float,
) -> tuple[Array, Array, Array, Array, float]:
    """Weighted least squares of the track against the model: θ, cov, α_fit, ∂α_now/∂θ, χ²."""
    times = np.append(tr.t, t_end)
    sig = np.maximum(tr.sigma, 1e-6)
    rel_step = 1e-4
    cache: dict[tuple[float, float], tuple[Array, Array]] = {}

    def evaluate(theta: Array) -> tuple[Array, Array]:
        key = (float(theta[0]), float(theta[1]))
        if key not in cache:
            b, mc = key
            db, dm = rel_step * b, rel_step * mc
            a = model_alpha(ph, t0, times, [b, b + db, b], [mc, mc, mc + dm], params, eps)
            cache.clear()
            cache[key] = (a[0], np.column_stack([(a[1] - a[0]) / db, (a[2] - a[0]) / dm]))
        return cache[key]

    def residuals(theta: Array) -> Array:
        return (tr.alpha - evaluate(theta)[0][:-1]) / sig

    def jacobian(theta: Array) -> Array:
        return -evaluate(theta)[1][:-1] / sig[:, None]

    x0 = np.asarray(guess, dtype=float)
    sol = least_squares(
        residuals,
        x0,
        jac=jacobian,
        bounds=([1e-6, 1e-9], [np.inf, np.inf]),
        x_scale=x0,
        method="trf",
        xtol=1e-8,
        ftol=1e-10,
    )
    a_fit, jac = evaluate(sol.x)
    J = -jac[:-1] / sig[:, None]
    chi2 = float(np.sum(sol.fun**2))
    dof = max(int(tr.t.size) - 2, 1)
    cov = np.linalg.inv(J.T @ J) * max(1.0, chi2 / dof)
    return sol.x, cov, a_fit, jac[-1], chi2


def fit_log(
    log: DriveLog,
    *,
    params: DriveParams = PAPER,
    kind: str = "ekf",
    max_window: float = 2.0,
    max_windows: int = 40,
    eps: float = 1e-2,
    progress: bool = False,
) -> WearLawFit:
    """Identify b and m·c of the logged unit, and α and D̄ now (module docstring).

    Two passes: a quick one over at most 5 start-ups with ``params``' law as the filter's
    local slope, then all (at most ``max_windows``, evenly spread) start-ups with the
    slope that pass found, so the filter's α drift matches the unit's.

    Parameters
    ----------
    log : DriveLog
        A log from new (D = 0 at its first row) under an on/off current.
    params : DriveParams
        The drive fields (Table 3); its wear law is only the starting guess.
    kind : {"ekf", "ukf"}
        The filter of step 1.
    max_window : float
        Longest start-up window [s].
    max_windows : int
        Most start-up windows filtered in the final pass (evenly spread over the log).
    eps : float
        Step control of the model integration (relative change of α per step) [–].
    progress : bool
        Show a tqdm bar on stderr.

    Returns
    -------
    WearLawFit
        b, m·c, α and D̄ now, with their uncertainty.
    """
    wall0 = time.perf_counter()
    ph = segments.phases(log)
    t0, t_end = float(log.t[0]), float(log.t[-1])
    n_on = int(ph.starts.size)
    mc_used = _nominal_mc(params)
    guess: tuple[float, float] | None = None
    bar = _progress(progress, 2)
    for every in (max(1, math.ceil(n_on / 5)), max(1, math.ceil(n_on / max_windows))):
        tr = alpha_track(
            log, params=params, mc=mc_used, kind=kind, max_window=max_window, every=every
        )
        alive = tr.alpha > 0.02 * tr.alpha[0]  # beyond D̄ ≈ 0.98 the unit has failed
        tr = _subset(tr, alive)
        start = (float(tr.alpha[0]), mc_used) if guess is None else guess
        theta, cov, a_fit, g_alpha, chi2 = _fit_track(tr, ph, t0, t_end, params, start, eps)
        guess = (float(theta[0]), float(theta[1]))
        mc_used = guess[1]  # the second pass's filter drifts with the first pass's slope
        bar.update(1)
    bar.close()
    b, mc = float(theta[0]), float(theta[1])
    alpha_now = float(a_fit[-1])
    var_alpha = float(g_alpha @ cov @ g_alpha)
    g_dbar = np.array([alpha_now / b**2, 0.0]) - g_alpha / b
    var_dbar = float(g_dbar @ cov @ g_dbar)
    return WearLawFit(
        b=b,
        b_sigma=math.sqrt(cov[0, 0]),
        mc=mc,
        mc_sigma=math.sqrt(cov[1, 1]),
        cov=cov,
        alpha_now=alpha_now,
        alpha_now_sigma=math.sqrt(max(var_alpha, 0.0)),
        dbar_now=1.0 - alpha_now / b,
        dbar_now_sigma=math.sqrt(max(var_dbar, 0.0)),
        t_end=t_end,
        track=tr,
        alpha_fit=a_fit[:-1],
        chi2=chi2,
        dof=max(int(tr.t.size) - 2, 1),
        amplitude=ph.amplitude,
        params=params,
        grad_now=g_alpha,
        filter_kind=kind,
        wall_s=time.perf_counter() - wall0,
    )


def _subset(tr: AlphaTrack, keep: NDArray[np.bool_]) -> AlphaTrack:
    if keep.sum() < 3:
        raise ValueError("fewer than 3 start-ups before failure: nothing to fit")
    return AlphaTrack(
        tr.t[keep], tr.alpha[keep], tr.sigma[keep], tr.t_switch[keep], tr.rows, tr.noise, tr.gated
    )


class _NoBar:
    def update(self, n: int) -> None:
        pass

    def close(self) -> None:
        pass


def _progress(show: bool, total: int):
    if not show:
        return _NoBar()
    from tqdm import tqdm

    return tqdm(total=total, desc="fit passes", unit="pass", leave=False)

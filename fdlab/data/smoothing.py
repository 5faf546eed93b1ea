"""Offline smoothing of a whole log: filter forward, RTS smoother backward, α/D̄ with bands.

The unknown-law filter (state ``(ω1, ω2, α)``, α a random walk; see
:mod:`fdlab.estimation`) runs over a *measurement plan* of the log, then a
Rauch–Tung–Striebel smoother runs back over it:

* **EKF**: the forward pass is :class:`fdlab.estimation.DriveEstimator` (NIS-gated); the
  backward pass is filterpy's :func:`filterpy.kalman.rts_smoother` on the filter's
  Jacobians. That smoother is written for linear transitions ``x⁺ = F·x``; the EKF's
  transition is affine about each estimate, ``x⁺ ≈ F·x + d`` with ``d = f(x̂) − F·x̂``,
  so the state is extended by a constant 1 (homogeneous coordinates,
  ``F̃ = [[F, d], [0, 1]]``, the constant given unit process noise so filterpy's inverse
  exists; it decouples exactly and stays 1), which makes the extended RTS smoother
  exactly filterpy's linear one.
* **UKF**: filterpy's :meth:`~filterpy.kalman.UnscentedKalmanFilter.batch_filter` forward
  and :meth:`~filterpy.kalman.UnscentedKalmanFilter.rts_smoother` backward. The motor
  current of each interval travels with its time step (a float carrying ``.current``),
  since filterpy passes only ``dt`` to the transition.

**Measurement plan** (the information about α is in the sharp stages; see
:mod:`fdlab.estimation.life`): after every switch the high-rate burst is used row by row for
``raw_s`` seconds, then in blocks of ``block`` rows (mean, covariance R/count); after the
burst a few single rows at growing delays while the mechanics settle; in the smooth stage
one block mean per ``coarse_s`` seconds (exact while the speeds are quasi-steady). Before
filtering, readings more than :data:`OUTLIER_SIGMAS` noise standard deviations from the
median of their 7 neighbours are dropped (spikes).

D̄ follows from α by eq. 26 with ``b = α(0)``: the smoothed α at the first row unless a
fitted b is given.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from filterpy.kalman import MerweScaledSigmaPoints, UnscentedKalmanFilter, rts_smoother
from numpy.typing import NDArray
from scipy.ndimage import median_filter

from .._choices import Filter
from ..estimation import process
from ..estimation.filters import FILTERS, DriveEstimator, FilterConfig
from ..params import PAPER, DriveParams
from . import segments
from .schema import DriveLog

__all__ = [
    "OUTLIER_SIGMAS",
    "MeasurementPlan",
    "plan_measurements",
    "SmoothedHistory",
    "smooth_log",
]

Array = NDArray[np.float64]
OUTLIER_SIGMAS = 8.0
"""A reading this many noise standard deviations from its neighbours' median is a spike."""
Z90 = 1.6448536269514722
"""Half-width of a two-sided 90 % normal band in standard deviations."""
_UNOBSERVED = 1e12
_SETTLE = (1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0)


@dataclass(frozen=True, eq=False)
class MeasurementPlan:
    """What the filter sees: one measurement per group of rows.

    Attributes
    ----------
    t : (k,) mean time of each group [s]
    z : (k, 2) mean speeds [rad/s] (0 in a column the log lacks)
    count : (k, 2) rows averaged per column (0: no reading, i.e. no information)
    current : (k,) current held over the interval ending at ``t`` [A]
    rows : int
        Rows of the log used.
    """

    t: Array
    z: Array
    count: Array
    current: Array
    rows: int


def _spikes(log: DriveLog, sigma: tuple[float, float]) -> NDArray[np.bool_]:
    z = log.speeds()
    bad = np.zeros(z.shape, dtype=bool)
    for j in range(2):
        if not math.isfinite(sigma[j]):
            bad[:, j] = True
            continue
        med = median_filter(z[:, j], size=7, mode="nearest")
        bad[:, j] = np.abs(z[:, j] - med) > OUTLIER_SIGMAS * sigma[j]
    return bad


def plan_measurements(
    log: DriveLog,
    *,
    raw_s: float = 0.1,
    block: int = 10,
    burst_s: float = 2.0,
    coarse_s: float = 1000.0,
) -> MeasurementPlan:
    """Group the rows of ``log`` into the measurements the filter uses (module docstring).

    Parameters
    ----------
    log : DriveLog
        The log.
    raw_s : float
        After a switch, rows of the first ``raw_s`` seconds are used one by one [s].
    block : int
        Later rows of the burst are averaged in blocks of ``block`` rows.
    burst_s : float
        Length of the high-rate burst after a switch [s].
    coarse_s : float
        In the smooth stage, one block mean per ``coarse_s`` seconds [s].

    Returns
    -------
    MeasurementPlan
        The measurements: times, mean speeds, row counts, currents.
    """
    t = log.t
    n = t.size
    cur = log.current
    jump = np.abs(np.diff(cur)) > 0.1 * max(float(cur.max()), 1e-9)
    starts = np.r_[0, np.flatnonzero(jump) + 1]
    ends = np.r_[starts[1:], n]
    group = np.full(n, -1, dtype=np.int64)
    gid = 0
    dt = np.diff(t, append=np.inf)
    for a, b in zip(starts, ends, strict=True):
        ta = t[a]
        k = a
        while k < b and (t[k] - ta) < burst_s and (k == a or dt[k - 1] < segments.HIGH_RATE_DT):
            k += 1
        burst = np.arange(a, k)
        raw = burst[t[burst] - ta <= raw_s]
        group[raw] = gid + np.arange(raw.size)
        gid += raw.size
        rest = burst[raw.size :]
        if rest.size:
            group[rest] = gid + np.arange(rest.size) // block
            gid = int(group[rest].max()) + 1
        settle_end = (t[k - 1] if k > a else ta) + _SETTLE[-1]
        after = np.arange(k, b)
        if after.size == 0:
            continue
        t0 = t[after[0]]
        for s in _SETTLE:
            j = int(np.searchsorted(t, t0 + s - 1.0))
            if a <= j < b and j >= k and group[j] < 0 and t[j] < settle_end:
                group[j] = gid
                gid += 1
        smooth = after[(t[after] >= settle_end) & (group[after] < 0)]
        if smooth.size:
            bins = np.floor((t[smooth] - settle_end) / coarse_s).astype(np.int64)
            _, inv = np.unique(bins, return_inverse=True)
            group[smooth] = gid + inv
            gid = int(group[smooth].max()) + 1
    used = np.flatnonzero(group >= 0)
    g = group[used]
    order = np.argsort(g, kind="stable")
    used, g = used[order], g[order]
    edges = np.flatnonzero(np.r_[True, np.diff(g) > 0, True])
    sig = segments.noise_sigma(log)
    ok = ~_spikes(log, sig)[used]
    z = np.nan_to_num(log.speeds()[used]) * ok
    cnt_rows = np.diff(edges).astype(float)
    tm = np.add.reduceat(t[used], edges[:-1]) / cnt_rows
    count = np.add.reduceat(ok.astype(float), edges[:-1], axis=0)
    zsum = np.add.reduceat(z, edges[:-1], axis=0)
    zm = np.where(count > 0, zsum / np.maximum(count, 1.0), 0.0)
    order = np.argsort(tm)
    tm, zm, count = tm[order], zm[order], count[order]
    before = np.maximum(np.searchsorted(t, tm, side="left") - 1, 0)
    current = cur[before]
    current[0] = cur[0]
    return MeasurementPlan(tm, zm, count, current, int(used.size))


@dataclass(frozen=True, eq=False)
class SmoothedHistory:
    """α and D̄ over a whole log, filtered and smoothed, with 90 % bands.

    Attributes
    ----------
    t : ndarray (k,)
        Instants of the measurements [s].
    alpha, alpha_sigma : ndarray (k,)
        Smoothed α̂ and its standard deviation [N·s/m].
    alpha_filtered, alpha_filtered_sigma : ndarray (k,)
        The forward filter's α̂ and standard deviation [N·s/m].
    b : float
        α(0) used for D̄ (eq. 26) [N·s/m].
    filter_kind : str
        ``"ekf"`` or ``"ukf"``.
    rows, updates : int
        Rows of the log used, and filter updates.
    gated : int
        Measurements the filter's NIS gate rejected (EKF).
    wall_s : float
        Time the smoothing took [s].
    speeds : ndarray (k, 2)
        Smoothed motor and wheel speeds at ``t`` [rad/s].
    """

    t: Array
    alpha: Array
    alpha_sigma: Array
    alpha_filtered: Array
    alpha_filtered_sigma: Array
    b: float
    filter_kind: str
    rows: int
    updates: int
    gated: int
    wall_s: float
    speeds: Array = field(repr=False)

    @property
    def dbar(self) -> Array:
        """Smoothed D̄ = (b − α̂)/b (eq. 26)."""
        return (self.b - self.alpha) / self.b

    @property
    def dbar_sigma(self) -> Array:
        """Standard deviation of D̄ [–] (of α̂, scaled by the law's b)."""
        return self.alpha_sigma / self.b

    def table(self) -> dict[str, Array]:
        """Columns of the CSV history (90 % bands: ±1.645 σ)."""
        w = Z90 * self.alpha_sigma
        return {
            "t_s": self.t,
            "alpha": self.alpha,
            "alpha_sigma": self.alpha_sigma,
            "alpha_lo": self.alpha - w,
            "alpha_hi": self.alpha + w,
            "dbar": self.dbar,
            "dbar_lo": self.dbar - w / self.b,
            "dbar_hi": self.dbar + w / self.b,
            "alpha_filtered": self.alpha_filtered,
            "alpha_filtered_sigma": self.alpha_filtered_sigma,
        }

    def write_csv(self, path: str | Path) -> Path:
        """Write :meth:`table` as CSV.

        Parameters
        ----------
        path : str or pathlib.Path
            The file to write.

        Returns
        -------
        pathlib.Path
            The file written.
        """
        p = Path(path)
        cols = self.table()
        with open(p, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(",".join(cols) + "\n")
            np.savetxt(fh, np.column_stack(list(cols.values())), delimiter=",", fmt="%.10g")
        return p

    def to_dict(self) -> dict[str, object]:
        """Return the history's summary as JSON-ready values."""
        return {
            "filter": self.filter_kind,
            "smoother": "filterpy rts_smoother"
            if self.filter_kind == "ekf"
            else "filterpy UKF batch_filter + rts_smoother",
            "b": self.b,
            "alpha_now": float(self.alpha[-1]),
            "alpha_now_sigma": float(self.alpha_sigma[-1]),
            "dbar_now": float(self.dbar[-1]),
            "dbar_now_sigma": float(self.dbar_sigma[-1]),
            "t_end_h": float(self.t[-1] / 3600.0),
            "rows_used": self.rows,
            "updates": self.updates,
            "gated": self.gated,
            "band": "90 % (±1.645 sigma)",
            "wall_s": self.wall_s,
        }


Q_BURST = 0.05
"""α random-walk density at the sample rate [(N·s/m)²/s]: lets α̂ follow the drop of a
start-up (0.1–0.5 N·s/m in a fraction of a second for m·c = 0.01–0.05) without a law."""


def _config(kind: Filter) -> FilterConfig:
    # a plain random walk for α (no nominal-law drift: the law is what the history shows)
    return FilterConfig(kind, "unknown", q_third=Q_BURST, drift_gain=0.0)


Q_COAST = 1e-6
"""α random-walk density over coasting intervals (> 20 ms) [(N·s/m)²/s]."""


def _Q(cfg: FilterConfig, dt: float) -> Array:
    Q = cfg.Q(dt)
    if dt > 10 * process.RK4_MAX_STEP:
        Q[2, 2] = Q_COAST * dt
    return Q


def _R(R: Array, count: Array) -> Array:
    var = np.where(count > 0, np.diag(R) / np.maximum(count, 1.0), _UNOBSERVED)
    return np.diag(var)


def _prior(plan: MeasurementPlan, params: DriveParams, sig: tuple[float, float]):
    s = [v if math.isfinite(v) else 1e3 for v in sig]
    x0 = np.array([plan.z[0, 0], plan.z[0, 1], params.alpha0])
    P0 = np.diag([s[0] ** 2 + 1.0, s[1] ** 2 + 1.0, (0.5 * params.alpha0) ** 2])
    return x0, P0


def _ekf(plan, params, R, x0, P0, bar):
    cfg = _config("ekf")
    est = DriveEstimator(cfg, x0, P0, params=params, R=R, t0=float(plan.t[0]))
    est.update(np.where(plan.count[0] > 0, plan.z[0], x0[:2]), _R(R, plan.count[0]))
    k = plan.t.size
    xs, Ps = np.empty((k, 3)), np.empty((k, 3, 3))
    Fs, Qs, ds = np.empty((k, 3, 3)), np.empty((k, 3, 3)), np.empty((k, 3))
    xs[0], Ps[0] = est.x, est.P
    for i in range(1, k):
        dt = float(plan.t[i] - plan.t[i - 1])
        est.predict(float(plan.current[i]), dt, q_third=Q_COAST if dt > 0.02 else None)
        F = np.asarray(est.filter.F, dtype=float)
        Fs[i - 1], Qs[i - 1] = F, np.asarray(est.filter.Q, dtype=float)
        ds[i - 1] = est.x - F @ xs[i - 1]
        z = np.where(plan.count[i] > 0, plan.z[i], est.x[:2])
        est.update(z, _R(R, plan.count[i]))
        xs[i], Ps[i] = est.x, est.P
        bar.update(1)
    Fs[-1], Qs[-1], ds[-1] = np.eye(3), np.zeros((3, 3)), 0.0
    # homogeneous coordinates: the affine step x⁺ = F·x + d is linear in (x, 1)
    Xa = np.c_[xs, np.ones(k)]
    Pa = np.zeros((k, 4, 4))
    Pa[:, :3, :3] = Ps
    Fa = np.zeros((k, 4, 4))
    Fa[:, :3, :3], Fa[:, :3, 3], Fa[:, 3, 3] = Fs, ds, 1.0
    Qa = np.zeros((k, 4, 4))
    Qa[:, :3, :3], Qa[:, 3, 3] = Qs, 1.0
    xsm, Psm, _, _ = rts_smoother(Xa, Pa, Fa, Qa)
    return xs, Ps, xsm[:, :3], Psm[:, :3, :3], est.n_gated


class _Interval(float):
    """A time step [s] that carries the motor current held over it [A]."""

    current: float

    def __new__(cls, dt: float, current: float) -> _Interval:
        obj = super().__new__(cls, dt)
        obj.current = float(current)
        return obj


class _BatchUKF(UnscentedKalmanFilter):
    """filterpy UKF: vectorised sigma-point propagation, Q from each step's length.

    ``Q`` is a property of the length of the step last propagated: filterpy's
    ``rts_smoother`` applies ``self.Q`` at every step (its ``Qs`` argument is not used),
    so a per-step Q has to come from the step itself.
    """

    cfg: FilterConfig
    P: Array  # the state covariance (an attribute of filterpy's untyped filter)
    _dt_last: float = 1e-3

    @property
    def Q(self) -> Array:
        return _Q(self.cfg, self._dt_last)

    @Q.setter
    def Q(self, value: Array) -> None:
        pass

    def compute_process_sigmas(self, dt, fx=None, **fx_args):
        sigmas = self.points_fn.sigma_points(self.x, self.P)
        self.sigmas_f = (fx or self.fx)(sigmas, dt, **fx_args)

    def predict(self, dt=None, UT=None, fx=None, **fx_args):
        super().predict(dt=dt, UT=UT, fx=fx, **fx_args)
        self.P = 0.5 * (self.P + self.P.T)


def _ukf(plan, params, R, x0, P0, bar):
    cfg = _config("ukf")
    a, beta, kappa = cfg.merwe

    def fx(x: Array, dt: _Interval) -> Array:
        f._dt_last = float(dt)
        return process.propagate(x, dt.current, float(dt), "unknown", params=params)[0]

    f = _BatchUKF(
        dim_x=3,
        dim_z=2,
        dt=1e-3,
        hx=lambda x: x[:2],
        fx=fx,
        points=MerweScaledSigmaPoints(3, alpha=a, beta=beta, kappa=kappa),
    )
    f.cfg = cfg
    f.x, f.P, f.R = x0.copy(), P0.copy(), R.copy()
    f.update(np.where(plan.count[0] > 0, plan.z[0], x0[:2]), _R(R, plan.count[0]))
    x_first, P_first = f.x.copy(), f.P.copy()
    dts = [_Interval(plan.t[i] - plan.t[i - 1], plan.current[i]) for i in range(1, plan.t.size)]
    zs = [np.where(plan.count[i] > 0, plan.z[i], 0.0) for i in range(1, plan.t.size)]
    Rs = [_R(R, plan.count[i]) for i in range(1, plan.t.size)]
    xs, Ps = f.batch_filter(zs, Rs=Rs, dts=dts)
    bar.update(len(zs))
    xs = np.vstack([x_first, xs])
    Ps = np.concatenate([P_first[None], Ps])
    # filterpy's smoother propagates step k → k+1 with dts[k] (and Q of that step, above)
    step = [*dts, _Interval(1e-3, 0.0)]
    xsm, Psm, _ = f.rts_smoother(xs, Ps, dts=step)
    return xs, Ps, xsm, Psm, 0


def smooth_log(
    log: DriveLog,
    *,
    params: DriveParams = PAPER,
    kind: str = "ekf",
    b: float | None = None,
    coarse_s: float = 1000.0,
    progress: bool = False,
) -> SmoothedHistory:
    """Filter and smooth the whole log into an α/D̄ history with bands (module docstring).

    Parameters
    ----------
    log : DriveLog
    params : DriveParams
        The drive fields of the filter's model (its b is only the prior mean of α).
    kind : {"ekf", "ukf"}
    b : float, optional
        α(0) for D̄ (eq. 26) [N·s/m], e.g. from :func:`fdlab.data.identify.fit_log`; default the
        smoothed α at the first row (the log starts new).
    coarse_s : float
        Smooth-stage block length [s].
    progress : bool
        Show a tqdm bar on stderr.
    """
    if kind not in FILTERS:
        raise ValueError(f"filter must be one of {FILTERS}, got {kind!r}")
    wall0 = time.perf_counter()
    plan = plan_measurements(log, coarse_s=coarse_s)
    sig = segments.noise_sigma(log)
    R = np.diag([s * s if math.isfinite(s) else 1.0 for s in sig])
    x0, P0 = _prior(plan, params, sig)
    bar = _bar(progress, plan.t.size - 1, kind)
    run = _ekf if kind == "ekf" else _ukf
    xs, Ps, xsm, Psm, gated = run(plan, params, R, x0, P0, bar)
    bar.close()
    s_f = np.sqrt(np.maximum(Ps[:, 2, 2], 0.0))
    s_s = np.sqrt(np.maximum(Psm[:, 2, 2], 0.0))
    b_ref = float(xsm[0, 2]) if b is None else float(b)
    if not (math.isfinite(b_ref) and b_ref > 0):
        raise ValueError(f"b must be finite and > 0, got {b_ref!r}")
    return SmoothedHistory(
        plan.t,
        xsm[:, 2],
        s_s,
        xs[:, 2],
        s_f,
        b_ref,
        kind,
        plan.rows,
        int(plan.t.size),
        int(gated),
        time.perf_counter() - wall0,
        xsm[:, :2],
    )


class _NoBar:
    def update(self, n: int) -> None:
        pass

    def close(self) -> None:
        pass


def _bar(show: bool, total: int, kind: str):
    if not show:
        return _NoBar()
    from tqdm import tqdm

    return tqdm(total=total, desc=f"{kind} filter", unit="update", leave=False)

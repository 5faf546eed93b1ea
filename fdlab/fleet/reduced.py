"""The two-time-scale (reduced) model: quasi-steady wear plus sharp-stage increments.

Why it works (singular perturbation). The mechanics (ω1, ω2) relax in τ ≈ 0.02–0.5 s at
α = 10 (the slow mode is ≈ 14 s only near failure, α ≈ 0.1), while α changes on a scale of
10⁶ s. Away from the switches the speeds sit on the slow manifold ``ω = ω*(α, I)``
(:func:`fdlab.model.steady_state`), so eq. 14 reduces to the scalar ODE

    dD/dt = c·α·Δv*(α, I)²,  Δv* = r1·Km·I·B2 / (B1·B2 + α·(B1·r2² + B2·r1²)),

and with the linear law α = b − m·D (eq. 15) it integrates in closed form:
``t(α_a → α_b) = (Φ(α_a) − Φ(α_b)) / (m·c·K²)`` with ``K = r1·Km·I·B2``,
``Φ(α) = β²·ln α + 2βS·α + S²α²/2``, ``β = B1·B2``, ``S = B1·r2² + B2·r1²``.

Each switch leaves the slow manifold for a short *sharp stage* (boundary layer) that
deposits an increment of D: ≈ 6.4 at a start of a new drive and ≈ 6.3 at a stop, against
≈ 4.7 for 9980 s of smooth running. The increments depend on α, the current and the
rest time (the wheel may not have stopped after a short rest). They are tabulated once
from the full model (:func:`sharp_stage_table`): each is the *phase shift* of the slow
flow, i.e. the D a jump at the switch must add so that the slow flow then matches the
full model once the boundary layer has died out.

A life becomes a loop over cycles with closed-form work per cycle, vectorised over units.

Where it breaks: on pieces shorter than the boundary layer (th of a few seconds: the
stop then starts from off the slow manifold; tl → 0 is tabulated), ramps or any
non-square current (no tabulated boundary layer: rejected), and very close to failure
where α ≈ 0.1 makes the slow mechanical mode (≈ 15 s) comparable with the wear (minutes).

The full model behind the table is the fleet integrator of :mod:`fdlab.fleet.lives`, i.e.
the one frozen-α propagator :class:`fdlab.fleet.FrozenAlphaPropagator`; the slow mode that
sets how long a boundary layer is followed is that propagator's λ1. For millions of
lives, :func:`fdlab.fleet.reduced_fleet` runs the same arithmetic chunk by chunk.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import inputs, model
from ..inputs import CycleSource, DutyCycle, as_cycle_source
from ..params import DRIVE_FIELDS, PAPER, DriveParams, LinearWear, dbar_from_alpha
from ..simulation import DEFAULT_MAX_TIME
from . import lives as lockstep
from .propagator import FrozenAlphaPropagator, _drive_fields

__all__ = [
    "phi",
    "smooth_time",
    "alpha_after",
    "SharpStageTable",
    "sharp_stage_table",
    "reduced_lives",
]

Array = NDArray[np.float64]
Index = NDArray[np.intp]
ALPHA_GRID = np.geomspace(0.05, 20.0, 22)
"""α at which the sharp stage is tabulated [N·s/m] (clamped outside)."""
REST_GRID = np.array(
    [
        1e-3,
        0.01,
        0.02,
        0.04,
        0.07,
        0.12,
        0.2,
        0.35,
        0.6,
        1.0,
        2.0,
        4.0,
        7.0,
        10.0,
        15.0,
        25.0,
        50.0,
        100.0,
        1000.0,
    ]
)
"""Rest times at which the stop + rest + restart increment is tabulated [s]."""
M_REF = 0.01
"""Wear slope used to tabulate the sharp stage (the increments depend on m only at
second order: α changes by m·ΔD ≈ 0.6 % during a start)."""


NEWTON_STEPS = 8
"""Newton steps inverting Φ for every value (then only for those not converged)."""


def _coeffs(p: DriveParams, current: ArrayLike) -> tuple[Array, Array, Array]:
    """``β = B1·B2``, ``S = B1·r2² + B2·r1²`` and ``K = r1·Km·I·B2`` of the slow flow."""
    beta = np.asarray(p.B1 * p.B2, dtype=float)
    s = np.asarray(p.B1 * p.r2**2 + p.B2 * p.r1**2, dtype=float)
    k = p.r1 * p.Km * np.asarray(current, dtype=float) * p.B2
    return beta, s, k


def _linear(params: DriveParams) -> LinearWear:
    """Return the linear wear law of ``params`` (eq. 15), or raise a one-line error."""
    if not isinstance(params.wear, LinearWear):
        raise ValueError(
            f"params.wear: the reduced model needs the linear wear law (eq. 15), got "
            f"{type(params.wear).__name__}"
        )
    return params.wear


def phi(alpha: ArrayLike, beta: ArrayLike, s: ArrayLike) -> Array:
    """``Φ(α) = β² ln α + 2βSα + S²α²/2``, the antiderivative of ``(β + Sα)²/α``.

    With the linear law (eq. 15) the slow flow of eq. 14 is ``dΦ(α)/dt = −m·c·K²``.

    Parameters
    ----------
    alpha : array_like
        Contact coefficient α > 0 [N·s/m].
    beta : array_like
        ``β = B1·B2`` [N²·m²·s²].
    s : array_like
        ``S = B1·r2² + B2·r1²`` [N·m³·s].

    Returns
    -------
    ndarray
        Φ(α) [units of β²].
    """
    a = np.asarray(alpha, dtype=float)
    b = np.asarray(beta, dtype=float)
    sv = np.asarray(s, dtype=float)
    return np.asarray(b * b * np.log(a) + 2.0 * b * sv * a + 0.5 * sv * sv * a * a)


def smooth_time(
    alpha_a: ArrayLike, alpha_b: ArrayLike, current: ArrayLike, params: DriveParams
) -> Array:
    """Time the quasi-steady flow takes from α_a down to α_b (eqs. 14–15, closed form).

    Parameters
    ----------
    alpha_a, alpha_b : array_like
        Contact coefficient at the start and at the end, ``alpha_a ≥ alpha_b > 0`` [N·s/m].
    current : array_like
        Current held [A].
    params : DriveParams
        Drive parameters with the linear wear law.

    Returns
    -------
    ndarray
        Duration [s].
    """
    beta, s, k = _coeffs(params, current)
    m = _linear(params).m
    return (phi(alpha_a, beta, s) - phi(alpha_b, beta, s)) / (m * params.c * k * k)


def _alpha_from_phi(target: ArrayLike, start: ArrayLike, beta: Array, s: Array) -> Array:
    """α ≤ start with Φ(α) = target: Newton in ln α from start.

    Φ(e^u) is increasing and convex in u, so Newton from above decreases monotonically
    to the root. :data:`NEWTON_STEPS` steps for all, then more only where a value's own
    last step was not yet negligible: whether a value iterates again depends on that
    value alone, so a unit's result does not depend on the units computed with it.
    """
    target_b, start_b = np.broadcast_arrays(np.asarray(target, float), np.asarray(start, float))
    tgt = target_b.ravel()
    u = np.log(start_b).ravel()
    for _ in range(NEWTON_STEPS):
        u = u - _newton_step(u, tgt, beta, s)
    step = _newton_step(u, tgt, beta, s)
    todo = np.nonzero(np.abs(step) > 1e-14)[0]
    for _ in range(60):
        if not todo.size:
            break
        u[todo] -= step[todo]
        step[todo] = _newton_step(u[todo], tgt[todo], beta, s)
        todo = todo[np.abs(step[todo]) > 1e-14]
    return np.exp(u).reshape(target_b.shape)


def _newton_step(u: Array, target: Array, beta: Array, s: Array) -> Array:
    a = np.exp(u)
    q = beta + s * a
    return np.asarray((phi(a, beta, s) - target) / (q * q))


def alpha_after(
    alpha: ArrayLike, duration: ArrayLike, current: ArrayLike, params: DriveParams
) -> Array:
    """α after ``duration`` of quasi-steady running from ``alpha`` (eqs. 14–15).

    Parameters
    ----------
    alpha : array_like
        Contact coefficient at the start [N·s/m].
    duration : array_like
        Time on the slow manifold, ≥ 0 [s].
    current : array_like
        Current held [A].
    params : DriveParams
        Drive parameters with the linear wear law.

    Returns
    -------
    ndarray
        Contact coefficient at the end [N·s/m].
    """
    beta, s, k = _coeffs(params, current)
    a0 = np.asarray(alpha, dtype=float)
    target = phi(a0, beta, s) - _linear(params).m * params.c * k * k * np.asarray(duration)
    return _alpha_from_phi(target, a0, beta, s)


@dataclass(frozen=True, eq=False)
class SharpStageTable:
    """Sharp-stage increments of D computed from the full model.

    Attributes
    ----------
    current : float
        Current while on [A].
    alpha : ndarray (na,)
        α at the switch [N·s/m].
    rest : ndarray (nr,)
        Rest (off) time before a restart [s].
    start : ndarray (na,)
        Increment of a start from rest (new drive, first start) [–].
    cycle : ndarray (na, nr)
        Increment of a stop, a rest of ``rest`` and the restart, together [–].
    """

    current: float
    alpha: Array
    rest: Array
    start: Array
    cycle: Array

    def start_increment(self, alpha: ArrayLike) -> Array:
        """Increment of D of the first start-up, from rest and new (linear in ln α).

        Parameters
        ----------
        alpha : array_like
            Contact coefficient at the start [N·s/m] (clamped to the table).

        Returns
        -------
        ndarray
            Increment of D [–].
        """
        return np.asarray(np.interp(np.log(alpha), np.log(self.alpha), self.start))

    def cycle_increment(self, alpha: ArrayLike, rest: ArrayLike) -> Array:
        """Increment of D of a stop, a rest and the restart (bilinear in ln α, ln rest).

        Parameters
        ----------
        alpha : array_like
            Contact coefficient at the stop [N·s/m] (clamped to the table).
        rest : array_like
            Off time before the restart [s] (clamped to the table).

        Returns
        -------
        ndarray
            Increment of D [–].
        """
        la = np.clip(np.log(np.asarray(alpha, dtype=float)), *np.log(self.alpha[[0, -1]]))
        lr = np.clip(np.log(np.asarray(rest, dtype=float)), *np.log(self.rest[[0, -1]]))
        ga, gr = np.log(self.alpha), np.log(self.rest)
        i = np.clip(np.searchsorted(ga, la) - 1, 0, ga.size - 2)
        j = np.clip(np.searchsorted(gr, lr) - 1, 0, gr.size - 2)
        fa = (la - ga[i]) / (ga[i + 1] - ga[i])
        fr = (lr - gr[j]) / (gr[j + 1] - gr[j])
        c = self.cycle
        return np.asarray(
            (1 - fa) * (1 - fr) * c[i, j]
            + fa * (1 - fr) * c[i + 1, j]
            + (1 - fa) * fr * c[i, j + 1]
            + fa * fr * c[i + 1, j + 1]
        )


def _settle_time(alpha: float, current: float, params: DriveParams) -> float:
    """How long the full model follows a switch [s]: 12 slow time constants, bounded."""
    # the slow mechanical mode λ1 < 0 of the shared frozen-α propagator
    slow = float(FrozenAlphaPropagator(_drive_fields(params), alpha, current, 0.0, 0.0).lam1)
    # long enough for the boundary layer to die out, short enough that α is not worn away
    halving = float(smooth_time(alpha, 0.5 * alpha, current, params))
    return float(np.clip(min(12.0 / abs(slow), halving), 6.0, 600.0))


def _shift(alpha: float, d_end: float, t_settle: float, current: float, p: DriveParams) -> float:
    """Jump in D at the switch that makes the slow flow reach the full model's D."""
    a_end = max(alpha - M_REF * d_end, 1e-12)
    beta, s, k = _coeffs(p, current)
    target = phi(a_end, beta, s) + M_REF * p.c * k * k * t_settle
    # α' ≥ a_end with Φ(α') = target; Newton from above
    a = np.array(max(alpha, a_end) * 2.0)
    for _ in range(100):
        step = (phi(a, beta, s) - target) / ((beta + s * a) ** 2 / a)
        a = np.maximum(a - step, a_end)
        if abs(float(step)) < 1e-14:
            break
    return (alpha - float(a)) / M_REF


def sharp_stage_table(
    params: DriveParams = PAPER,
    current: float = 20.0,
    alphas: ArrayLike = ALPHA_GRID,
    rests: ArrayLike = REST_GRID,
) -> SharpStageTable:
    """Tabulate the sharp-stage increments with the full model (cached per drive).

    All cases run as one vectorised full-model integration (:func:`fdlab.fleet.full_lives`,
    eqs. 4, 5, 14, 15, validated against :func:`fdlab.simulate`). Each increment is the
    jump of D at the switch that makes the slow flow meet the full model once the
    boundary layer has died out.

    Parameters
    ----------
    params : DriveParams
        Drive parameters (its wear law is replaced by ``b = α``, ``m = M_REF``).
    current : float
        Current while on [A].
    alphas : array_like
        Contact coefficients of the table [N·s/m], increasing.
    rests : array_like
        Rest times of the table [s], increasing.

    Returns
    -------
    SharpStageTable
    """
    key = tuple(getattr(params, k) for k in DRIVE_FIELDS)
    alphas_t = tuple(np.asarray(alphas, float))
    return _table(key, float(current), alphas_t, tuple(np.asarray(rests, float)))


@lru_cache(maxsize=16)
def _table(
    key: tuple[float, ...], current: float, alphas: tuple[float, ...], rests: tuple[float, ...]
) -> SharpStageTable:
    drive: dict[str, Any] = dict(zip(DRIVE_FIELDS, key, strict=True))
    base = DriveParams(**drive)
    # every (α, rest) case is one unit of a single vectorised full-model run (lockstep):
    # column 0 starts from rest, column j ≥ 1 from the slow manifold, off for rests[j-1]
    units: list[DriveParams] = []
    x0: list[tuple[float, float, float]] = []
    off: list[float] = []
    horizon: list[float] = []
    settle: list[float] = []
    on_forever = DutyCycle(current, math.inf, 1.0)
    for a in alphas:
        p = base.with_values(b=a, m=M_REF)
        ts = _settle_time(a, current, p)
        w1, w2 = model.steady_state(current, a, p)
        for j, tl in enumerate((0.0, *rests)):
            units.append(p)
            x0.append((0.0, 0.0, 0.0) if j == 0 else (float(w1), float(w2), 0.0))
            off.append(tl)
            horizon.append(tl + ts)
            settle.append(ts)
    end: dict[str, Array] = {}
    lockstep.full_lives(
        units,
        [on_forever] * len(units),
        threshold=1.0 - 1e-12,
        horizon=np.array(horizon),
        initial_state=np.array(x0),
        first_off=np.array(off),
        final_state=end,
    )
    shifts = np.array(
        [
            _shift(_linear(p).b, d, ts, current, p)
            for p, d, ts in zip(units, end["deterioration"], settle, strict=True)
        ]
    ).reshape(len(alphas), len(rests) + 1)
    return SharpStageTable(current, np.array(alphas), np.array(rests), shifts[:, 0], shifts[:, 1:])


def reduced_lives(
    params: Sequence[DriveParams],
    schedules: Sequence[inputs.Schedule],
    *,
    threshold: float = 0.99,
    horizon: float = DEFAULT_MAX_TIME,
    grid: ArrayLike | None = None,
) -> tuple[Array, Array]:
    """Failure times and D̄ on ``grid`` of many units under the reduced model.

    Per cycle: the tabulated sharp-stage increment at the switch, then the slow flow of
    eqs. 14–15 in closed form (:func:`smooth_time`, :func:`alpha_after`); vectorised over
    the units. Units may differ in the wear law's m, b and in their on/off usage; units
    with other drive parameters or currents are grouped, each group with its own table.

    Parameters
    ----------
    params : sequence of DriveParams
        One per unit; linear wear law (eq. 15).
    schedules : sequence of Schedule
        One per unit; an on/off square current, fixed or random (no ramps).
    threshold : float
        Failure when D̄ first reaches it [–].
    horizon : float
        Give up (censor) at this time [s].
    grid : array_like, optional
        Times [s] at which D̄ is recorded (NaN after the unit's failure or horizon).

    Returns
    -------
    failure_time : ndarray (n,)
        [s]; NaN if the unit did not fail before ``horizon``.
    dbar : ndarray (n, len(grid))
        D̄ on the grid [–].
    """
    n = len(params)
    grid = np.zeros(0) if grid is None else np.asarray(grid, dtype=float)
    ft = np.full(n, np.nan)
    db = np.full((n, grid.size), np.nan)
    groups: dict[tuple[tuple[float, ...], float], list[int]] = {}
    sources: list[CycleSource] = []
    for i, (p, s) in enumerate(zip(params, schedules, strict=True)):
        src = as_cycle_source(s)
        if src is None or not isinstance(p.wear, LinearWear):
            raise ValueError(
                "the reduced model needs the linear wear law and an on/off square current "
                "(fixed or random); use model='full' for ramps and other schedules"
            )
        sources.append(src)
        groups.setdefault((tuple(getattr(p, k) for k in DRIVE_FIELDS), src.amplitude), []).append(i)
    for (key, amp), idx in groups.items():
        table = _table(key, amp, tuple(ALPHA_GRID), tuple(REST_GRID))
        f, d = _group(
            table, [params[i] for i in idx], [sources[i] for i in idx], threshold, horizon, grid
        )
        ft[idx], db[idx] = f, d
    return ft, db


def _group(
    table: SharpStageTable,
    params: list[DriveParams],
    srcs: list[CycleSource],
    threshold: float,
    horizon: float,
    grid: Array,
) -> tuple[Array, Array]:
    n = len(params)
    p0 = params[0]
    b = np.array([_linear(p).b for p in params])
    m = np.array([_linear(p).m for p in params])
    beta, s, k = _coeffs(p0, table.current)
    rate = m * p0.c * k * k  # dΦ/dt
    a_fail = b * (1.0 - threshold)
    t = np.zeros(n)
    alpha = b.copy()
    prev_tl = np.full(n, np.inf)
    ft = np.full(n, np.nan)
    db = np.full((n, grid.size), np.nan)
    active = np.arange(n)
    kc = 0
    th_all: Array = np.zeros((n, 0))
    tl_all: Array = np.zeros((n, 0))
    while active.size:
        if kc >= th_all.shape[1]:
            blocks = [src.cycles(kc, kc + 64) for src in srcs]
            th_all = np.hstack([th_all, np.array([bl[0] for bl in blocks])])
            tl_all = np.hstack([tl_all, np.array([bl[1] for bl in blocks])])
        a = active
        th, tl = th_all[a, kc], tl_all[a, kc]
        first = np.isinf(prev_tl[a])
        inc = np.where(
            first,
            table.start_increment(alpha[a]),
            table.cycle_increment(alpha[a], np.where(first, 1.0, prev_tl[a])),
        )
        # D̄ on the grid during the previous rest: constant (the stop is booked at restart)
        alpha_on = np.maximum(alpha[a] - m[a] * inc, a_fail[a] * 0.5)
        failed_now = alpha_on <= a_fail[a]
        phi_on = phi(alpha_on, beta, s)
        t_fail = (phi_on - phi(a_fail[a], beta, s)) / rate[a]
        dur = np.minimum(th, np.maximum(horizon - t[a], 0.0))
        fails = failed_now | (t_fail <= dur)
        ft[a[fails]] = t[a][fails] + np.where(failed_now[fails], 0.0, t_fail[fails])
        # grid points inside this on-phase
        t_stop = np.where(fails, ft[a], t[a] + dur)
        _record(db, grid, a, t[a], t_stop, alpha_on, phi_on, rate[a], b[a], beta, s)
        alpha_end = _alpha_from_phi(phi_on - rate[a] * np.where(fails, 0.0, dur), alpha_on, beta, s)
        alpha[a] = np.where(fails, a_fail[a], alpha_end)
        t_off_end = t[a] + th + tl
        # D̄ constant during the rest
        _record_const(
            db,
            grid,
            a[~fails],
            (t[a] + th)[~fails],
            t_off_end[~fails],
            np.asarray(dbar_from_alpha(alpha[a], b[a]))[~fails],
        )
        t[a] = t_off_end
        prev_tl[a] = tl
        keep = ~fails & (t[a] < horizon)
        active = a[keep]
        kc += 1
    return ft, db


def _record(
    db: Array,
    grid: Array,
    a: Index,
    t0: Array,
    t1: Array,
    alpha_on: Array,
    phi_on: Array,
    rate: Array,
    b: Array,
    beta: Array,
    s: Array,
) -> None:
    """D̄ on the grid points inside the on-phases ``[t0, t1]`` (slow flow from α_on)."""
    if grid.size == 0:
        return
    lo = np.searchsorted(grid, t0, side="left")
    hi = np.searchsorted(grid, t1, side="right")
    cnt = np.maximum(hi - lo, 0)
    if not cnt.any():
        return
    rows, cols = _ranges(lo, cnt)
    tau = grid[cols] - t0[rows]
    al = _alpha_from_phi(phi_on[rows] - rate[rows] * tau, alpha_on[rows], beta, s)
    db[a[rows], cols] = dbar_from_alpha(al, b[rows])


def _record_const(db: Array, grid: Array, a: Index, t0: Array, t1: Array, value: Array) -> None:
    """D̄ held at ``value`` on the grid points inside the rests ``(t0, t1]``."""
    if grid.size == 0 or a.size == 0:
        return
    lo = np.searchsorted(grid, t0, side="right")
    hi = np.searchsorted(grid, t1, side="right")
    rows, cols = _ranges(lo, np.maximum(hi - lo, 0))
    db[a[rows], cols] = value[rows]


def _ranges(
    lo: NDArray[np.intp], cnt: NDArray[np.intp]
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Row and column indices of the ranges ``lo[j] .. lo[j] + cnt[j] - 1`` (vectorised)."""
    rows = np.repeat(np.arange(lo.size), cnt)
    starts = np.cumsum(cnt) - cnt
    cols = np.repeat(lo, cnt) + np.arange(rows.size) - np.repeat(starts, cnt)
    return rows, cols

"""Many lives of the full model at once: exact exponential steps, vectorised over units.

The full model (eqs. 4, 5, 14, 15) is *linear* in the speeds ``x = (ω1, ω2)`` once α is
frozen: ``ẋ = A(α)·x + B·I``. Over a step of length h with α frozen the speeds are exact,
``x(s) = x* + e^{A s}(x0 − x*)`` (A is 2×2 with real negative eigenvalues λ1, λ2, so
``e^{As} = e^{λ1 s}P1 + e^{λ2 s}P2`` with spectral projectors), and the slip
``Δv(s) = Δv* + g1·e^{λ1 s} + g2·e^{λ2 s}`` gives ``∫Δv² ds`` in closed form, hence the
deterioration increment ``ΔD = c·α·∫Δv² ds`` (eq. 14). The only approximation is that α
varies within a step: α is taken at the step's predicted midpoint (exponential midpoint
rule, second order) and the step is chosen so that ``|Δα|/α ≤ eps`` (α floored at
0.1 % of b, i.e. D̄ > 0.999, where its accuracy no longer matters). Stiffness costs
nothing, the sharp stage takes a handful of steps and the smooth stage a few per cycle.

Every unit advances with its own step, phase and clock; the units only share the numpy
arrays (elementwise arithmetic), so a unit's result does not depend on which other units
are in the batch. Supported: the linear wear law and piecewise-constant square usage
(fixed or :class:`fdlab.sampling.RandomSquare`, a step is a square with th = ∞). Other
schedules go through :func:`fdlab.simulate.simulate` (see :func:`cycle_source`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..inputs import PiecewiseSchedule, Schedule
from ..params import DRIVE_FIELDS, DriveParams, LinearWear

__all__ = ["SquareCycles", "cycle_source", "supported", "full_lives"]

Array = NDArray[np.float64]
_BLOCK = 64


@dataclass(frozen=True)
class SquareCycles:
    """A fixed square current as a cycle source (``th = inf``: a step)."""

    amplitude: float
    t_high: float
    t_low: float

    def cycles(self, k0: int, k1: int) -> tuple[Array, Array]:
        n = k1 - k0
        return np.full(n, self.t_high), np.full(n, self.t_low)


def cycle_source(schedule: Schedule) -> tuple[float, object] | None:
    """``(amplitude [A], source with .cycles(k0, k1))`` for on/off schedules, else None."""
    if hasattr(schedule, "cycles") and hasattr(schedule, "amplitude"):
        return float(schedule.amplitude), schedule
    if not isinstance(schedule, PiecewiseSchedule) or schedule.interpolation != "previous":
        return None
    t, v = schedule.times, schedule.values
    if schedule.period is None and t.size == 1:
        return float(v[0]), SquareCycles(float(v[0]), math.inf, 1.0)
    if schedule.period is not None and t.size == 2 and v[1] == 0.0 and v[0] > 0.0:
        return float(v[0]), SquareCycles(float(v[0]), float(t[1]), schedule.period - t[1])
    return None


def supported(params: DriveParams, schedule: Schedule) -> bool:
    """True if :func:`full_lives` can integrate this unit."""
    return isinstance(params.wear, LinearWear) and cycle_source(schedule) is not None


def _phi(lam: Array, h: Array) -> Array:
    """``∫_0^h e^{λ s} ds = expm1(λh)/λ`` (→ h as λ → 0)."""
    x = lam * h
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(np.abs(x) < 1e-12, h, np.expm1(x) / np.where(lam == 0, 1.0, lam))
    return out


class _Prop:
    """Exact frozen-α propagation for a set of units (arrays of equal length)."""

    def __init__(self, p: dict[str, Array], alpha: Array, current: Array, w1: Array, w2: Array):
        r1, r2, J1, J2 = p["r1"], p["r2"], p["J1"], p["J2"]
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

    def dD(self, h: Array) -> Array:
        """Deterioration gained over ``[0, h]`` (eq. 14 integrated exactly at frozen α)."""
        l1, l2, g1, g2, dvs = self.lam1, self.lam2, self.g1, self.g2, self.dvs
        integral = (
            dvs * dvs * h
            + 2.0 * dvs * (g1 * _phi(l1, h) + g2 * _phi(l2, h))
            + g1 * g1 * _phi(2 * l1, h)
            + 2.0 * g1 * g2 * _phi(l1 + l2, h)
            + g2 * g2 * _phi(2 * l2, h)
        )
        return self.ca * np.maximum(integral, 0.0)

    def slip(self, h: Array) -> Array:
        return self.dvs + self.g1 * np.exp(self.lam1 * h) + self.g2 * np.exp(self.lam2 * h)

    def speeds(self, h: Array) -> tuple[Array, Array]:
        e1, e2 = np.exp(self.lam1 * h), np.exp(self.lam2 * h)
        return self.w1s + e1 * self.u11 + e2 * self.u21, self.w2s + e1 * self.u12 + e2 * self.u22


def _param_arrays(params: Sequence[DriveParams]) -> dict[str, Array]:
    out = {k: np.array([getattr(p, k) for p in params], dtype=float) for k in DRIVE_FIELDS}
    out["b"] = np.array([p.wear.b for p in params], dtype=float)
    out["m"] = np.array([p.wear.m for p in params], dtype=float)
    return out


def full_lives(
    params: Sequence[DriveParams],
    schedules: Sequence[Schedule],
    *,
    threshold: float = 0.99,
    horizon: float = 1e4 * 3600.0,
    grid: Array | None = None,
    eps: float = 2e-3,
    h_init: float = 1e-3,
    initial_state: Array | None = None,
    first_off: Array | None = None,
    final_state: dict[str, Array] | None = None,
) -> tuple[Array, Array]:
    """Integrate the full model for many units from rest and new, until failure or horizon.

    Parameters
    ----------
    params : sequence of DriveParams
        One per unit; linear wear law.
    schedules : sequence of Schedule
        One per unit; on/off currents (see :func:`supported`).
    threshold : float
        Failure when D̄ first reaches it.
    horizon : float
        Give up (censor) at this time [s].
    grid : array, optional
        Times [s] at which D̄ is recorded (NaN after the unit's failure or horizon).
    eps : float
        Bound on the relative change of α within a step [–].
    h_init : float
        First step after each switch [s].
    initial_state : ndarray (n, 3), optional
        ``(ω1, ω2, D)`` at t = 0 per unit (default at rest and new).
    first_off : ndarray (n,), optional
        Length of an off phase the units start with [s] (default 0: start on).
    final_state : dict, optional
        If given, filled with ``t``, ``omega_motor``, ``omega_wheel``, ``deterioration``
        at the end (failure or horizon); ``horizon`` may then be an array (n,).

    Returns
    -------
    failure_time : ndarray (n,)
        [s]; NaN if the unit did not fail before ``horizon``.
    dbar : ndarray (n, len(grid))
    """
    n = len(params)
    if len(schedules) != n:
        raise ValueError("params and schedules must have the same length")
    grid = np.zeros(0) if grid is None else np.asarray(grid, dtype=float)
    p = _param_arrays(params)
    src = [cycle_source(s) for s in schedules]
    if any(s is None for s in src) or not all(isinstance(q.wear, LinearWear) for q in params):
        raise ValueError(
            "full_lives() supports the linear wear law and on/off square schedules only"
        )
    amp = np.array([a for a, _ in src], dtype=float)
    d_max = p["b"] / p["m"]
    d_fail = threshold * d_max
    th = np.zeros((n, 0))
    tl = np.zeros((n, 0))

    def fetch(k: int) -> None:
        nonlocal th, tl
        while th.shape[1] <= k:
            k0 = th.shape[1]
            blocks = [s.cycles(k0, k0 + _BLOCK) for _, s in src]
            th = np.hstack([th, np.array([b[0] for b in blocks])])
            tl = np.hstack([tl, np.array([b[1] for b in blocks])])

    fetch(0)
    t = np.zeros(n)
    x0 = np.zeros((n, 3)) if initial_state is None else np.asarray(initial_state, dtype=float)
    w1, w2, D = x0[:, 0].copy(), x0[:, 1].copy(), x0[:, 2].copy()
    off0 = np.zeros(n) if first_off is None else np.asarray(first_off, dtype=float)
    on = off0 <= 0.0
    k = np.where(on, 0, -1)
    t_end_phase = np.where(on, th[:, 0], off0)
    horizon = np.broadcast_to(np.asarray(horizon, dtype=float), (n,))
    h = np.full(n, h_init)
    failure = np.full(n, np.nan)
    dbar = np.full((n, grid.size), np.nan)
    gi = np.zeros(n, dtype=int)  # next grid index per unit
    active = np.arange(n)
    while active.size:
        a = active
        pa = {key: v[a] for key, v in p.items()}
        cur = np.where(on[a], amp[a], 0.0)
        t_a, D_a = t[a], D[a]
        left = t_end_phase[a] - t_a
        hh = np.minimum(np.minimum(h[a], left), horizon[a] - t_a)
        alpha0 = np.maximum(pa["b"] - pa["m"] * D_a, 0.0)
        p1 = _Prop(pa, alpha0, cur, w1[a], w2[a])
        dd1 = p1.dD(hh)
        alpha_m = np.maximum(pa["b"] - pa["m"] * (D_a + 0.5 * dd1), 0.0)
        p2 = _Prop(pa, alpha_m, cur, w1[a], w2[a])
        dd2 = p2.dD(hh)
        # relative change of α; below 0.1 % of b (D̄ > 0.999) its accuracy no longer matters
        rel = pa["m"] * dd2 / np.maximum(alpha0, 1e-3 * pa["b"])
        reject = (rel > 2.0 * eps) & (hh > 1e-9)
        if not np.all(np.isfinite(dd2)):
            bad = a[~np.isfinite(dd2)]
            raise FloatingPointError(f"non-finite deterioration for units {bad.tolist()}")
        acc = ~reject
        grow = np.clip(0.9 * eps / np.maximum(rel, 1e-300), 0.2, 4.0)
        h[a] = np.where(reject, hh * 0.25, hh * grow)
        ia = a[acc]
        hh_a, dd_a, Dn = hh[acc], dd2[acc], D_a[acc] + dd2[acc]
        w1n, w2n = p2.speeds(hh)
        fail = Dn >= d_fail[ia]
        t_new = t_a[acc] + hh_a
        if np.any(fail):
            jf = np.nonzero(acc)[0][fail]  # positions in `a`
            s = _crossing(p2, jf, D_a[jf], d_fail[a[jf]], hh[jf], dd2[jf])
            failure[a[jf]] = t_a[jf] + s
        # D̄ on the grid: linear in time within the step (D is monotone and smooth there),
        # up to the failure time for a unit that fails in this step
        t_rec = np.where(fail, failure[ia], t_new)
        lo, hi = gi[ia], np.searchsorted(grid, t_rec, side="right")
        for j in np.nonzero(hi > lo)[0]:
            u = ia[j]
            ts = grid[lo[j] : hi[j]]
            frac = (ts - t[u]) / hh_a[j]
            dbar[u, lo[j] : hi[j]] = (D[u] + frac * dd_a[j]) / d_max[u]
        gi[ia] = hi
        t[ia], D[ia], w1[ia], w2[ia] = t_new, Dn, w1n[acc], w2n[acc]
        # phase switches
        at_end = acc & (hh >= left)
        ie = a[at_end]
        if ie.size:
            t[ie] = t_end_phase[ie]
            turning_off = on[ie]
            off_units, on_units = ie[turning_off], ie[~turning_off]
            t_end_phase[off_units] += tl[off_units, k[off_units]]
            k[on_units] += 1
            fetch(int(k.max()))
            t_end_phase[on_units] += th[on_units, k[on_units]]
            on[ie] = ~on[ie]
            h[ie] = h_init
        done = ~np.isnan(failure[a]) | (t[a] >= horizon[a] * (1 - 1e-15))
        active = a[~done]
    if final_state is not None:
        final_state.update(t=t, omega_motor=w1, omega_wheel=w2, deterioration=D)
    return failure, dbar


def _crossing(
    pr: _Prop, j: NDArray[np.intp], d0: Array, d_fail: Array, h: Array, dd: Array
) -> Array:
    """Time within the step where D reaches ``d_fail`` (Newton on the exact D(s))."""
    sub = _Prop.__new__(_Prop)
    for name in ("w1s", "w2s", "u11", "u12", "u21", "u22", "lam1", "lam2", "dvs", "g1", "g2", "ca"):
        setattr(sub, name, getattr(pr, name)[j])
    s = h * np.clip((d_fail - d0) / np.maximum(dd, 1e-300), 0.0, 1.0)
    for _ in range(30):
        f = d0 + sub.dD(s) - d_fail
        fp = sub.ca * sub.slip(s) ** 2
        step = f / np.maximum(fp, 1e-300)
        s = np.clip(s - step, 0.0, h)
        if np.all(np.abs(step) <= 1e-9 * np.maximum(h, 1.0)):
            break
    return s

"""Many lives of the full model at once: exact exponential steps, vectorised over units.

The full model (eqs. 4, 5, 14, 15) is *linear* in the speeds ``x = (ω1, ω2)`` once α is
frozen, so over a step with α frozen the speeds and the deterioration increment
``ΔD = c·α·∫Δv² ds`` (eq. 14) are exact (:class:`fdlab.fleet.FrozenAlphaPropagator`, the
propagator the sampled closed loop uses too). The only approximation is that α
varies within a step: α is taken at the step's predicted midpoint (exponential midpoint
rule, second order) and the step is chosen so that ``|Δα|/α ≤ eps`` (α floored at
0.1 % of b, i.e. D̄ > 0.999, where its accuracy no longer matters). Stiffness costs
nothing, the sharp stage takes a handful of steps and the smooth stage a few per cycle.

Every unit advances with its own step, phase and clock; the units only share the numpy
arrays (elementwise arithmetic), so a unit's result does not depend on which other units
are in the batch. Supported: the linear wear law and on/off usage (any
:class:`fdlab.inputs.CycleSource` that is also a schedule: :data:`fdlab.inputs.FIG10`, a
hard :func:`fdlab.inputs.square` or :func:`fdlab.inputs.step`, a
:class:`fdlab.reliability.RandomSquare`; see :func:`fdlab.inputs.as_cycle_source`). Other
schedules go through :func:`fdlab.simulate`.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..inputs import Schedule, as_cycle_source
from ..params import DRIVE_FIELDS, DriveParams, LinearWear
from .propagator import FrozenAlphaPropagator

__all__ = ["supported", "full_lives"]

Array = NDArray[np.float64]
_BLOCK = 64


def supported(params: DriveParams, schedule: Schedule) -> bool:
    """Tell whether :func:`full_lives` can integrate this unit (linear law, on/off usage).

    Parameters
    ----------
    params : DriveParams
        The unit's parameters; the wear law must be linear (eq. 15).
    schedule : Schedule
        The unit's usage; it must read as an on/off :class:`fdlab.inputs.CycleSource`.

    Returns
    -------
    bool
    """
    return isinstance(params.wear, LinearWear) and as_cycle_source(schedule) is not None


def _param_arrays(params: Sequence[DriveParams]) -> dict[str, Array]:
    """Every field the integrator reads, one value per unit (a 0-d array if all agree)."""
    laws = [cast(LinearWear, p.wear) for p in params]  # full_lives checked the law
    cols = {k: [getattr(p, k) for p in params] for k in DRIVE_FIELDS}
    cols["b"] = [w.b for w in laws]
    cols["m"] = [w.m for w in laws]
    out = {}
    for k, v in cols.items():
        a = np.array(v, dtype=float)
        out[k] = np.array(a[0]) if np.all(a == a[0]) else a
    return out


def full_lives(
    params: Sequence[DriveParams],
    schedules: Sequence[Schedule],
    *,
    threshold: float = 0.99,
    horizon: float | Array = 1e4 * 3600.0,
    grid: Array | None = None,
    eps: float = 2e-3,
    h_init: float = 1e-3,
    initial_state: Array | None = None,
    first_off: Array | None = None,
    final_state: dict[str, Array] | None = None,
    wear: tuple[ArrayLike, ArrayLike] | None = None,
) -> tuple[Array, Array]:
    """Integrate the full model for many units from rest and new, until failure or horizon.

    Parameters
    ----------
    params : sequence of DriveParams
        One per unit; linear wear law.
    schedules : sequence of Schedule
        One per unit; on/off currents (see :func:`supported`).
    threshold : float
        Failure when D̄ first reaches it [–].
    horizon : float or ndarray (n,)
        Give up (censor) at this time [s].
    grid : array, optional
        Times [s] at which D̄ is recorded (NaN after the unit's failure or horizon).
    eps : float
        Bound on the relative change of α within a step [–].
    h_init : float
        First step after each switch [s].
    initial_state : ndarray (n, 3), optional
        ``(ω1, ω2, D)`` at t = 0 per unit [rad/s, rad/s, –] (default at rest and new).
    first_off : ndarray (n,), optional
        Length of an off phase the units start with [s] (default 0: start on).
    final_state : dict, optional
        If given, filled with ``t``, ``omega_motor``, ``omega_wheel``, ``deterioration``
        at the end (failure or horizon); ``horizon`` may then be an array (n,).
    wear : (array_like (n,), array_like (n,)), optional
        Per-unit ``(b [N·s/m], m [–])`` of the linear law in place of those of ``params``
        (which then give the drive fields only): many wear-law samples of one drive
        without a :class:`~fdlab.params.DriveParams` each.

    Returns
    -------
    failure_time : ndarray (n,)
        [s]; NaN if the unit did not fail before ``horizon``.
    dbar : ndarray (n, len(grid))
        D̄ on the grid [–].
    """
    n = len(params)
    if len(schedules) != n:
        raise ValueError("params and schedules must have the same length")
    grid = np.zeros(0) if grid is None else np.asarray(grid, dtype=float)
    p = _param_arrays(params)
    if wear is not None:
        p["b"], p["m"] = (np.broadcast_to(np.asarray(w, dtype=float), (n,)) for w in wear)
    found = [as_cycle_source(s) for s in schedules]
    if any(s is None for s in found) or not all(isinstance(q.wear, LinearWear) for q in params):
        raise ValueError(
            "full_lives() supports the linear wear law and on/off square schedules only"
        )
    src = [s for s in found if s is not None]
    amp = np.array([s.amplitude for s in src], dtype=float)
    d_max = np.broadcast_to(p["b"] / p["m"], (n,))
    d_fail = threshold * d_max
    th = np.zeros((n, 0))
    tl = np.zeros((n, 0))

    def fetch(k: int) -> None:
        nonlocal th, tl
        while th.shape[1] <= k:
            k0 = th.shape[1]
            blocks = [s.cycles(k0, k0 + _BLOCK) for s in src]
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
    horizon_at = np.broadcast_to(np.asarray(horizon, dtype=float), (n,))
    h = np.full(n, h_init)
    failure = np.full(n, np.nan)
    dbar = np.full((n, grid.size), np.nan)
    gi = np.zeros(n, dtype=int)  # next grid index per unit
    active = np.arange(n)
    pa: dict[str, Array] = {}
    a = np.zeros(0, dtype=int)
    while active.size:
        if a.size != active.size:  # the active set changed: restrict the parameters
            a = active
            pa = {key: (v if v.ndim == 0 else v[a]) for key, v in p.items()}
        cur = np.where(on[a], amp[a], 0.0)
        t_a, D_a = t[a], D[a]
        left = t_end_phase[a] - t_a
        hh = np.minimum(np.minimum(h[a], left), horizon_at[a] - t_a)
        alpha0 = np.maximum(pa["b"] - pa["m"] * D_a, 0.0)
        p1 = FrozenAlphaPropagator(pa, alpha0, cur, w1[a], w2[a])
        dd1 = p1.deterioration(hh)
        alpha_m = np.maximum(pa["b"] - pa["m"] * (D_a + 0.5 * dd1), 0.0)
        p2 = FrozenAlphaPropagator(pa, alpha_m, cur, w1[a], w2[a])
        dd2 = p2.deterioration(hh)
        # relative change of α; below 0.1 % of b (D̄ > 0.999) its accuracy no longer matters
        rel = pa["m"] * dd2 / np.maximum(alpha0, 1e-3 * pa["b"])
        reject = (rel > 2.0 * eps) & (hh > 1e-9)
        if not np.isfinite(dd2).all():
            bad = a[~np.isfinite(dd2)]
            raise FloatingPointError(f"non-finite deterioration for units {bad.tolist()}")
        acc = ~reject
        grow = np.clip(0.9 * eps / np.maximum(rel, 1e-300), 0.2, 4.0)
        h[a] = np.where(reject, hh * 0.25, hh * grow)
        all_acc = not reject.any()
        ia = a if all_acc else a[acc]
        hh_a = hh if all_acc else hh[acc]
        dd_a = dd2 if all_acc else dd2[acc]
        Dn = D_a + dd2 if all_acc else D_a[acc] + dd_a
        w1n, w2n = p2.speeds(hh)
        fail = Dn >= d_fail[ia]
        t_new = (t_a if all_acc else t_a[acc]) + hh_a
        if fail.any():
            jf = np.nonzero(acc)[0][fail]  # positions in `a`
            s = _crossing(p2, jf, D_a[jf], d_fail[a[jf]], hh[jf], dd2[jf])
            failure[a[jf]] = t_a[jf] + s
            t_rec = np.where(fail, failure[ia], t_new)
        else:
            t_rec = t_new
        if grid.size:
            # D̄ on the grid: linear in time within the step (D is monotone and smooth
            # there), up to the failure time for a unit that fails in this step
            lo, hi = gi[ia], np.searchsorted(grid, t_rec, side="right")
            for j in np.nonzero(hi > lo)[0]:
                u = ia[j]
                ts = grid[lo[j] : hi[j]]
                frac = (ts - t[u]) / hh_a[j]
                dbar[u, lo[j] : hi[j]] = (D[u] + frac * dd_a[j]) / d_max[u]
            gi[ia] = hi
        t[ia], D[ia] = t_new, Dn
        w1[ia], w2[ia] = (w1n, w2n) if all_acc else (w1n[acc], w2n[acc])
        # phase switches
        at_end = acc & (hh >= left)
        if at_end.any():
            ie = a[at_end]
            t[ie] = t_end_phase[ie]
            turning_off = on[ie]
            off_units, on_units = ie[turning_off], ie[~turning_off]
            t_end_phase[off_units] += tl[off_units, k[off_units]]
            k[on_units] += 1
            fetch(int(k.max()))
            t_end_phase[on_units] += th[on_units, k[on_units]]
            on[ie] = ~on[ie]
            h[ie] = h_init
        done = ~np.isnan(failure[a]) | (t[a] >= horizon_at[a] * (1 - 1e-15))
        if done.any():
            active = a[~done]
    if final_state is not None:
        final_state.update(t=t, omega_motor=w1, omega_wheel=w2, deterioration=D)
    return failure, dbar


def _crossing(
    pr: FrozenAlphaPropagator,
    j: NDArray[np.intp],
    d0: Array,
    d_fail: Array,
    h: Array,
    dd: Array,
) -> Array:
    """Time within the step where D reaches ``d_fail`` (Newton on the exact D(s))."""
    sub = pr.take(j)
    s = h * np.clip((d_fail - d0) / np.maximum(dd, 1e-300), 0.0, 1.0)
    for _ in range(30):
        f = d0 + sub.deterioration(s) - d_fail
        fp = sub.ca * sub.slip(s) ** 2
        step = f / np.maximum(fp, 1e-300)
        s = np.clip(s - step, 0.0, h)
        if np.all(np.abs(step) <= 1e-9 * np.maximum(h, 1.0)):
            break
    return s

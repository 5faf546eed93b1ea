"""What a log's sampling and current reveal before any model.

On/off phases, start-up windows, and the sensors' noise level.

* **On/off phases.** Identification and the reduced model need an on/off current: one
  level while on, zero while off (the on/off durations may vary from cycle to cycle).
  Rows are classified on/off at half the on level; a row whose current is neither near 0
  nor near the on level is rejected with its row number.
* **Start-up windows.** After every switch-on the slip is large and both speeds respond to
  α (eq. 24): the high-rate rows that follow a switch-on, up to a window length, are where
  the filter learns α.
* **Noise.** The encoder noise is estimated from the high-rate rows by the median absolute
  second difference (for white noise of standard deviation σ the second difference has
  standard deviation √6·σ; the median ignores the few rows where the motion itself
  curves, and outliers), floored at the quantisation ``q/√12`` the readings reveal.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016 (eq. 24, the start-up's slip).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .schema import CURRENT, DriveLog, fail

__all__ = ["Phases", "phases", "startup_windows", "noise_sigma", "HIGH_RATE_DT", "LEVEL_TOLERANCE"]

Array = NDArray[np.float64]
Index = NDArray[np.intp]

HIGH_RATE_DT = 0.02
"""Rows closer than this [s] count as a high-rate burst."""
LEVEL_TOLERANCE = 0.1
"""Relative distance from 0 or the on level beyond which a current is not on/off [–]."""


@dataclass(frozen=True, eq=False)
class Phases:
    """On/off structure of a log's current.

    Attributes
    ----------
    amplitude : float
        Mean current over the on rows [A] (0 if never on).
    on : ndarray of bool (n,)
        Row k is on (its held current is the on level) [–].
    starts : ndarray of int
        Rows where an on phase starts (switch-on rows, the first row if it is on) [–].
    stops : ndarray of int
        Rows where an off phase starts after an on phase [–].
    t_high, t_low : ndarray
        Durations of the on phases and of the off phase after each [s] (the last phase
        ends at the last row).
    first_off : float
        Length of an off phase the log starts with [s] (0 if it starts on).
    """

    amplitude: float
    on: NDArray[np.bool_]
    starts: Index
    stops: Index
    t_high: Array
    t_low: Array
    first_off: float


def phases(log: DriveLog, tolerance: float = LEVEL_TOLERANCE) -> Phases:
    """Classify the rows of ``log`` on/off and measure the phases.

    Parameters
    ----------
    log : DriveLog
        The log.
    tolerance : float
        Largest deviation of a row's current from 0 (off) or from the on level (on),
        relative to the on level [–].

    Returns
    -------
    Phases
        The on/off structure.

    Raises
    ------
    LogError
        If the log never switches on, or a row's current is neither off nor at the on level.
    """
    cur = log.current
    positive = cur > 0.0
    if not positive.any():
        raise fail("the current is never on: nothing to identify", column=CURRENT)
    level = float(np.median(cur[positive]))
    on = cur > 0.5 * level
    amp = float(cur[on].mean())
    off_bad = ~on & (cur > tolerance * amp)
    on_bad = on & (np.abs(cur - amp) > tolerance * amp)
    bad = np.flatnonzero(off_bad | on_bad)
    if bad.size:
        k = int(bad[0])
        raise fail(
            f"{float(cur[k])!r} A is neither off (< {tolerance * amp:.3g} A) nor at the on "
            f"level {amp:.4g} A ± {100 * tolerance:.0f} %: identification needs an on/off "
            "current",
            row=k + 1,
            column=CURRENT,
        )
    t = log.t
    change = np.flatnonzero(np.diff(on.astype(np.int8))) + 1
    edges = np.concatenate(([0], change))
    starts = edges[on[edges]]
    stops = edges[~on[edges]]
    stops = stops[stops > starts[0]]
    first_off = float(t[starts[0]] - t[0])
    bounds = np.append(t[edges], t[-1])
    durations = np.diff(bounds)
    is_on = on[edges]
    k0 = int(np.argmax(is_on))
    th, tl = [], []
    for j in range(k0, edges.size):
        if is_on[j]:
            th.append(durations[j])
            tl.append(0.0)
        else:
            tl[-1] += durations[j]
    return Phases(amp, on, starts, stops, np.array(th), np.array(tl), first_off)


def startup_windows(log: DriveLog, ph: Phases, length: Array | float) -> list[Index]:
    """Rows of the high-rate window after each switch-on, at most ``length`` s long.

    A window is the switch-on row and the consecutive rows after it that are closer
    than :data:`HIGH_RATE_DT`, are still on, and lie within ``length`` [s] (one value, or
    one per switch-on). Windows with fewer than 10 rows are left out.

    Parameters
    ----------
    log : DriveLog
        The log.
    ph : Phases
        Its on/off phases (:func:`phases`).
    length : float or ndarray
        Longest window [s]: one value, or one per switch-on.

    Returns
    -------
    list of ndarray of int
        The rows of each window kept.
    """
    t = log.t
    lengths = np.broadcast_to(np.asarray(length, dtype=float), ph.starts.shape)
    dt = np.diff(t)
    out = []
    for s, w in zip(ph.starts, lengths, strict=True):
        k = int(s)
        stop = k
        while (
            stop + 1 < t.size
            and dt[stop] < HIGH_RATE_DT
            and ph.on[stop + 1]
            and t[stop + 1] - t[k] <= w
        ):
            stop += 1
        if stop - k + 1 >= 10:
            out.append(np.arange(k, stop + 1))
    return out


def noise_sigma(log: DriveLog) -> tuple[float, float]:
    """Robust encoder-noise standard deviations ``(σ(ω1), σ(ω2))`` [rad/s] (NaN if absent).

    Second differences over runs of three equally spaced high-rate rows; a median of
    absolute values (so outliers and the few curved rows do not count), floored at the
    quantisation step the readings reveal.

    Parameters
    ----------
    log : DriveLog
        The log, with at least 30 such runs of rows.

    Returns
    -------
    (float, float)
        ``σ(ω1), σ(ω2)`` [rad/s].
    """
    t = log.t
    dt = np.diff(t)
    regular = (dt[1:] < HIGH_RATE_DT) & np.isclose(dt[1:], dt[:-1], rtol=1e-6, atol=1e-9)
    out = []
    for col in (log.omega_motor, log.omega_wheel):
        if col is None:
            out.append(math.nan)
            continue
        if regular.sum() < 30:
            raise fail(
                "needs at least 30 high-rate rows (a burst after a switch) to measure the "
                "encoder noise"
            )
        d2 = (col[2:] - 2.0 * col[1:-1] + col[:-2])[regular]
        sigma = 1.482602218505602 * float(np.median(np.abs(d2))) / math.sqrt(6.0)
        steps = np.abs(np.diff(np.unique(col[: min(col.size, 200000)])))
        steps = steps[steps > 1e-12]
        quantum = float(np.median(steps)) if steps.size else 0.0
        out.append(max(sigma, quantum / math.sqrt(12.0), 1e-6))
    return out[0], out[1]

"""Segment-wise integration of the nonlinear drive, with failure as a terminal event.

Why segments: the mechanics settle in ~1 s while D evolves over hundreds of hours.
An adaptive implicit solver takes huge steps in the smooth stage and, in one call over a
square wave, steps straight over the 10-s off phases (returning a wrong 300 h). So the
simulator starts a fresh ``solve_ivp`` call at every breakpoint of the schedule, with the
analytic Jacobian, and stops at the first time ``D̄ ≥ threshold``.

The model keeps ``α ≥ 0`` and ``Ḋ ≥ 0`` by construction; that D never decreases and stays
in ``[0, Dmax]`` holds for the solver's raw states up to its error, so the saved D is
made to hold it and the largest change is reported
(:attr:`SolverStats.max_clip_correction`).

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016 (eqs. 4, 5, 14, 15; Figs. 8–11).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from . import model
from ._choices import METHODS
from .inputs import Schedule
from .params import PAPER, DriveParams, InputError

__all__ = [
    "METHODS",
    "DEFAULT_RTOL",
    "DEFAULT_ATOL",
    "DEFAULT_MAX_TIME",
    "SolverStats",
    "SimulationResult",
    "simulate",
    "check_threshold",
    "check_state",
    "keep_deterioration_physical",
]

DEFAULT_RTOL = 1e-7
DEFAULT_ATOL = (1e-6, 1e-7, 1e-6)
DEFAULT_MAX_TIME = 1e4 * 3600.0
"""Horizon used when simulating "until failure" without ``t_end``: 10,000 h [s]."""

Array = NDArray[np.float64]


@dataclass(frozen=True)
class SolverStats:
    """Work done by the integrator over a whole simulation, and how far its output was moved.

    Attributes
    ----------
    method : str
        The ``solve_ivp`` method.
    rtol : float
        Its relative tolerance [–].
    n_segments : int
        ``solve_ivp`` calls, one per piece of the schedule.
    n_steps : int
        Accepted solver steps (counted only when no ``t_eval`` grid is given).
    nfev, njev, nlu : int
        Right-hand-side evaluations, Jacobian evaluations and LU decompositions.
    wall_s : float
        Wall time of the simulation [s].
    max_clip_correction : float
        The largest change [units of D] that keeping the saved D non-decreasing and in
        ``[0, Dmax]`` made to the solver's raw states: the size of the solver's violation
        of those invariants (0 when it kept them by itself).
    """

    method: str
    rtol: float
    n_segments: int
    n_steps: int
    nfev: int
    njev: int
    nlu: int
    wall_s: float
    max_clip_correction: float = 0.0

    def as_dict(self) -> dict[str, float | int | str]:
        """Every field, for JSON output."""
        return dict(self.__dict__)


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """A trajectory of the drive.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Time [s].
    states : ndarray, shape (n, 3)
        ω1 [rad/s], ω2 [rad/s], D [–].
    params : DriveParams
        The drive simulated.
    schedule : Schedule
        The current it was driven with.
    threshold : float
        D̄ at which the drive counts as failed [–].
    failure_time : float or None
        First time D̄ ≥ threshold [s]; None if it did not happen before the end.
    stats : SolverStats
        What the integrator did.
    currents : ndarray, shape (n,), optional
        I at each saved point [A], from the piece that point belongs to (left limit at a
        switch); None: read from ``schedule``.

    Examples
    --------
    >>> from fdlab import inputs
    >>> res = simulate(inputs.step(20.0), t_end=60.0)
    >>> res.failure_time is None, res.states.shape[1]
    (True, 3)
    """

    t: Array
    states: Array
    params: DriveParams
    schedule: Schedule
    threshold: float
    failure_time: float | None
    stats: SolverStats
    currents: Array | None = field(default=None, repr=False)
    _cache: dict[str, dict[str, Array]] = field(default_factory=dict, repr=False)

    @property
    def omega_motor(self) -> Array:
        """ω1 [rad/s]."""
        return self.states[:, 0]

    @property
    def omega_wheel(self) -> Array:
        """ω2 [rad/s]."""
        return self.states[:, 1]

    @property
    def deterioration(self) -> Array:
        """D [–]."""
        return self.states[:, 2]

    @property
    def dbar(self) -> Array:
        """Normalised deterioration D̄ (eq. 22) [–]."""
        return self.states[:, 2] / self.params.d_max

    @property
    def current(self) -> Array:
        """I(t) [A] at the saved times.

        A point saved at the end of a piece carries that piece's current (its left limit),
        so a trapezoid over ``signals()["power_motor"]`` integrates the energy of each piece
        with the current that drove it, even across a switch.
        """
        if self.currents is not None:
            return self.currents
        return np.asarray(self.schedule.current(self.t), dtype=float)

    @property
    def failure_time_h(self) -> float | None:
        """The failure time in hours [h], or None."""
        return None if self.failure_time is None else self.failure_time / 3600.0

    @property
    def final_dbar(self) -> float:
        """D̄ at the last saved point [–]."""
        return float(self.dbar[-1])

    def signals(self) -> dict[str, Array]:
        """Return every derived signal (see :func:`fdlab.model.signals`), computed once."""
        if "signals" not in self._cache:
            self._cache["signals"] = model.signals(self.t, self.states, self.current, self.params)
        return self._cache["signals"]


def check_threshold(threshold: float) -> float:
    """Validate a failure threshold on D̄: finite and in (0, 1).

    Parameters
    ----------
    threshold : float
        D̄ at failure [–].

    Returns
    -------
    float
        ``threshold``.
    """
    try:
        x = float(threshold)
    except (TypeError, ValueError):
        raise InputError(f"threshold must be a number in (0, 1), got {threshold!r}") from None
    if not (math.isfinite(x) and 0.0 < x < 1.0):
        raise InputError(f"threshold must be in (0, 1), got {threshold!r}")
    return x


def check_state(state: ArrayLike, params: DriveParams) -> Array:
    """Validate an initial state ``(ω1, ω2, D)``: finite, speeds ≥ 0, 0 ≤ D ≤ Dmax.

    Parameters
    ----------
    state : array_like, shape (3,)
        ω1 [rad/s], ω2 [rad/s], D [–].
    params : DriveParams
        The drive (for Dmax).

    Returns
    -------
    ndarray, shape (3,)
        The state as floats.
    """
    x = np.asarray(state, dtype=float)
    if x.shape != (3,):
        raise InputError(
            f"initial_state must be (omega_motor, omega_wheel, D), got shape {x.shape}"
        )
    for name, value in zip(model.STATE_NAMES, x, strict=True):
        if not math.isfinite(value):
            raise InputError(f"initial_state.{name} must be finite, got {value!r}")
    if x[0] < 0 or x[1] < 0:
        raise InputError("initial_state speeds must be in [0, inf) rad/s (no motion reversal)")
    if not 0.0 <= x[2] <= params.d_max:
        raise InputError(
            f"initial_state.deterioration must be in [0, Dmax] = [0, {params.d_max}], got {x[2]!r}"
        )
    return x


def keep_deterioration_physical(deterioration: ArrayLike, d_max: float) -> tuple[Array, float]:
    """Make a saved D non-decreasing and confined to ``[0, Dmax]``; say how far it moved.

    The model keeps ``α ≥ 0`` and ``Ḋ = c·α·Δv² ≥ 0`` by construction (D is clipped to
    ``[0, Dmax]`` before α is evaluated, eq. 15), so the exact D is non-decreasing and
    stays in ``[0, Dmax]``; the solver's states may leave that set by its error. This is
    the one place the saved D is corrected, and the correction is measured, not assumed.

    Parameters
    ----------
    deterioration : array_like, shape (n,)
        The solver's raw D along the trajectory [units of D].
    d_max : float
        Dmax [units of D].

    Returns
    -------
    corrected : ndarray, shape (n,)
        ``clip(running maximum of D, 0, Dmax)`` [units of D].
    max_correction : float
        ``max |corrected − raw|`` [units of D] (0 for an empty trajectory).

    Examples
    --------
    >>> d, moved = keep_deterioration_physical([0.0, 2.0, 1.5, 1000.25], 1000.0)
    >>> d.tolist(), moved
    ([0.0, 2.0, 2.0, 1000.0], 0.5)
    """
    raw = np.asarray(deterioration, dtype=float)
    corrected = np.clip(np.maximum.accumulate(raw), 0.0, d_max) if raw.size else raw.copy()
    return corrected, float(np.max(np.abs(corrected - raw))) if raw.size else 0.0


def _check_method(method: str) -> str:
    if method not in METHODS:
        raise InputError(f"method must be one of {METHODS}, got {method!r}")
    return method


def _solve_segment(f, jac, ta, tb, x, *, event, method, rtol, atol, t_eval):
    """One solve_ivp call on a piece with no breakpoint inside; solver failure is an error."""
    sol = solve_ivp(
        f,
        (ta, tb),
        x,
        method=method,
        jac=jac,
        rtol=rtol,
        atol=atol,
        t_eval=t_eval,
        events=event,
    )
    if sol.status < 0:
        raise RuntimeError(f"solver {method} failed on [{ta:.6g}, {tb:.6g}] s: {sol.message}")
    return sol


def simulate(
    schedule: Schedule,
    params: DriveParams = PAPER,
    *,
    t_end: float | None = None,
    initial_state: ArrayLike = (0.0, 0.0, 0.0),
    t_start: float = 0.0,
    threshold: float = 0.99,
    stop_at_failure: bool = True,
    method: str = "LSODA",
    rtol: float = DEFAULT_RTOL,
    atol: float | tuple[float, float, float] = DEFAULT_ATOL,
    t_eval: ArrayLike | None = None,
    max_points_per_segment: int | None = None,
) -> SimulationResult:
    """Simulate the drive from ``initial_state`` until ``t_end`` or failure.

    Parameters
    ----------
    schedule : Schedule
        Motor current I(t) [A] (see :mod:`fdlab.inputs`).
    params : DriveParams
        Table 3 and the wear law; default the paper's.
    t_end : float, optional
        End time [s]. ``None``: run until failure, at most 10,000 h.
    initial_state : (ω1 [rad/s], ω2 [rad/s], D [–])
        Default: at rest and new.
    t_start : float
        Start time [s] on the schedule's clock.
    threshold : float
        Failure when D̄ first reaches this value [–]; in (0, 1), default 0.99.
    stop_at_failure : bool
        Stop at failure (terminal event) or carry on to ``t_end``.
    method : {"LSODA", "BDF", "Radau"}
        Implicit/adaptive scipy method; the analytic Jacobian is supplied.
    rtol : float
        Relative tolerance of the solver [–].
    atol : float or (float, float, float)
        Absolute tolerance, per state or shared [rad/s, rad/s, –].
    t_eval : array_like, optional
        Save grid [s]. Default: every accepted solver step (a few thousand per life).
    max_points_per_segment : int, optional
        With the default grid, thin each segment to at most this many points.

    Returns
    -------
    SimulationResult
        The trajectory, the failure time and the solver statistics.

    Examples
    --------
    >>> from fdlab import inputs
    >>> round(simulate(inputs.step(20.0)).failure_time_h, 2)  # Fig. 8
    300.0
    """
    threshold = check_threshold(threshold)
    method = _check_method(method)
    x0 = check_state(initial_state, params)
    if t_end is None:
        if not stop_at_failure:
            raise InputError("t_end is required when stop_at_failure is False")
        t_stop = t_start + DEFAULT_MAX_TIME
    else:
        t_stop = float(t_end)
        if not (math.isfinite(t_stop) and t_stop > t_start):
            raise InputError(f"t_end must be finite and > t_start = {t_start} s, got {t_end!r}")
    grid = None if t_eval is None else np.asarray(t_eval, dtype=float)
    if grid is not None and (np.any(np.diff(grid) < 0) or not np.all(np.isfinite(grid))):
        raise InputError("t_eval must be finite and sorted")

    d_fail = threshold * params.d_max
    wall0 = time.perf_counter()
    ts: list[Array] = [np.array([t_start])]
    xs: list[Array] = [x0[None, :]]
    cs: list[Array] = [np.array([schedule.piece(t_start, t_start + 1e-9)[0]])]
    failure_time = t_start if x0[2] >= d_fail else None
    n_steps = nfev = njev = nlu = n_segments = 0

    def event(_t: float, x: Array) -> float:
        return x[2] - d_fail

    event.terminal = stop_at_failure  # type: ignore[attr-defined]
    event.direction = 1.0  # type: ignore[attr-defined]

    edges = np.concatenate(([t_start], schedule.breakpoints(t_start, t_stop), [t_stop]))
    x = x0
    if not (failure_time is not None and stop_at_failure):
        for ta, tb in zip(edges[:-1], edges[1:], strict=True):
            i_start, slope = schedule.piece(ta, tb)
            f, jac = model.make_rhs(params, i_start, slope, ta)
            seg_eval = None
            if grid is not None:
                seg_eval = grid[(grid > ta) & (grid <= tb)]
                seg_eval = (
                    np.append(seg_eval, tb) if seg_eval.size == 0 or seg_eval[-1] < tb else seg_eval
                )

            # Event location costs ~30% of a life; D is monotone, so integrate without it
            # and redo only the one segment whose end crosses the threshold.
            solve = dict(method=method, rtol=rtol, atol=atol, t_eval=seg_eval)
            sol = _solve_segment(f, jac, ta, tb, x, event=None, **solve)
            if failure_time is None and sol.y[2, -1] >= d_fail:
                nfev += sol.nfev
                sol = _solve_segment(f, jac, ta, tb, x, event=event, **solve)
            n_segments += 1
            n_steps += max(len(sol.t) - 1, 0) if seg_eval is None else 0
            nfev += sol.nfev
            njev += sol.njev
            nlu += sol.nlu
            seg_t, seg_x = sol.t, sol.y.T
            if seg_eval is not None:
                # tb was added only to carry the state across; save the grid's points (and
                # the very end of the run)
                assert grid is not None  # seg_eval is set from the grid only
                in_grid = np.isin(seg_t, grid) | (seg_t == t_stop)
                seg_t, seg_x = seg_t[in_grid], seg_x[in_grid]
            else:
                seg_t, seg_x = seg_t[1:], seg_x[1:]
                if max_points_per_segment and seg_t.size > max_points_per_segment:
                    keep = np.unique(
                        np.linspace(0, seg_t.size - 1, max_points_per_segment).astype(int)
                    )
                    seg_t, seg_x = seg_t[keep], seg_x[keep]
            hit = failure_time is None and sol.t_events and sol.t_events[0].size > 0
            if hit:
                failure_time = float(sol.t_events[0][0])
                x_fail = sol.y_events[0][0]
                before, after = seg_t < failure_time, seg_t > failure_time
                if stop_at_failure:
                    after[:] = False
                seg_t = np.concatenate([seg_t[before], [failure_time], seg_t[after]])
                seg_x = np.vstack([seg_x[before], x_fail, seg_x[after]])
            ts.append(seg_t)
            xs.append(seg_x)
            cs.append(i_start + slope * (seg_t - ta))
            if hit and stop_at_failure:
                break
            x = sol.y[:, -1]
    t = np.concatenate(ts)
    states = np.vstack(xs)
    states[:, 2], clip_correction = keep_deterioration_physical(states[:, 2], params.d_max)
    stats = SolverStats(
        method=method,
        rtol=float(rtol),
        n_segments=n_segments,
        n_steps=n_steps,
        nfev=nfev,
        njev=njev,
        nlu=nlu,
        wall_s=time.perf_counter() - wall0,
        max_clip_correction=clip_correction,
    )
    return SimulationResult(
        t, states, params, schedule, threshold, failure_time, stats, np.concatenate(cs)
    )

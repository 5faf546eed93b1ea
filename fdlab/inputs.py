"""Motor-current schedules I(t): step, square, ramps and arbitrary piecewise schedules.

A schedule is piecewise affine in time. It exposes its *breakpoints* (the instants
where the current or its slope jumps) so that the simulator can integrate segment by
segment and never step over a switch. The model assumes no motion reversal, so a
negative current is rejected.

All schedules satisfy :class:`Schedule`; the concrete one is :class:`PiecewiseSchedule`
(optionally periodic), built by :func:`step`, :func:`square`, :func:`ramp` and
:func:`from_arrays`.

A *usage* is an on/off current seen cycle by cycle (:class:`CycleSource`): a fixed
:class:`DutyCycle` (the paper's :data:`FIG10`), the random law :class:`ExponentialSquare`
of Section 2.4 and its seeded realisations (:class:`fdlab.reliability.RandomSquare`).
:func:`usage` builds one by name; :func:`as_cycle_source` reads a hard :func:`square` or
:func:`step` as one.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016 (the inputs of Figs. 5–13, the random usage of
Section 2.4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._choices import INTERPOLATIONS, USAGES, Interpolation, UsageKind
from ._cycles import GivenCycles, cycle_shape
from .params import InputError, check_positive

__all__ = [
    "Schedule",
    "PiecewiseSchedule",
    "INTERPOLATIONS",
    "step",
    "square",
    "ramp",
    "from_arrays",
    "check_current",
    "CycleSource",
    "DutyCycle",
    "FIG10",
    "ExponentialSquare",
    "usage",
    "as_cycle_source",
]

Array = NDArray[np.float64]


def check_current(name: str, value: float) -> float:
    """Return ``value`` as a float if it is a finite current ≥ 0, else raise InputError.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : float
        The current [A].
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a current in [0, inf) A, got {value!r}") from None
    if not math.isfinite(v) or v < 0.0:
        raise InputError(
            f"{name} must be finite and in [0, inf) A (the model assumes no motion reversal), "
            f"got {value!r}"
        )
    return v


@runtime_checkable
class Schedule(Protocol):
    """What the simulator needs from a current schedule."""

    def current(self, t: ArrayLike) -> NDArray[np.float64] | float:
        """Motor current I(t) [A], right-continuous at breakpoints.

        Parameters
        ----------
        t : array_like
            Time [s].
        """

    def breakpoints(self, t_start: float, t_stop: float) -> NDArray[np.float64]:
        """Sorted instants strictly inside ``(t_start, t_stop)`` where I or dI/dt jumps [s].

        Parameters
        ----------
        t_start, t_stop : float
            The window [s].
        """

    def piece(self, t_start: float, t_stop: float) -> tuple[float, float]:
        """``(I(t_start⁺) [A], dI/dt [A/s])`` on a piece with no breakpoint inside.

        Parameters
        ----------
        t_start, t_stop : float
            The piece [s].
        """


@dataclass(frozen=True, eq=False)
class PiecewiseSchedule:
    """Current through knots ``(times, values)``, held or interpolated, optionally periodic.

    Parameters
    ----------
    times : array_like
        Knot instants [s], strictly increasing, starting at 0.
    values : array_like
        Current at each knot [A], finite and ≥ 0.
    interpolation : {"previous", "linear"}
        ``"previous"``: piecewise constant, ``I = values[k]`` on ``[times[k], times[k+1])``.
        ``"linear"``: linear between knots. After the last knot the last value holds,
        unless ``period`` is set.
    period : float, optional
        Repeat the pattern every ``period`` seconds [s]; must exceed ``times[-1]``. For a
        linear periodic schedule the last knot interpolates back to ``values[0]`` at
        ``period``.
    """

    times: NDArray[np.float64]
    values: NDArray[np.float64]
    interpolation: Interpolation = "previous"
    period: float | None = None

    def __post_init__(self) -> None:
        times = np.atleast_1d(np.asarray(self.times, dtype=float))
        values = np.atleast_1d(np.asarray(self.values, dtype=float))
        if times.ndim != 1 or times.shape != values.shape or times.size == 0:
            raise InputError(
                f"times and values must be 1-D arrays of the same non-zero length, got "
                f"shapes {times.shape} and {values.shape}"
            )
        if not np.all(np.isfinite(times)):
            raise InputError("times must be finite")
        if times[0] != 0.0:
            raise InputError(f"times must start at 0 s, got times[0] = {times[0]!r}")
        if np.any(np.diff(times) <= 0):
            raise InputError("times must be strictly increasing")
        for k, v in enumerate(values):
            check_current(f"values[{k}]", v)
        if self.interpolation not in INTERPOLATIONS:
            raise InputError(
                f"interpolation must be one of {INTERPOLATIONS}, got {self.interpolation!r}"
            )
        if self.period is not None:
            period = check_positive("period", self.period)
            if period <= times[-1]:
                raise InputError(
                    f"period must exceed the last knot time {times[-1]!r} s, got {period!r}"
                )
            object.__setattr__(self, "period", period)
        times.setflags(write=False)
        values.setflags(write=False)
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "values", values)

    def _knots(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        if self.period is not None and self.interpolation == "linear":
            return np.append(self.times, self.period), np.append(self.values, self.values[0])
        return self.times, self.values

    def _phase(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        if self.period is None:
            return t
        return np.mod(t, self.period)

    def current(self, t: ArrayLike) -> NDArray[np.float64] | float:
        """Motor current I(t) [A]; zero before t = 0.

        Parameters
        ----------
        t : array_like
            Time [s].
        """
        t_arr = np.asarray(t, dtype=float)
        tau = self._phase(np.maximum(t_arr, 0.0))
        knots_t, knots_v = self._knots()
        if self.interpolation == "previous":
            idx = np.searchsorted(knots_t, tau, side="right") - 1
            out = knots_v[np.clip(idx, 0, knots_v.size - 1)]
        else:
            out = np.interp(tau, knots_t, knots_v)
        out = np.where(t_arr < 0.0, 0.0, out)
        return float(out) if out.ndim == 0 else out

    def breakpoints(self, t_start: float, t_stop: float) -> NDArray[np.float64]:
        """Knot instants strictly inside ``(t_start, t_stop)``, every period [s].

        Parameters
        ----------
        t_start, t_stop : float
            The window [s].
        """
        knots_t, _ = self._knots()
        if self.period is None:
            bp = knots_t
        else:
            first = math.floor(t_start / self.period)
            last = math.ceil(t_stop / self.period)
            cycles = np.arange(first, last + 1, dtype=float)[:, None] * self.period
            bp = (cycles + self.times[None, :]).ravel()
        return np.unique(bp[(bp > t_start) & (bp < t_stop)])

    def piece(self, t_start: float, t_stop: float) -> tuple[float, float]:
        """``(I(t_start⁺) [A], dI/dt [A/s])`` on a piece with no knot inside.

        Parameters
        ----------
        t_start, t_stop : float
            The piece [s].
        """
        # Evaluate strictly inside the piece: at the breakpoint itself, round-off in
        # ``t mod period`` can put t_start on the wrong side of a switch.
        width = t_stop - t_start
        if self.interpolation == "previous" or width <= 0:
            return float(self.current(t_start + 0.5 * width)), 0.0
        i_q1 = float(self.current(t_start + 0.25 * width))
        i_q3 = float(self.current(t_start + 0.75 * width))
        slope = (i_q3 - i_q1) / (0.5 * width)
        return i_q1 - 0.25 * width * slope, slope

    @property
    def max_current(self) -> float:
        """Largest current the schedule ever commands [A]."""
        return float(np.max(self.values))


def step(amplitude: float, t_on: float = 0.0) -> PiecewiseSchedule:
    """Step the current to ``amplitude`` at ``t_on`` (Figs. 5–9: 20 A at 0 s).

    Parameters
    ----------
    amplitude : float
        Current after the step [A], ≥ 0.
    t_on : float
        Instant of the step [s], ≥ 0 (zero current before it).

    Examples
    --------
    >>> s = step(20.0, t_on=2.0)
    >>> s.current([1.0, 2.0]).tolist(), s.breakpoints(0.0, 10.0).tolist()
    ([0.0, 20.0], [2.0])
    """
    amplitude = check_current("amplitude", amplitude)
    if t_on == 0.0:
        return PiecewiseSchedule(np.array([0.0]), np.array([amplitude]))
    t_on = check_positive("t_on", t_on)
    return PiecewiseSchedule(np.array([0.0, t_on]), np.array([0.0, amplitude]))


def square(
    amplitude: float, t_high: float, t_low: float, ramp_time: float = 0.0
) -> PiecewiseSchedule:
    """Periodic on/off current (Fig. 10: 20 A, th = 10000 s, tl = 10 s).

    Parameters
    ----------
    amplitude : float
        Current while on [A], ≥ 0.
    t_high, t_low : float
        On and off durations th, tl [s], > 0. The cycle starts on.
    ramp_time : float
        Optional soft start/stop: the current ramps linearly over ``ramp_time`` [s] at
        each switch (0 = hard square wave). Must not exceed ``t_high`` or ``t_low``.

    Returns
    -------
    PiecewiseSchedule
        Periodic, with period ``t_high + t_low``.

    Examples
    --------
    >>> sq = square(20.0, 100.0, 10.0)
    >>> sq.current([0.0, 99.0, 100.0, 110.0]).tolist()
    [20.0, 20.0, 0.0, 20.0]
    """
    amplitude = check_current("amplitude", amplitude)
    t_high = check_positive("t_high", t_high)
    t_low = check_positive("t_low", t_low)
    if ramp_time == 0.0:
        return PiecewiseSchedule(
            np.array([0.0, t_high]), np.array([amplitude, 0.0]), "previous", t_high + t_low
        )
    ramp_time = check_positive("ramp_time", ramp_time)
    if ramp_time > min(t_high, t_low):
        raise InputError(
            f"ramp_time must be in (0, min(t_high, t_low)] = (0, {min(t_high, t_low)}] s, "
            f"got {ramp_time!r}"
        )
    times = [0.0, ramp_time, t_high, t_high + ramp_time]
    values = [0.0, amplitude, amplitude, 0.0]
    if t_high + ramp_time == t_high + t_low:  # ramp_time == t_low: the off plateau vanishes
        times, values = times[:3], values[:3]
    return PiecewiseSchedule(np.array(times), np.array(values), "linear", t_high + t_low)


def ramp(amplitude: float, t_rise: float, t_start: float = 0.0) -> PiecewiseSchedule:
    """Zero until ``t_start``, then a linear rise to ``amplitude`` over ``t_rise``, then hold.

    Parameters
    ----------
    amplitude : float
        Final current [A], ≥ 0.
    t_rise : float
        Duration of the rise [s], > 0.
    t_start : float
        Start of the rise [s], ≥ 0.
    """
    amplitude = check_current("amplitude", amplitude)
    t_rise = check_positive("t_rise", t_rise)
    if t_start == 0.0:
        return PiecewiseSchedule(np.array([0.0, t_rise]), np.array([0.0, amplitude]), "linear")
    t_start = check_positive("t_start", t_start)
    return PiecewiseSchedule(
        np.array([0.0, t_start, t_start + t_rise]), np.array([0.0, 0.0, amplitude]), "linear"
    )


def from_arrays(
    times: ArrayLike,
    values: ArrayLike,
    interpolation: Interpolation = "previous",
    period: float | None = None,
) -> PiecewiseSchedule:
    """Build a schedule from arrays of knot times and currents.

    Parameters
    ----------
    times : array_like
        Knot instants [s], strictly increasing from 0.
    values : array_like
        Current at each knot [A], ≥ 0.
    interpolation : {"previous", "linear"}
        Held or interpolated between knots (see :class:`PiecewiseSchedule`).
    period : float, optional
        Repeat the pattern every ``period`` [s].
    """
    return PiecewiseSchedule(
        np.asarray(times, dtype=float), np.asarray(values, dtype=float), interpolation, period
    )


# --- usage: on/off duty cycles as cycle sources ---------------------------------------
@runtime_checkable
class CycleSource(Protocol):
    """An on/off usage: ``amplitude`` while on; cycle k is on for th_k, then off for tl_k.

    What the fleet integrators, the closed loop and RUL prediction read a usage through;
    see the module docstring for its three implementations.
    """

    @property
    def amplitude(self) -> float:
        """Current while on [A]."""
        ...

    @property
    def mean_period(self) -> float:
        """Mean on + off duration of a cycle [s] (``inf`` for a constant current)."""
        ...

    def cycles(
        self, k0: int, k1: int, rng: np.random.Generator | None = None, units: int | None = None
    ) -> tuple[Array, Array]:
        """On and off durations ``(th, tl)`` [s] of cycles ``k0 .. k1-1``.

        Shape ``(k1 - k0,)``, or ``(units, k1 - k0)`` with ``units`` (independent draws
        per row where the usage is random).

        Parameters
        ----------
        k0, k1 : int
            First and one-past-last cycle index, ``0 <= k0 <= k1``.
        rng : numpy.random.Generator, optional
            Where a random usage draws from (required for one).
        units : int, optional
            Number of rows (units), each its own draw.
        """


@dataclass(frozen=True)
class DutyCycle(GivenCycles):
    """A fixed on/off current: on ``t_high`` at ``amplitude``, then off ``t_low``, repeated.

    A :class:`Schedule` (the simulator runs it like :func:`square`, which it wraps) and a
    :class:`CycleSource`. ``t_high = inf`` is a constant current (a step from t = 0).

    Parameters
    ----------
    amplitude : float
        Current while on [A], ≥ 0.
    t_high, t_low : float
        On and off durations [s], > 0 (``t_high`` may be ``inf``).
    """

    amplitude: float
    t_high: float
    t_low: float
    schedule: PiecewiseSchedule = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "amplitude", check_current("amplitude", self.amplitude))
        if not (float(self.t_high) > 0.0):  # also rejects NaN
            raise InputError(f"t_high must be in (0, inf] s, got {self.t_high!r}")
        object.__setattr__(self, "t_high", float(self.t_high))
        object.__setattr__(self, "t_low", check_positive("t_low", self.t_low))
        sched = (
            step(self.amplitude)
            if math.isinf(self.t_high)
            else square(self.amplitude, self.t_high, self.t_low)
        )
        object.__setattr__(self, "schedule", sched)

    @property
    def mean_period(self) -> float:
        """``t_high + t_low`` [s]."""
        return self.t_high + self.t_low

    def durations(self, k0: int, k1: int) -> tuple[Array, Array]:
        """``(th, tl)`` [s] of cycles ``k0 .. k1-1``: all equal (read through ``cycles``).

        Parameters
        ----------
        k0, k1 : int
            First and one-past-last cycle index, ``0 <= k0 <= k1``.
        """
        return np.full(k1 - k0, self.t_high), np.full(k1 - k0, self.t_low)

    def current(self, t: ArrayLike) -> NDArray[np.float64] | float:
        """Motor current I(t) [A].

        Parameters
        ----------
        t : array_like
            Time [s].
        """
        return self.schedule.current(t)

    def breakpoints(self, t_start: float, t_stop: float) -> NDArray[np.float64]:
        """Switch instants strictly inside ``(t_start, t_stop)`` [s].

        Parameters
        ----------
        t_start, t_stop : float
            The window [s].
        """
        return self.schedule.breakpoints(t_start, t_stop)

    def piece(self, t_start: float, t_stop: float) -> tuple[float, float]:
        """``(I [A], dI/dt [A/s])`` on a piece with no switch inside.

        Parameters
        ----------
        t_start, t_stop : float
            The piece [s].
        """
        return self.schedule.piece(t_start, t_stop)

    @property
    def max_current(self) -> float:
        """Largest current [A]."""
        return self.amplitude


FIG10 = DutyCycle(20.0, 10000.0, 10.0)
"""The paper's duty cycle (Fig. 10): 20 A on for 10000 s, off for 10 s."""


@dataclass(frozen=True)
class ExponentialSquare:
    """The law of Section 2.4's random usage: ``th ~ Exp(mean_high)``, ``tl ~ Exp(mean_low)``.

    Its :meth:`cycles` draw from ``rng`` (independently per row with ``units``); a seeded
    realisation the simulator can run is :func:`fdlab.reliability.random_square`.

    Parameters
    ----------
    amplitude : float
        Current while on [A].
    mean_high, mean_low : float
        Means of the on and off durations [s].
    """

    amplitude: float = 20.0
    mean_high: float = 10000.0
    mean_low: float = 10.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "amplitude", check_current("amplitude", self.amplitude))
        object.__setattr__(self, "mean_high", check_positive("mean_high", self.mean_high))
        object.__setattr__(self, "mean_low", check_positive("mean_low", self.mean_low))

    @property
    def mean_period(self) -> float:
        """``mean_high + mean_low`` [s]."""
        return self.mean_high + self.mean_low

    def cycles(
        self, k0: int, k1: int, rng: np.random.Generator | None = None, units: int | None = None
    ) -> tuple[Array, Array]:
        """Fresh exponential ``(th, tl)`` [s] for ``k1 - k0`` cycles (``units`` rows).

        Parameters
        ----------
        k0, k1 : int
            First and one-past-last cycle index, ``0 <= k0 <= k1``.
        rng : numpy.random.Generator
            Where the durations are drawn from (required).
        units : int, optional
            Number of rows (units), each its own draw.
        """
        shape = cycle_shape(k0, k1, units)
        if rng is None:
            raise InputError("rng is required to draw cycles of a random usage")
        return rng.exponential(self.mean_high, shape), rng.exponential(self.mean_low, shape)


def usage(
    kind: UsageKind = "square",
    amplitude: float = FIG10.amplitude,
    t_high: float = FIG10.t_high,
    t_low: float = FIG10.t_low,
) -> CycleSource:
    """Build a usage by name.

    Parameters
    ----------
    kind : {"square", "step", "stochastic"}
        A :class:`DutyCycle` (default :data:`FIG10`), a constant ``amplitude``, or an
        :class:`ExponentialSquare` with means ``t_high``, ``t_low``.
    amplitude : float
        Current while on [A].
    t_high, t_low : float
        On and off durations, or their means for ``"stochastic"`` [s].
    """
    if kind not in USAGES:
        raise InputError(f"usage kind must be one of {USAGES}, got {kind!r}")
    if kind == "stochastic":
        return ExponentialSquare(amplitude, t_high, t_low)
    return DutyCycle(amplitude, math.inf if kind == "step" else t_high, t_low)


def as_cycle_source(schedule: object) -> CycleSource | None:
    """Read ``schedule`` as a :class:`CycleSource`, or None if it is not an on/off current.

    A cycle source is returned as is; a :class:`PiecewiseSchedule` that holds one
    current (a :func:`step` at t = 0) or switches between a current and 0 (a hard
    :func:`square`) becomes the equivalent :class:`DutyCycle`.

    Parameters
    ----------
    schedule : object
        A schedule or a cycle source.

    Examples
    --------
    >>> as_cycle_source(square(20.0, 10000.0, 10.0)) == FIG10
    True
    """
    if isinstance(schedule, CycleSource):
        return schedule
    if not isinstance(schedule, PiecewiseSchedule) or schedule.interpolation != "previous":
        return None
    t, v = schedule.times, schedule.values
    if schedule.period is None and t.size == 1:
        return DutyCycle(float(v[0]), math.inf, 1.0)
    if schedule.period is not None and t.size == 2 and v[1] == 0.0 and v[0] > 0.0:
        return DutyCycle(float(v[0]), float(t[1]), schedule.period - t[1])
    return None

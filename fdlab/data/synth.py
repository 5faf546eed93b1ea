"""Drive logs from any scenario, through the sensor model, with a logger's irregular sampling.

The truth is :func:`fdlab.simulate` (the full nonlinear model, eqs. 4, 5, 14, 15)
saved at the logger's sample instants; the readings go through the encoder model
(:func:`fdlab.estimation.corrupt`: Gaussian noise, optional quantisation) plus what real
loggers add: lost rows (dropouts and gaps) and occasional outliers (spikes). The
sampling is what a trigger-on-switch logger records: a row at every switch of the current,
a 1-kHz burst after it, a slow base rate in between.

Same ``rng``, same log (noise first, then outliers, then lost rows, all from one
generator).

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016 (the model of eqs. 4, 5, 14, 15).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .._random import RNGLike
from ..estimation.sensors import DEFAULT_SENSORS, EncoderSpec, corrupt
from ..inputs import Schedule
from ..params import PAPER, DriveParams, check_positive
from ..simulation import simulate
from .schema import DriveLog

__all__ = ["LogSampling", "SyntheticLog", "sample_instants", "synthesize_log", "DEFAULT_SAMPLING"]

Array = NDArray[np.float64]


def _fraction(name: str, value: float) -> float:
    v = float(value)
    if not (math.isfinite(v) and 0.0 <= v < 1.0):
        raise ValueError(f"{name} must be in [0, 1), got {value!r}")
    return v


def _nonneg(name: str, value: float) -> float:
    v = float(value)
    if not (math.isfinite(v) and v >= 0.0):
        raise ValueError(f"{name} must be finite and in [0, inf), got {value!r}")
    return v


@dataclass(frozen=True)
class LogSampling:
    """How the logger samples and what it loses.

    Parameters
    ----------
    burst_rate : float
        Sample rate of the burst after every switch [Hz]; > 0. Default 1 kHz.
    burst_s : float
        Length of that burst [s]; ≥ 0. Default 2 s.
    base_rate : float
        Sample rate between bursts [Hz]; > 0. Default 1 Hz.
    dropout : float
        Probability that a row is lost [–], in [0, 1). The row at a switch is never lost (the
        logger is triggered by it). Default 0.
    gaps_per_hour : float
        Mean number of longer outages per hour of log (Poisson) [1/h]; ≥ 0. Default 0.
    gap_s : float
        Length of each outage [s]; > 0.
    outliers : float
        Probability that a row carries a spike on one speed reading [–], in [0, 1).
        Default 0.
    outlier_sigmas : float
        Size of a spike in standard deviations of that sensor's noise [–] (random sign).
    motor, wheel : bool
        Which encoders the log holds (at least one).
    """

    burst_rate: float = 1000.0
    burst_s: float = 2.0
    base_rate: float = 1.0
    dropout: float = 0.0
    gaps_per_hour: float = 0.0
    gap_s: float = 30.0
    outliers: float = 0.0
    outlier_sigmas: float = 20.0
    motor: bool = True
    wheel: bool = True

    def __post_init__(self) -> None:
        for name in ("burst_rate", "base_rate", "gap_s", "outlier_sigmas"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        for name in ("burst_s", "gaps_per_hour"):
            object.__setattr__(self, name, _nonneg(name, getattr(self, name)))
        for name in ("dropout", "outliers"):
            object.__setattr__(self, name, _fraction(name, getattr(self, name)))
        if not (self.motor or self.wheel):
            raise ValueError("a log needs at least one encoder: motor or wheel must be True")


DEFAULT_SAMPLING = LogSampling()
"""1-kHz bursts of 2 s after every switch, 1 Hz in between, nothing lost."""


def sample_instants(
    schedule: Schedule, t_end: float, sampling: LogSampling = DEFAULT_SAMPLING
) -> tuple[Array, NDArray[np.bool_]]:
    """Draw the logger's sample instants on ``[0, t_end)`` [s] and a mask of the switch rows.

    A row at t = 0 and at every breakpoint of ``schedule``, a burst at ``burst_rate`` for
    ``burst_s`` after it, then ``base_rate`` until the next switch.

    Parameters
    ----------
    schedule : Schedule
        The current; its breakpoints are the switches.
    t_end : float
        End of the log [s], > 0.
    sampling : LogSampling
        The logger's rates.

    Returns
    -------
    t : ndarray
        The sample instants [s], increasing.
    switch : ndarray of bool
        Which of them are at a switch (or t = 0).
    """
    t_end = check_positive("t_end", t_end)
    edges = np.concatenate(([0.0], schedule.breakpoints(0.0, t_end), [t_end]))
    parts, marks = [], []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        burst_end = min(a + sampling.burst_s, b)
        n_burst = int(math.ceil((burst_end - a) * sampling.burst_rate - 1e-9))
        burst = a + np.arange(max(n_burst, 1)) / sampling.burst_rate
        start = a + sampling.burst_s
        n_base = int(math.ceil((b - start) * sampling.base_rate - 1e-9)) if b > start else 0
        base = start + np.arange(max(n_base, 0)) / sampling.base_rate
        seg = np.concatenate((burst, base))
        seg = seg[seg < b]
        parts.append(seg)
        mark = np.zeros(seg.size, dtype=bool)
        mark[0] = True
        marks.append(mark)
    return np.concatenate(parts), np.concatenate(marks)


@dataclass(frozen=True, eq=False)
class SyntheticLog:
    """A log made by :func:`synthesize_log` and the truth behind it.

    Attributes
    ----------
    log : DriveLog
    states : ndarray (n, 3)
        True ``(ω1 [rad/s], ω2 [rad/s], D [–])`` at the log's rows.
    params : DriveParams
        The true unit.
    failure_time : float or None
        True failure time (D̄ = 0.99) if within the log [s].
    sampling : LogSampling
    sensors : EncoderSpec
    """

    log: DriveLog
    states: Array = field(repr=False)
    params: DriveParams
    failure_time: float | None
    sampling: LogSampling
    sensors: EncoderSpec

    @property
    def alpha(self) -> Array:
        """True α at the rows [N·s/m]."""
        return np.asarray(self.params.alpha(self.states[:, 2]), dtype=float)

    @property
    def dbar(self) -> Array:
        """True D̄ at the rows [–]."""
        return self.states[:, 2] / self.params.d_max

    def to_dict(self) -> dict[str, object]:
        """Return the log's summary and how it was made, as JSON-ready values."""
        return {
            "rows": self.log.n,
            "duration_h": self.log.duration / 3600.0,
            "columns": list(self.log.columns),
            "failure_time_h": None if self.failure_time is None else self.failure_time / 3600.0,
            "final_dbar": float(self.dbar[-1]),
            "final_alpha": float(self.alpha[-1]),
            "sampling": dict(self.sampling.__dict__),
            "sensors": dict(self.sensors.__dict__),
        }


def synthesize_log(
    schedule: Schedule,
    *,
    t_end: float | None = None,
    sampling: LogSampling = DEFAULT_SAMPLING,
    sensors: EncoderSpec = DEFAULT_SENSORS,
    params: DriveParams = PAPER,
    rng: RNGLike = None,
    threshold: float = 0.99,
) -> SyntheticLog:
    """Simulate a unit from new and log it as a real logger would.

    Parameters
    ----------
    schedule : Schedule
        The current (step, square, random square, ...) [A].
    t_end : float, optional
        End of the log [s]; default at failure (D̄ = ``threshold``), at most 10,000 h.
    sampling : LogSampling
        Sample instants and what the logger loses.
    sensors : EncoderSpec
        Encoder noise and quantisation; ``sigma_current`` adds noise to the logged current
        (clipped at 0).
    params : DriveParams
        The true unit.
    rng : int, Generator, SeedSequence or None
        Seed of the sensor noise, the outliers and the lost rows.
    threshold : float
        Failure at D̄ ≥ threshold [–] (ends the log when ``t_end`` is None).

    Returns
    -------
    SyntheticLog
    """
    rng = np.random.default_rng(rng)
    if t_end is None:
        life = simulate(schedule, params, threshold=threshold)
        if life.failure_time is None:
            raise ValueError("the unit does not fail within 10,000 h: give t_end")
        t_stop = life.failure_time
    else:
        t_stop = check_positive("t_end", t_end)
    times, switch = sample_instants(schedule, t_stop, sampling)
    res = simulate(
        schedule, params, t_end=t_stop, t_eval=times, threshold=threshold, stop_at_failure=False
    )
    idx = np.searchsorted(res.t, times)
    if not np.array_equal(res.t[np.minimum(idx, res.t.size - 1)], times):
        raise RuntimeError("the simulator did not save the requested sample instants")
    states = res.states[idx]
    z = corrupt(states[:, :2], sensors, rng)
    current = np.asarray(schedule.current(times), dtype=float)
    if sensors.sigma_current > 0.0:
        current = np.maximum(current + sensors.sigma_current * rng.standard_normal(times.size), 0.0)
    cols = [c for c, keep in ((0, sampling.motor), (1, sampling.wheel)) if keep]
    if sampling.outliers > 0.0:
        hit = rng.random(times.size) < sampling.outliers
        which = rng.choice(cols, size=times.size)
        sign = rng.choice((-1.0, 1.0), size=times.size)
        sd = np.sqrt(np.diag(sensors.R))
        for col in cols:
            sel = hit & (which == col)
            z[sel, col] += sign[sel] * sampling.outlier_sigmas * max(sd[col], 1e-3)
    keep = np.ones(times.size, dtype=bool)
    if sampling.dropout > 0.0:
        keep &= rng.random(times.size) >= sampling.dropout
    if sampling.gaps_per_hour > 0.0:
        n_gaps = rng.poisson(sampling.gaps_per_hour * t_stop / 3600.0)
        for g in rng.uniform(0.0, t_stop, n_gaps):
            keep &= ~((times >= g) & (times < g + sampling.gap_s))
    keep |= switch
    log = DriveLog(
        times[keep],
        current[keep],
        z[keep, 0] if sampling.motor else None,
        z[keep, 1] if sampling.wheel else None,
        source="fdlab.data.synthesize_log",
    )
    ft = res.failure_time if res.failure_time is not None and res.failure_time <= t_stop else None
    return SyntheticLog(log, states[keep], params, ft, sampling, sensors)

"""Whole-life tracking: the Fig. 10 duty cycle from new to failure, filtered where it pays.

:class:`LifeScenario` (:data:`LIFE`): the Fig. 10 duty cycle (20 A, on 10000 s, off 10 s)
from new to failure (≈ 96.5 h). Filtering every 1 ms sample of 96 h (3.5·10⁸ samples) is
neither affordable nor useful: the information about α is in the *sharp stages*. After a
switch-on the slip is large and both speeds respond to α (a start-up pins D̄ to σ < 1e-3),
while in the smooth stage the quasi-steady speeds hardly depend on α (∂ω2*/∂α ≈ 4e-3
rad/s per N·s/m against σ = 0.05 rad/s: hours of data give σ(D̄) ≈ 0.07). So the design is

* full rate (every sample) for a window after each switch: ``3·τ2(α̂)`` after a switch-on,
  clipped to ``[window_on_min, window_on_max]`` (the wheel's time constant
  ``τ2 = J2/(r2²·α + B2)`` grows from 0.16 s when new to ~16 s near failure), and
  ``window_off`` after a switch-off;
* in the smooth stage, one *decimated* measurement every ``coarse_interval`` seconds: the
  mean of ``block_samples`` raw samples (a decimation filter; its noise covariance is
  ``R/block_samples``, exact while the speeds are quasi-steady), between which the filter
  coasts with the implicit integrator (:func:`fdlab.estimation.propagate`);
* no filtering at all in the off stage after its window: coast to the next switch.

The truth is co-simulated segment by segment with :func:`fdlab.simulate`, so the
sampling grid can follow the estimator's own α̂.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..inputs import FIG10, Schedule
from ..params import PAPER, DriveParams
from ..simulation import simulate
from .filters import DriveEstimator, FilterConfig, make_prior
from .sensors import DEFAULT_SENSORS, EncoderSpec, corrupt, sample_times
from .track import BLOCK, NONE, RAW, TrackResult, assemble_track

__all__ = ["LifeScenario", "LIFE", "run_life"]


@dataclass(frozen=True)
class LifeScenario:
    """A whole life under a duty cycle, with the sharp-stage/smooth-stage sampling design.

    Parameters
    ----------
    schedule : Schedule
        Current; default :data:`fdlab.inputs.FIG10` (20 A, on 10000 s, off 10 s).
    t_end : float or None
        Stop time [s]; None: at failure (D̄ = 0.99).
    window_on_min, window_on_max : float
        Bounds of the full-rate window after a switch-on [s] (3·τ2(α̂) in between).
    window_off : float
        Full-rate window after a switch-off [s].
    coarse_interval : float
        Spacing of the decimated measurements in the smooth stage [s].
    block_samples : int
        Raw samples averaged into one decimated measurement.
    q_third_coast : float or None
        Random-walk density of the third state during coasts (dt > 20 ms); None: the
        filter's own. For the unknown law the α drift in the smooth stage is ~100×
        slower than during a start-up.
    prior_dbar, prior_sigma_dbar : float
        The filter's belief at t = 0.
    sensors : EncoderSpec
    """

    schedule: Schedule = FIG10
    t_end: float | None = None
    window_on_min: float = 1.0
    window_on_max: float = 10.0
    window_off: float = 0.5
    coarse_interval: float = 1000.0
    block_samples: int = 1000
    q_third_coast: float | None = None
    prior_dbar: float = 0.0
    prior_sigma_dbar: float = 0.1
    sensors: EncoderSpec = DEFAULT_SENSORS


LIFE = LifeScenario()
"""Fig. 10's duty cycle from new to failure with the default sampling design."""


def _tau_wheel(alpha: float, p: DriveParams) -> float:
    return p.J2 / (p.r2**2 * max(alpha, 1e-3) + p.B2)


def run_life(
    config: FilterConfig,
    scenario: LifeScenario = LIFE,
    rng: np.random.Generator | None = None,
    params: DriveParams = PAPER,
    true_params: DriveParams = PAPER,
) -> TrackResult:
    """Track D̄ over a whole life with the sharp-stage/smooth-stage design (module doc)."""
    if rng is None:
        raise ValueError("rng is required (numpy.random.Generator)")
    sc = scenario
    spec = sc.sensors
    sched = sc.schedule
    x0, P0 = make_prior(params, config.formulation, sc.prior_dbar, sc.prior_sigma_dbar)
    est = DriveEstimator(params, config, x0, P0, sensors=spec)
    t_stop = sc.t_end if sc.t_end is not None else 4 * 300 * 3600.0
    x_true = np.zeros(3)
    t = 0.0
    ts, xs, Ps, kinds, nis, truth = [0.0], [est.x], [est.P], [NONE], [math.nan], [x_true.copy()]
    currents = [0.0]
    startup_ends: list[int] = []
    switch_on: list[float] = []
    wall = 0.0
    n_updates = 0
    failure_time = None
    r_block = est.R / sc.block_samples
    while t < t_stop and failure_time is None:
        bps = sched.breakpoints(t, t_stop)
        t_next = float(bps[0]) if bps.size else t_stop
        cur = float(sched.current(t))
        on = cur > 0.0
        # sampling grid of this segment, decided from the estimator's own α̂
        if on:
            win = min(
                max(3.0 * _tau_wheel(est.estimate().alpha, params), sc.window_on_min),
                sc.window_on_max,
            )
        else:
            win = sc.window_off
        win = min(win, t_next - t)
        raw = sample_times(t, t + win, spec)
        raw = raw[raw <= t_next + 1e-12]
        coarse = np.arange(t + win + sc.coarse_interval, t_next - 1e-9, sc.coarse_interval)
        coarse = coarse if on else coarse[:0]
        grid = np.r_[raw, coarse, t_next]
        kind = np.r_[np.full(raw.size, RAW), np.full(coarse.size, BLOCK), NONE]
        grid, idx = np.unique(grid, return_index=True)
        kind = kind[idx]
        res = simulate(
            sched,
            true_params,
            t_start=t,
            t_end=t_next,
            initial_state=x_true,
            t_eval=grid,
            stop_at_failure=True,
        )
        keep = np.searchsorted(res.t, grid)
        ok = keep < res.t.size
        if res.failure_time is not None:
            failure_time = res.failure_time
            ok &= grid <= failure_time
        keep = keep[ok]
        grid, kind = grid[ok], kind[ok]
        states = res.states[keep]
        z = corrupt(states[:, :2], spec, rng)
        n_block = kind == BLOCK
        if n_block.any():  # block means: noise R/N about the (quasi-steady) true speeds
            z[n_block] = states[n_block, :2] + rng.standard_normal((int(n_block.sum()), 2)) * (
                np.sqrt(np.diag(r_block))
            )
        if on:
            switch_on.append(t)
        t_prev = t
        wall0 = time.perf_counter()
        for k in range(grid.size):
            h = grid[k] - t_prev
            if h <= 0:
                continue
            est.predict(cur, h, sc.q_third_coast if h > 0.02 else None)
            if kind[k] == RAW:
                nis.append(est.update(z[k]))
                n_updates += 1
            elif kind[k] == BLOCK:
                nis.append(est.update(z[k], R=r_block))
                n_updates += 1
            else:
                nis.append(math.nan)
            ts.append(grid[k])
            xs.append(est.x)
            Ps.append(est.P)
            kinds.append(int(kind[k]))
            currents.append(cur)
            truth.append(states[k])
            t_prev = grid[k]
            if on and kind[k] == RAW and (k + 1 == grid.size or kind[k + 1] != RAW):
                startup_ends.append(len(ts) - 1)
        wall += time.perf_counter() - wall0
        if res.failure_time is None:
            x_true = res.states[-1].copy()
            # the solver's round-off may leave a stopped roller at −1e-12 rad/s
            x_true[:2] = np.maximum(x_true[:2], 0.0)
        t = t_next
    return assemble_track(
        est,
        ts,
        xs,
        Ps,
        kinds,
        nis,
        np.array(truth),
        true_params,
        wall,
        n_updates,
        failure_time=failure_time,
        startup_ends=np.array(startup_ends, dtype=int),
        switch_on_times=np.array(switch_on),
        current=np.array(currents),
    )

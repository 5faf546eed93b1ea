"""Estimation scenarios: a start-up of a half-worn drive, and a whole life under a duty cycle.

``startup`` (:class:`StartupScenario`): a drive at D̄ = 0.5 (true α = 5) starts from rest
at 20 A; the filter believes it is new (α = 10) with a wide variance. One second of 1 kHz
encoder data. The truth is simulated once; each Monte Carlo run draws new sensor noise.

``life`` (:class:`LifeScenario`): the Fig. 10 duty cycle (20 A, on 10000 s, off 10 s) from
new to failure (≈ 96.5 h). Filtering every 1 ms sample of 96 h (3.5·10⁸ samples) is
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
  coasts with the implicit integrator (:func:`fdlab.discrete.propagate`);
* no filtering at all in the off stage after its window: coast to the next switch.

The truth is co-simulated segment by segment with :func:`fdlab.simulate.simulate`, so the
sampling grid can follow the estimator's own α̂.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .. import inputs, model
from ..inputs import Schedule
from ..params import PAPER, DriveParams
from ..simulation import simulate
from .filters import DriveEstimator, FilterConfig, make_prior
from .sensors import DEFAULT_SENSORS, EncoderSpec, corrupt, sample_times

__all__ = [
    "StartupScenario",
    "LifeScenario",
    "STARTUP",
    "LIFE",
    "TrackResult",
    "startup_truth",
    "run_startup",
    "run_life",
    "truth_in_formulation",
]

Array = NDArray[np.float64]

RAW, BLOCK, NONE = 1, 2, 0


@dataclass(frozen=True)
class StartupScenario:
    """A start-up from rest of a partly worn drive.

    Parameters
    ----------
    dbar_true : float
        True D̄ at the start (0.5: α = 5 for the paper's law).
    current : float
        Step current [A].
    duration : float
        Data length [s].
    prior_dbar, prior_sigma_dbar : float
        The filter's belief (new, σ = 0.5: α = 10 ± 5).
    sensors : EncoderSpec
    q_motor, q_wheel : float
        Torque disturbances acting on the true drive, as white-noise densities on ω̇1, ω̇2
        [(rad/s)²/s] (motor torque ripple, road load). They make the filter's process
        noise Q a real property of the truth, so NEES can be χ²(3): with a deterministic
        truth two of the three error directions carry no error at all. 0 and 0: the
        deterministic simulator is used instead.
    truth_substeps : int
        RK4 sub-steps per sample of the noisy truth (20: 50 µs, much finer than the
        filter's single 1 ms step).
    """

    dbar_true: float = 0.5
    current: float = 20.0
    duration: float = 1.0
    prior_dbar: float = 0.0
    prior_sigma_dbar: float = 0.5
    sensors: EncoderSpec = DEFAULT_SENSORS
    q_motor: float = 1e-2
    q_wheel: float = 1e-4
    truth_substeps: int = 20


@dataclass(frozen=True)
class LifeScenario:
    """A whole life under a duty cycle, with the sharp-stage/smooth-stage sampling design.

    Parameters
    ----------
    schedule : Schedule
        Current; default Fig. 10's ``square(20, 10000, 10)``.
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

    schedule: Schedule = field(default_factory=lambda: inputs.square(20.0, 10000.0, 10.0))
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


STARTUP = StartupScenario()
"""The issue's start-up: D̄ = 0.5, 20 A from rest, prior α = 10 ± 5, 1 s of 1 kHz data."""
LIFE = LifeScenario()
"""Fig. 10's duty cycle from new to failure with the default sampling design."""


@dataclass(frozen=True)
class TrackResult:
    """Estimates against the truth along one run.

    Attributes
    ----------
    t : (n,) [s]; x, x_true : (n, 3) in the filter's formulation; P : (n, 3, 3)
    kind : (n,) int
        0 prediction only, 1 raw sample, 2 decimated (block-mean) measurement.
    nis : (n,)
        NIS of each measurement (NaN where none).
    alpha_hat, alpha_sigma, alpha_true, dbar_hat, dbar_sigma, dbar_true : (n,)
    formulation, filter_kind : str
    wall_s : float
        Filter compute time (truth simulation excluded) [s].
    n_updates : int
    n_gated : int
    failure_time : float or None
        True failure time [s] (life scenario).
    startup_ends : (k,) int
        Indices of the last full-rate sample of each switch-on window (life scenario).
    switch_on_times : (k,)
        Instants of the switch-ons [s] (life scenario).
    current : (n,)
        Current on the interval ending at ``t[k]`` [A] (life scenario).
    """

    t: Array
    x: Array
    P: Array
    x_true: Array
    kind: Array
    nis: Array
    alpha_hat: Array
    alpha_sigma: Array
    alpha_true: Array
    dbar_hat: Array
    dbar_sigma: Array
    dbar_true: Array
    formulation: str
    filter_kind: str
    wall_s: float
    n_updates: int
    n_gated: int
    failure_time: float | None = None
    startup_ends: Array = field(default_factory=lambda: np.zeros(0, dtype=int))
    switch_on_times: Array = field(default_factory=lambda: np.zeros(0))
    current: Array = field(default_factory=lambda: np.zeros(0))

    @property
    def us_per_step(self) -> float:
        """Filter compute per measurement update [µs]."""
        return 1e6 * self.wall_s / max(self.n_updates, 1)

    def nees(self) -> Array:
        """NEES ``(x − x̂)ᵀ P⁻¹ (x − x̂)`` at every instant (see :mod:`fdlab.consistency`)."""
        e = self.x_true - self.x
        return np.einsum("ni,ni->n", e, np.linalg.solve(self.P, e[..., None])[..., 0])

    def dbar_rmse(self) -> float:
        """Time-weighted RMSE of D̄̂ (each estimate held until the next one)."""
        err2 = (self.dbar_hat - self.dbar_true) ** 2
        w = np.diff(self.t, append=self.t[-1])
        if w.sum() <= 0:
            return float(np.sqrt(err2.mean()))
        return float(np.sqrt((err2 * w).sum() / w.sum()))


def truth_in_formulation(states: Array, params: DriveParams, formulation: str) -> Array:
    """True states ``(ω1, ω2, D)`` mapped to the filter's state (third entry α for "unknown")."""
    x = np.array(states, dtype=float, copy=True)
    if formulation == "unknown":
        x[:, 2] = np.asarray(params.alpha(x[:, 2]), dtype=float)
    return x


def _derived(x: Array, P: Array, params: DriveParams, formulation: str) -> tuple[Array, ...]:
    s3 = np.sqrt(np.maximum(P[:, 2, 2], 0.0))
    if formulation == "known":
        alpha = np.asarray(params.wear.alpha(x[:, 2]), dtype=float)
        alpha_sigma = np.abs(np.asarray(params.wear.dalpha_dD(x[:, 2]), dtype=float)) * s3
        return alpha, alpha_sigma, x[:, 2] / params.d_max, s3 / params.d_max
    a0 = params.alpha0
    return x[:, 2], s3, (a0 - x[:, 2]) / a0, s3 / a0


def startup_truth(
    scenario: StartupScenario,
    true_params: DriveParams = PAPER,
    rng: np.random.Generator | list[np.random.Generator] | None = None,
    runs: int = 1,
) -> tuple[Array, Array, Array]:
    """True start-ups: sample times (n,), states (runs, n, 3) ``(ω1, ω2, D)``, current (n,).

    With the scenario's torque disturbances, the truth is integrated by RK4 on
    :func:`fdlab.model.rhs` with ``truth_substeps`` sub-steps per sample and the disturbance
    added on every sub-step (all runs at once); without them, by :func:`fdlab.simulate.simulate`.
    ``rng``: one generator per run (run i's disturbances come from ``rng[i]`` only, so a
    run does not depend on how many are made), or a single generator for all.
    """
    sc = scenario
    ts = sample_times(0.0, sc.duration, sc.sensors)
    d0 = true_params.deterioration_at(sc.dbar_true)
    cur = np.full(ts.size, sc.current)
    if sc.q_motor == 0.0 and sc.q_wheel == 0.0:
        res = simulate(
            inputs.step(sc.current),
            true_params,
            t_end=ts[-1],
            initial_state=(0, 0, d0),
            t_eval=ts,
            stop_at_failure=False,
        )
        states = res.states[np.searchsorted(res.t, ts)]
        return ts, np.broadcast_to(states, (runs,) + states.shape).copy(), cur
    if rng is None:
        raise ValueError("rng is required for a start-up truth with torque disturbances")
    n_sub = int(sc.truth_substeps)
    h = sc.sensors.dt / n_sub
    x = np.zeros((3, runs))
    x[2] = d0
    out = np.empty((runs, ts.size, 3))
    sd = np.sqrt(np.array([sc.q_motor, sc.q_wheel]) * h)[:, None]
    if isinstance(rng, np.random.Generator):
        noise = rng.standard_normal((ts.size * n_sub, 2, runs))
    else:
        if len(rng) != runs:
            raise ValueError(f"need one generator per run: got {len(rng)} for {runs} runs")
        noise = np.stack([g.standard_normal((ts.size * n_sub, 2)) for g in rng], axis=-1)
    j = 0
    for k in range(ts.size):
        for _ in range(n_sub):
            k1 = model.rhs(x, sc.current, true_params)
            k2 = model.rhs(x + 0.5 * h * k1, sc.current, true_params)
            k3 = model.rhs(x + 0.5 * h * k2, sc.current, true_params)
            k4 = model.rhs(x + h * k3, sc.current, true_params)
            x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
            x[:2] += sd * noise[j]
            j += 1
        out[:, k, :] = x.T
    return ts, out, cur


def _assemble(
    est: DriveEstimator,
    ts: list,
    xs: list,
    Ps: list,
    kinds: list,
    nis: list,
    truth: Array,
    true_params: DriveParams,
    wall: float,
    n_updates: int,
    **extra: object,
) -> TrackResult:
    form = est.config.formulation
    x = np.array(xs)
    P = np.array(Ps)
    a, sa, d, sd = _derived(x, P, est.params, form)
    xt = truth_in_formulation(truth, true_params, form)
    return TrackResult(
        t=np.array(ts),
        x=x,
        P=P,
        x_true=xt,
        kind=np.array(kinds, dtype=int),
        nis=np.array(nis, dtype=float),
        alpha_hat=a,
        alpha_sigma=sa,
        alpha_true=np.asarray(true_params.alpha(truth[:, 2]), dtype=float),
        dbar_hat=d,
        dbar_sigma=sd,
        dbar_true=truth[:, 2] / true_params.d_max,
        formulation=form,
        filter_kind=est.config.kind,
        wall_s=wall,
        n_updates=n_updates,
        n_gated=est.n_gated,
        **extra,  # type: ignore[arg-type]
    )


def run_startup(
    config: FilterConfig,
    scenario: StartupScenario = STARTUP,
    rng: np.random.Generator | None = None,
    params: DriveParams = PAPER,
    true_params: DriveParams = PAPER,
    truth: tuple[Array, Array, Array] | None = None,
) -> TrackResult:
    """Filter one start-up; ``truth = (t, states (n, 3), current)`` (else drawn from ``rng``)."""
    if rng is None:
        raise ValueError("rng is required (numpy.random.Generator)")
    if truth is None:
        ts, many, cur = startup_truth(scenario, true_params, rng, 1)
        states = many[0]
    else:
        ts, states, cur = truth
    z = corrupt(states[:, :2], scenario.sensors, rng)
    x0, P0 = make_prior(params, config.formulation, scenario.prior_dbar, scenario.prior_sigma_dbar)
    est = DriveEstimator(params, config, x0, P0, sensors=scenario.sensors)
    xs, Ps, nis = [], [], []
    t_prev = 0.0
    wall0 = time.perf_counter()
    for k in range(ts.size):
        est.predict(float(cur[k]), ts[k] - t_prev)
        nis.append(est.update(z[k]))
        xs.append(est.x)
        Ps.append(est.P)
        t_prev = ts[k]
    wall = time.perf_counter() - wall0
    return _assemble(
        est, list(ts), xs, Ps, [RAW] * ts.size, nis, states, true_params, wall, ts.size
    )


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
    return _assemble(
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

"""Whole lives of the drive under an on/off usage: closed loop, open loop, estimator feedback.

:func:`closed_loop_life` strings the stages of :mod:`fdlab.loop.stages` together: every
on phase starts with a sampled stage (the soft start, until settled), continues
quasi-steady, and every off phase is a sampled stage (the soft stop, or the motor off
with :attr:`AdaptivePolicy.off_phase` ``"switch-off"``). The open-loop baseline is the core
simulator itself (:func:`open_loop_life`). :func:`ukf_feedback` closes the loop on the
filterpy UKF's estimate of D̄ instead of the true state. Each life is a
:class:`LifeResult` (SI inside; hours, km and kJ only in :meth:`LifeResult.to_dict`).

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._choices import FEEDBACKS, Feedback
from .._docs import loop_doc as _doc
from ..estimation.sensors import EncoderSpec
from ..fleet.propagator import ZeroOrderHold
from ..inputs import CycleSource, Schedule, as_cycle_source
from ..params import PAPER, DriveParams
from .noise import averaged_sensors
from .pi import PIController
from .policy import DEFAULT_POLICY, AdaptivePolicy, nominal_speed
from .stages import (
    LoopState,
    RNGLike,
    StageRecord,
    StageTotals,
    re_engage,
    sharp_stage,
    smooth_stage,
)

__all__ = [
    "FEEDBACKS",
    "DbarEstimator",
    "LifeResult",
    "closed_loop_life",
    "open_loop_life",
    "ukf_feedback",
]

Array = NDArray[np.float64]

DbarEstimator = Callable[[StageRecord, float, np.random.Generator], float]
"""``estimator(record, current estimate, rng) -> D̄̂``: called after each start stage."""

_HOUR, _KM, _KJ = 3600.0, 1e3, 1e3


@dataclass(frozen=True)
class LifeResult:
    """One life of the drive under a usage, open or closed loop (SI units).

    Parameters
    ----------
    label : str
        Name of the run (plots, tables).
    life : float or None
        Failure time (D̄ ≥ threshold) [s]; None if it did not fail within the horizon.
    end_time : float
        Simulated time [s].
    distance : float
        Wheel distance ``∫v2 dt`` [m].
    energy : float
        Converted energy ``∫Km·I·ω1 dt`` [J] (Table 2's ``Pmotor``; the motor model has no
        winding resistance, so this is the electrical energy).
    mean_cycle : float
        Mean on+off period of the usage [s].
    rms_speed_error : float
        RMS of ``v_nominal − v2`` over the on phases [m/s] (what the user loses to
        derating and soft starts; for the open loop: to its falling speed).
    sharp_wear_fraction : float
        Share of the deterioration accumulated in the sampled (sharp) stages [–] (NaN for
        the open loop).
    cycles : int
        On phases started.
    off_phase_current_mean : float
        Mean motor current over all off phases [A] (what holding the roller in step with
        the coasting wheel costs; 0 when the motor is off).
    off_phase_energy : float
        Converted energy in the off phases [J].
    history : mapping of str to numpy.ndarray
        Closed loop, per cycle: ``t`` (start) [s], ``dbar`` (true at start) [–],
        ``dbar_feedback`` (what the loop used) [–], ``i_max`` [A], ``v_ref`` [m/s].
        Open loop: the simulator's saved ``t`` [s] and ``dbar`` [–].
    wall_time : float
        Wall-clock time of the simulation [s].
    """

    label: str
    life: float | None
    end_time: float
    distance: float
    energy: float
    mean_cycle: float
    rms_speed_error: float
    sharp_wear_fraction: float
    cycles: int
    off_phase_current_mean: float
    off_phase_energy: float
    history: Mapping[str, Array] = field(default_factory=dict, repr=False, compare=False)
    wall_time: float = field(default=0.0, compare=False)

    @property
    def distance_per_cycle(self) -> float:
        """Distance per mean usage cycle [m]: ``distance / (end_time / mean_cycle)``."""
        n = self.end_time / self.mean_cycle
        return self.distance / n if n > 0 else math.nan

    @property
    def energy_per_distance(self) -> float:
        """Converted energy per distance [J/m] (numerically equal to kJ/km)."""
        return self.energy / self.distance if self.distance > 0 else math.nan

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON view: display units in keys ending ``_h``, ``_km``, ``_kJ``, ``_A``."""
        return {
            "life_h": None if self.life is None else self.life / _HOUR,
            "end_time_h": self.end_time / _HOUR,
            "distance_km": self.distance / _KM,
            "distance_per_cycle_km": self.distance_per_cycle / _KM,
            "energy_kJ": self.energy / _KJ,
            "rms_error_mps": self.rms_speed_error,
            "sharp_wear_fraction": self.sharp_wear_fraction,
            "cycles": self.cycles,
            "wall_s": self.wall_time,
            "energy_per_km_kJ": self.energy_per_distance,
            "off_phase_current_mean_A": self.off_phase_current_mean,
            "off_phase_energy_kJ": self.off_phase_energy / _KJ,
        }


def _cycle_source(usage: Schedule) -> CycleSource:
    src = as_cycle_source(usage)
    if src is None:
        raise ValueError(
            "usage must be an on/off current (fdlab.inputs.FIG10, fdlab.inputs.DutyCycle, a "
            "hard fdlab.inputs.square or fdlab.reliability.random_square)"
        )
    return src


@_doc
def closed_loop_life(
    usage: Schedule,
    ctrl: PIController,
    policy: AdaptivePolicy = DEFAULT_POLICY,
    *,
    feedback: Feedback = "true",
    v_nominal: float | None = None,
    estimator: DbarEstimator | None = None,
    sensors: EncoderSpec | None = None,
    rng: RNGLike = None,
    threshold: float = 0.99,
    horizon: float = 3000.0 * _HOUR,
    settle: tuple[float, float] = (2e-3, 1.0),
    max_start: float = 180.0,
    label: str | None = None,
    progress: bool = False,
    params: DriveParams = PAPER,
) -> LifeResult:
    """Simulate the closed loop over a whole life under an on/off usage.

    Every on phase starts with a sampled stage (the soft start, until settled, at most
    ``max_start``), continues quasi-steady (:func:`fdlab.loop.smooth_stage`), and every
    off phase is a sampled stage with target speed 0: the soft stop (``policy.off_phase
    == "track"``) or the motor off, ``I = 0`` (``"switch-off"``; the next start then
    re-engages from the wheel's remaining speed, :func:`fdlab.loop.re_engage`).

    Parameters
    ----------
    usage : Schedule
        An on/off current (:data:`fdlab.inputs.FIG10`, ``inputs.square(20, th, tl)`` or
        :func:`fdlab.reliability.random_square`); only its timing is used: "on" asks for
        ``v_nominal``, "off" for 0.
    {speed_ctrl}
    policy : AdaptivePolicy
        The adaptation (derating, soft stages, off phase).
    feedback : {"true", "estimated"}
        The D̄ the adaptation uses: the true state, or the estimate of ``estimator``.
    v_nominal : float, optional
        Speed asked for while on [m/s]; default the open loop's steady v2 of a new drive
        at the usage's amplitude (:func:`fdlab.loop.nominal_speed`).
    estimator : callable, optional
        For ``feedback="estimated"``: ``estimator(record, current_estimate, rng) -> D̄̂``
        called after each start stage with its samples; default :func:`ukf_feedback`.
    sensors : EncoderSpec, optional
        Encoder noise on the speed the controller measures (averaged over a controller
        sample); default: exact for ``"true"``, the 1-kHz default encoder for
        ``"estimated"``.
    rng : int, numpy.random.Generator, numpy.random.SeedSequence or None
        Randomness of the measurement noise (normalised with
        :func:`numpy.random.default_rng`); unused without noise.
    {threshold}
    horizon : float
        Longest simulated time [s] (default 3000 h).
    settle : (float, float)
        ``(tol [m/s], hold [s])``: when a start stage hands over to the smooth stage.
    max_start : float
        Longest sampled start stage [s].
    label : str, optional
        Name of the result (plots, tables).
    progress : bool
        Show a tqdm bar of D̄ on stderr.
    {params}

    Returns
    -------
    LifeResult
        The life, with one history row per cycle.
    """
    if feedback not in FEEDBACKS:
        raise ValueError(f"feedback must be one of {FEEDBACKS}, got {feedback!r}")
    wall0 = time.perf_counter()
    src = _cycle_source(usage)
    period = float(src.mean_period)
    v0 = nominal_speed(src.amplitude, params=params) if v_nominal is None else float(v_nominal)
    gen = np.random.default_rng(rng)
    if feedback == "estimated":
        from ..estimation.sensors import DEFAULT_SENSORS

        sensors = averaged_sensors(DEFAULT_SENSORS if sensors is None else sensors, ctrl.dt)
        estimator = estimator or ukf_feedback(sensors, ctrl.dt, params=params)
    elif sensors is not None:
        sensors = averaged_sensors(sensors, ctrl.dt)
    sigma_speed = 0.0 if sensors is None else params.r2 * sensors.sigma_wheel
    switch_off = policy.off_phase == "switch-off"
    d_fail = threshold * params.d_max
    zoh = ZeroOrderHold(params, ctrl.dt)
    common: dict[str, Any] = dict(d_fail=d_fail, sensors=sensors, rng=gen, zoh=zoh, params=params)
    tot = off = StageTotals()
    state = LoopState()
    dbar_hat = 0.0
    hist: dict[str, list[float]] = {k: [] for k in ("t", "dbar", "dbar_feedback", "i_max", "v_ref")}
    fail_t = None
    n_cyc = k0 = 0
    decel = policy.decel_limit(v0, params=params)
    label = label or f"closed loop ({feedback} D̄)"
    bar = _progress_bar(label, threshold) if progress else None
    while fail_t is None and state.t < horizon:
        ths, tls = src.cycles(k0, k0 + 64)
        k0 += 64
        for th, tl in zip(ths, tls, strict=True):
            n_cyc += 1
            t_on_end = state.t + th
            x = state.deterioration / params.d_max if feedback == "true" else dbar_hat
            target = policy.speed_reference(v0, x)
            i_max = policy.i_max(x)
            for key, val in zip(
                hist, (state.t, state.deterioration / params.d_max, x, i_max, target), strict=True
            ):
                hist[key].append(val)
            if switch_off:
                state = re_engage(state, ctrl, params=params)
            res = sharp_stage(
                state,
                ctrl,
                target=target,
                duration=min(th, max_start),
                i_max=i_max,
                rate_up=policy.accel_limit(x),
                rate_down=decel,
                goal=v0,
                settle=settle,
                record=feedback == "estimated",
                **common,
            )
            state, fail_t, tot = res.state, res.failure_time, tot + res.totals
            if fail_t is not None:
                break
            if estimator is not None and res.record is not None:
                dbar_hat = float(estimator(res.record, dbar_hat, gen))
            remaining = min(t_on_end, horizon) - state.t
            if remaining > 1e-9:
                res = smooth_stage(
                    state,
                    ctrl,
                    policy,
                    duration=remaining,
                    v_nominal=v0,
                    dbar_feedback=None if feedback == "true" else dbar_hat,
                    d_fail=d_fail,
                    sigma_speed=sigma_speed,
                    params=params,
                )
                state, fail_t, tot = res.state, res.failure_time, tot + res.totals
                if fail_t is not None:
                    break
            x = state.deterioration / params.d_max if feedback == "true" else dbar_hat
            res = sharp_stage(
                state,
                ctrl,
                target=0.0,
                duration=tl,
                i_max=0.0 if switch_off else policy.i_max(x),
                rate_up=policy.accel_limit(x),
                rate_down=decel,
                **common,
            )
            state, fail_t = res.state, res.failure_time
            tot, off = tot + res.totals, off + res.totals
            if bar is not None:
                bar.update(round(100 * state.deterioration / params.d_max) - bar.n)
            if fail_t is not None or state.t >= horizon:
                break
    if bar is not None:
        bar.close()
    end_t = fail_t if fail_t is not None else state.t
    return LifeResult(
        label=label,
        life=fail_t,
        end_time=end_t,
        distance=tot.distance,
        energy=tot.energy,
        mean_cycle=period,
        rms_speed_error=(
            math.sqrt(tot.goal_error / tot.goal_time) if tot.goal_time > 0 else math.nan
        ),
        sharp_wear_fraction=tot.sharp_wear / tot.wear if tot.wear > 0 else 0.0,
        cycles=n_cyc,
        off_phase_current_mean=off.mean_current if off.duration > 0 else 0.0,
        off_phase_energy=off.energy,
        history={k: np.asarray(v) for k, v in hist.items()},
        wall_time=time.perf_counter() - wall0,
    )


def _progress_bar(label: str, threshold: float) -> Any:
    """Return a tqdm bar over D̄ in percent, on stderr."""
    from tqdm.auto import tqdm

    return tqdm(total=round(100 * threshold), unit="% D̄", desc=label, leave=False)


@_doc
def ukf_feedback(
    sensors: EncoderSpec,
    dt: float,
    *,
    window: float = 2.0,
    q_alpha: float = 1e-7,
    sigma_dbar0: float = 0.3,
    params: DriveParams = PAPER,
) -> DbarEstimator:
    """Return a D̄̂ estimator built on :class:`fdlab.estimation.DriveEstimator` (filterpy UKF).

    After each start stage the UKF (unknown wear law, state α) is run over its first
    ``window`` seconds of encoder readings (the soft start's acceleration makes the slip,
    hence α, visible, eq. 24). Between windows the filter keeps only its belief about α:
    α̂ and its variance, grown by the random-walk density ``q_alpha`` over the elapsed
    time; the speeds are re-initialised from the first reading of each window.
    ``D̄̂ = (α(0) − α̂)/α(0)`` (eq. 26).

    Parameters
    ----------
    sensors : EncoderSpec
        The encoders as read at the controller rate (:func:`fdlab.loop.averaged_sensors`).
    {dt}
    window : float
        Length of each start's window the filter reads [s].
    q_alpha : float
        Random-walk density of α [(N·s/m)²/s].
    sigma_dbar0 : float
        Prior standard deviation of D̄ [–] of the new drive.
    params : DriveParams
        The drive (Table 3) the filter assumes.

    Returns
    -------
    callable
        ``estimator(record, current_estimate, rng) -> D̄̂`` for :func:`closed_loop_life`.
        It keeps its belief between calls: use one per life.
    """
    from ..estimation.filters import DriveEstimator, FilterConfig
    from ..estimation.sensors import corrupt

    config = FilterConfig("ukf", "unknown", q_third=q_alpha)
    belief = {"alpha": params.alpha0, "var": (sigma_dbar0 * params.alpha0) ** 2, "t": 0.0}
    n_win = max(int(round(window / dt)), 2)

    def update(rec: StageRecord, dbar_hat: float, rng: np.random.Generator) -> float:
        n = min(n_win, rec.t.size)
        if n < 2:
            return dbar_hat
        z = corrupt(np.column_stack([rec.omega_motor[:n], rec.omega_wheel[:n]]), sensors, rng)
        var = belief["var"] + q_alpha * max(rec.t[0] - belief["t"], 0.0)
        x0 = [z[0, 0], z[0, 1], belief["alpha"]]
        P0 = np.diag([sensors.R[0, 0], sensors.R[1, 1], var])
        est = DriveEstimator(config, x0, P0, params=params, sensors=sensors, t0=float(rec.t[0]))
        e = None
        for j in range(1, n):
            e = est.step(z[j], float(rec.current[j - 1]), dt)
        assert e is not None  # n ≥ 2
        belief.update(alpha=max(e.alpha, 1e-6), var=e.alpha_sigma**2, t=float(rec.t[n - 1]))
        return float(min(max(e.dbar, 0.0), 1.0))

    return update


@_doc
def open_loop_life(
    usage: Schedule, *, threshold: float = 0.99, params: DriveParams = PAPER
) -> LifeResult:
    """Run the open-loop baseline: the usage's current applied directly (:func:`fdlab.simulate`).

    Parameters
    ----------
    usage : Schedule
        An on/off current (see :func:`closed_loop_life`).
    {threshold params}

    Returns
    -------
    LifeResult
        The life; its history is the simulator's saved ``t`` and ``dbar``.
    """
    from ..simulation import simulate

    wall0 = time.perf_counter()
    src = _cycle_source(usage)
    period = float(src.mean_period)
    v0 = nominal_speed(src.amplitude, params=params)
    res = simulate(usage, params=params, threshold=threshold)
    # The simulator saves every segment end and the current is piecewise constant, so on
    # each saved interval the current is its value at the midpoint (the value at a switch
    # instant belongs to the next segment); speeds are integrated by the trapezoid rule.
    t, w1, v2 = res.t, res.omega_motor, params.r2 * res.omega_wheel
    h = np.diff(t)
    i_mid = np.asarray(usage.current(0.5 * (t[1:] + t[:-1])), dtype=float)
    on = i_mid > 0

    def mid(y: Array) -> Array:
        return 0.5 * (y[1:] + y[:-1])

    power = params.Km * i_mid * mid(w1)
    off_time = float(np.sum(~on * h))
    end = res.failure_time if res.failure_time is not None else float(t[-1])
    return LifeResult(
        label="open loop",
        life=res.failure_time,
        end_time=end,
        distance=float(np.sum(mid(v2) * h)),
        energy=float(np.sum(power * h)),
        mean_cycle=period,
        rms_speed_error=float(math.sqrt(np.sum(on * mid((v0 - v2) ** 2) * h) / np.sum(on * h))),
        sharp_wear_fraction=math.nan,
        cycles=int(math.ceil(end / period)),
        off_phase_current_mean=float(np.sum(~on * i_mid * h) / off_time) if off_time else 0.0,
        off_phase_energy=float(np.sum(~on * power * h)),
        history={"t": np.asarray(t), "dbar": np.asarray(res.dbar)},
        wall_time=time.perf_counter() - wall0,
    )

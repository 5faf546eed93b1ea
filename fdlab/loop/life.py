"""Whole lives of the drive under an on/off usage: closed loop, open loop, estimator feedback.

:func:`closed_loop_life` strings the stages of :mod:`fdlab.loop.stages` together: every
on phase starts with a sampled stage (the soft start, until settled), continues
quasi-steady, and every off phase is a sampled stage (the soft stop). The open-loop
baseline is the core simulator itself (:func:`open_loop_life`). :func:`ukf_feedback`
closes the loop on the filterpy UKF's estimate of D̄ instead of the true state. Each life
is a :class:`LifeResult`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .._choices import FEEDBACKS
from ..estimation.sensors import EncoderSpec
from ..fleet.propagator import ZeroOrderHold
from ..inputs import CycleSource, Schedule, as_cycle_source
from ..params import PAPER, DriveParams
from .pi import PIController
from .policy import AdaptivePolicy, nominal_speed
from .stages import (
    LoopState,
    StageRecord,
    _Totals,
    averaged_sensors,
    sharp_stage,
    smooth_stage,
)

__all__ = [
    "FEEDBACKS",
    "LifeResult",
    "closed_loop_life",
    "open_loop_life",
    "ukf_feedback",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class LifeResult:
    """One life of the drive under a usage, open or closed loop.

    Attributes
    ----------
    life_h : float or None
        Failure time (D̄ ≥ threshold) [h]; None if it did not fail within the horizon.
    end_time_h : float
        Simulated time [h].
    distance_km, energy_kJ : float
        Wheel distance ``∫v2 dt`` [km] and converted energy ``∫Km·I·ω1 dt`` [kJ] (the motor
        model has no winding resistance, so this is the electrical energy).
    mean_cycle_s : float
        Mean on+off period of the usage [s].
    distance_per_cycle_km : float
        ``distance / (end_time / mean_cycle)`` [km], the mean speed times the period.
    rms_error_mps : float
        RMS of ``v_nominal − v2`` over the on phases [m/s] (what the user loses to derating
        and soft starts; for the open loop: to its falling speed).
    sharp_wear_fraction : float
        Share of the deterioration accumulated in the sampled (sharp) stages.
    cycles : int
        On phases started.
    history : dict of arrays
        Per cycle: ``t_h`` (start), ``dbar`` (true at start), ``dbar_feedback`` (what the
        loop used), ``i_max`` [A], ``v_ref`` [m/s].
    wall_s : float
        Wall-clock time of the simulation [s].
    """

    label: str
    life_h: float | None
    end_time_h: float
    distance_km: float
    energy_kJ: float
    mean_cycle_s: float
    rms_error_mps: float
    sharp_wear_fraction: float
    cycles: int
    history: dict[str, Array] = field(default_factory=dict, repr=False)
    wall_s: float = 0.0

    @property
    def distance_per_cycle_km(self) -> float:
        n = self.end_time_h * 3600.0 / self.mean_cycle_s
        return self.distance_km / n if n > 0 else math.nan

    def as_dict(self) -> dict[str, object]:
        return {
            "life_h": self.life_h,
            "end_time_h": self.end_time_h,
            "distance_km": self.distance_km,
            "distance_per_cycle_km": self.distance_per_cycle_km,
            "energy_kJ": self.energy_kJ,
            "rms_error_mps": self.rms_error_mps,
            "sharp_wear_fraction": self.sharp_wear_fraction,
            "cycles": self.cycles,
            "wall_s": self.wall_s,
        }


def _cycle_source(usage: Schedule) -> CycleSource:
    src = as_cycle_source(usage)
    if src is None:
        raise ValueError(
            "usage must be an on/off current (fdlab.inputs.FIG10, fdlab.inputs.DutyCycle, a "
            "hard fdlab.inputs.square or fdlab.reliability.random_square)"
        )
    return src


def closed_loop_life(
    usage: Schedule,
    ctrl: PIController,
    policy: AdaptivePolicy,
    params: DriveParams = PAPER,
    *,
    feedback: str = "true",
    v_nominal: float | None = None,
    estimator: Callable[..., object] | None = None,
    sensors: EncoderSpec | None = None,
    seed: int = 0,
    threshold: float = 0.99,
    max_time_h: float = 3000.0,
    settle: tuple[float, float] = (2e-3, 1.0),
    max_start_s: float = 180.0,
    label: str | None = None,
) -> LifeResult:
    """Simulate the closed loop over a whole life under an on/off usage.

    Every on phase starts with a sampled stage (the soft start, until settled, at most
    ``max_start_s``), continues quasi-steady (:func:`smooth_stage`), and every off phase
    is a sampled stage (the soft stop) with target speed 0.

    Parameters
    ----------
    usage : Schedule
        An on/off current (:data:`fdlab.inputs.FIG10`, ``inputs.square(20, th, tl)`` or
        :func:`fdlab.reliability.random_square`);
        only its timing is used: "on" asks for ``v_nominal``, "off" for 0.
    ctrl : PIController
    policy : AdaptivePolicy
    params : DriveParams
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
    seed : int
        Seed of the measurement noise.
    threshold : float
        Failure at D̄ ≥ threshold.
    max_time_h : float
        Horizon [h].
    settle : (tol [m/s], hold [s])
        When a start stage hands over to the quasi-steady smooth stage.
    max_start_s : float
        Longest sampled start stage [s].
    label : str, optional
        Name of the result (plots, tables).
    """
    if feedback not in FEEDBACKS:
        raise ValueError(f"feedback must be one of {FEEDBACKS}, got {feedback!r}")
    wall0 = time.perf_counter()
    src = _cycle_source(usage)
    period = float(src.mean_period)
    v0 = nominal_speed(src.amplitude, params) if v_nominal is None else float(v_nominal)
    rng = np.random.default_rng(seed)
    if feedback == "estimated":
        from ..estimation.sensors import DEFAULT_SENSORS

        sensors = averaged_sensors(DEFAULT_SENSORS if sensors is None else sensors, ctrl.dt)
        estimator = estimator or ukf_feedback(params, sensors, ctrl.dt)
    elif sensors is not None:
        sensors = averaged_sensors(sensors, ctrl.dt)
    d_fail = threshold * params.d_max
    horizon = max_time_h * 3600.0
    tot = _Totals()
    disc = ZeroOrderHold(params, ctrl.dt)
    state = LoopState()
    dbar_hat = 0.0
    hist: dict[str, list[float]] = {
        k: [] for k in ("t_h", "dbar", "dbar_feedback", "i_max", "v_ref")
    }
    fail_t = None
    n_cyc = 0
    k0 = 0
    decel = policy.decel_limit(v0, params)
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
                hist,
                (state.t / 3600, state.deterioration / params.d_max, x, i_max, target),
                strict=True,
            ):
                hist[key].append(val)
            state, rec, fail_t = sharp_stage(
                state,
                ctrl,
                params,
                target=target,
                duration=min(th, max_start_s),
                i_max=i_max,
                rate_up=policy.accel_limit(x),
                rate_down=decel,
                goal=v0,
                settle=settle,
                d_fail=d_fail,
                sensors=sensors,
                rng=rng,
                record=feedback == "estimated",
                disc=disc,
                _totals=tot,
            )
            if fail_t is not None:
                break
            if feedback == "estimated" and rec is not None:
                dbar_hat = float(estimator(rec, dbar_hat, rng))  # type: ignore[misc, arg-type]
            remaining = min(t_on_end, horizon) - state.t
            if remaining > 1e-9:
                xs = None if feedback == "true" else dbar_hat
                state, fail_t, _ = smooth_stage(
                    state,
                    ctrl,
                    policy,
                    params,
                    duration=remaining,
                    v_nominal=v0,
                    dbar_feedback=xs,
                    d_fail=d_fail,
                    sigma_speed=0.0 if sensors is None else params.r2 * sensors.sigma_wheel,
                    _totals=tot,
                )
                if fail_t is not None:
                    break
            x = state.deterioration / params.d_max if feedback == "true" else dbar_hat
            state, _, fail_t = sharp_stage(
                state,
                ctrl,
                params,
                target=0.0,
                duration=tl,
                i_max=policy.i_max(x),
                rate_up=policy.accel_limit(x),
                rate_down=decel,
                d_fail=d_fail,
                sensors=sensors,
                rng=rng,
                disc=disc,
                _totals=tot,
            )
            if fail_t is not None or state.t >= horizon:
                break
    end_t = fail_t if fail_t is not None else state.t
    return LifeResult(
        label=label or f"closed loop ({feedback} D̄)",
        life_h=None if fail_t is None else fail_t / 3600.0,
        end_time_h=end_t / 3600.0,
        distance_km=tot.distance / 1e3,
        energy_kJ=tot.energy / 1e3,
        mean_cycle_s=period,
        rms_error_mps=math.sqrt(tot.ise_goal / tot.on_time) if tot.on_time > 0 else math.nan,
        sharp_wear_fraction=tot.sharp_wear / tot.wear if tot.wear > 0 else 0.0,
        cycles=n_cyc,
        history={k: np.asarray(v) for k, v in hist.items()},
        wall_s=time.perf_counter() - wall0,
    )


def ukf_feedback(
    params: DriveParams,
    sensors: EncoderSpec,
    dt: float,
    *,
    window: float = 2.0,
    q_alpha: float = 1e-7,
    sigma_dbar0: float = 0.3,
) -> Callable[[StageRecord, float, np.random.Generator], float]:
    """D̄̂ from :class:`fdlab.estimation.DriveEstimator` (filterpy UKF, unknown wear law).

    After each start stage the UKF is run over its first ``window`` seconds of encoder
    readings (the soft start's acceleration makes the slip, hence α, visible, eq. 24).
    Between windows the filter keeps only its belief about α: α̂ and its variance, grown by
    the random-walk density ``q_alpha`` [(N·s/m)²/s] over the elapsed time; the speeds are
    re-initialised from the first reading of each window. Returns a callable for
    :func:`closed_loop_life`.
    """
    from ..estimation.filters import DriveEstimator, FilterConfig

    config = FilterConfig("ukf", "unknown", q_third=q_alpha)
    belief = {"alpha": params.alpha0, "var": (sigma_dbar0 * params.alpha0) ** 2, "t": 0.0}
    n_win = max(int(round(window / dt)), 2)

    def update(rec: StageRecord, dbar_hat: float, rng: np.random.Generator) -> float:
        from ..estimation.sensors import corrupt

        n = min(n_win, rec.t.size)
        if n < 2:
            return dbar_hat
        z = corrupt(np.column_stack([rec.omega_motor[:n], rec.omega_wheel[:n]]), sensors, rng)
        var = belief["var"] + q_alpha * max(rec.t[0] - belief["t"], 0.0)
        x0 = [z[0, 0], z[0, 1], belief["alpha"]]
        P0 = np.diag([sensors.R[0, 0], sensors.R[1, 1], var])
        est = DriveEstimator(params, config, x0, P0, sensors=sensors, t0=float(rec.t[0]))
        for j in range(1, n):
            e = est.step(z[j], float(rec.current[j - 1]), dt)
        belief.update(alpha=max(e.alpha, 1e-6), var=e.alpha_sigma**2, t=float(rec.t[n - 1]))
        return float(min(max(e.dbar, 0.0), 1.0))

    return update


def open_loop_life(
    usage: Schedule, params: DriveParams = PAPER, *, threshold: float = 0.99
) -> LifeResult:
    """The open-loop baseline: the usage's current applied directly (:func:`fdlab.simulate`)."""
    from ..simulation import simulate

    wall0 = time.perf_counter()
    src = _cycle_source(usage)
    period = float(src.mean_period)
    v0 = nominal_speed(src.amplitude, params)
    res = simulate(usage, params, threshold=threshold)
    # The simulator saves every segment end and the current is piecewise constant, so on
    # each saved interval the current is its value at the midpoint (the value at a switch
    # instant belongs to the next segment); speeds are integrated by the trapezoid rule.
    t, w1, v2 = res.t, res.omega_motor, params.r2 * res.omega_wheel
    h = np.diff(t)
    i_mid = np.asarray(usage.current(0.5 * (t[1:] + t[:-1])), dtype=float)
    on = i_mid > 0
    mid = lambda y: 0.5 * (y[1:] + y[:-1])  # noqa: E731
    end = res.failure_time if res.failure_time is not None else float(t[-1])
    return LifeResult(
        label="open loop",
        life_h=res.failure_time_h,
        end_time_h=end / 3600.0,
        distance_km=float(np.sum(mid(v2) * h)) / 1e3,
        energy_kJ=float(np.sum(params.Km * i_mid * mid(w1) * h)) / 1e3,
        mean_cycle_s=period,
        rms_error_mps=float(math.sqrt(np.sum(on * mid((v0 - v2) ** 2) * h) / np.sum(on * h))),
        sharp_wear_fraction=math.nan,
        cycles=int(math.ceil(end / period)),
        wall_s=time.perf_counter() - wall0,
    )

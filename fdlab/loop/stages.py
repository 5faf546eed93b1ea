"""The engine of the closed-loop simulator: sampled sharp stages and quasi-steady smooth stages.

A sampled loop at 100 Hz over a 300-h life is 10⁸ controller steps, far too many for a
solve_ivp call per sample. The drive has two time scales (the mechanics settle in
seconds, D moves over hours), and so does this simulator:

* **Sharp stages** (every start and every off phase, seconds): the discrete controller
  runs sample by sample against the drive (:func:`sharp_stage`). Over one sample the
  current is held (zero-order hold) and α is frozen at its value at the sample start, so
  the mechanics (eqs. 4–5) are linear and are advanced *exactly* with a matrix
  exponential, and the wear of the sample, ``ΔD = c·α·∫Δv² dt`` (eqs. 13–14), the
  distance ``r2·∫ω2 dt`` and the energy ``Km·I·∫ω1 dt`` (Table 2) are exact
  quadratic/linear integrals of the same exponential (:class:`fdlab.fleet.ZeroOrderHold`,
  the fleet integrator's propagator). The only nonlinearity, α(D) (eq. 15), is thus
  followed sample by sample; tests replay the controller's current through
  :func:`fdlab.simulate` (solve_ivp) to confirm it.
* **Smooth stage** (the rest of each on phase, hours): once the loop has settled, v2
  sits on its reference, so the mechanics are quasi-steady and the current is the one
  that holds the reference (:func:`fdlab.loop.steady_current`, the inverse of
  :func:`fdlab.model.steady_state`), capped by ``I_max(D̄)``. Then only D (plus distance,
  energy, charge and tracking error) is integrated, a smooth ODE (solve_ivp, LSODA)
  (:func:`smooth_stage`). A test checks this shortcut against a fully sampled simulation
  of whole cycles.

Each stage returns a :class:`StageResult`: the state it ends in, its :class:`StageTotals`
(the integrals a life adds up) and the failure time if D reached the failure level.
Whole lives are built from these stages in :mod:`fdlab.loop.life`.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields, replace

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

from .. import model
from .._docs import loop_doc as _doc
from .._random import RNGLike
from .._random import seed_sequence as _seed_sequence  # noqa: F401 - read by loop.studies, .comparison
from ..estimation.sensors import EncoderSpec
from ..fleet.propagator import ZeroOrderHold
from ..params import PAPER, DriveParams, LinearWear
from .noise import noise_wear_rate
from .pi import PIController, slew
from .policy import AdaptivePolicy, steady_current

__all__ = [
    "LoopState",
    "StageRecord",
    "StageTotals",
    "StageResult",
    "sharp_stage",
    "re_engage",
    "smooth_stage",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class LoopState:
    """Everything the loop carries from one stage to the next.

    Parameters
    ----------
    omega_motor, omega_wheel : float
        Roller and wheel speeds ω1, ω2 [rad/s].
    deterioration : float
        D [–].
    integral : float
        PI integral state [A].
    reference : float
        Slew-limited speed reference [m/s].
    current : float
        Last output current [A].
    t : float
        Time [s].
    """

    omega_motor: float = 0.0
    omega_wheel: float = 0.0
    deterioration: float = 0.0
    integral: float = 0.0
    reference: float = 0.0
    current: float = 0.0
    t: float = 0.0


@dataclass(frozen=True)
class StageTotals:
    """Integrals over a stage, or over several (``a + b``).

    Parameters
    ----------
    duration : float
        Simulated time [s].
    wear : float
        Deterioration gained ΔD [–] (eqs. 13–14).
    sharp_wear : float
        The part of ``wear`` made in sampled (sharp) stages [–].
    distance : float
        Wheel distance ``∫r2·ω2 dt`` [m].
    energy : float
        Converted (electrical) energy ``∫Km·I·ω1 dt`` [J] (Table 2, ``Pmotor``).
    charge : float
        ``∫I dt`` [A·s].
    goal_time : float
        Time during which a goal speed was asked for [s].
    goal_error : float
        ``∫(goal − v2)² dt`` over ``goal_time`` [m²/s].
    """

    duration: float = 0.0
    wear: float = 0.0
    sharp_wear: float = 0.0
    distance: float = 0.0
    energy: float = 0.0
    charge: float = 0.0
    goal_time: float = 0.0
    goal_error: float = 0.0

    def __add__(self, other: StageTotals) -> StageTotals:
        """Return the totals of both stages."""
        return StageTotals(
            *(getattr(self, f.name) + getattr(other, f.name) for f in fields(StageTotals))
        )

    @property
    def mean_current(self) -> float:
        """Mean current ``charge/duration`` [A] (NaN over zero time)."""
        return self.charge / self.duration if self.duration > 0 else math.nan


@dataclass(frozen=True)
class StageRecord:
    """Samples of one sharp stage (``record=True``).

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    omega_motor, omega_wheel : numpy.ndarray
        ω1, ω2 at the sample times [rad/s].
    deterioration : numpy.ndarray
        D [–].
    current : numpy.ndarray
        Current held on ``[t_k, t_k+1)`` [A].
    reference : numpy.ndarray
        Slew-limited reference [m/s].
    measured : numpy.ndarray
        Measured v2 [m/s].
    integral : numpy.ndarray
        PI integral before the sample [A].
    """

    t: Array
    omega_motor: Array
    omega_wheel: Array
    deterioration: Array
    current: Array
    reference: Array
    measured: Array
    integral: Array

    @classmethod
    def concatenate(cls, records: list[StageRecord]) -> StageRecord:
        """Return the records one after the other (consecutive stages)."""
        return cls(*(np.concatenate([getattr(r, f.name) for r in records]) for f in fields(cls)))


@dataclass(frozen=True)
class StageResult:
    """What a stage ends with.

    Parameters
    ----------
    state : LoopState
        The state at the end of the stage.
    totals : StageTotals
        The stage's integrals.
    failure_time : float or None
        Time D reached the failure level [s]; None if it did not.
    record : StageRecord or None
        Every sample (sharp stage with ``record=True``).
    """

    state: LoopState
    totals: StageTotals
    failure_time: float | None = None
    record: StageRecord | None = None


def _scalar_alpha(params: DriveParams) -> Callable[[float], float]:
    """Return ``D ↦ α(D)`` on Python floats (the wear law, eq. 15 for the linear one).

    The linear law ``α = b − m·D`` in plain float arithmetic gives bit for bit what its
    array method gives (the same IEEE operations) without the per-call array overhead;
    other laws use their own method.
    """
    law = params.wear
    if type(law) is LinearWear:
        b, m = law.b, law.m
        return lambda d: b - m * d
    return lambda d: float(law.alpha(d))


@_doc
def sharp_stage(
    state: LoopState,
    ctrl: PIController,
    *,
    target: float,
    duration: float,
    i_max: float,
    rate_up: float,
    rate_down: float,
    goal: float | None = None,
    settle: tuple[float, float] | None = None,
    d_fail: float = math.inf,
    sensors: EncoderSpec | None = None,
    rng: RNGLike = None,
    record: bool = False,
    zoh: ZeroOrderHold | None = None,
    params: DriveParams = PAPER,
) -> StageResult:
    """Run the sampled loop for ``duration`` (or until settled / failed).

    Parameters
    ----------
    state : LoopState
        Start of the stage.
    ctrl : PIController
        The controller (its ``dt`` is the sample interval).
    target : float
        Speed the reference slews to [m/s].
    duration : float
        Longest stage length [s].
    i_max : float
        Current limit for this stage [A] (0: the motor is off).
    rate_up, rate_down : float
        Reference slew limits [m/s²] (``inf``: steps), applied by :func:`fdlab.loop.slew`.
    goal : float, optional
        Speed the user wants during this stage [m/s] (for the tracking-error metric).
    settle : (float, float), optional
        ``(tol [m/s], hold [s])``: stop early once the reference is on target and
        ``|target − v2| < tol`` for ``hold`` (or the current is pinned at ``i_max`` with v2
        at rest for ``hold``).
    {d_fail}
    sensors : EncoderSpec, optional
        Noise on the measured wheel speed (as the controller sees it, see
        :func:`fdlab.loop.averaged_sensors`); ``None``: exact measurement.
    rng : int, numpy.random.Generator, numpy.random.SeedSequence or None
        Randomness of the sensor noise (normalised with :func:`numpy.random.default_rng`).
    record : bool
        Keep every sample in :attr:`StageResult.record`.
    zoh : fdlab.fleet.ZeroOrderHold, optional
        The zero-order-hold maps at ``ctrl.dt`` to reuse (a cache shared by the stages of
        a life); default a new one.
    {params}

    Returns
    -------
    StageResult
        End state, totals, failure time and (``record=True``) the samples.
    """
    p = params
    dt = ctrl.dt
    if zoh is None:
        zoh = ZeroOrderHold(p, dt)
    elif zoh.dt != dt or zoh.p != p:
        raise ValueError(f"zoh must be built for these params and dt = {dt} s, got dt = {zoh.dt} s")
    n_max = int(round(duration / dt))
    noise = None
    if sensors is not None and sensors.sigma_wheel > 0:
        noise = np.random.default_rng(rng).standard_normal(n_max) * sensors.sigma_wheel
    w1, w2, d = state.omega_motor, state.omega_wheel, state.deterioration
    xi, ref, u = state.integral, state.reference, state.current
    r2, c, Km = p.r2, p.c, p.Km
    dmax = p.d_max
    alpha_of = _scalar_alpha(p)
    n_settle = 0 if settle is None else max(int(round(settle[1] / dt)), 1)
    tol = 0.0 if settle is None else settle[0]
    run = run_sat = 0
    v_sat = 0.0
    rec: list[tuple[float, ...]] = []
    wear = distance = energy = charge = goal_err = goal_time = 0.0
    fail_t = None
    k = 0
    for k in range(n_max):
        alpha = alpha_of(min(max(d, 0.0), dmax))
        phi0, phi1, W, s0, s1 = zoh.get(alpha)
        y = r2 * (w2 + (noise[k] if noise is not None else 0.0))
        ref = slew(ref, target, rate_up, rate_down, dt)
        u, xi_next = ctrl.step(xi, ref, y, i_max, u)
        if record:
            rec.append((state.t + k * dt, w1, w2, d, u, ref, y, xi))
        xi = xi_next
        # exact integrals over the sample
        z0, z1, z2 = w1, w2, u
        quad = (
            z0 * (W[0] * z0 + W[1] * z1 + W[2] * z2)
            + z1 * (W[3] * z0 + W[4] * z1 + W[5] * z2)
            + z2 * (W[6] * z0 + W[7] * z1 + W[8] * z2)
        )
        dd = c * alpha * quad
        distance += r2 * (s1[0] * z0 + s1[1] * z1 + s1[2] * z2)
        energy += Km * u * (s0[0] * z0 + s0[1] * z1 + s0[2] * z2)
        charge += u * dt
        if goal is not None:
            goal_err += (goal - r2 * w2) ** 2 * dt
            goal_time += dt
        w1 = phi0[0] * z0 + phi0[1] * z1 + phi0[2] * z2
        w2 = phi1[0] * z0 + phi1[1] * z1 + phi1[2] * z2
        if d + dd >= d_fail:
            fail_t = state.t + k * dt + dt * (d_fail - d) / dd
            d += dd
            wear += dd
            k += 1
            break
        d += dd
        wear += dd
        if settle is not None:
            # settled: reference on target and v2 within tol of it for `hold` seconds, or
            # (current limited by a derated I_max) pinned at the limit with v2 at rest
            if ref == target and abs(target - r2 * w2) < tol:
                run += 1
            elif ref == target and u >= i_max:
                if run_sat == 0:
                    v_sat = r2 * w2
                run_sat += 1
                if run_sat >= n_settle:
                    if abs(r2 * w2 - v_sat) < 0.1 * tol:
                        k += 1
                        break
                    run_sat = 0
                run = 0
            else:
                run = run_sat = 0
            if run >= n_settle:
                k += 1
                break
    else:
        k = n_max
    new = LoopState(w1, w2, min(d, dmax), xi, ref, u, state.t + k * dt)
    totals = StageTotals(
        duration=k * dt,
        wear=wear,
        sharp_wear=wear,
        distance=distance,
        energy=energy,
        charge=charge,
        goal_time=goal_time,
        goal_error=goal_err,
    )
    out = None
    if record and rec:
        a = np.array(rec)
        out = StageRecord(*(a[:, j].copy() for j in range(8)))
    return StageResult(new, totals, fail_t, out)


@_doc
def re_engage(state: LoopState, ctrl: PIController, *, params: DriveParams = PAPER) -> LoopState:
    """Return the state a switched-off loop restarts from: the roller synchronised, bumpless.

    After an off phase with the motor off (``I = 0``) the wheel may still roll while the
    idle roller, dragged through the contact, turns slower. The restart sets the output
    to the current that holds the roller at the wheel's speed with no contact force,
    ``I_sync = B1·v2/(r1·Km)`` (eq. 4 with ``Δv = 0``, ``ω̇1 = 0``): the light roller
    catches up within tens of milliseconds instead of being pulled up through the
    contact by a slowly rising current. The reference starts at the wheel's present
    speed ``v2 = r2·ω2`` and the PI integral makes the first output ``I_sync``
    (:meth:`PIController.bumpless_integral`); the start stage then ramps the reference up
    at its slew limit. (The true speed is used; a noisy reading would shift the start of
    the ramp by the noise.) A wheel at rest restarts from 0 A, as a normal soft start.

    Parameters
    ----------
    state : LoopState
        The state at the end of the off phase.
    {ctrl params}

    Returns
    -------
    LoopState
        The same speeds and D, with reference, integral and current re-initialised.
    """
    p = params
    y = p.r2 * state.omega_wheel
    i_sync = max(p.B1 * y / (p.r1 * p.Km), 0.0)
    return replace(
        state, reference=y, integral=ctrl.bumpless_integral(i_sync, y, y), current=i_sync
    )


def _saturated_integral(
    ctrl: PIController, u: float, ref: float, y: float, t_sat: float, xi0: float
) -> float:
    """Return the PI integral after ``t_sat`` [s] at a constant saturated output ``u`` [A]."""
    e = ref - y
    if ctrl.anti_windup == "back-calculation":  # equilibrium of ẋ = ki·e + (u − v)/tt
        return u + ctrl.tracking_time * ctrl.ki * e - ctrl.kp * (ctrl.setpoint_weight * ref - y)
    if ctrl.anti_windup == "conditional":  # integration stops where v reaches the limit
        return ctrl.bumpless_integral(u, ref, y)
    return xi0 + ctrl.ki * e * t_sat  # no anti-windup: the integral ramps without bound


@_doc
def smooth_stage(
    state: LoopState,
    ctrl: PIController,
    policy: AdaptivePolicy,
    *,
    duration: float,
    v_nominal: float,
    dbar_feedback: float | None,
    d_fail: float = math.inf,
    sigma_speed: float = 0.0,
    rtol: float = 1e-9,
    params: DriveParams = PAPER,
) -> StageResult:
    """Run the quasi-steady closed loop for ``duration``: v2 on its reference, D integrated.

    The current is the one that holds ``v_ref(D̄)`` (:func:`steady_current`), capped at
    ``I_max(D̄)``; the speeds are its steady state (eqs. 4–5) and ``Ḋ = c·α·Δv²`` (eq. 14).

    Parameters
    ----------
    state : LoopState
        Start of the stage (settled).
    ctrl : PIController
        The controller (for the hand-over integral and the noise wear).
    policy : AdaptivePolicy
        The derating laws.
    duration : float
        Stage length [s].
    v_nominal : float
        Speed the usage asks for [m/s].
    dbar_feedback : float or None
        The D̄ [–] the adaptation uses: None for the true D̄(t) (state feedback), a number
        for a frozen estimate over the whole stage.
    {d_fail}
    sigma_speed : float
        Noise on the measured speed [m/s]; its extra wear (:func:`fdlab.loop.noise_wear_rate`)
        is added while the loop is not saturated.
    rtol : float
        Relative tolerance of the LSODA integration [–].
    {params}

    Returns
    -------
    StageResult
        End state (with the bumpless or saturated PI integral), totals and failure time.
    """
    p = params
    dmax, c = p.d_max, p.c

    def operating(d: float) -> tuple[float, float, float, float, float]:
        x = d / dmax if dbar_feedback is None else dbar_feedback
        v_ref = policy.speed_reference(v_nominal, x)
        alpha = float(p.alpha(min(max(d, 0.0), dmax)))
        i = min(float(steady_current(v_ref, alpha, params=p)), policy.i_max(x))
        w1, w2 = model.steady_state(i, alpha, p)
        return float(w1), float(w2), i, alpha, v_ref

    def f(_t: float, y: Array) -> list[float]:
        w1, w2, i, alpha, v_ref = operating(y[0])
        dv = p.r1 * w1 - p.r2 * w2
        dd = c * alpha * dv * dv
        if sigma_speed > 0.0 and p.r2 * w2 > v_ref - 1e-9:  # in the loop, not saturated
            dd += noise_wear_rate(ctrl, alpha, sigma_speed, params=p)
        return [dd, p.r2 * w2, p.Km * i * w1, (v_nominal - p.r2 * w2) ** 2, i]

    def event(_t: float, y: Array) -> float:
        return float(y[0] - d_fail)

    event.terminal = True  # type: ignore[attr-defined]
    event.direction = 1.0  # type: ignore[attr-defined]
    sol = solve_ivp(
        f,
        (0.0, duration),
        [state.deterioration, 0.0, 0.0, 0.0, 0.0],
        method="LSODA",
        rtol=rtol,
        atol=[1e-9, 1e-6, 1e-3, 1e-9, 1e-6],
        events=event,
    )
    if sol.status < 0:  # pragma: no cover - solver failure
        raise RuntimeError(f"smooth stage: {sol.message}")
    yend = sol.y[:, -1]
    t_len = float(sol.t[-1])
    fail_t = state.t + float(sol.t_events[0][0]) if sol.t_events[0].size else None
    w1, w2, i, _, v_ref = operating(yend[0])
    y2 = p.r2 * w2
    if i < float(steady_current(v_ref, p.alpha(yend[0]), params=p)) - 1e-12:  # saturated
        xi = _saturated_integral(ctrl, i, v_ref, y2, t_len, state.integral)
    else:
        xi = ctrl.bumpless_integral(i, v_ref, y2)
    new = LoopState(w1, w2, min(float(yend[0]), dmax), xi, v_ref, i, state.t + t_len)
    totals = StageTotals(
        duration=t_len,
        wear=float(yend[0]) - state.deterioration,
        distance=float(yend[1]),
        energy=float(yend[2]),
        charge=float(yend[4]),
        goal_time=t_len,
        goal_error=float(yend[3]),
    )
    return StageResult(new, totals, fail_t)

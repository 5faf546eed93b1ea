"""The engine of the closed-loop simulator: sampled sharp stages and quasi-steady smooth stages.

A sampled loop at 100 Hz over a 300-h life is 10⁸ controller steps: ≈ 8 min even with the
closed-form per-sample update below, days with a solve_ivp call per sample. The drive has
two time scales (MODEL.md), and so does this simulator (≈ 1 s per life):

* **Sharp stages** (every start and every off phase, seconds): the discrete controller
  runs sample by sample against the drive. Over one sample the current is held (zero-
  order hold) and α is frozen at its value at the sample start, so the mechanics (eqs.
  4–5) are linear and are advanced *exactly* with a matrix exponential, and the wear of
  the sample, ``ΔD = c·α·∫Δv² dt`` (eqs. 13–14), the distance ``r2·∫ω2 dt`` and the energy
  ``Km·I·∫ω1 dt`` are exact quadratic/linear integrals of the same exponential
  (:class:`fdlab.fleet.ZeroOrderHold`, the fleet integrator's propagator). α is
  re-discretised whenever it moved by more than ``1e-4`` relative.
  The only nonlinearity, α(D), is thus followed sample by sample; tests replay the
  controller's current through :func:`fdlab.simulate` (solve_ivp) to confirm it.
* **Smooth stage** (the rest of each on phase, hours): once the loop has settled, v2
  sits on its reference, so the mechanics are quasi-steady and the current is the one
  that holds the reference (:func:`fdlab.loop.steady_current`, the inverse of
  :func:`fdlab.model.steady_state`), capped by ``I_max(D̄)``. Then only D (plus distance,
  energy and tracking error) is integrated, a 4-state smooth ODE (solve_ivp, LSODA). A
  test checks this shortcut against a fully sampled simulation of whole cycles.

Whole lives are built from these stages in :mod:`fdlab.loop.life`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp
from scipy.linalg import solve_discrete_lyapunov

from .. import model
from ..estimation.sensors import EncoderSpec
from ..fleet.propagator import ZeroOrderHold
from ..params import DriveParams
from .pi import PIController
from .policy import AdaptivePolicy, steady_current

__all__ = [
    "LoopState",
    "StageRecord",
    "sharp_stage",
    "smooth_stage",
    "averaged_sensors",
    "noise_wear_rate",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class LoopState:
    """Everything the loop carries from one stage to the next.

    ``omega_motor, omega_wheel`` [rad/s], ``deterioration`` D [–], ``integral`` (PI state)
    [A], ``reference`` (slew-limited reference) [m/s], ``current`` (last output) [A],
    ``t`` [s].
    """

    omega_motor: float = 0.0
    omega_wheel: float = 0.0
    deterioration: float = 0.0
    integral: float = 0.0
    reference: float = 0.0
    current: float = 0.0
    t: float = 0.0


@dataclass
class _Totals:
    wear: float = 0.0
    distance: float = 0.0
    energy: float = 0.0
    ise_goal: float = 0.0
    on_time: float = 0.0
    sharp_wear: float = 0.0


@dataclass(frozen=True)
class StageRecord:
    """Samples of one sharp stage (``record=True``): times [s], ω1, ω2 [rad/s], D [–],
    current held on ``[t_k, t_k+1)`` [A], slew-limited reference and measured v2 [m/s],
    PI integral [A].
    """

    t: Array
    omega_motor: Array
    omega_wheel: Array
    deterioration: Array
    current: Array
    reference: Array
    measured: Array
    integral: Array


def averaged_sensors(spec: EncoderSpec, dt: float) -> EncoderSpec:
    """The encoder as the controller sees it: ``spec.rate`` samples averaged over ``dt``.

    Averaging ``n = rate·dt`` independent readings divides the noise σ by √n (a 1-kHz
    encoder read by a 100-Hz loop: σ/√10).
    """
    n = max(spec.rate * dt, 1.0)
    return EncoderSpec(
        rate=1.0 / dt,
        sigma_motor=spec.sigma_motor / math.sqrt(n),
        sigma_wheel=spec.sigma_wheel / math.sqrt(n),
        quantum_motor=spec.quantum_motor,
        quantum_wheel=spec.quantum_wheel,
    )


def sharp_stage(
    state: LoopState,
    ctrl: PIController,
    params: DriveParams,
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
    rng: np.random.Generator | None = None,
    record: bool = False,
    disc: ZeroOrderHold | None = None,
    _totals: _Totals | None = None,
) -> tuple[LoopState, StageRecord | None, float | None]:
    """Run the sampled loop for ``duration`` [s] (or until settled / failed).

    Parameters
    ----------
    state : LoopState
        Start of the stage.
    ctrl : PIController
    params : DriveParams
    target : float
        Speed the reference slews to [m/s].
    duration : float
        Longest stage length [s].
    i_max : float
        Current limit for this stage [A].
    rate_up, rate_down : float
        Reference slew limits [m/s²] (``inf``: steps).
    goal : float, optional
        Speed the user wants during this stage [m/s] (for the tracking-error metric).
    settle : (tol [m/s], hold [s]), optional
        Stop early once the reference is on target and ``|target − v2| < tol`` for ``hold``.
    d_fail : float
        Deterioration at failure; the stage stops there.
    sensors : EncoderSpec, optional
        Noise on the measured wheel speed (as the controller sees it, see
        :func:`averaged_sensors`); ``None``: exact measurement.
    rng : numpy.random.Generator
        Required with ``sensors``.
    record : bool
        Return every sample as a :class:`StageRecord`.

    Returns
    -------
    (LoopState, StageRecord or None, failure time [s] or None)
    """
    p = params
    dt = ctrl.dt
    disc = disc or ZeroOrderHold(p, dt)
    tot = _totals if _totals is not None else _Totals()
    n_max = int(round(duration / dt))
    sig_w2 = 0.0
    if sensors is not None:
        if rng is None:
            raise ValueError("rng is required when sensors are given")
        sig_w2 = sensors.sigma_wheel
    w1, w2, d = state.omega_motor, state.omega_wheel, state.deterioration
    xi, ref, u = state.integral, state.reference, state.current
    r2, c, Km = p.r2, p.c, p.Km
    dmax = p.d_max
    wear = p.wear
    n_settle = 0 if settle is None else max(int(round(settle[1] / dt)), 1)
    tol = 0.0 if settle is None else settle[0]
    run = run_sat = 0
    v_sat = 0.0
    noise = rng.standard_normal(n_max) * sig_w2 if sig_w2 > 0 else None
    rec: list[tuple] = [] if record else []
    fail_t = None
    k = 0
    for k in range(n_max):
        alpha = float(wear.alpha(min(max(d, 0.0), dmax)))
        phi0, phi1, W, s0, s1 = disc.get(alpha)
        y = r2 * (w2 + (noise[k] if noise is not None else 0.0))
        ref = min(target, ref + rate_up * dt) if target > ref else max(target, ref - rate_down * dt)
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
        tot.distance += r2 * (s1[0] * z0 + s1[1] * z1 + s1[2] * z2)
        tot.energy += Km * u * (s0[0] * z0 + s0[1] * z1 + s0[2] * z2)
        if goal is not None:
            tot.ise_goal += (goal - r2 * w2) ** 2 * dt
            tot.on_time += dt
        w1 = phi0[0] * z0 + phi0[1] * z1 + phi0[2] * z2
        w2 = phi1[0] * z0 + phi1[1] * z1 + phi1[2] * z2
        if d + dd >= d_fail:
            fail_t = state.t + k * dt + dt * (d_fail - d) / dd
            d += dd
            tot.wear += dd
            tot.sharp_wear += dd
            k += 1
            break
        d += dd
        tot.wear += dd
        tot.sharp_wear += dd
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
    out = None
    if record and rec:
        a = np.array(rec)
        out = StageRecord(*(a[:, j].copy() for j in range(8)))
    return new, out, fail_t


def _saturated_integral(
    ctrl: PIController, u: float, ref: float, y: float, t_sat: float, xi0: float
) -> float:
    """The PI integral after ``t_sat`` [s] at a constant saturated output ``u`` [A]."""
    e = ref - y
    if ctrl.anti_windup == "back-calculation":  # equilibrium of ẋ = ki·e + (u − v)/tt
        return u + ctrl.tt * ctrl.ki * e - ctrl.kp * (ctrl.setpoint_weight * ref - y)
    if ctrl.anti_windup == "conditional":  # integration stops where v reaches the limit
        return ctrl.bumpless_integral(u, ref, y)
    return xi0 + ctrl.ki * e * t_sat  # no anti-windup: the integral ramps without bound


def noise_wear_rate(
    ctrl: PIController, params: DriveParams, alpha: float, sigma_speed: float
) -> float:
    """Mean extra wear rate from measurement noise in the settled, unsaturated loop [1/s].

    White noise of σ ``sigma_speed`` [m/s] on the measured v2 passes through the PI into the
    current and makes the slip fluctuate; since ``Ḋ = c·α·Δv²`` is quadratic, the mean
    wear grows by ``c·α·E[δΔv²]``. The sampled closed loop ``s = (ω1, ω2, x_I)`` is linear
    around the operating point, ``s⁺ = A·s + G·n``; its stationary covariance comes from
    :func:`scipy.linalg.solve_discrete_lyapunov`, and the intra-sample slip from the
    exact quadratic form ``W`` of the zero-order hold.
    """
    if sigma_speed <= 0.0:
        return 0.0
    p, dt, kp, ki = params, ctrl.dt, ctrl.kp, ctrl.ki
    phi0, phi1, W, _, _ = ZeroOrderHold(p, dt).get(alpha)
    Phi = np.array([phi0, phi1])  # (2, 3): [Φ | Γ] acting on (ω1, ω2, I)
    # u = −kp·(r2·ω2 + n) + x_I (β·r is constant), x_I⁺ = x_I − dt·ki·(r2·ω2 + n)
    T = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -kp * p.r2, 1.0]])  # s → z
    e = np.array([0.0, 0.0, -kp])  # n → z
    A = np.zeros((3, 3))
    A[:2] = Phi @ T
    A[2] = [0.0, -dt * ki * p.r2, 1.0]
    G = np.append(Phi @ e, -dt * ki)
    Sigma = solve_discrete_lyapunov(A, np.outer(G, G) * sigma_speed**2)
    Z = T @ Sigma @ T.T + np.outer(e, e) * sigma_speed**2
    return float(p.c * alpha * np.trace(np.reshape(W, (3, 3)) @ Z) / dt)


def smooth_stage(
    state: LoopState,
    ctrl: PIController,
    policy: AdaptivePolicy,
    params: DriveParams,
    *,
    duration: float,
    v_nominal: float,
    dbar_feedback: float | None,
    d_fail: float = math.inf,
    sigma_speed: float = 0.0,
    _totals: _Totals | None = None,
    rtol: float = 1e-9,
) -> tuple[LoopState, float | None, float]:
    """Quasi-steady closed loop for ``duration`` [s]: v2 on its reference, D integrated.

    ``dbar_feedback=None`` means the loop sees the true D̄(t) (state feedback); a number is
    a frozen estimate for the whole stage. ``sigma_speed`` [m/s]: noise on the measured
    speed, whose extra wear (:func:`noise_wear_rate`) is added while the loop is not
    saturated. Returns ``(state, failure time or None, mean current [A])``.
    """
    p = params
    tot = _totals if _totals is not None else _Totals()
    dmax, c = p.d_max, p.c

    def operating(d: float) -> tuple[float, float, float, float, float]:
        x = d / dmax if dbar_feedback is None else dbar_feedback
        v_ref = policy.speed_reference(v_nominal, x)
        alpha = float(p.alpha(min(max(d, 0.0), dmax)))
        i = min(float(steady_current(v_ref, alpha, p)), policy.i_max(x))
        w1, w2 = model.steady_state(i, alpha, p)
        return float(w1), float(w2), i, alpha, v_ref

    def f(_t: float, y: Array) -> list[float]:
        w1, w2, i, alpha, v_ref = operating(y[0])
        dv = p.r1 * w1 - p.r2 * w2
        dd = c * alpha * dv * dv
        if sigma_speed > 0.0 and p.r2 * w2 > v_ref - 1e-9:  # in the loop, not saturated
            dd += noise_wear_rate(ctrl, p, alpha, sigma_speed)
        return [dd, p.r2 * w2, p.Km * i * w1, (v_nominal - p.r2 * w2) ** 2, i]

    def event(_t: float, y: Array) -> float:
        return y[0] - d_fail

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
    tot.wear += yend[0] - state.deterioration
    tot.distance += yend[1]
    tot.energy += yend[2]
    tot.ise_goal += yend[3]
    tot.on_time += t_len
    w1, w2, i, _, v_ref = operating(yend[0])
    y2 = p.r2 * w2
    if i < float(steady_current(v_ref, p.alpha(yend[0]), p)) - 1e-12:  # saturated
        xi = _saturated_integral(ctrl, i, v_ref, y2, t_len, state.integral)
    else:
        xi = ctrl.bumpless_integral(i, v_ref, y2)
    new = LoopState(w1, w2, min(float(yend[0]), dmax), xi, v_ref, i, state.t + t_len)
    return new, fail_t, (yend[4] / t_len if t_len > 0 else i)

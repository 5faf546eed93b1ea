"""The PI speed loop against the nonlinear drive over whole lives, on two time scales.

A sampled loop at 100 Hz over a 300-h life is 10⁸ controller steps: ≈ 8 min even with the
closed-form per-sample update below, days with a solve_ivp call per sample. The drive has
two time scales (MODEL.md), and so does this simulator (≈ 1 s per life):

* **Sharp stages** (every start and every off phase, seconds): the discrete controller
  runs sample by sample against the drive. Over one sample the current is held (zero-
  order hold) and α is frozen at its value at the sample start, so the mechanics (eqs.
  4–5) are linear and are advanced *exactly* with a matrix exponential, and the wear of
  the sample, ``ΔD = c·α·∫Δv² dt`` (eqs. 13–14), the distance ``r2·∫ω2 dt`` and the energy
  ``Km·I·∫ω1 dt`` are exact quadratic/linear integrals of the same exponential (Van
  Loan's method). α is re-discretised whenever it moved by more than ``1e-4`` relative.
  The only nonlinearity, α(D), is thus followed sample by sample; tests replay the
  controller's current through :func:`fdlab.simulate.simulate` (solve_ivp) to confirm it.
* **Smooth stage** (the rest of each on phase, hours): once the loop has settled, v2
  sits on its reference, so the mechanics are quasi-steady and the current is the one
  that holds the reference (:func:`fdlab.controller.steady_current`, the inverse of
  :func:`fdlab.model.steady_state`), capped by ``I_max(D̄)``. Then only D (plus distance,
  energy and tracking error) is integrated, a 4-state smooth ODE (solve_ivp, LSODA). A
  test checks this shortcut against a fully sampled simulation of whole cycles.

The open-loop baseline is the core simulator itself (:func:`open_loop_life`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp
from scipy.linalg import solve_discrete_lyapunov

from .. import model
from ..estimation.sensors import EncoderSpec
from ..inputs import Schedule
from ..params import PAPER, DriveParams
from .pi import AdaptivePolicy, PIController, nominal_speed, steady_current

__all__ = [
    "FEEDBACKS",
    "LoopState",
    "StageRecord",
    "LifeResult",
    "sharp_stage",
    "smooth_stage",
    "closed_loop_life",
    "open_loop_life",
    "averaged_sensors",
    "noise_wear_rate",
    "ukf_feedback",
    "DEFAULT_POLICY",
    "SOFT_ONLY",
    "windup_demo",
    "compare",
    "comparison",
    "pareto",
    "random_usage_study",
]

FEEDBACKS = ("true", "estimated")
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
    PI integral [A]."""

    t: Array
    omega_motor: Array
    omega_wheel: Array
    deterioration: Array
    current: Array
    reference: Array
    measured: Array
    integral: Array


class _Discretiser:
    """Exact ZOH discretisation of the mechanics at frozen α, cached by α."""

    def __init__(self, params: DriveParams, dt: float, rel_tol: float = 1e-4) -> None:
        self.p, self.dt, self.rel_tol = params, dt, rel_tol
        self.alpha = math.nan
        self.n_builds = 0

    def get(self, alpha: float) -> tuple:
        if not abs(alpha - self.alpha) <= self.rel_tol * max(self.alpha, 1e-12):
            self._build(alpha)
        return self.coeffs

    def matrix(self, alpha: float) -> Array:
        """``F`` of ``ż = F·z`` for ``z = (ω1, ω2, I)`` with the current held (İ = 0)."""
        p = self.p
        F = np.zeros((3, 3))
        F[0, 0] = -(p.B1 + alpha * p.r1**2) / p.J1
        F[0, 1] = alpha * p.r1 * p.r2 / p.J1
        F[1, 0] = alpha * p.r1 * p.r2 / p.J2
        F[1, 1] = -(p.B2 + alpha * p.r2**2) / p.J2
        F[0, 2] = p.Km / p.J1
        return F

    def _build(self, alpha: float) -> None:
        # F has the two real, distinct mechanical poles and 0 (the held current), so it is
        # diagonalisable: e^{Fs} = V·diag(e^{λs})·V⁻¹. Then, with φ(λ, h) = ∫₀ʰ e^{λs} ds,
        #   Φ = e^{Fh},  S = ∫₀ʰ e^{Fs} ds = V·diag(φ(λ))·V⁻¹,
        #   W = ∫₀ʰ e^{Fᵀs}·Q·e^{Fs} ds = V⁻ᵀ·[(VᵀQV)ᵢⱼ·φ(λᵢ+λⱼ)]·V⁻¹   (Q = q·qᵀ, Δv = q·z).
        # Closed form instead of scipy.linalg.expm (Van Loan), which gives the same numbers
        # (tested) but costs 10–20 ms per call on a loaded machine (threaded BLAS).
        p, h = self.p, self.dt
        lam, V = np.linalg.eig(self.matrix(alpha))
        lam, V = lam.real, V.real
        Vi = np.linalg.inv(V)

        def phi(x: Array) -> Array:
            small = np.abs(x * h) < 1e-8
            safe = np.where(small, 1.0, x)
            return np.where(small, h + 0.5 * x * h * h, np.expm1(safe * h) / safe)

        Phi = (V * np.exp(lam * h)) @ Vi
        S = (V * phi(lam)) @ Vi
        qv = np.array([p.r1, -p.r2, 0.0]) @ V
        W = Vi.T @ (np.outer(qv, qv) * phi(lam[:, None] + lam[None, :])) @ Vi
        W = 0.5 * (W + W.T)
        self.alpha = alpha
        self.n_builds += 1
        self.coeffs = (tuple(Phi[0]), tuple(Phi[1]), tuple(W.ravel()), tuple(S[0]), tuple(S[1]))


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
    disc: _Discretiser | None = None,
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
    disc = disc or _Discretiser(p, dt)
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
    phi0, phi1, W, _, _ = _Discretiser(p, dt).get(alpha)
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

    def f(t: float, y: Array) -> list[float]:
        w1, w2, i, alpha, v_ref = operating(y[0])
        dv = p.r1 * w1 - p.r2 * w2
        dd = c * alpha * dv * dv
        if sigma_speed > 0.0 and p.r2 * w2 > v_ref - 1e-9:  # in the loop, not saturated
            dd += noise_wear_rate(ctrl, p, alpha, sigma_speed)
        return [dd, p.r2 * w2, p.Km * i * w1, (v_nominal - p.r2 * w2) ** 2, i]

    def event(t: float, y: Array) -> float:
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


def _cycle_source(
    usage: Schedule,
) -> tuple[float, Callable[[int, int], tuple[Array, Array]], float]:
    from ..fleet.lives import cycle_source

    src = cycle_source(usage)
    if src is None:
        raise ValueError(
            "usage must be an on/off square current (fdlab.inputs.square or "
            "fdlab.sampling.random_square)"
        )
    amplitude, source = src
    mean = getattr(source, "mean_high", None)
    if mean is not None:
        period = float(source.mean_high + source.mean_low)
    else:
        th, tl = source.cycles(0, 1)
        period = float(th[0] + tl[0])
    return amplitude, source.cycles, period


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
        An on/off current (``inputs.square(20, th, tl)`` or ``sampling.random_square``);
        only its timing is used: "on" asks for ``v_nominal``, "off" for 0.
    ctrl : PIController
    policy : AdaptivePolicy
    params : DriveParams
    feedback : {"true", "estimated"}
        The D̄ the adaptation uses: the true state, or the estimate of ``estimator``.
    v_nominal : float, optional
        Speed asked for while on [m/s]; default the open loop's steady v2 of a new drive
        at the usage's amplitude (:func:`fdlab.controller.nominal_speed`).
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
    amplitude, cycles, period = _cycle_source(usage)
    v0 = nominal_speed(amplitude, params) if v_nominal is None else float(v_nominal)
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
    disc = _Discretiser(params, ctrl.dt)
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
        ths, tls = cycles(k0, k0 + 64)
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
                dbar_hat = float(estimator(rec, dbar_hat, rng))  # type: ignore[misc]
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
    amplitude, _, period = _cycle_source(usage)
    v0 = nominal_speed(amplitude, params)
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


# --- studies ----------------------------------------------------------------------------
DEFAULT_POLICY = AdaptivePolicy(k_speed=0.06, k_current=0.3, knee=0.5)
"""The adaptive design compared with the open loop: soft starts (0.1 m/s²), coast-rate
stops, 6 % speed derating at D̄ = 1, current limit 25 A derated by 30 % from D̄ = 0.5."""

SOFT_ONLY = AdaptivePolicy()
"""Soft starts and stops, no derating."""


def windup_demo(
    ctrl: PIController,
    params: DriveParams = PAPER,
    *,
    dbar: float = 0.0,
    i_low: float = 15.0,
    i_high: float = 25.0,
    t_before: float = 5.0,
    t_low: float = 30.0,
    t_after: float = 40.0,
    modes: tuple[str, ...] = ("none", "conditional", "back-calculation"),
) -> dict[str, StageRecord]:
    """The windup that anti-windup prevents, on a derating event.

    The drive cruises at the nominal speed; the current limit drops from ``i_high`` to
    ``i_low`` [A] for ``t_low`` [s] (a derating step: the loop saturates, the speed sags),
    then returns. Without anti-windup the integral grows by ``ki·e·t_low`` during the
    saturation and the speed overshoots long after the limit is lifted. Returns one
    concatenated :class:`StageRecord` per anti-windup mode.
    """
    v0 = nominal_speed(20.0, params)
    d = params.deterioration_at(dbar)
    alpha = float(params.alpha(d))
    i0 = float(steady_current(v0, alpha, params))
    w1, w2 = model.steady_state(i0, alpha, params)
    out = {}
    for mode in modes:
        c = ctrl.with_values(anti_windup=mode)
        st = LoopState(float(w1), float(w2), d, c.bumpless_integral(i0, v0, v0), v0, i0, 0.0)
        recs = []
        for i_max, dur in ((i_high, t_before), (i_low, t_low), (i_high, t_after)):
            st, rec, _ = sharp_stage(
                st,
                c,
                params,
                target=v0,
                duration=dur,
                i_max=i_max,
                rate_up=math.inf,
                rate_down=math.inf,
                record=True,
            )
            recs.append(rec)
        out[mode] = StageRecord(
            *(
                np.concatenate([getattr(r, f) for r in recs])
                for f in StageRecord.__dataclass_fields__
            )
        )
    return out


def compare(
    usage: Schedule,
    ctrl: PIController,
    policy: AdaptivePolicy = DEFAULT_POLICY,
    params: DriveParams = PAPER,
    *,
    feedback: str = "true",
    seed: int = 0,
    open_loop: LifeResult | None = None,
) -> dict[str, object]:
    """Open loop against the adaptive closed loop on the same usage (the CLI's JSON core).

    ``life_ratio`` = adaptive life / open-loop life; ``distance_ratio`` = adaptive distance
    per cycle / open-loop distance per cycle; ``energy_per_km_ratio`` likewise.
    """
    ol = open_loop if open_loop is not None else open_loop_life(usage, params)
    ad = closed_loop_life(usage, ctrl, policy, params, feedback=feedback, seed=seed)
    return comparison(ol, ad, nominal_speed(_cycle_source(usage)[0], params))


def comparison(open_loop: LifeResult, adaptive: LifeResult, reference: float) -> dict[str, object]:
    """The comparison dict of :func:`compare` from two finished lives."""
    ol, ad = open_loop, adaptive
    return {
        "open_loop": ol.as_dict(),
        "adaptive": ad.as_dict(),
        "life_ratio": _ratio(ad.life_h, ol.life_h),
        "distance_ratio": ad.distance_per_cycle_km / ol.distance_per_cycle_km,
        "energy_per_km_ratio": (ad.energy_kJ / ad.distance_km) / (ol.energy_kJ / ol.distance_km),
        "reference_mps": reference,
    }


def _ratio(a: float | None, b: float | None) -> float | None:
    return None if a is None or b is None else a / b


def pareto(
    usage: Schedule,
    ctrl: PIController,
    *,
    knob: str = "k_speed",
    values: tuple[float, ...] = (0.0, 0.05, 0.1, 0.2, 0.3),
    base: AdaptivePolicy = SOFT_ONLY,
    params: DriveParams = PAPER,
    feedback: str = "true",
    seed: int = 0,
) -> dict[str, Array]:
    """Life against distance per cycle as one derating knob of the policy varies.

    Returns arrays ``value, life_h, distance_per_cycle_km, energy_kJ, rms_error_mps`` (one
    closed-loop life per value).
    """
    if knob not in AdaptivePolicy.__dataclass_fields__:
        raise ValueError(f"knob must be a field of AdaptivePolicy, got {knob!r}")
    rows = []
    for v in values:
        r = closed_loop_life(
            usage, ctrl, base.with_values(**{knob: v}), params, feedback=feedback, seed=seed
        )
        rows.append(
            (v, r.life_h or math.nan, r.distance_per_cycle_km, r.energy_kJ, r.rms_error_mps)
        )
    a = np.array(rows, dtype=float)
    return {
        k: a[:, j]
        for j, k in enumerate(
            ("value", "life_h", "distance_per_cycle_km", "energy_kJ", "rms_error_mps")
        )
    }


def random_usage_study(
    ctrl: PIController,
    policy: AdaptivePolicy = DEFAULT_POLICY,
    params: DriveParams = PAPER,
    *,
    n_units: int = 4,
    seed: int = 2016,
    feedback: str = "true",
) -> dict[str, Array]:
    """The comparison under the paper's external randomness (th ~ Exp(10000 s), tl ~ Exp(10 s)).

    Unit ``j`` uses :func:`fdlab.sampling.random_square` with the ``j``-th child of
    ``SeedSequence(seed)``; open and closed loop see the same cycles. Returns per-unit
    arrays ``open_life_h, adaptive_life_h, life_ratio, distance_ratio``.
    """
    from ..reliability.sampling import random_square

    if int(n_units) < 1:
        raise ValueError(f"n_units must be an int >= 1, got {n_units!r}")
    rows = []
    for j, ss in enumerate(np.random.SeedSequence(seed).spawn(int(n_units))):
        usage = random_square(ss)
        ol = open_loop_life(usage, params)
        ad = closed_loop_life(usage, ctrl, policy, params, feedback=feedback, seed=seed + j)
        rows.append(
            (
                ol.life_h,
                ad.life_h,
                ad.life_h / ol.life_h,
                ad.distance_per_cycle_km / ol.distance_per_cycle_km,
            )
        )
    a = np.array(rows, dtype=float)
    return {
        k: a[:, j]
        for j, k in enumerate(("open_life_h", "adaptive_life_h", "life_ratio", "distance_ratio"))
    }

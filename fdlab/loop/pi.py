"""The PI speed controller of the reliability-adaptive loop, and its design on the linear plant.

The loop controls the wheel (cruise) speed ``v2 = r2·ω2`` [m/s] with the motor current
``I`` [A] as its output, saturated to ``[0, I_max]`` (no motion reversal, eqs. 4–5).

* :class:`PIController` — discrete PI at ``dt`` (default 100 Hz) with setpoint weighting
  ``β`` (bumpless reference changes: with ``β = 0`` a reference step never kicks the
  current), an output slew limit, and anti-windup by **back-calculation** (default;
  ``"conditional"`` integration and ``"none"`` are there to compare).
  :meth:`PIController.step` is a pure float-in/float-out map used at every sample.
* :func:`slew` — the rate limiter of the reference (and of nothing else: one definition).
* Design on the linearized plant of :mod:`fdlab.linear` with python-control
  (:func:`plant`, :func:`loop_transfer_function`, :func:`reference_transfer_function`,
  :func:`design_pi`, :func:`loop_margins`, :func:`reference_step_info`).

How the loop adapts to the wear is :mod:`fdlab.loop.policy`.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import control as ct
import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from .._choices import ANTI_WINDUP, AntiWindup
from .._docs import loop_doc as _doc
from ..params import PAPER, DriveParams, check_positive

__all__ = [
    "ANTI_WINDUP",
    "PIController",
    "slew",
    "plant",
    "loop_transfer_function",
    "reference_transfer_function",
    "design_pi",
    "loop_margins",
    "reference_step_info",
    "DEFAULT_DT",
]

DEFAULT_DT = 0.01
"""Default controller sample interval [s] (100 Hz; a realistic e-bike speed loop)."""


def _check_unit(name: str, value: float) -> float:
    v = float(value)
    if not (math.isfinite(v) and 0.0 <= v <= 1.0):
        raise ValueError(f"{name} must be in [0, 1], got {value!r}")
    return v


def _check_rate(name: str, value: float) -> float:
    """Return a slew rate as float: > 0, ``inf`` allowed (no limit); else ValueError."""
    v = float(value)
    if math.isnan(v) or v <= 0.0:
        raise ValueError(f"{name} must be in (0, inf], got {value!r}")
    return v


@dataclass(frozen=True)
class PIController:
    """Discrete PI on wheel speed with saturation, anti-windup and setpoint weighting.

    Control law at sample k (error ``e = r − y``, integral state ``x_I`` [A])::

        v   = kp·(β·r − y) + x_I                     unsaturated output [A]
        u   = clip(v, 0, i_max), then |u − u_prev| ≤ slew_current·dt
        x_I ← x_I + dt·(kp/ti·e + (u − v)/tt)        back-calculation
        x_I ← x_I + dt·kp/ti·e   unless saturated and e pushes further   conditional

    Parameters
    ----------
    kp : float
        Proportional gain [A/(m/s)]; > 0.
    ti : float
        Integral time [s]; > 0.
    dt : float
        Sample interval [s]; > 0 (default 0.01 s = 100 Hz).
    setpoint_weight : float
        β [–] in [0, 1]: the fraction of the reference in the proportional term. β = 0
        (default) makes reference changes bumpless (the output never jumps when r jumps).
    anti_windup : {"back-calculation", "conditional", "none"}
        How the integral is kept bounded while the output saturates.
    tt : float or None
        Back-calculation tracking time [s]; default ``ti/2``; must exceed ``dt``.
    slew_current : float
        Output slew limit [A/s]; ``inf`` (default) for none.
    """

    kp: float
    ti: float
    dt: float = DEFAULT_DT
    setpoint_weight: float = 0.0
    anti_windup: AntiWindup = "back-calculation"
    tt: float | None = None
    slew_current: float = math.inf

    def __post_init__(self) -> None:
        for name in ("kp", "ti", "dt"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        object.__setattr__(
            self, "setpoint_weight", _check_unit("setpoint_weight", self.setpoint_weight)
        )
        if self.anti_windup not in ANTI_WINDUP:
            raise ValueError(f"anti_windup must be one of {ANTI_WINDUP}, got {self.anti_windup!r}")
        tt = 0.5 * self.ti if self.tt is None else check_positive("tt", self.tt)
        if tt <= self.dt:
            raise ValueError(
                f"tt must exceed dt = {self.dt} s for a stable tracking loop, got {tt!r}"
            )
        object.__setattr__(self, "tt", tt)
        object.__setattr__(self, "slew_current", _check_rate("slew_current", self.slew_current))

    @property
    def ki(self) -> float:
        """Integral gain ``kp/ti`` [A/(m/s)/s]."""
        return self.kp / self.ti

    @property
    def tracking_time(self) -> float:
        """Back-calculation tracking time [s] (``tt``, resolved from its default ``ti/2``)."""
        return float(self.tt if self.tt is not None else 0.5 * self.ti)

    def with_values(self, **values: Any) -> PIController:
        """Return a copy with some fields changed (validated).

        Parameters
        ----------
        **values
            Field names of :class:`PIController` and their new values.

        Returns
        -------
        PIController
            The changed copy.
        """
        return replace(self, **values)

    def step(
        self, integral: float, ref: float, meas: float, i_max: float, u_prev: float = 0.0
    ) -> tuple[float, float]:
        """Run one sample: the output current and the next integral state.

        Pure: the same inputs give the same outputs; nothing is stored.

        Parameters
        ----------
        integral : float
            PI integral state ``x_I`` [A].
        ref : float
            Reference speed r [m/s].
        meas : float
            Measured wheel speed y [m/s].
        i_max : float
            Current limit [A], ≥ 0.
        u_prev : float
            Output of the previous sample [A] (for the slew limit).

        Returns
        -------
        (float, float)
            ``(u [A], next integral [A])``.
        """
        e = ref - meas
        v = self.kp * (self.setpoint_weight * ref - meas) + integral
        u = min(max(v, 0.0), i_max)
        if self.slew_current != math.inf:
            du = self.slew_current * self.dt
            u = min(max(u, u_prev - du), u_prev + du)
        aw = self.anti_windup
        if aw == "back-calculation":
            integral = integral + self.dt * (self.ki * e + (u - v) / self.tracking_time)
        elif aw == "conditional":
            if not ((v >= i_max and e > 0.0) or (v <= 0.0 and e < 0.0)):
                integral = integral + self.dt * self.ki * e
        else:
            integral = integral + self.dt * self.ki * e
        return u, integral

    def bumpless_integral(self, current: float, ref: float, meas: float) -> float:
        """Return the integral state that makes the output equal ``current`` now.

        Use it to hand over from open-loop operation, or from the quasi-steady smooth stage
        back to the sampled loop, without a jump in the current (a bumpless start).

        Parameters
        ----------
        current : float
            Output to reproduce [A].
        ref : float
            Reference speed [m/s].
        meas : float
            Measured wheel speed [m/s].

        Returns
        -------
        float
            ``x_I`` [A].
        """
        return current - self.kp * (self.setpoint_weight * ref - meas)

    def transfer_function(self) -> ct.TransferFunction:
        """Return the continuous feedback part ``C(s) = kp·(1 + 1/(ti·s))`` (error → current)."""
        return ct.tf([self.kp * self.ti, self.kp], [self.ti, 0.0], inputs="e", outputs="current")

    def discrete_transfer_function(self) -> ct.TransferFunction:
        """Return the sampled law's error → current map (forward-Euler integrator), at ``dt``."""
        # u_k = kp e_k + x_k, x_{k+1} = x_k + dt ki e_k → C(z) = kp + dt·ki/(z − 1)
        return ct.tf(
            [self.kp, self.dt * self.ki - self.kp],
            [1.0, -1.0],
            self.dt,
            inputs="e",
            outputs="current",
        )


def slew(previous: float, target: float, rate_up: float, rate_down: float, dt: float) -> float:
    """Move ``previous`` toward ``target`` by at most ``rate_up·dt`` up / ``rate_down·dt`` down.

    Parameters
    ----------
    previous : float
        Value at the last sample [any unit u].
    target : float
        Value to move toward [u].
    rate_up, rate_down : float
        Largest rise and fall rates [u/s], > 0; ``inf``: jump to the target.
    dt : float
        Sample interval [s].

    Returns
    -------
    float
        The rate-limited value [u].
    """
    if target > previous:
        return min(target, previous + rate_up * dt)
    return max(target, previous - rate_down * dt)


# --- design on the linear model -------------------------------------------------------
@_doc
def plant(
    dbar: float = 0.0, current: float = 20.0, *, params: DriveParams = PAPER
) -> ct.StateSpace:
    """Return the linearized speed plant ``I → v2`` at D̄ (D frozen).

    The 2-state mechanical linearization (eqs. 4–5) of :func:`fdlab.linear.linearize_at`:
    on the controller's time scale (seconds) D is constant; the slow wear pole lives on a
    10⁷ times longer scale.

    Parameters
    ----------
    dbar : float
        Normalised deterioration D̄ [–] of the operating point.
    current : float
        Operating current [A].
    {params}

    Returns
    -------
    control.StateSpace
        Input ``current`` [A], output ``v2`` [m/s] (deviation variables).
    """
    from ..linear.system import linearize_at

    sys = linearize_at(current, dbar, params=params, mechanical_only=True)
    return sys["v2", "current"]


@_doc
def loop_transfer_function(
    ctrl: PIController, dbar: float = 0.0, *, discrete: bool = True, params: DriveParams = PAPER
) -> ct.LTI:
    """Return the loop transfer function ``L = C·P`` at D̄.

    Parameters
    ----------
    {ctrl dbar}
    discrete : bool
        True (default): the sampled controller and the zero-order-hold plant at
        ``ctrl.dt`` (what runs); False: the continuous loop.
    {params}

    Returns
    -------
    control.LTI
        Error [m/s] → v2 [m/s].
    """
    g = plant(dbar, params=params)
    if discrete:
        return ct.series(
            ct.sample_system(g, ctrl.dt, method="zoh"), ctrl.discrete_transfer_function()
        )
    return ct.series(g, ctrl.transfer_function())


@_doc
def reference_transfer_function(
    ctrl: PIController, dbar: float = 0.0, *, params: DriveParams = PAPER
) -> ct.LTI:
    """Return the linear closed loop reference → v2 of the 2-DOF PI at D̄ (continuous).

    With setpoint weight β the reference enters as ``(β·kp + kp/(ti·s))``, the measurement
    as ``C(s)``: ``T_r = (β·kp + ki/s)·P/(1 + C·P)``, i.e. the unity loop
    (:func:`control.feedback`) behind the pre-filter ``(β·kp·s + ki)/(kp·s + ki)``.

    Parameters
    ----------
    {ctrl dbar params}

    Returns
    -------
    control.LTI
        Reference [m/s] → v2 [m/s].
    """
    g = plant(dbar, params=params)
    closed = ct.feedback(ct.series(g, ctrl.transfer_function()), 1)
    pre = ct.tf(
        [ctrl.setpoint_weight * ctrl.kp, ctrl.ki], [ctrl.kp, ctrl.ki], inputs="r", outputs="e"
    )
    return ct.series(pre, closed)


@_doc
def loop_margins(
    ctrl: PIController,
    dbars: ArrayLike = (0.0, 0.3, 0.6, 0.9),
    *,
    discrete: bool = True,
    params: DriveParams = PAPER,
) -> list[dict[str, float]]:
    """Return gain/phase margins and crossover of the loop ``C·P`` along the wear path.

    Parameters
    ----------
    {ctrl}
    dbars : array_like
        Normalised deteriorations D̄ [–] at which to evaluate.
    discrete : bool
        True (default): the sampled controller and the zero-order-hold plant (what runs).
    {params}

    Returns
    -------
    list of dict
        One dict per D̄: ``dbar`` [–], ``gain_margin`` [–] (``inf``: the phase never
        reaches −180°), ``phase_margin_deg`` [°], ``crossover_rad_s`` [rad/s].
    """
    out = []
    # The sampled loop: python-control's polynomial method (the crossings are roots of
    # polynomials in z on the unit circle; its default "best" method warns here and falls
    # back to interpolating a frequency grid, some 50 times slower, which agrees to 1e-4°).
    # The continuous loop: the frequency-response method on a dense grid (the polynomial
    # method reports this loop's infinite gain margin as a finite ~1e15).
    w = np.logspace(-3.0, 4.0 - 1e-6, 6000)
    for x in np.atleast_1d(np.asarray(dbars, dtype=float)):
        lti = loop_transfer_function(ctrl, float(x), discrete=discrete, params=params)
        if discrete:
            gm, pm, _, _, wc, _ = ct.stability_margins(lti, method="poly")
        else:
            gm, pm, _, _, wc, _ = ct.stability_margins(ct.frd(lti, w), method="frd")
        out.append(
            {
                "dbar": float(x),
                "gain_margin": float(gm),
                "phase_margin_deg": float(pm),
                "crossover_rad_s": float(wc),
            }
        )
    return out


@_doc
def design_pi(
    *,
    crossover: float = 2.0,
    dt: float = DEFAULT_DT,
    ti: float | None = None,
    params: DriveParams = PAPER,
    **controller_options: Any,
) -> PIController:
    """Design the PI for the new drive: zero on the slow wheel pole, gain for a crossover.

    The slow mechanical pole of the new drive (≈ 2.2 rad/s) is cancelled by the PI zero
    (``ti = 1/|p_slow|``), leaving an integrator and the fast roller pole (≈ 51 rad/s); the
    gain is chosen so that ``|C·P(jω)| = 1`` at ``crossover``, solved with brentq on
    python-control's frequency response. Check the result with :func:`loop_margins`.

    Why 2 rad/s and not faster: encoder noise on the measured speed reaches the current
    through ``kp`` and makes the slip fluctuate, and the wear is quadratic in the slip
    (eq. 14; :func:`fdlab.loop.noise_wear_rate`): the extra wear grows ≈ as ``kp²``.

    Parameters
    ----------
    crossover : float
        Loop crossover frequency [rad/s], > 0.
    {dt}
    ti : float or None
        Integral time [s]; default: the inverse of the new drive's slow pole.
    {params}
    **controller_options
        Further :class:`PIController` fields (``anti_windup``, ``setpoint_weight`` ...).

    Returns
    -------
    PIController
        The designed controller.
    """
    crossover = check_positive("crossover", crossover)
    g = plant(0.0, params=params)
    if ti is None:
        poles = np.sort(np.abs(np.real(g.poles())))
        ti = 1.0 / float(poles[0])

    def mag_minus_one(kp: float) -> float:
        c = PIController(kp=kp, ti=ti, dt=dt)
        resp = ct.frequency_response(ct.series(g, c.transfer_function()), [crossover])
        return float(np.abs(np.asarray(resp.magnitude).ravel()[0])) - 1.0

    kp = brentq(mag_minus_one, 1e-3, 1e4, xtol=1e-10)
    return PIController(kp=kp, ti=ti, dt=dt, **controller_options)


@_doc
def reference_step_info(
    ctrl: PIController, dbar: float = 0.0, *, t_end: float = 10.0, params: DriveParams = PAPER
) -> dict[str, float]:
    """Return :func:`control.step_info` of the linear closed loop reference → v2 at D̄.

    Parameters
    ----------
    {ctrl dbar}
    t_end : float
        Length of the simulated step [s].
    {params}

    Returns
    -------
    dict
        python-control's step characteristics (``RiseTime`` [s], ``SettlingTime`` [s],
        ``Overshoot`` [%], ...), see :func:`reference_transfer_function`.
    """
    t = np.linspace(0.0, t_end, 4001)
    info = ct.step_info(reference_transfer_function(ctrl, dbar, params=params), T=t)
    return {k: float(v) for k, v in info.items()}

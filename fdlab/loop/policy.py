"""How the loop adapts to the deterioration: the derating policy and all its presets.

:class:`AdaptivePolicy` is the reliability adaptation: the current-derating law
``I_max(D̄)``, an optional speed derating ``v_ref(D̄)`` and the reference slew limits at
starts and stops that turn the sharp stages into soft ones. The presets compared in the
studies live here too: :data:`DEFAULT_POLICY` (the adaptive design), :data:`SOFT_ONLY`
(soft starts and stops, no derating) and :data:`OPEN_LOOP_LIKE` (hard steps, no
adaptation). The physics helpers the policy needs (the nominal speed, the coast-down
deceleration, the current that holds a speed) are the steady state of eqs. 4–5.

Why soft stages (the physics). The contact force on the wheel is ``F = (J2·ω̇2 +
B2·ω2)/r2`` (eq. 5) and the wear rate is ``Ḋ = c·F²/α`` (eqs. 1, 14). Changing the wheel
speed by ``Δω`` in a time ``T`` needs a contact impulse ``≈ J2·Δω/r2``; by Cauchy–Schwarz
the wear of that manoeuvre is at least ``c·(J2·Δω/r2)²/(α·T)``: it falls like ``1/T``,
and a constant acceleration attains the bound. A hard start or stop (``T`` ≈ the slow
mechanical time constant, 0.3–0.5 s) costs ≈ 6.4 in D; a ramp over 60 s about 0.1. The
wheel's own damping decelerates it at ``B2·v2/J2`` (≈ 0.04 m/s² at 4.7 m/s) with no
contact force at all: a stop no faster than that "coast-down" rate does not wear the
contact. In the smooth stage the wear rate at speed v2 is ``c·(B2·v2/r2²)²/α``: it
grows as α falls, which is what the speed/current derating trades against distance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import model
from ..params import PAPER, DriveParams, check_positive
from .pi import _check_rate

__all__ = [
    "AdaptivePolicy",
    "DEFAULT_POLICY",
    "SOFT_ONLY",
    "OPEN_LOOP_LIKE",
    "nominal_speed",
    "coast_deceleration",
    "steady_current",
]

Array = NDArray[np.float64]


def nominal_speed(current: float = 20.0, params: DriveParams = PAPER) -> float:
    """Steady wheel speed v2 [m/s] of a *new* drive at a constant current (eqs. 4–5).

    The fair reference for the comparison with the open loop: the closed loop asks for
    exactly the cruise speed that the open loop's 20 A gives when the drive is new.
    """
    _, w2 = model.steady_state(current, params.alpha0, params)
    return float(params.r2 * w2)


def coast_deceleration(speed: float, params: DriveParams = PAPER) -> float:
    """Deceleration of the wheel with zero contact force, ``B2·v2/J2`` [m/s²] (eq. 5, Fc = 0)."""
    return float(params.B2 * speed / params.J2)


def steady_current(speed: ArrayLike, alpha: ArrayLike, params: DriveParams = PAPER) -> Array:
    """Current that holds the wheel at ``speed`` [m/s] at contact coefficient α [A].

    :func:`fdlab.model.steady_state` is linear in I, so it is inverted by one evaluation at
    1 A: ``I = ω2_target / ω2*(1 A, α)``.
    """
    _, w2_per_amp = model.steady_state(1.0, alpha, params)
    return np.asarray(speed, dtype=float) / (params.r2 * np.asarray(w2_per_amp))


@dataclass(frozen=True)
class AdaptivePolicy:
    """How the loop adapts to the (true or estimated) deterioration D̄.

    Current derating law (``I_max`` never exceeds the undegraded limit ``i_max0``)::

        I_max(D̄) = clip(i_max0 · (1 − k_current · max(D̄ − knee, 0)/(1 − knee)), i_floor, i_max0)

    Speed derating: ``v_ref(D̄) = v_nominal · (1 − k_speed · D̄)``.

    Soft stages: the reference moves at most ``accel`` [m/s²] up and ``decel`` [m/s²] down.
    ``decel=None`` uses the coast-down rate of the nominal speed (:func:`coast_deceleration`),
    so a stop never brakes the wheel through the contact. With ``accel_scales_with_alpha``
    the start ramp slows in proportion to ``α/α(0) = 1 − D̄`` (floor 0.2), which keeps the
    start-up wear per cycle constant as the contact wears (the ramp wear ∝ 1/(α·T)).

    Parameters
    ----------
    i_max0 : float
        Undegraded current limit [A]; > 0 (default 25 A, 25 % headroom over 20 A).
    k_current : float
        Current-derating aggressiveness in [0, 1) (0: no derating).
    knee : float
        D̄ below which the current is not derated, in [0, 1).
    i_floor : float
        Lowest current limit [A]; in (0, i_max0].
    k_speed : float
        Speed-derating aggressiveness in [0, 1).
    accel, decel : float
        Reference slew limits [m/s²]; ``inf`` = hard (the open loop's step).
    accel_scales_with_alpha : bool
    """

    i_max0: float = 25.0
    k_current: float = 0.0
    knee: float = 0.0
    i_floor: float = 5.0
    k_speed: float = 0.0
    accel: float = 0.1
    decel: float | None = None
    accel_scales_with_alpha: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "i_max0", check_positive("i_max0", self.i_max0))
        for name in ("k_current", "knee", "k_speed"):
            v = float(getattr(self, name))
            if not (math.isfinite(v) and 0.0 <= v < 1.0):
                raise ValueError(f"{name} must be in [0, 1), got {v!r}")
            object.__setattr__(self, name, v)
        f = check_positive("i_floor", self.i_floor)
        if f > self.i_max0:
            raise ValueError(f"i_floor must be in (0, i_max0 = {self.i_max0}] A, got {f!r}")
        object.__setattr__(self, "i_floor", f)
        object.__setattr__(self, "accel", _check_rate("accel", self.accel))
        if self.decel is not None:
            object.__setattr__(self, "decel", _check_rate("decel", self.decel))

    def with_values(self, **values: object) -> AdaptivePolicy:
        """A copy with some fields changed (validated)."""
        return replace(self, **values)  # type: ignore[arg-type]

    def i_max(self, dbar: float) -> float:
        """Current limit ``I_max(D̄)`` [A]; non-increasing in D̄ and ≤ ``i_max0``."""
        x = min(max(float(dbar), 0.0), 1.0)
        frac = max(x - self.knee, 0.0) / (1.0 - self.knee)
        return min(max(self.i_max0 * (1.0 - self.k_current * frac), self.i_floor), self.i_max0)

    def speed_reference(self, v_nominal: float, dbar: float) -> float:
        """Derated speed reference ``v_ref(D̄)`` [m/s]."""
        x = min(max(float(dbar), 0.0), 1.0)
        return v_nominal * (1.0 - self.k_speed * x)

    def accel_limit(self, dbar: float) -> float:
        """Start-up slew limit [m/s²] at D̄."""
        if not self.accel_scales_with_alpha:
            return self.accel
        return self.accel * max(1.0 - min(max(float(dbar), 0.0), 1.0), 0.2)

    def decel_limit(self, v_nominal: float, params: DriveParams = PAPER) -> float:
        """Stop slew limit [m/s²]: ``decel`` or the coast-down rate at ``v_nominal``."""
        return coast_deceleration(v_nominal, params) if self.decel is None else float(self.decel)


OPEN_LOOP_LIKE = AdaptivePolicy(accel=math.inf, decel=math.inf)
"""No adaptation and hard steps (what a plain speed loop does to the contact)."""


DEFAULT_POLICY = AdaptivePolicy(k_speed=0.06, k_current=0.3, knee=0.5)
"""The adaptive design compared with the open loop: soft starts (0.1 m/s²), coast-rate
stops, 6 % speed derating at D̄ = 1, current limit 25 A derated by 30 % from D̄ = 0.5."""


SOFT_ONLY = AdaptivePolicy()
"""Soft starts and stops, no derating."""

"""How the loop adapts to the deterioration: the derating policy and all its presets.

:class:`AdaptivePolicy` is the reliability adaptation: the current-derating law
``I_max(D̄)``, an optional speed derating ``v_ref(D̄)``, the reference slew limits at
starts and stops that turn the sharp stages into soft ones, and what the drive does in
the off phases. Every preset compared in the studies lives here (:data:`PRESETS`):
:data:`DEFAULT_POLICY` (the adaptive design), :data:`SOFT_ONLY` (soft starts and stops, no
derating), :data:`OPEN_LOOP_LIKE` (hard steps, no adaptation) and :data:`SWITCH_OFF` (the
adaptive design with the motor really off, ``I = 0``, through every off phase). The
physics helpers the policy needs (the nominal speed, the coast-down deceleration, the
current that holds a speed) are the steady state of eqs. 4–5.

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

What the coast-rate stop costs. To keep the contact force near zero while the wheel
coasts, the roller must keep turning in step with it, and the roller's own viscous
friction ``B1·ω1`` (eq. 4) then needs almost the whole running current (≈ 19 A of 20 A):
the motor stays on through the off phase (``off_phase="track"``). With
``off_phase="switch-off"`` the current is zero instead, the roller's friction brakes the
wheel through the contact (a hard stop, ≈ 6 in D), and the next start re-engages softly
from whatever speed the wheel has left (:func:`fdlab.loop.re_engage`).

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import model
from .._choices import OFF_PHASES, POLICY_KNOBS, POLICY_NAMES, OffPhase, PolicyName
from .._docs import loop_doc as _doc
from ..params import PAPER, DriveParams, check_positive
from .pi import _check_rate

__all__ = [
    "AdaptivePolicy",
    "DEFAULT_POLICY",
    "SOFT_ONLY",
    "OPEN_LOOP_LIKE",
    "SWITCH_OFF",
    "PRESETS",
    "policy_from_spec",
    "nominal_speed",
    "coast_deceleration",
    "steady_current",
]

Array = NDArray[np.float64]


def nominal_speed(current: float = 20.0, *, params: DriveParams = PAPER) -> float:
    """Return the steady wheel speed v2 of a *new* drive at a constant current (eqs. 4–5).

    The fair reference for the comparison with the open loop: the closed loop asks for
    exactly the cruise speed that the open loop's 20 A gives when the drive is new.

    Parameters
    ----------
    current : float
        Motor current [A].
    params : DriveParams
        The drive (Table 3); its α(0) is used.

    Returns
    -------
    float
        ``r2·ω2*(I, α(0))`` [m/s].
    """
    _, w2 = model.steady_state(current, params.alpha0, params)
    return float(params.r2 * w2)


@_doc
def coast_deceleration(speed: float, *, params: DriveParams = PAPER) -> float:
    """Return the wheel's deceleration with zero contact force, ``B2·v2/J2`` (eq. 5, Fc = 0).

    Parameters
    ----------
    speed : float
        Wheel speed v2 [m/s].
    {params}

    Returns
    -------
    float
        ``B2·v2/J2`` [m/s²].
    """
    return float(params.B2 * speed / params.J2)


@_doc
def steady_current(speed: ArrayLike, alpha: ArrayLike, *, params: DriveParams = PAPER) -> Array:
    """Return the current that holds the wheel at ``speed`` at contact coefficient α (eqs. 4–5).

    :func:`fdlab.model.steady_state` is linear in I, so it is inverted by one evaluation at
    1 A: ``I = ω2_target / ω2*(1 A, α)``.

    Parameters
    ----------
    speed : array_like
        Wheel speed v2 to hold [m/s].
    alpha : array_like
        Contact coefficient α [N·s/m].
    {params}

    Returns
    -------
    numpy.ndarray
        Current [A] (broadcast of ``speed`` and ``alpha``).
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
        Current-derating aggressiveness [–] in [0, 1) (0: no derating).
    knee : float
        D̄ below which the current is not derated [–], in [0, 1).
    i_floor : float
        Lowest current limit [A]; in (0, i_max0].
    k_speed : float
        Speed-derating aggressiveness [–] in [0, 1).
    accel : float
        Start-up reference slew limit [m/s²] in (0, inf]; ``inf``: a step.
    decel : float or None
        Stop reference slew limit [m/s²] in (0, inf]; ``None``: the coast-down rate.
    accel_scales_with_alpha : bool
        Slow the start ramp as the contact wears (see above).
    off_phase : {"track", "switch-off"}
        What the drive does while the usage is off. ``"track"`` (default): the loop keeps
        following the slew-limited reference toward 0 (with the coast-rate ``decel`` the
        roller turns in step with the coasting wheel, which needs ≈ the running current).
        ``"switch-off"``: ``I = 0`` through the whole off phase; the next start re-engages
        from the wheel's remaining speed with the roller synchronised
        (:func:`fdlab.loop.re_engage`) and ramps up at ``accel``.
    """

    i_max0: float = 25.0
    k_current: float = 0.0
    knee: float = 0.0
    i_floor: float = 5.0
    k_speed: float = 0.0
    accel: float = 0.1
    decel: float | None = None
    accel_scales_with_alpha: bool = False
    off_phase: OffPhase = "track"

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
        if self.off_phase not in OFF_PHASES:
            raise ValueError(f"off_phase must be one of {OFF_PHASES}, got {self.off_phase!r}")

    def with_values(self, **values: object) -> AdaptivePolicy:
        """Return a copy with some fields changed (validated).

        Parameters
        ----------
        **values
            Field names of :class:`AdaptivePolicy` and their new values.

        Returns
        -------
        AdaptivePolicy
            The changed copy.
        """
        known = {f.name for f in fields(self)}
        for name in values:
            if name not in known:
                valid = ", ".join(sorted(known))
                raise ValueError(f"unknown AdaptivePolicy field {name!r}; valid names: {valid}")
        return replace(self, **values)  # type: ignore[arg-type]

    @_doc
    def i_max(self, dbar: float) -> float:
        """Return the current limit ``I_max(D̄)`` [A]; non-increasing in D̄ and ≤ ``i_max0``.

        Parameters
        ----------
        {dbar_clipped}

        Returns
        -------
        float
            ``I_max(D̄)`` [A].
        """
        x = min(max(float(dbar), 0.0), 1.0)
        frac = max(x - self.knee, 0.0) / (1.0 - self.knee)
        return min(max(self.i_max0 * (1.0 - self.k_current * frac), self.i_floor), self.i_max0)

    @_doc
    def speed_reference(self, v_nominal: float, dbar: float) -> float:
        """Return the derated speed reference ``v_ref(D̄)`` [m/s].

        Parameters
        ----------
        v_nominal : float
            Speed asked for by the usage [m/s].
        {dbar_clipped}

        Returns
        -------
        float
            ``v_nominal·(1 − k_speed·D̄)`` [m/s].
        """
        x = min(max(float(dbar), 0.0), 1.0)
        return v_nominal * (1.0 - self.k_speed * x)

    def accel_limit(self, dbar: float) -> float:
        """Return the start-up slew limit [m/s²] at D̄.

        Parameters
        ----------
        dbar : float
            Normalised deterioration D̄ [–].

        Returns
        -------
        float
            ``accel``, or ``accel·max(1 − D̄, 0.2)`` with ``accel_scales_with_alpha``.
        """
        if not self.accel_scales_with_alpha:
            return self.accel
        return self.accel * max(1.0 - min(max(float(dbar), 0.0), 1.0), 0.2)

    @_doc
    def decel_limit(self, v_nominal: float, *, params: DriveParams = PAPER) -> float:
        """Return the stop slew limit [m/s²]: ``decel`` or the coast-down rate at ``v_nominal``.

        Parameters
        ----------
        v_nominal : float
            Speed the stop starts from [m/s] (for the coast-down rate).
        {params}

        Returns
        -------
        float
            The stop slew limit [m/s²].
        """
        if self.decel is None:
            return coast_deceleration(v_nominal, params=params)
        return float(self.decel)


OPEN_LOOP_LIKE = AdaptivePolicy(accel=math.inf, decel=math.inf)
"""No adaptation and hard steps (what a plain speed loop does to the contact)."""

DEFAULT_POLICY = AdaptivePolicy(k_speed=0.06, k_current=0.3, knee=0.5)
"""The adaptive design compared with the open loop: soft starts (0.1 m/s²), coast-rate
stops with the roller kept in step (the motor stays on through the off phase), 6 % speed
derating at D̄ = 1, current limit 25 A derated by 30 % from D̄ = 0.5."""

SOFT_ONLY = AdaptivePolicy()
"""Soft starts and coast-rate stops, no derating."""

SWITCH_OFF = DEFAULT_POLICY.with_values(off_phase="switch-off")
""":data:`DEFAULT_POLICY` with the motor really off (``I = 0``) through every off phase and
a soft re-engagement at the next start: what the coast-rate stop's off-phase current buys."""

PRESETS: Mapping[PolicyName, AdaptivePolicy] = MappingProxyType(
    {
        "default": DEFAULT_POLICY,
        "soft": SOFT_ONLY,
        "none": OPEN_LOOP_LIKE,
        "switch-off": SWITCH_OFF,
    }
)
"""Every named policy (``fdlab control --derate NAME``; read-only)."""


def _knob_value(name: str, text: str) -> float | None:
    text = text.strip()
    if name == "decel" and text == "coast":
        return None
    if text == "inf":
        return math.inf
    try:
        v = float(text)
    except ValueError:
        raise ValueError(f"derating {name} must be a number, got {text!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"derating {name} must be finite or 'inf', got {text!r}")
    return v


def policy_from_spec(spec: str) -> AdaptivePolicy:
    """Return the policy a text names: a preset, or ``NAME=VALUE,...`` over the default.

    Parameters
    ----------
    spec : str
        One of :data:`PRESETS` (``"default"``, ``"soft"``, ``"none"``, ``"switch-off"``), or
        comma-separated ``NAME=VALUE`` with ``NAME`` in ``k_speed, k_current, knee, i_max0,
        i_floor, accel, decel`` applied on top of :data:`DEFAULT_POLICY`. ``VALUE`` is a
        number, ``inf`` (a hard step for ``accel``/``decel``) or ``coast`` (``decel``: the
        coast-down rate).

    Returns
    -------
    AdaptivePolicy
        The validated policy.
    """
    spec = spec.strip()
    if spec in POLICY_NAMES:
        return PRESETS[spec]
    values: dict[str, float | None] = {}
    for item in spec.split(","):
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or name not in POLICY_KNOBS:
            raise ValueError(
                f"derating expects {', '.join(POLICY_NAMES)} or NAME=VALUE with NAME in "
                f"{', '.join(POLICY_KNOBS)}; got {item!r}"
            )
        values[name] = _knob_value(name, text)
    return DEFAULT_POLICY.with_values(**values)

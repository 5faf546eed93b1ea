"""Studies of the reliability-adaptive loop: windup, trade-offs, random usage.

* :func:`windup_demo`: the windup that anti-windup prevents, on a derating event
  (:class:`WindupDemo`);
* :func:`pareto`: life against distance per cycle as one derating knob varies
  (:class:`ParetoFront`);
* :func:`random_usage_study`: open against closed loop under the paper's external
  randomness, unit by unit (:class:`RandomUsageStudy`).

The open-against-closed comparison on one usage is :mod:`fdlab.loop.comparison`.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import model
from .._choices import POLICY_KNOBS, AntiWindup, Feedback, PolicyKnob
from .._docs import loop_doc as _doc
from ..inputs import Schedule
from ..params import PAPER, DriveParams
from .life import LifeResult, closed_loop_life, open_loop_life
from .pi import PIController
from .policy import DEFAULT_POLICY, SOFT_ONLY, AdaptivePolicy, nominal_speed, steady_current
from .stages import LoopState, RNGLike, StageRecord, _seed_sequence, sharp_stage

__all__ = [
    "WindupDemo",
    "windup_demo",
    "ParetoFront",
    "pareto",
    "RandomUsageStudy",
    "random_usage_study",
]

Array = NDArray[np.float64]
_HOUR, _KM, _KJ = 3600.0, 1e3, 1e3


@_doc
@dataclass(frozen=True)
class WindupDemo:
    """The loop through a derating event, one record per anti-windup mode.

    Parameters
    ----------
    records : mapping of str to StageRecord
        The samples of the whole event per anti-windup mode.
    v_nominal : float
        Cruise speed and reference [m/s].
    t_recovery : float
        Time the current limit returns to ``i_high`` [s].
    {event_currents params}
    """

    records: Mapping[AntiWindup, StageRecord]
    v_nominal: float
    t_recovery: float
    i_low: float
    i_high: float
    params: DriveParams = field(default=PAPER, repr=False)

    @_doc
    def integral_peak(self, mode: AntiWindup) -> float:
        """Return the largest PI integral state of a mode [A].

        Parameters
        ----------
        {windup_mode}
        """
        return float(self.records[mode].integral.max())

    @_doc
    def overshoot(self, mode: AntiWindup) -> float:
        """Return the speed overshoot after the limit returns, ``max(v2)/v_nominal − 1`` [–].

        Parameters
        ----------
        {windup_mode}
        """
        r = self.records[mode]
        after = r.t >= self.t_recovery
        return float(self.params.r2 * r.omega_wheel[after].max() / self.v_nominal - 1.0)

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON view: per mode the integral peak [A] and overshoot [–]."""
        return {
            "v_nominal_mps": self.v_nominal,
            "i_low_A": self.i_low,
            "i_high_A": self.i_high,
            "modes": {
                m: {"integral_peak_A": self.integral_peak(m), "overshoot": self.overshoot(m)}
                for m in self.records
            },
        }


@_doc
def windup_demo(
    ctrl: PIController,
    *,
    dbar: float = 0.0,
    current: float = 20.0,
    i_low: float = 15.0,
    i_high: float = 25.0,
    t_before: float = 5.0,
    t_low: float = 30.0,
    t_after: float = 40.0,
    modes: tuple[AntiWindup, ...] = ("none", "conditional", "back-calculation"),
    params: DriveParams = PAPER,
) -> WindupDemo:
    """Run the loop through a derating event with each anti-windup mode.

    The drive cruises at the nominal speed; the current limit drops from ``i_high`` to
    ``i_low`` for ``t_low`` (a derating step: the loop saturates, the speed sags), then
    returns. Without anti-windup the integral grows by ``ki·e·t_low`` during the
    saturation and the speed overshoots long after the limit is lifted.

    Parameters
    ----------
    ctrl : PIController
        The controller (its ``anti_windup`` is replaced by each mode).
    dbar : float
        Normalised deterioration D̄ [–] of the contact (frozen for the demo).
    current : float
        Open-loop current whose new-drive speed is the cruise speed [A].
    {event_currents}
    t_before, t_low, t_after : float
        Durations before, during and after the event [s].
    modes : tuple of str
        Anti-windup modes to run.
    {params}

    Returns
    -------
    WindupDemo
        One record per mode.
    """
    v0 = nominal_speed(current, params=params)
    d = params.deterioration_at(dbar)
    alpha = float(params.alpha(d))
    i0 = float(steady_current(v0, alpha, params=params))
    w1, w2 = model.steady_state(i0, alpha, params)
    out: dict[AntiWindup, StageRecord] = {}
    for mode in modes:
        c = ctrl.with_values(anti_windup=mode)
        st = LoopState(float(w1), float(w2), d, c.bumpless_integral(i0, v0, v0), v0, i0, 0.0)
        recs = []
        for i_max, dur in ((i_high, t_before), (i_low, t_low), (i_high, t_after)):
            res = sharp_stage(
                st,
                c,
                target=v0,
                duration=dur,
                i_max=i_max,
                rate_up=math.inf,
                rate_down=math.inf,
                record=True,
                params=params,
            )
            st = res.state
            assert res.record is not None  # record=True and duration > 0
            recs.append(res.record)
        out[mode] = StageRecord.concatenate(recs)
    return WindupDemo(out, v0, t_before + t_low, i_low, i_high, params)


@dataclass(frozen=True)
class ParetoFront:
    """Closed-loop lives along one derating knob of the policy.

    Parameters
    ----------
    knob : str
        The :class:`AdaptivePolicy` field varied.
    values : tuple of float
        Its values, one life each [the unit of the knob: A for currents, – for D̄ levels].
    lives : tuple of LifeResult
        The lives, in the order of ``values``.
    """

    knob: PolicyKnob
    values: tuple[float, ...]
    lives: tuple[LifeResult, ...]

    @property
    def life(self) -> Array:
        """Failure times [s] (NaN where a life outlasted the horizon)."""
        return np.array([math.nan if r.life is None else r.life for r in self.lives])

    @property
    def distance_per_cycle(self) -> Array:
        """Distance per usage cycle [m]."""
        return np.array([r.distance_per_cycle for r in self.lives])

    @property
    def energy(self) -> Array:
        """Converted energy over each life [J]."""
        return np.array([r.energy for r in self.lives])

    @property
    def rms_speed_error(self) -> Array:
        """RMS speed error over the on phases [m/s]."""
        return np.array([r.rms_speed_error for r in self.lives])

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON view (lists, display units in ``_h``/``_km``/``_kJ`` keys)."""
        return {
            "knob": self.knob,
            "value": list(self.values),
            "life_h": (self.life / _HOUR).tolist(),
            "distance_per_cycle_km": (self.distance_per_cycle / _KM).tolist(),
            "energy_kJ": (self.energy / _KJ).tolist(),
            "rms_error_mps": self.rms_speed_error.tolist(),
        }


@_doc
def pareto(
    usage: Schedule,
    ctrl: PIController,
    *,
    knob: PolicyKnob = "k_speed",
    values: tuple[float, ...] = (0.0, 0.05, 0.1, 0.2, 0.3),
    base: AdaptivePolicy = SOFT_ONLY,
    feedback: Feedback = "true",
    rng: RNGLike = None,
    params: DriveParams = PAPER,
) -> ParetoFront:
    """Trace life against distance per cycle as one derating knob of the policy varies.

    Parameters
    ----------
    {usage speed_ctrl}
    knob : str
        The :class:`AdaptivePolicy` field to vary (``k_speed``, ``k_current``, ``knee``,
        ``i_max0``, ``i_floor``, ``accel``, ``decel``).
    values : tuple of float
        Its values, in the knob's unit ([–] for ``k_speed``, ``k_current``, ``knee``; [A]
        for ``i_max0``, ``i_floor``; [m/s²] for ``accel``, ``decel``).
    base : AdaptivePolicy
        The policy the knob is set on.
    {feedback}
    rng : int, numpy.random.Generator, numpy.random.SeedSequence or None
        Randomness of the measurement noise; every life gets the same noise.
    {params}

    Returns
    -------
    ParetoFront
        One closed-loop life per value.
    """
    if knob not in POLICY_KNOBS:
        raise ValueError(f"knob must be one of {POLICY_KNOBS}, got {knob!r}")
    seed = _seed_sequence(rng)  # every life sees the same noise (common random numbers)
    lives = tuple(
        closed_loop_life(
            usage,
            ctrl,
            base.with_values(**{knob: v}),
            feedback=feedback,
            rng=np.random.default_rng(seed),
            params=params,
        )
        for v in values
    )
    return ParetoFront(knob, tuple(float(v) for v in values), lives)


@dataclass(frozen=True)
class RandomUsageStudy:
    """Open against closed loop, unit by unit, under random usage.

    Parameters
    ----------
    open_loop, adaptive : tuple of LifeResult
        Unit ``j``'s open-loop and closed-loop lives (the same usage realisation).
    """

    open_loop: tuple[LifeResult, ...]
    adaptive: tuple[LifeResult, ...]

    @staticmethod
    def _lives(results: tuple[LifeResult, ...]) -> Array:
        return np.array([math.nan if r.life is None else r.life for r in results])

    @property
    def open_life(self) -> Array:
        """Open-loop failure times [s] (NaN: no failure within the horizon)."""
        return self._lives(self.open_loop)

    @property
    def adaptive_life(self) -> Array:
        """Closed-loop failure times [s] (NaN: no failure within the horizon)."""
        return self._lives(self.adaptive)

    @property
    def life_ratio(self) -> Array:
        """Closed over open-loop life per unit [–]."""
        return self.adaptive_life / self.open_life

    @property
    def distance_ratio(self) -> Array:
        """Closed over open-loop distance per cycle per unit [–]."""
        pairs = zip(self.open_loop, self.adaptive, strict=True)
        return np.array([a.distance_per_cycle / o.distance_per_cycle for o, a in pairs])

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON view: per-unit lists and the life ratio's min, mean and max."""
        ratio = self.life_ratio
        return {
            "units": len(self.adaptive),
            "open_life_h": (self.open_life / _HOUR).tolist(),
            "adaptive_life_h": (self.adaptive_life / _HOUR).tolist(),
            "life_ratio": ratio.tolist(),
            "distance_ratio": self.distance_ratio.tolist(),
            "life_ratio_min": float(np.min(ratio)),
            "life_ratio_mean": float(np.mean(ratio)),
            "life_ratio_max": float(np.max(ratio)),
            "distance_ratio_mean": float(np.mean(self.distance_ratio)),
        }


@_doc
def random_usage_study(
    ctrl: PIController,
    policy: AdaptivePolicy = DEFAULT_POLICY,
    *,
    n_units: int = 4,
    rng: RNGLike = 2016,
    feedback: Feedback = "true",
    params: DriveParams = PAPER,
) -> RandomUsageStudy:
    """Compare open and closed loop under the paper's external randomness (Section 2.4).

    Every cycle draws ``th ~ Exp(10000 s)``, ``tl ~ Exp(10 s)``. Unit ``j`` uses
    :func:`fdlab.reliability.random_square` with the ``j``-th child of ``rng``'s
    :class:`numpy.random.SeedSequence` (``SeedSequence(rng).spawn(n_units)`` for an int),
    and its measurement noise comes from that child too; open and closed loop see the same
    cycles.

    Parameters
    ----------
    {speed_ctrl policy}
    n_units : int
        Number of units, ≥ 1.
    rng : int, numpy.random.Generator, numpy.random.SeedSequence or None
        Root of the units' randomness (normalised with :func:`numpy.random.default_rng`).
    {feedback params}

    Returns
    -------
    RandomUsageStudy
        Both lives of every unit.
    """
    from ..reliability.sampling import random_square

    if isinstance(n_units, bool) or not isinstance(n_units, (int, np.integer)) or n_units < 1:
        raise ValueError(f"n_units must be an int >= 1, got {n_units!r}")
    open_lives, closed_lives = [], []
    for ss in _seed_sequence(rng).spawn(int(n_units)):
        usage = random_square(ss)
        open_lives.append(open_loop_life(usage, params=params))
        closed_lives.append(
            closed_loop_life(
                usage, ctrl, policy, feedback=feedback, rng=np.random.default_rng(ss), params=params
            )
        )
    return RandomUsageStudy(tuple(open_lives), tuple(closed_lives))

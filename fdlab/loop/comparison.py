"""Open loop against the reliability-adaptive closed loop on the same usage.

* :class:`LoopComparison` — two finished lives side by side: life, distance and energy
  ratios, and what the adaptive loop draws in the off phases (the cost of keeping the
  roller in step with the coasting wheel);
* :func:`compare_lives` — run both lives on one usage and compare them;
* :func:`control_study` / :class:`ControlStudy` — everything ``fdlab control`` prints:
  the PI designed for a crossover and rate, its margins, the comparison on the chosen
  usage (:func:`control_usage`) and, with estimated feedback, the true-feedback life that
  says how much of the gain the estimate keeps.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from .._choices import CONTROL_SCENARIOS, FEEDBACKS, ControlScenario, Feedback
from .._docs import loop_doc as _doc
from ..inputs import Schedule
from ..params import PAPER, DriveParams
from .life import LifeResult, _cycle_source, closed_loop_life, open_loop_life
from .pi import PIController, design_pi, loop_margins
from .policy import DEFAULT_POLICY, AdaptivePolicy, nominal_speed
from .stages import RNGLike, _seed_sequence

__all__ = [
    "LoopComparison",
    "compare_lives",
    "ControlStudy",
    "control_study",
    "control_usage",
]


def _ratio(a: float | None, b: float | None) -> float | None:
    return None if a is None or b is None else a / b


@dataclass(frozen=True)
class LoopComparison:
    """The open loop and the adaptive closed loop on the same usage.

    Parameters
    ----------
    open_loop, adaptive : LifeResult
        The two lives.
    reference : float
        The speed the closed loop asks for while on [m/s].
    """

    open_loop: LifeResult
    adaptive: LifeResult
    reference: float

    @property
    def life_ratio(self) -> float | None:
        """Adaptive over open-loop life [–] (None if either did not fail)."""
        return _ratio(self.adaptive.life, self.open_loop.life)

    @property
    def distance_ratio(self) -> float:
        """Adaptive over open-loop distance per usage cycle [–]."""
        return self.adaptive.distance_per_cycle / self.open_loop.distance_per_cycle

    @property
    def energy_ratio(self) -> float:
        """Adaptive over open-loop electrical energy per distance [–] (J/m over J/m)."""
        return self.adaptive.energy_per_distance / self.open_loop.energy_per_distance

    @property
    def off_phase_current_mean(self) -> float:
        """The adaptive loop's mean current in the off phases [A] (the open loop's is 0)."""
        return self.adaptive.off_phase_current_mean

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON view (the core of ``fdlab control --json``)."""
        return {
            "open_loop": self.open_loop.to_dict(),
            "adaptive": self.adaptive.to_dict(),
            "life_ratio": self.life_ratio,
            "distance_ratio": self.distance_ratio,
            "energy_per_km_ratio": self.energy_ratio,
            "reference_mps": self.reference,
            "energy_ratio": self.energy_ratio,
            "off_phase_current_mean_A": self.off_phase_current_mean,
        }


@_doc
def compare_lives(
    usage: Schedule,
    ctrl: PIController,
    policy: AdaptivePolicy = DEFAULT_POLICY,
    *,
    feedback: Feedback = "true",
    rng: RNGLike = None,
    open_loop: LifeResult | None = None,
    progress: bool = False,
    params: DriveParams = PAPER,
) -> LoopComparison:
    """Run the open loop and the adaptive closed loop on the same usage and compare them.

    Parameters
    ----------
    {usage speed_ctrl policy feedback}
    rng : int, numpy.random.Generator, numpy.random.SeedSequence or None
        Randomness of the measurement noise.
    open_loop : LifeResult, optional
        The open-loop life on this usage, if already computed.
    progress : bool
        Show a tqdm bar of the closed loop's D̄ on stderr.
    {params}

    Returns
    -------
    LoopComparison
        Both lives and their ratios.
    """
    ol = open_loop if open_loop is not None else open_loop_life(usage, params=params)
    ad = closed_loop_life(
        usage, ctrl, policy, feedback=feedback, rng=rng, progress=progress, params=params
    )
    amplitude = float(_cycle_source(usage).amplitude)
    return LoopComparison(ol, ad, nominal_speed(amplitude, params=params))


def control_usage(scenario: ControlScenario, rng: RNGLike = None) -> Schedule:
    """Return the usage of a ``fdlab control`` scenario.

    Parameters
    ----------
    scenario : {"paper-square", "external"}
        ``"paper-square"``: :data:`fdlab.inputs.FIG10` (20 A, on 10000 s, off 10 s);
        ``"external"``: :func:`fdlab.reliability.random_square` (``th ~ Exp(10000 s)``,
        ``tl ~ Exp(10 s)``, Section 2.4) seeded by ``rng``.
    rng : int, numpy.random.Generator, numpy.random.SeedSequence or None
        Randomness of the external usage.

    Returns
    -------
    Schedule
        The usage (also a :class:`fdlab.inputs.CycleSource`).
    """
    from ..inputs import FIG10

    if scenario not in CONTROL_SCENARIOS:
        raise ValueError(f"scenario must be one of {CONTROL_SCENARIOS}, got {scenario!r}")
    if scenario == "paper-square":
        return FIG10
    from ..reliability.sampling import random_square

    return random_square(_seed_sequence(rng))


@_doc
@dataclass(frozen=True)
class ControlStudy:
    """What ``fdlab control`` computes: the design, its margins and the comparison.

    Parameters
    ----------
    {scenario}
    feedback : {"true", "estimated"}
        The D̄ the adaptation used.
    {policy}
    ctrl : PIController
        The designed controller.
    margins : tuple of dict
        :func:`fdlab.loop.loop_margins` at D̄ = 0, 0.3, 0.6, 0.9.
    comparison : LoopComparison
        Open loop against the adaptive loop.
    true_feedback : LifeResult or None
        With estimated feedback: the same loop on the true D̄ (exact speeds).
    """

    scenario: ControlScenario
    feedback: Feedback
    policy: AdaptivePolicy
    ctrl: PIController
    margins: tuple[dict[str, float], ...]
    comparison: LoopComparison
    true_feedback: LifeResult | None = field(default=None)

    @property
    def true_feedback_life_ratio(self) -> float | None:
        """True-feedback over open-loop life [–] (None without estimated feedback)."""
        if self.true_feedback is None:
            return None
        return _ratio(self.true_feedback.life, self.comparison.open_loop.life)

    @property
    def gain_fraction_of_true(self) -> float | None:
        """Share of the true-feedback life gain the estimate keeps, ``(r − 1)/(r_true − 1)``."""
        lr, true_ratio = self.comparison.life_ratio, self.true_feedback_life_ratio
        if lr is None or not true_ratio or true_ratio == 1.0:
            return None
        return (lr - 1.0) / (true_ratio - 1.0)

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON view printed by ``fdlab control --json``."""
        out = self.comparison.to_dict()
        if self.true_feedback is not None:
            out["true_feedback"] = self.true_feedback.to_dict()
            out["true_feedback_life_ratio"] = self.true_feedback_life_ratio
            out["gain_fraction_of_true"] = self.gain_fraction_of_true
        out["scenario"] = self.scenario
        out["feedback"] = self.feedback
        out["policy"] = asdict(self.policy)
        out["controller"] = {
            "kp_A_per_mps": self.ctrl.kp,
            "ti_s": self.ctrl.ti,
            "rate_hz": 1.0 / self.ctrl.dt,
            "anti_windup": self.ctrl.anti_windup,
            "margins": [dict(m) for m in self.margins],
        }
        return out


@_doc
def control_study(
    scenario: ControlScenario = "paper-square",
    *,
    feedback: Feedback = "true",
    policy: AdaptivePolicy = DEFAULT_POLICY,
    rate: float = 100.0,
    crossover: float = 2.0,
    rng: RNGLike = 0,
    progress: bool = False,
    params: DriveParams = PAPER,
) -> ControlStudy:
    """Design the PI, run the open and the adaptive loop on a scenario, and compare.

    With ``feedback="estimated"`` the same loop is also run on the true D̄, so that the
    study says which share of the life gain the estimate keeps.

    Parameters
    ----------
    {scenario feedback}
    policy : AdaptivePolicy
        The adaptation (e.g. :func:`fdlab.loop.policy_from_spec`).
    rate : float
        Controller rate [Hz] in [10, 10000].
    crossover : float
        Design crossover [rad/s] in [0.1, 20] (:func:`fdlab.loop.design_pi`).
    rng : int, numpy.random.Generator, numpy.random.SeedSequence or None
        Randomness of the external usage and of the measurement noise.
    progress : bool
        Show tqdm bars of the closed loops' D̄ on stderr.
    {params}

    Returns
    -------
    ControlStudy
        The design, the margins and the comparison.
    """
    if feedback not in FEEDBACKS:
        raise ValueError(f"feedback must be one of {FEEDBACKS}, got {feedback!r}")
    rate, crossover = float(rate), float(crossover)
    if not (math.isfinite(rate) and 10.0 <= rate <= 10000.0):
        raise ValueError(f"rate must be in [10, 10000] Hz, got {rate!r}")
    if not (math.isfinite(crossover) and 0.1 <= crossover <= 20.0):
        raise ValueError(f"crossover must be in [0.1, 20] rad/s, got {crossover!r}")
    ss = _seed_sequence(rng)
    usage = control_usage(scenario, ss)
    ctrl = design_pi(crossover=crossover, dt=1.0 / rate, params=params)
    comparison = compare_lives(
        usage,
        ctrl,
        policy,
        feedback=feedback,
        rng=np.random.default_rng(ss),
        progress=progress,
        params=params,
    )
    true_run = None
    if feedback == "estimated":
        true_run = closed_loop_life(
            usage, ctrl, policy, feedback="true", progress=progress, params=params
        )
    margins = tuple(loop_margins(ctrl, (0.0, 0.3, 0.6, 0.9), params=params))
    return ControlStudy(scenario, feedback, policy, ctrl, margins, comparison, true_run)

"""Every choice argument of fdlab, said once: a ``Literal`` type and its tuple of values.

Standard library only, so that the CLI (``argparse`` ``choices=``) can use the same tuples
as the library without importing numpy or scipy. Each tuple is ``typing.get_args`` of its
``Literal``, so the two cannot drift apart.
"""

from __future__ import annotations

from typing import Literal, get_args

__all__ = [
    "Interpolation",
    "INTERPOLATIONS",
    "SolverMethod",
    "METHODS",
    "Filter",
    "FILTERS",
    "Formulation",
    "FORMULATIONS",
    "ObservabilityMode",
    "OBSERVABILITY_MODES",
    "Randomness",
    "MODES",
    "PAPER_MODES",
    "Nonpositive",
    "NONPOSITIVE_POLICIES",
    "Model",
    "MODELS",
    "UsageKind",
    "USAGES",
    "Feedback",
    "FEEDBACKS",
    "AntiWindup",
    "ANTI_WINDUP",
    "EstimationScenario",
    "ESTIMATION_SCENARIOS",
    "RULScenario",
    "RUL_SCENARIOS",
    "ControlScenario",
    "CONTROL_SCENARIOS",
    "OffPhase",
    "OFF_PHASES",
    "PolicyName",
    "POLICY_NAMES",
    "PolicyKnob",
    "POLICY_KNOBS",
]

Interpolation = Literal["previous", "linear"]
"""How a piecewise schedule goes between knots (:class:`fdlab.inputs.PiecewiseSchedule`)."""
INTERPOLATIONS: tuple[Interpolation, ...] = get_args(Interpolation)

SolverMethod = Literal["LSODA", "BDF", "Radau"]
"""Stiff ``scipy.integrate.solve_ivp`` methods the simulator accepts."""
METHODS: tuple[SolverMethod, ...] = get_args(SolverMethod)

Filter = Literal["ekf", "ukf"]
"""The filterpy filters of :mod:`fdlab.estimation.filters`."""
FILTERS: tuple[Filter, ...] = get_args(Filter)

Formulation = Literal["known", "unknown"]
"""Known wear law (state D) or unknown (state α, a random walk)."""
FORMULATIONS: tuple[Formulation, ...] = get_args(Formulation)

ObservabilityMode = Literal["steady", "startup"]
"""Where the observability of D is evaluated: quasi-steady point or start-up."""
OBSERVABILITY_MODES: tuple[ObservabilityMode, ...] = get_args(ObservabilityMode)

Randomness = Literal["internal", "external", "both", "fixed"]
"""What varies between units in a Monte Carlo study (Section 2.4)."""
MODES: tuple[Randomness, ...] = get_args(Randomness)
PAPER_MODES: tuple[Randomness, ...] = ("internal", "external", "both")
"""The randomness of the paper's Monte Carlo figures (``"fixed"`` excluded)."""

Nonpositive = Literal["redraw", "fail"]
"""What a Monte Carlo draw ≤ 0 of a physical parameter does."""
NONPOSITIVE_POLICIES: tuple[Nonpositive, ...] = get_args(Nonpositive)

Model = Literal["full", "reduced", "ivp"]
"""How a Monte Carlo life is integrated (vectorised full model, reduced, solve_ivp)."""
MODELS: tuple[Model, ...] = get_args(Model)

UsageKind = Literal["square", "step", "stochastic"]
"""Assumed future usage of a RUL prediction (:func:`fdlab.inputs.usage`)."""
USAGES: tuple[UsageKind, ...] = get_args(UsageKind)

Feedback = Literal["true", "estimated"]
"""The D̄ the reliability-adaptive loop uses: the true state or a filter's estimate."""
FEEDBACKS: tuple[Feedback, ...] = get_args(Feedback)

AntiWindup = Literal["back-calculation", "conditional", "none"]
"""Anti-windup of the PI controller."""
ANTI_WINDUP: tuple[AntiWindup, ...] = get_args(AntiWindup)

EstimationScenario = Literal["startup", "life"]
"""Scenarios of ``fdlab estimate``."""
ESTIMATION_SCENARIOS: tuple[EstimationScenario, ...] = get_args(EstimationScenario)

RULScenario = Literal["paper-square", "internal"]
"""Scenarios of a RUL study (:func:`fdlab.reliability.run_rul`)."""
RUL_SCENARIOS: tuple[RULScenario, ...] = get_args(RULScenario)

ControlScenario = Literal["paper-square", "external"]
"""Usages of ``fdlab control``: Fig. 10's square or the paper's random square."""
CONTROL_SCENARIOS: tuple[ControlScenario, ...] = get_args(ControlScenario)

OffPhase = Literal["track", "switch-off"]
"""What the adaptive loop does while the usage is off: keep tracking the slew-limited
reference (the roller turns in step with the coasting wheel) or switch the motor off."""
OFF_PHASES: tuple[OffPhase, ...] = get_args(OffPhase)

PolicyName = Literal["default", "soft", "none", "switch-off"]
"""The named presets of :mod:`fdlab.loop.policy` (``fdlab control --derate NAME``)."""
POLICY_NAMES: tuple[PolicyName, ...] = get_args(PolicyName)

PolicyKnob = Literal["k_speed", "k_current", "knee", "i_max0", "i_floor", "accel", "decel"]
"""The numeric fields of :class:`fdlab.loop.AdaptivePolicy` (``--derate NAME=VALUE``, Pareto)."""
POLICY_KNOBS: tuple[PolicyKnob, ...] = get_args(PolicyKnob)

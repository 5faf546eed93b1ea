"""Type stub of ``fdlab.loop`` (read by lazy_loader at run time)."""

from . import life, pi, policy, stages, studies
from .life import (
    FEEDBACKS,
    LifeResult,
    closed_loop_life,
    open_loop_life,
    ukf_feedback,
)
from .pi import (
    ANTI_WINDUP,
    PIController,
    slew,
    plant,
    design_pi,
    loop_margins,
    reference_step_info,
    DEFAULT_DT,
)
from .policy import (
    AdaptivePolicy,
    DEFAULT_POLICY,
    SOFT_ONLY,
    OPEN_LOOP_LIKE,
    nominal_speed,
    coast_deceleration,
    steady_current,
)
from .stages import (
    LoopState,
    StageRecord,
    sharp_stage,
    smooth_stage,
    averaged_sensors,
    noise_wear_rate,
)
from .studies import (
    windup_demo,
    compare,
    comparison,
    pareto,
    random_usage_study,
)

__all__ = [
    "FEEDBACKS",
    "LifeResult",
    "closed_loop_life",
    "open_loop_life",
    "ukf_feedback",
    "ANTI_WINDUP",
    "PIController",
    "slew",
    "plant",
    "design_pi",
    "loop_margins",
    "reference_step_info",
    "DEFAULT_DT",
    "AdaptivePolicy",
    "DEFAULT_POLICY",
    "SOFT_ONLY",
    "OPEN_LOOP_LIKE",
    "nominal_speed",
    "coast_deceleration",
    "steady_current",
    "LoopState",
    "StageRecord",
    "sharp_stage",
    "smooth_stage",
    "averaged_sensors",
    "noise_wear_rate",
    "windup_demo",
    "compare",
    "comparison",
    "pareto",
    "random_usage_study",
    "life",
    "pi",
    "policy",
    "stages",
    "studies",
]

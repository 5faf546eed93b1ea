"""Type stub of ``fdlab.loop`` (read by lazy_loader at run time)."""

from . import (
    comparison as comparison,
    life as life,
    noise as noise,
    pi as pi,
    policy as policy,
    stages as stages,
    studies as studies,
)
from .comparison import (
    LoopComparison as LoopComparison,
    compare_lives as compare_lives,
    ControlStudy as ControlStudy,
    control_study as control_study,
    control_usage as control_usage,
)
from .life import (
    FEEDBACKS as FEEDBACKS,
    DbarEstimator as DbarEstimator,
    LifeResult as LifeResult,
    closed_loop_life as closed_loop_life,
    open_loop_life as open_loop_life,
    ukf_feedback as ukf_feedback,
)
from .noise import (
    averaged_sensors as averaged_sensors,
    noise_wear_rate as noise_wear_rate,
)
from .pi import (
    ANTI_WINDUP as ANTI_WINDUP,
    PIController as PIController,
    slew as slew,
    plant as plant,
    loop_transfer_function as loop_transfer_function,
    reference_transfer_function as reference_transfer_function,
    design_pi as design_pi,
    loop_margins as loop_margins,
    reference_step_info as reference_step_info,
    DEFAULT_DT as DEFAULT_DT,
)
from .policy import (
    AdaptivePolicy as AdaptivePolicy,
    DEFAULT_POLICY as DEFAULT_POLICY,
    SOFT_ONLY as SOFT_ONLY,
    OPEN_LOOP_LIKE as OPEN_LOOP_LIKE,
    SWITCH_OFF as SWITCH_OFF,
    PRESETS as PRESETS,
    policy_from_spec as policy_from_spec,
    nominal_speed as nominal_speed,
    coast_deceleration as coast_deceleration,
    steady_current as steady_current,
)
from .stages import (
    LoopState as LoopState,
    StageRecord as StageRecord,
    StageTotals as StageTotals,
    StageResult as StageResult,
    sharp_stage as sharp_stage,
    re_engage as re_engage,
    smooth_stage as smooth_stage,
)
from .studies import (
    WindupDemo as WindupDemo,
    windup_demo as windup_demo,
    ParetoFront as ParetoFront,
    pareto as pareto,
    RandomUsageStudy as RandomUsageStudy,
    random_usage_study as random_usage_study,
)

"""Type stub of ``fdlab.reliability`` (read by lazy_loader at run time)."""

from . import (
    calibration as calibration,
    metrics as metrics,
    montecarlo as montecarlo,
    rul as rul,
    sampling as sampling,
    stats as stats,
    study as study,
)
from .calibration import (
    SPREAD_SCALE as SPREAD_SCALE,
    CALIBRATION_UNITS as CALIBRATION_UNITS,
    CALIBRATION_LAMBDAS as CALIBRATION_LAMBDAS,
    conformity_scores as conformity_scores,
    lambda_scores as lambda_scores,
    conformal_scale as conformal_scale,
)
from .metrics import (
    AlphaLambda as AlphaLambda,
    alpha_lambda as alpha_lambda,
    interval_coverage as interval_coverage,
    prognostic_horizon as prognostic_horizon,
    relative_accuracy as relative_accuracy,
    lambda_index as lambda_index,
)
from .montecarlo import (
    MODELS as MODELS,
    DEFAULT_GRID as DEFAULT_GRID,
    MonteCarloResult as MonteCarloResult,
    run_seed as run_seed,
    run_study as run_study,
    load as load,
)
from .rul import (
    SHARP_STAGE_S as SHARP_STAGE_S,
    RULPrediction as RULPrediction,
    predict_rul as predict_rul,
    rul_samples as rul_samples,
    settle_sharp_stage as settle_sharp_stage,
    reduced_model_error as reduced_model_error,
    contact_energy as contact_energy,
    WearLawEstimator as WearLawEstimator,
)
from .sampling import (
    MODES as MODES,
    NONPOSITIVE_POLICIES as NONPOSITIVE_POLICIES,
    RandomSquare as RandomSquare,
    random_square as random_square,
    internal_distributions as internal_distributions,
    Study as Study,
    paper_study as paper_study,
)
from .stats import (
    failure_times_h as failure_times_h,
    summary as summary,
    Reliability as Reliability,
    reliability as reliability,
    NormalityReport as NormalityReport,
    normality as normality,
)
from .study import (
    SCENARIOS as SCENARIOS,
    RULStudy as RULStudy,
    RULCoverage as RULCoverage,
    rul_coverage as rul_coverage,
    unit_for as unit_for,
    track_unit as track_unit,
    predict_along as predict_along,
    run_rul as run_rul,
)

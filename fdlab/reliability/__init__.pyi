"""Type stub of ``fdlab.reliability`` (read by lazy_loader at run time)."""

from . import metrics, montecarlo, rul, sampling, stats, study
from .metrics import (
    alpha_lambda,
    interval_coverage,
    prognostic_horizon,
    relative_accuracy,
)
from .montecarlo import (
    MODELS,
    DEFAULT_GRID,
    MonteCarloResult,
    run_seed,
    run_study,
    load,
)
from .rul import (
    RULPrediction,
    predict_rul,
    rul_samples,
    reduced_model_error,
    contact_energy,
    WearLawEstimator,
)
from .sampling import (
    MODES,
    NONPOSITIVE_POLICIES,
    RandomSquare,
    random_square,
    internal_distributions,
    Study,
    paper_study,
)
from .stats import (
    failure_times_h,
    summary,
    Reliability,
    reliability,
    NormalityReport,
    normality,
)
from .study import (
    SCENARIOS,
    RULStudy,
    RULCoverage,
    rul_coverage,
    unit_for,
    run_rul,
)

__all__ = [
    "alpha_lambda",
    "interval_coverage",
    "prognostic_horizon",
    "relative_accuracy",
    "MODELS",
    "DEFAULT_GRID",
    "MonteCarloResult",
    "run_seed",
    "run_study",
    "load",
    "RULPrediction",
    "predict_rul",
    "rul_samples",
    "reduced_model_error",
    "contact_energy",
    "WearLawEstimator",
    "MODES",
    "NONPOSITIVE_POLICIES",
    "RandomSquare",
    "random_square",
    "internal_distributions",
    "Study",
    "paper_study",
    "failure_times_h",
    "summary",
    "Reliability",
    "reliability",
    "NormalityReport",
    "normality",
    "SCENARIOS",
    "RULStudy",
    "RULCoverage",
    "rul_coverage",
    "unit_for",
    "run_rul",
    "metrics",
    "montecarlo",
    "rul",
    "sampling",
    "stats",
    "study",
]

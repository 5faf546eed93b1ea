"""Type stub of ``fdlab.plots`` (read by lazy_loader at run time)."""

from . import (
    analysis,
    concepts,
    control,
    core,
    data,
    diagrams,
    estimation,
    explorer,
    linear,
    montecarlo,
    paper,
    prognosis,
)
from .analysis import (
    energy_figure,
    peak_loss_figure,
    restart_figure,
    quasi_steady_figure,
)
from .concepts import (
    drive_figure,
    alpha_law_figure,
    time_scales_figure,
    sharp_stage_figure,
    duty_cycle_figure,
)
from .control import (
    design_figure,
    windup_figure,
    pareto_figure,
    life_comparison_figure,
    estimator_figure,
)
from .core import (
    new_figure,
    life_figure,
)
from .data import (
    fit_figure,
    history_figure,
    rul_histogram,
)
from .diagrams import (
    loop_diagram,
    kalman_cycle_diagram,
    sigma_points_figure,
    consistency_band_figure,
    filter_tuning_figure,
    prognostic_metrics_figure,
    derating_figure,
)
from .estimation import (
    startup_figure,
    consistency_figure,
    nees_figure,
    life_tracking_figure,
    estimation_figure,
)
from .explorer import (
    Slider,
    widgets_enabled,
    explore,
)
from .linear import (
    pole_migration_figure,
    bode_figure,
    step_comparison_figure,
    observability_figure,
)
from .montecarlo import (
    fan_figure,
    reliability_figure,
    histogram_figure,
)
from .paper import (
    fig05_powers,
    fig06_contact_loss,
    fig07_deterioration,
    fig09_efficiency,
    fig11_alpha,
    deterministic_figures,
)
from .prognosis import (
    rul_figure,
    wear_law_figure,
)

__all__ = [
    "energy_figure",
    "peak_loss_figure",
    "restart_figure",
    "quasi_steady_figure",
    "drive_figure",
    "alpha_law_figure",
    "time_scales_figure",
    "sharp_stage_figure",
    "duty_cycle_figure",
    "design_figure",
    "windup_figure",
    "pareto_figure",
    "life_comparison_figure",
    "estimator_figure",
    "new_figure",
    "life_figure",
    "fit_figure",
    "history_figure",
    "rul_histogram",
    "loop_diagram",
    "kalman_cycle_diagram",
    "sigma_points_figure",
    "consistency_band_figure",
    "filter_tuning_figure",
    "prognostic_metrics_figure",
    "derating_figure",
    "startup_figure",
    "consistency_figure",
    "nees_figure",
    "life_tracking_figure",
    "estimation_figure",
    "Slider",
    "widgets_enabled",
    "explore",
    "pole_migration_figure",
    "bode_figure",
    "step_comparison_figure",
    "observability_figure",
    "fan_figure",
    "reliability_figure",
    "histogram_figure",
    "fig05_powers",
    "fig06_contact_loss",
    "fig07_deterioration",
    "fig09_efficiency",
    "fig11_alpha",
    "deterministic_figures",
    "rul_figure",
    "wear_law_figure",
    "analysis",
    "concepts",
    "control",
    "core",
    "data",
    "diagrams",
    "estimation",
    "explorer",
    "linear",
    "montecarlo",
    "paper",
    "prognosis",
]

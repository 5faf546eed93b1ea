"""Type stub of ``fdlab.plots`` (read by lazy_loader at run time)."""

from . import (
    analysis as analysis,
    concepts as concepts,
    control as control,
    core as core,
    data as data,
    diagrams as diagrams,
    estimation as estimation,
    explorer as explorer,
    linear as linear,
    montecarlo as montecarlo,
    paper as paper,
    prognosis as prognosis,
)
from .analysis import (
    energy_figure as energy_figure,
    peak_loss_figure as peak_loss_figure,
    restart_figure as restart_figure,
    quasi_steady_figure as quasi_steady_figure,
)
from .concepts import (
    drive_figure as drive_figure,
    alpha_law_figure as alpha_law_figure,
    time_scales_figure as time_scales_figure,
    sharp_stage_figure as sharp_stage_figure,
    duty_cycle_figure as duty_cycle_figure,
)
from .control import (
    design_figure as design_figure,
    windup_figure as windup_figure,
    pareto_figure as pareto_figure,
    life_comparison_figure as life_comparison_figure,
    estimator_figure as estimator_figure,
)
from .core import (
    new_figure as new_figure,
    life_figure as life_figure,
)
from .data import (
    fit_figure as fit_figure,
    history_figure as history_figure,
    rul_histogram as rul_histogram,
)
from .diagrams import (
    loop_diagram as loop_diagram,
    kalman_cycle_diagram as kalman_cycle_diagram,
    sigma_points_figure as sigma_points_figure,
    consistency_band_figure as consistency_band_figure,
    filter_tuning_figure as filter_tuning_figure,
    prognostic_metrics_figure as prognostic_metrics_figure,
    derating_figure as derating_figure,
)
from .estimation import (
    startup_figure as startup_figure,
    consistency_figure as consistency_figure,
    nees_figure as nees_figure,
    life_tracking_figure as life_tracking_figure,
    estimation_figure as estimation_figure,
)
from .explorer import (
    Slider as Slider,
    widgets_enabled as widgets_enabled,
    explore as explore,
)
from .linear import (
    pole_migration_figure as pole_migration_figure,
    bode_figure as bode_figure,
    step_comparison_figure as step_comparison_figure,
    observability_figure as observability_figure,
)
from .montecarlo import (
    fan_figure as fan_figure,
    reliability_figure as reliability_figure,
    histogram_figure as histogram_figure,
)
from .paper import (
    fig05_powers as fig05_powers,
    fig06_contact_loss as fig06_contact_loss,
    fig07_deterioration as fig07_deterioration,
    fig09_efficiency as fig09_efficiency,
    fig11_alpha as fig11_alpha,
    deterministic_figures as deterministic_figures,
)
from .prognosis import (
    rul_figure as rul_figure,
    wear_law_figure as wear_law_figure,
)

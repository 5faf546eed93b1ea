"""Type stub of ``fdlab.paper`` (read by lazy_loader at run time)."""

from . import claims, montecarlo, report
from .claims import (
    Claim,
    CLAIMS,
    FIXED_ALPHAS,
    fixed_alpha_params,
    sharp_stage,
    peak_contact_loss,
    alpha_at_peak_loss,
    step_life,
    square_life,
    figure_numbers,
)
from .montecarlo import (
    FIGURES,
    reference_run,
    paper_fan_study,
    summary,
    delta_method_estimate,
    renewal_estimate,
)
from .report import (
    MC_RUNS,
    write_report,
    monte_carlo_figure,
    check_out_dir,
    reproduce,
)

__all__ = [
    "Claim",
    "CLAIMS",
    "FIXED_ALPHAS",
    "fixed_alpha_params",
    "sharp_stage",
    "peak_contact_loss",
    "alpha_at_peak_loss",
    "step_life",
    "square_life",
    "figure_numbers",
    "FIGURES",
    "reference_run",
    "paper_fan_study",
    "summary",
    "delta_method_estimate",
    "renewal_estimate",
    "MC_RUNS",
    "write_report",
    "monte_carlo_figure",
    "check_out_dir",
    "reproduce",
    "claims",
    "montecarlo",
    "report",
]

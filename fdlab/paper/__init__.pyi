"""Type stub of ``fdlab.paper`` (read by lazy_loader at run time)."""

from . import claims as claims, montecarlo as montecarlo, report as report
from .claims import (
    Claim as Claim,
    CLAIMS as CLAIMS,
    FIXED_ALPHAS as FIXED_ALPHAS,
    fixed_alpha_params as fixed_alpha_params,
    sharp_stage as sharp_stage,
    peak_contact_loss as peak_contact_loss,
    alpha_at_peak_loss as alpha_at_peak_loss,
    step_life as step_life,
    square_life as square_life,
    figure_numbers as figure_numbers,
)
from .montecarlo import (
    FIGURES as FIGURES,
    reference_run as reference_run,
    paper_fan_study as paper_fan_study,
    summary as summary,
    delta_method_estimate as delta_method_estimate,
    renewal_estimate as renewal_estimate,
)
from .report import (
    MC_RUNS as MC_RUNS,
    write_report as write_report,
    monte_carlo_figure as monte_carlo_figure,
    check_out_dir as check_out_dir,
    reproduce as reproduce,
)

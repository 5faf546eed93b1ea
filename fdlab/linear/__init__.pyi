"""Type stub of ``fdlab.linear`` (read by lazy_loader at run time)."""

from . import observability as observability, response as response, system as system
from .observability import (
    MEASURED as MEASURED,
    ObservabilityMatrix as ObservabilityMatrix,
    local_observability as local_observability,
    observability_vs_dbar as observability_vs_dbar,
    Gramian as Gramian,
    observability_gramian as observability_gramian,
    steady_gramian as steady_gramian,
    startup_gramian as startup_gramian,
    crb_vs_dbar as crb_vs_dbar,
)
from .response import (
    BODE_OUTPUTS as BODE_OUTPUTS,
    default_frequencies as default_frequencies,
    frequency_responses as frequency_responses,
    ChannelSummary as ChannelSummary,
    channel_summary as channel_summary,
    StepComparison as StepComparison,
    compare_small_steps as compare_small_steps,
)
from .system import (
    INPUT_NAME as INPUT_NAME,
    STATE_NAMES as STATE_NAMES,
    MECH_STATE_NAMES as MECH_STATE_NAMES,
    OUTPUT_NAMES as OUTPUT_NAMES,
    MECH_OUTPUT_NAMES as MECH_OUTPUT_NAMES,
    OperatingPointError as OperatingPointError,
    OperatingPoint as OperatingPoint,
    check_dbar as check_dbar,
    drive_system as drive_system,
    mechanical_system as mechanical_system,
    operating_point as operating_point,
    linearize_at as linearize_at,
    jacobian_at as jacobian_at,
    wear_pole_slow_manifold as wear_pole_slow_manifold,
    PoleMigration as PoleMigration,
    pole_migration as pole_migration,
    dc_gains as dc_gains,
    steady_state_slopes as steady_state_slopes,
)

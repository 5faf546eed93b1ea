"""Type stub of ``fdlab.estimation`` (read by lazy_loader at run time)."""

from . import (
    baseline as baseline,
    comparison as comparison,
    consistency as consistency,
    filters as filters,
    life as life,
    process as process,
    sensors as sensors,
    startup as startup,
    track as track,
)
from .baseline import (
    direct_alpha as direct_alpha,
)
from .comparison import (
    BaselineStudy as BaselineStudy,
    baseline_study as baseline_study,
    comparison_table as comparison_table,
    format_table as format_table,
    StartupReport as StartupReport,
    estimate_startup as estimate_startup,
)
from .consistency import (
    nees as nees,
    nis as nis,
    chi2_interval as chi2_interval,
    Consistency as Consistency,
    check_consistency as check_consistency,
    REQUIRED_FRACTION as REQUIRED_FRACTION,
)
from .filters import (
    FILTERS as FILTERS,
    FilterConfig as FilterConfig,
    Estimate as Estimate,
    DriveEstimator as DriveEstimator,
    make_prior as make_prior,
    check_covariance as check_covariance,
    read_contact as read_contact,
)
from .life import (
    LifeScenario as LifeScenario,
    LIFE as LIFE,
    run_life as run_life,
    LifeStudy as LifeStudy,
    life_study as life_study,
)
from .process import (
    FORMULATIONS as FORMULATIONS,
    STATE_NAMES as STATE_NAMES,
    check_formulation as check_formulation,
    rhs as rhs,
    jacobian as jacobian,
    transition as transition,
    transition_jacobian as transition_jacobian,
    propagate as propagate,
    RK4_MAX_STEP as RK4_MAX_STEP,
    SampleStep as SampleStep,
)
from .sensors import (
    EncoderSpec as EncoderSpec,
    DEFAULT_SENSORS as DEFAULT_SENSORS,
    Measurements as Measurements,
    sample_times as sample_times,
    measure as measure,
    corrupt as corrupt,
)
from .startup import (
    StartupScenario as StartupScenario,
    STARTUP as STARTUP,
    STARTUP_WORN as STARTUP_WORN,
    startup_truth as startup_truth,
    run_startup as run_startup,
    BURN_IN as BURN_IN,
    StartupStudy as StartupStudy,
    startup_study as startup_study,
)
from .track import (
    RAW as RAW,
    BLOCK as BLOCK,
    NONE as NONE,
    TrackResult as TrackResult,
    truth_in_formulation as truth_in_formulation,
    assemble_track as assemble_track,
)

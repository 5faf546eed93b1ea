"""Type stub of ``fdlab.data`` (read by lazy_loader at run time)."""

from . import (
    identify as identify,
    io as io,
    mechanics as mechanics,
    prognosis as prognosis,
    schema as schema,
    segments as segments,
    smoothing as smoothing,
    synth as synth,
)
from .identify import (
    IDENTIFIABILITY as IDENTIFIABILITY,
    AlphaTrack as AlphaTrack,
    WearLawFit as WearLawFit,
    alpha_track as alpha_track,
    model_alpha as model_alpha,
    fit_log as fit_log,
)
from .io import (
    FORMATS as FORMATS,
    EXAMPLE_LOG as EXAMPLE_LOG,
    example_log as example_log,
    read_log as read_log,
    write_log as write_log,
    parquet_available as parquet_available,
    log_format as log_format,
)
from .mechanics import (
    CoastDown as CoastDown,
    coast_down as coast_down,
)
from .prognosis import (
    MODELS as MODELS,
    usage_fields as usage_fields,
    LogRUL as LogRUL,
    log_rul as log_rul,
)
from .schema import (
    TIME as TIME,
    CURRENT as CURRENT,
    OMEGA_MOTOR as OMEGA_MOTOR,
    OMEGA_WHEEL as OMEGA_WHEEL,
    COLUMNS as COLUMNS,
    SPEED_COLUMNS as SPEED_COLUMNS,
    REQUIRED_COLUMNS as REQUIRED_COLUMNS,
    LogError as LogError,
    DriveLog as DriveLog,
    check_columns as check_columns,
    fail as fail,
    from_columns as from_columns,
)
from .segments import (
    Phases as Phases,
    phases as phases,
    startup_windows as startup_windows,
    noise_sigma as noise_sigma,
    HIGH_RATE_DT as HIGH_RATE_DT,
    LEVEL_TOLERANCE as LEVEL_TOLERANCE,
)
from .smoothing import (
    OUTLIER_SIGMAS as OUTLIER_SIGMAS,
    MeasurementPlan as MeasurementPlan,
    plan_measurements as plan_measurements,
    SmoothedHistory as SmoothedHistory,
    smooth_log as smooth_log,
)
from .synth import (
    LogSampling as LogSampling,
    SyntheticLog as SyntheticLog,
    sample_instants as sample_instants,
    synthesize_log as synthesize_log,
    DEFAULT_SAMPLING as DEFAULT_SAMPLING,
)

"""Type stub of ``fdlab`` (read by lazy_loader at run time)."""

from . import (
    analysis as analysis,
    data as data,
    estimation as estimation,
    experiments as experiments,
    fleet as fleet,
    inputs as inputs,
    linear as linear,
    loop as loop,
    model as model,
    paper as paper,
    params as params,
    plots as plots,
    prose as prose,
    reliability as reliability,
    simulation as simulation,
)
from .params import (
    WearLaw as WearLaw,
    LinearWear as LinearWear,
    ExponentialWear as ExponentialWear,
    DriveParams as DriveParams,
    PAPER as PAPER,
    DRIVE_FIELDS as DRIVE_FIELDS,
    WEAR_FIELDS as WEAR_FIELDS,
    SETTABLE_FIELDS as SETTABLE_FIELDS,
)
from .inputs import (
    Schedule as Schedule,
    PiecewiseSchedule as PiecewiseSchedule,
    CycleSource as CycleSource,
    DutyCycle as DutyCycle,
    FIG10 as FIG10,
    ExponentialSquare as ExponentialSquare,
    step as step,
    square as square,
    ramp as ramp,
    from_arrays as from_arrays,
)
from .model import (
    STATE_NAMES as STATE_NAMES,
    rhs as rhs,
    jacobian as jacobian,
    steady_state as steady_state,
    quasi_steady_wear_rate as quasi_steady_wear_rate,
    signals as signals,
    slip_speed as slip_speed,
    contact_force as contact_force,
    power_motor as power_motor,
    power_contact as power_contact,
    efficiency as efficiency,
)
from .simulation import (
    simulate as simulate,
    SimulationResult as SimulationResult,
    SolverStats as SolverStats,
)
from .checker.checkpoint import (
    checkpoint as checkpoint,
)

__version__: str

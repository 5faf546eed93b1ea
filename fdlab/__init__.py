"""fdlab: deterioration of friction-drive contact surfaces (ESREL 2016 roller-on-tire model)."""

from . import inputs, model, params, simulation
from .params import PAPER, DriveParams, ExponentialWear, LinearWear
from .simulation import SimulationResult, simulate

__all__ = [
    "PAPER",
    "DriveParams",
    "ExponentialWear",
    "LinearWear",
    "SimulationResult",
    "inputs",
    "model",
    "params",
    "simulate",
    "simulation",
    "__version__",
]
__version__ = "0.1.0"

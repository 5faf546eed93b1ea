"""fdlab: deterioration of friction-drive contact surfaces (ESREL 2016 roller-on-tire model).

The core is re-exported here (``fdlab.simulate`` is the simulator *module*: use
``from fdlab.simulate import simulate``); the studies live in their own modules
(``fdlab.montecarlo``, ``fdlab.linear``, ``fdlab.estimation``, ``fdlab.prognosis``,
``fdlab.controller``) and are imported on demand.
"""

from . import inputs, model, params, simulate
from .params import PAPER, DriveParams, ExponentialWear, LinearWear
from .simulate import SimulationResult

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
    "__version__",
]
__version__ = "0.1.0"

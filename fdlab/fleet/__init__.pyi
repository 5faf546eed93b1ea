"""Type stub of ``fdlab.fleet`` (read by lazy_loader at run time)."""

from . import lives, propagator, reduced
from .lives import (
    supported,
    full_lives,
)
from .propagator import (
    phi_integral,
    FrozenAlphaPropagator,
    ZeroOrderHold,
)
from .reduced import (
    phi,
    smooth_time,
    alpha_after,
    SharpStageTable,
    sharp_stage_table,
    reduced_lives,
)

__all__ = [
    "supported",
    "full_lives",
    "phi_integral",
    "FrozenAlphaPropagator",
    "ZeroOrderHold",
    "phi",
    "smooth_time",
    "alpha_after",
    "SharpStageTable",
    "sharp_stage_table",
    "reduced_lives",
    "lives",
    "propagator",
    "reduced",
]

"""Type stub of ``fdlab.fleet`` (read by lazy_loader at run time)."""

from . import batch, lives, propagator, reduced
from .batch import (
    UnitDraws,
    FleetResult,
    reduced_fleet,
    cycle_lives,
)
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
    "UnitDraws",
    "FleetResult",
    "reduced_fleet",
    "cycle_lives",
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
    "batch",
    "lives",
    "propagator",
    "reduced",
]

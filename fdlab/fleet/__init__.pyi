"""Type stub of ``fdlab.fleet`` (read by lazy_loader at run time)."""

from . import batch as batch, lives as lives, propagator as propagator, reduced as reduced
from .batch import (
    UnitDraws as UnitDraws,
    FleetResult as FleetResult,
    reduced_fleet as reduced_fleet,
    cycle_lives as cycle_lives,
)
from .lives import (
    supported as supported,
    full_lives as full_lives,
)
from .propagator import (
    phi_integral as phi_integral,
    FrozenAlphaPropagator as FrozenAlphaPropagator,
    ZeroOrderHold as ZeroOrderHold,
)
from .reduced import (
    phi as phi,
    smooth_time as smooth_time,
    alpha_after as alpha_after,
    SharpStageTable as SharpStageTable,
    sharp_stage_table as sharp_stage_table,
    reduced_lives as reduced_lives,
)

"""Type stub of ``fdlab.fleet`` (read by lazy_loader at run time)."""

from . import lives, reduced
from .lives import (
    SquareCycles,
    cycle_source,
    supported,
    full_lives,
)
from .reduced import (
    quasi_steady_rate,
    phi,
    smooth_time,
    alpha_after,
    SharpStageTable,
    sharp_stage_table,
    reduced_lives,
)

__all__ = [
    "SquareCycles",
    "cycle_source",
    "supported",
    "full_lives",
    "quasi_steady_rate",
    "phi",
    "smooth_time",
    "alpha_after",
    "SharpStageTable",
    "sharp_stage_table",
    "reduced_lives",
    "lives",
    "reduced",
]

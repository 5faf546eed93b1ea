"""Random inputs shared by the exercises' checks: drives, states, currents.

Every function takes ``rng: numpy.random.Generator``; the ranges cover the drive's
working region (a new to a nearly failed contact, rest to full speed).
"""

from __future__ import annotations

import numpy as np

from ..params import PAPER, DriveParams, LinearWear

__all__ = ["random_params", "random_state", "random_current"]


def random_params(rng: np.random.Generator, spread: float = 0.3) -> DriveParams:
    """Table 3 with every field scaled by a factor in ``[1 − spread, 1 + spread]``."""
    names = ("B1", "B2", "J1", "J2", "r1", "r2", "Km", "c", "m", "b")
    wear = PAPER.wear
    if not isinstance(wear, LinearWear):  # pragma: no cover - the paper's law is linear
        raise TypeError(f"the paper's wear law is linear (m, b), got {type(wear).__name__}")
    base = {"m": wear.m, "b": wear.b} | {n: getattr(PAPER, n) for n in names if n not in ("m", "b")}
    return PAPER.with_values(
        **{n: float(base[n] * rng.uniform(1 - spread, 1 + spread)) for n in names}
    )


def random_state(rng: np.random.Generator, params: DriveParams) -> np.ndarray:
    """ω1 in [0, 250] rad/s, ω2 in [0, 25] rad/s, D in [0, 0.98·Dmax]."""
    return np.array(
        [rng.uniform(0, 250.0), rng.uniform(0, 25.0), rng.uniform(0, 0.98) * params.d_max]
    )


def random_current(rng: np.random.Generator) -> float:
    """I in [0, 30] A."""
    return float(rng.uniform(0.0, 30.0))

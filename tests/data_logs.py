"""Small synthetic drive logs shared by the tests of fdlab.data (built once per session).

Each log is made from a unit whose wear law is drawn from a seeded generator and handed to
the tests only as the truth to compare with: the functions under test never see it.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from fdlab import inputs
from fdlab.data.synth import LogSampling, SyntheticLog, synthesize_log
from fdlab.params import PAPER

NOISY = LogSampling(dropout=0.01, outliers=1e-3, gaps_per_hour=0.5, gap_s=20.0)


def hidden_unit(rng: np.random.Generator):
    """A unit whose (b, m, c) nobody tells the fit.

    b ~ U(8, 12), m ~ U(0.008, 0.012), c ~ U(2, 4): m·c from 0.016 to 0.048, up to five
    times the paper's, so the units wear out within a few dozen cycles.
    """
    return PAPER.with_values(b=rng.uniform(8, 12), m=rng.uniform(0.008, 0.012), c=rng.uniform(2, 4))


@lru_cache(maxsize=8)
def short_log(
    seed: int = 0, cycles: int = 8, t_high: float = 300.0, motor: bool = True, wheel: bool = True
) -> SyntheticLog:
    """``cycles`` cycles of a 20 A square (on ``t_high``, off 10 s) of a hidden unit."""
    rng = np.random.default_rng(seed)
    unit = hidden_unit(rng)
    sampling = LogSampling(
        dropout=NOISY.dropout,
        outliers=NOISY.outliers,
        gaps_per_hour=NOISY.gaps_per_hour,
        gap_s=NOISY.gap_s,
        motor=motor,
        wheel=wheel,
    )
    return synthesize_log(
        inputs.square(20.0, t_high, 10.0),
        t_end=cycles * (t_high + 10.0) - 5.0,
        params=unit,
        sampling=sampling,
        rng=rng,
    )


@lru_cache(maxsize=8)
def short_fit(seed: int = 0, motor: bool = True, wheel: bool = True):
    """:func:`fdlab.data.identify.fit_log` of :func:`short_log` (cached)."""
    from fdlab.data.identify import fit_log

    return fit_log(short_log(seed, motor=motor, wheel=wheel).log)

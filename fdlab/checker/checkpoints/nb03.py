"""Checkpoints of notebook 03 (Monte Carlo, and how the life scales with the wear law)."""

from ..checkpoint import Checkpoint


def _elasticity_b_smooth() -> float:
    """Elasticity d ln t_f / d ln b of the quasi-steady step life (20 A), central difference."""
    import math

    import fdlab as fd

    b, h = fd.PAPER.alpha0, 1e-4  # b = α(0) for the linear wear law (eq. 15)
    up = fd.analysis.quasi_steady_life(params=fd.PAPER.with_values(b=b * (1 + h)))
    down = fd.analysis.quasi_steady_life(params=fd.PAPER.with_values(b=b * (1 - h)))
    return (math.log(up) - math.log(down)) / (math.log1p(h) - math.log1p(-h))


CHECKPOINTS = [
    Checkpoint(
        "03-elasticity-b-smooth",
        question=(
            "the elasticity d ln t_f / d ln b of the quasi-steady life under a 20 A step "
            "(fd.analysis.quasi_steady_life), at the paper's wear law"
        ),
        unit="–",
        reference=_elasticity_b_smooth,
        rtol=1e-3,
        hint=(
            "compute the quasi-steady life at b·(1 + h) and b·(1 − h) with "
            "PAPER.with_values(b=...), h = 0.01 is small enough; divide the difference of "
            "the logarithms of the lives by that of the logarithms of the two b."
        ),
    ),
]

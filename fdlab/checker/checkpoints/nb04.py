"""Checkpoints of notebook 04 (linear analysis along the wear path)."""

from ..checkpoint import Checkpoint


def _wear_pole_15A() -> float:
    from fdlab.linear.system import pole_migration

    return float(pole_migration(15.0, [0.9]).wear[0])


CHECKPOINTS = [
    Checkpoint(
        "04-wear-pole-15A",
        question="the wear pole λ_D of the drive linearized at 15 A and D̄ = 0.9",
        unit="1/s",
        reference=_wear_pole_15A,
        rtol=1e-3,
        hint="the third pole of the 3-state linearization, as in the pole table of section 3.",
    ),
]

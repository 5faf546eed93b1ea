"""Checkpoints of notebook 01 (the model and the sharp stage)."""

from ..checkpoint import Checkpoint


def _matched_load_alpha() -> float:
    from fdlab.params import PAPER

    return PAPER.B1 / PAPER.r1**2


CHECKPOINTS = [
    Checkpoint(
        "01-matched-load",
        question="the matched-load contact coefficient B1/r1² of the paper's drive",
        unit="N·s/m",
        reference=_matched_load_alpha,
        rtol=1e-3,
        hint="the roller's damping seen at the contact is B1 divided by r1 squared (Table 3).",
    ),
]

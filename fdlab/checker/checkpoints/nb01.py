"""Checkpoints of notebook 01 (the model and the sharp stage)."""

from ..checkpoint import Checkpoint


def _matched_load_alpha() -> float:
    from fdlab.params import PAPER

    return PAPER.B1 / PAPER.r1**2


def _tau2_half_worn() -> float:
    from fdlab.analysis import time_scales
    from fdlab.params import PAPER

    return time_scales(20.0, 0.5 * PAPER.d_max).mechanical[1]


CHECKPOINTS = [
    Checkpoint(
        "01-matched-load",
        question="the matched-load contact coefficient B1/r1² of the paper's drive",
        unit="N·s/m",
        reference=_matched_load_alpha,
        rtol=1e-3,
        hint="the roller's damping seen at the contact is B1 divided by r1 squared (Table 3).",
    ),
    Checkpoint(
        "01-tau2-half-worn",
        question="the wheel time constant τ2 of a half-worn contact (D = 500, α = 5 N·s/m)",
        unit="s",
        reference=_tau2_half_worn,
        rtol=1e-3,
        hint=(
            "τ2 = −1/λ2 for the eigenvalue λ2 of the Jacobian's 2×2 mechanical block closer "
            "to zero, at D = 500 (the notebook's time_constants); not a diagonal entry."
        ),
    ),
]

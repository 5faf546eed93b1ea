"""Checkpoints of notebook 06 (prognosis: the prognostic metrics)."""

from ..checkpoint import Checkpoint


def _horizon_10pct_h() -> float:
    from fdlab.experiments import example_predictions
    from fdlab.reliability.metrics import prognostic_horizon

    t, rul, eol = example_predictions()
    return prognostic_horizon(t, rul, eol, alpha=0.1) / 3600.0


CHECKPOINTS = [
    Checkpoint(
        "06-horizon-10pct",
        question="the prognostic horizon of the made-up predictions with a ±10 % EOL band",
        unit="h",
        reference=_horizon_10pct_h,
        rtol=0.0,
        atol=0.05,
        hint="find the last prediction outside ±0.1·EOL of the true RUL; the horizon starts next.",
    ),
]

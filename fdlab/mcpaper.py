"""The paper's Monte Carlo figures: Fig. 12 (internal randomness) and Fig. 13 (external).

Entry points for ``fdlab reproduce``: :func:`paper_fan_study`, :func:`summary` and the
fan-plot builder :func:`fdlab.plots.montecarlo.fan_figure`.
"""

from __future__ import annotations

from concurrent.futures import Executor

from . import inputs
from .mcstats import summary
from .montecarlo import MonteCarloResult, run_study
from .params import PAPER
from .sampling import paper_study
from .simulate import simulate

__all__ = ["FIGURES", "reference_run", "paper_fan_study", "summary"]

FIGURES = {"internal": "fig12", "external": "fig13"}


def reference_run() -> dict:
    """The fixed-parameter life drawn on top of the fans: Fig. 10's square 20 A,
    th = 10000 s, tl = 10 s, m = 0.01, b = 10 (≈ 96.5 h)."""
    res = simulate(inputs.square(20.0, 10000.0, 10.0), PAPER, max_points_per_segment=20)
    return {"t": res.t, "dbar": res.dbar, "failure_time": res.failure_time}


def paper_fan_study(
    mode: str,
    runs: int,
    seed: int,
    model: str = "full",
    progress: bool = False,
    executor: Executor | None = None,
    jobs: int | None = None,
) -> MonteCarloResult:
    """Fig. 12 (``mode="internal"``: Fig. 10's square input, m ~ N(0.01, 0.001²),
    b ~ N(10, 1²)) or Fig. 13 (``"external"``: th ~ Exp(10000 s), tl ~ Exp(10 s) per
    cycle, b = 10, m = 0.01); ``"both"`` combines them. The result carries the
    fixed-parameter run as ``result.reference``."""
    if mode not in ("internal", "external", "both"):
        raise ValueError(f"mode must be 'internal', 'external' or 'both', got {mode!r}")
    res = run_study(paper_study(mode), runs, seed, model=model, executor=executor,
                    jobs=jobs, progress=progress)
    return res.with_reference(reference_run())



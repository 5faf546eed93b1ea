"""Accuracy and speed of the core simulator and of the paper's deterministic figures.

Run (from the repository root)::

    .venv/bin/python benchmarks/bench_core.py

and it writes ``benchmarks/results/core.json`` (see ``benchmarks/_results.py``), from
which the README quotes its figures:

* the lives of Fig. 8 (20 A step) and Fig. 10 (the duty cycle ``FIG10``): failure time,
  its distance from the paper and from a tight reference (rtol 1e-10), the wall time of
  ``fdlab.simulate`` (best of several runs in this process) against its budget, and the
  wall time of the whole ``fdlab simulate --current 20 --square 10000 10 --json`` process
  (interpreter start included);
* the largest correction ``simulate`` made to the solver's raw D
  (``SolverStats.max_clip_correction``), until failure and past it;
* Fig. 6's α at the peak contact loss and that peak, and its matched-load estimate;
* how Fig. 10's wear splits between the sharp stages and the smooth ones, and the
  quasi-steady life of a new contact beside the full model's;
* the life one ``solve_ivp`` call over Fig. 10's square wave returns, per method.

The tests pin the same figures at the README's precision (``tests/quoted.py`` reads this
file); wall times are recorded with the machine's load average and asserted nowhere.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import write_result

from fdlab import analysis, inputs, paper
from fdlab.params import PAPER
from fdlab.simulation import DEFAULT_ATOL, DEFAULT_RTOL, simulate

HOUR = 3600.0
REFERENCE = {"rtol": 1e-10, "atol": (1e-9, 1e-10, 1e-9)}
"""The tight reference the default tolerances are judged against."""
LIVES = {
    "fig08": (inputs.step(20.0), 300.0, 0.05),
    "fig10": (inputs.FIG10, 96.7, 0.5),
}
"""Life name: (schedule, the paper's failure time [h], wall-time budget [s])."""
PROCESS = ["simulate", "--current", "20", "--square", "10000", "10", "--json"]


def best_of(fn: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    """Return the smallest wall time of ``repeats`` calls [s], and the last result."""
    best, out = float("inf"), None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def lives(repeats: int) -> dict[str, Any]:
    """Measure failure times, their errors, and wall times of the paper's two lives."""
    out: dict[str, Any] = {}
    for name, (schedule, paper_h, budget) in LIVES.items():
        wall, res = best_of(lambda s=schedule: simulate(s), repeats)
        ref = simulate(schedule, **REFERENCE)
        out[name] = {
            "failure_time_h": res.failure_time_h,
            "paper_h": paper_h,
            "rel_error_vs_paper": res.failure_time_h / paper_h - 1.0,
            "rel_error_vs_reference": abs(res.failure_time / ref.failure_time - 1.0),
            "max_clip_correction": res.stats.max_clip_correction,
            "wall_s": wall,
            "budget_s": budget,
            "points": int(res.t.size),
            "nfev": res.stats.nfev,
        }
    past = simulate(inputs.step(20.0), t_end=310 * HOUR, stop_at_failure=False)
    out["fig08"]["max_clip_correction_to_310h"] = past.stats.max_clip_correction
    out["d_tolerance"] = DEFAULT_RTOL * PAPER.d_max + DEFAULT_ATOL[2]
    return out


def process_wall(repeats: int) -> dict[str, Any]:
    """Time the whole ``fdlab simulate`` process, best of ``repeats`` [s]."""
    cmd = [sys.executable, "-m", "fdlab", *PROCESS]
    wall, _ = best_of(lambda: subprocess.run(cmd, check=True, capture_output=True), repeats)
    return {"command": " ".join(["fdlab", *PROCESS]), "wall_s": wall, "budget_s": 1.5}


def main() -> None:
    """Measure, print and write ``benchmarks/results/core.json``."""
    figures: dict[str, Any] = {"load_average_before": list(os.getloadavg())}
    figures.update(lives(repeats=7))
    figures["process"] = process_wall(repeats=5)
    alpha, peak = paper.alpha_at_peak_loss()
    figures["fig06"] = {"alpha_at_peak_loss": alpha, "peak_loss_W": peak, "paper_alpha": 5.25}
    budget = analysis.wear_budget(simulate(inputs.FIG10))
    figures["wear_budget_fig10"] = {
        "sharp_fraction": budget.sharp_fraction,
        "sharp_time_fraction": budget.sharp_time_fraction,
        "window_s": budget.window,
    }
    figures["matched_load_alpha"] = analysis.matched_load_alpha(PAPER)
    figures["single_call_h"] = {
        m: analysis.single_call_failure_time(inputs.FIG10, method=m) / HOUR
        for m in ("LSODA", "BDF", "Radau")
    }
    figures["quasi_steady"] = {
        "life_new_h": analysis.quasi_steady_life() / HOUR,
        "step_life_h": figures["fig08"]["failure_time_h"],
    }
    figures["reference"] = {"rtol": REFERENCE["rtol"], "atol": list(REFERENCE["atol"])}
    figures["load_average_after"] = list(os.getloadavg())
    for name in LIVES:
        r = figures[name]
        print(
            f"{name}: failure {r['failure_time_h']:.3f} h ({100 * r['rel_error_vs_paper']:+.2f} % "
            f"vs paper, {r['rel_error_vs_reference']:.1e} vs reference), "
            f"{r['wall_s']:.3f} s (budget {r['budget_s']} s)"
        )
    p = figures["process"]
    print(f"{p['command']}: {p['wall_s']:.3f} s (budget {p['budget_s']} s)")
    print(f"fig06: alpha {alpha:.4f} N·s/m, peak {peak:.3f} W")
    print(f"written {write_result('core', figures)}")


if __name__ == "__main__":
    main()

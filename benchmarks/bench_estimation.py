"""Benchmarks of issue 5: start-up floors and whole-life tracking.

Run: ``python benchmarks/bench_estimation.py``. Prints the figures the README quotes. The
RUL prognosis over many units is ``benchmarks/bench_rul.py``.
"""

from __future__ import annotations

import time

import numpy as np

from fdlab import estimation
from fdlab.estimation.filters import FilterConfig
from fdlab.estimation.life import LIFE, run_life
from fdlab.estimation.startup import STARTUP


def startup(runs: int = 50) -> None:
    print(f"== start-up (D̄ = 0.5, α = 5, prior α = 10 ± 5), {runs} runs, t = 1 s ==")
    lo, hi = estimation.chi2_interval(3, runs)
    for form in ("unknown", "known"):
        rows = estimation.comparison_table(runs, 0, STARTUP, form)
        print(estimation.format_table(rows))
        for kind in ("ekf", "ukf"):
            s = estimation.startup_study(kind, form, runs, 0, STARTUP).summary()
            print(
                f"  {kind} {form}: max |α̂/α − 1| at 1 s = {s['alpha_rel_error_max']:.4f}, "
                f"all runs within 1 % from {s['time_within_1pct_s'] * 1e3:.0f} ms, "
                f"ANEES (t ≥ {estimation.BURN_IN} s) = {s['nees_mean']:.2f} "
                f"in [{lo:.2f}, {hi:.2f}]: "
                f"{s['nees']['passes']}"  # type: ignore[index]
            )


def life() -> None:
    from dataclasses import replace

    print("== life: Fig. 10 duty cycle, new to failure ==")
    for kind in ("ekf", "ukf"):
        for form in ("known", "unknown"):
            sc = LIFE if form == "known" else replace(LIFE, q_third_coast=1e-6)
            w0 = time.perf_counter()
            tr = run_life(FilterConfig(kind, form), sc, np.random.default_rng(0))
            wall = time.perf_counter() - w0
            print(
                f"  {kind} {form:7s}: D̄ RMSE {tr.dbar_rmse():.2e}, "
                f"failure {tr.failure_time / 3600:.2f} h, {tr.n_updates} updates, "
                f"filter {tr.wall_s:.1f} s ({tr.us_per_step:.0f} µs/update), "
                f"total with truth {wall:.1f} s"
            )


if __name__ == "__main__":
    t0 = time.perf_counter()
    startup()
    life()
    print(f"total {time.perf_counter() - t0:.0f} s")

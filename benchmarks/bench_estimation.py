"""Benchmarks of issue 5: start-up floors, whole-life tracking, RUL on random units.

Run: ``/tmp/venv/bin/python benchmarks/bench_estimation.py [units]`` (default 10 units;
about 10 minutes on 2 cores). Prints the figures the README quotes.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from fdlab import estimation
from fdlab.estimation.filters import FilterConfig
from fdlab.estimation.life import LIFE, run_life
from fdlab.estimation.startup import STARTUP
from fdlab.reliability.study import run_rul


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


def rul(units: int) -> None:
    print(f"== rul --scenario internal: {units} units (m, b unknown to the estimator) ==")
    passes = np.zeros(3, dtype=int)
    ph, ra = [], []
    for u in range(units):
        st = run_rul("internal", u)
        m = st.metrics()
        al = m["alpha_lambda"]
        passes += np.array(al["pass"], dtype=int)
        ph.append(m["prognostic_horizon_h"] / m["life_h"])
        ra.append(m["relative_accuracy_mean"])
        print(
            f"  unit {u}: m = {st.unit.wear.m:.5f}, b = {st.unit.wear.b:.3f}, "
            f"life {m['life_h']:.1f} h, PH {m['prognostic_horizon_h']:.1f} h, "
            f"α-λ {al['pass']}, RA {m['relative_accuracy_mean']:.3f}, "
            f"90% coverage {m['interval_coverage_90']:.2f}, {st.wall_s:.1f} s"
        )
    print(
        f"  α-λ (α = 0.2) passes at λ = 0.25/0.5/0.75: {passes.tolist()} of {units}; "
        f"PH/EOL median {np.median(ph):.2f}; RA mean {np.mean(ra):.3f}"
    )


if __name__ == "__main__":
    n_units = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    t0 = time.perf_counter()
    startup()
    life()
    rul(n_units)
    print(f"total {time.perf_counter() - t0:.0f} s")

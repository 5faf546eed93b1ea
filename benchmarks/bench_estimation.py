"""Estimation benchmark: start-up consistency and errors, whole-life tracking, RUL.

Run: ``python benchmarks/bench_estimation.py [units]`` (``units`` RUL units, default 0:
skip the RUL part, which takes minutes). Writes ``benchmarks/results/estimation.json``;
the README quotes its figures and ``tests/test_estimation_claims.py`` recomputes them.

* ``startup``: :data:`fdlab.estimation.STARTUP` (D̄ = 0.5 at 20 A, prior α = 10 ± 5), 50
  runs, seed 0, EKF and UKF, unknown and known law; the eq. 24 least squares on the same
  runs.
* ``startup_worn``: :data:`fdlab.estimation.STARTUP_WORN` (D̄ = 0.8 at 12 A), the second
  scenario, 50 runs, seed 0, unknown law.
* ``startup_fresh``: the start-up on seed 1 (the tuning was chosen on seed 0).
* ``life``: :func:`fdlab.estimation.life_study` (Fig. 10 duty cycle, new to failure),
  EKF, known and unknown law, seed 0.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import write_result

from fdlab import estimation

RUNS = 50
_KEYS = (
    "nees_mean",
    "nis_mean",
    "nees_in_band_fraction",
    "nis_in_band_fraction",
    "alpha_rmse",
    "alpha_rel_error_max",
    "dbar_rmse",
    "time_within_1pct_s",
)


def startup_figures(scenario: estimation.StartupScenario, seed: int, forms: tuple[str, ...]):
    """Summaries of the EKF and UKF (and the eq. 24 baseline) on one scenario."""
    out: dict[str, object] = {"runs": RUNS, "seed": seed, **scenario.to_dict()}
    del out["sensors"]
    for form in forms:
        for kind in estimation.FILTERS:
            s = estimation.startup_study(kind, form, RUNS, rng=seed, scenario=scenario).summary()
            out[f"{kind}_{form}"] = {k: s[k] for k in _KEYS}
            print(f"  {kind} {form}: " + ", ".join(f"{k} {s[k]:.4g}" for k in _KEYS))
    base = estimation.baseline_study(RUNS, rng=seed, scenario=scenario).to_dict()
    out["eq24"] = {k: base[k] for k in ("alpha_rmse", "dbar_rmse", "alpha_rel_error_max")}
    print(f"  eq. 24: alpha_rmse {base['alpha_rmse']:.4g}")
    lo, hi = estimation.chi2_interval(3, RUNS)
    out["nees_band"] = [lo, hi]
    out["nis_band"] = list(estimation.chi2_interval(2, RUNS))
    return out


def life_figures() -> dict[str, object]:
    """Whole-life tracking, EKF, both laws."""
    out: dict[str, object] = {}
    for form in ("known", "unknown"):
        w0 = time.perf_counter()
        d = estimation.life_study("ekf", form, 1, rng=0).to_dict()
        wall = time.perf_counter() - w0
        keep = ("life_h", "dbar_rmse", "updates", "nees_mean", "filter_compute_s")
        out[f"ekf_{form}"] = {k: d[k] for k in keep} | {"wall_s": wall}
        print(f"  ekf {form}: " + ", ".join(f"{k} {out[f'ekf_{form}'][k]:.4g}" for k in keep))
    return out


def rul_figures(units: int) -> dict[str, object]:
    """``fdlab rul --scenario internal`` on ``units`` random units."""
    from fdlab.reliability.study import run_rul

    passes = np.zeros(3, dtype=int)
    ph, ra = [], []
    for u in range(units):
        m = run_rul("internal", u).metrics()
        passes += np.array(m["alpha_lambda"]["pass"], dtype=int)
        ph.append(m["prognostic_horizon_h"] / m["life_h"])
        ra.append(m["relative_accuracy_mean"])
    return {
        "units": units,
        "alpha_lambda_passes": passes.tolist(),
        "ph_over_eol_median": float(np.median(ph)),
        "relative_accuracy_mean": float(np.mean(ra)),
    }


if __name__ == "__main__":
    n_units = int(sys.argv[1]) if len(sys.argv) > 1 else 0
    t0 = time.perf_counter()
    figures: dict[str, object] = {}
    print("== start-up, seed 0 ==")
    figures["startup"] = startup_figures(estimation.STARTUP, 0, ("unknown", "known"))
    print("== second start-up (worn), seed 0 ==")
    figures["startup_worn"] = startup_figures(estimation.STARTUP_WORN, 0, ("unknown",))
    print("== start-up, fresh seed 1 ==")
    figures["startup_fresh"] = startup_figures(estimation.STARTUP, 1, ("unknown",))
    print("== life ==")
    figures["life"] = life_figures()
    if n_units:
        figures["rul"] = rul_figures(n_units)
    figures["wall_s"] = time.perf_counter() - t0
    print(f"total {figures['wall_s']:.0f} s; wrote {write_result('estimation', figures)}")

"""RUL prognosis over many lives: ``benchmarks/results/rul.json``.

For each formulation, ``--units`` lives are tracked and predicted after every start-up
(:func:`fdlab.reliability.run_rul`, the ``fdlab rul`` pipeline):

* ``unknown`` (``--scenario internal``): unit ``u`` drawn from the internal randomness
  with seed ``u`` (m, b unknown to the estimator, learned along the life);
* ``known`` (``--scenario paper-square``): the paper's unit, sensor noise and RUL sampling
  seeded ``u``.

Per λ (0.25, 0.5, 0.75) the fraction of lives whose 90 % interval contains the true RUL
(:func:`fdlab.reliability.rul_coverage`, the ``interval_coverage_90`` of ``fdlab rul
--json``; the target is 0.85–0.95), the α-λ (α = 0.2) pass fraction, the prognostic
horizon over the life and the mean relative accuracy. Lives run in a process pool of
``--jobs`` workers; the CPU time per life is recorded.

Run: ``python benchmarks/bench_rul.py [--units 20] [--jobs 2] [--formulations unknown known]``
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import write_result

from fdlab.reliability.study import RULStudy, rul_coverage, run_rul

SCENARIO = {"unknown": "internal", "known": "paper-square"}


def _one(scenario: str, unit: int) -> tuple[RULStudy, float]:
    """One life's study and the CPU time it took [s]."""
    c0 = time.process_time()
    st = run_rul(scenario, unit)
    return st, time.process_time() - c0


def main() -> None:
    """Run the lives of each formulation, pool their metrics, write ``rul.json``."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--units", type=int, default=20)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--formulations", nargs="+", default=["unknown", "known"])
    args = ap.parse_args()
    figures: dict[str, object] = {"units": args.units, "load_average": os.getloadavg()[0]}
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for form in args.formulations:
            scenario = SCENARIO[form]
            futs = [pool.submit(_one, scenario, u) for u in range(args.units)]
            done = [f.result() for f in futs]
            studies = [d[0] for d in done]
            cov = rul_coverage(studies)
            mets = [s.metrics() for s in studies]
            ph = [m["prognostic_horizon_h"] / m["life_h"] for m in mets]
            ra = [m["relative_accuracy_mean"] for m in mets]
            per_unit = [
                {
                    "unit": u,
                    "life_h": m["life_h"],
                    "interval_coverage_90": m["interval_coverage_90"],
                    "rul_pred_h": m["alpha_lambda"]["rul_pred_h"],
                    "alpha_lambda_pass": m["alpha_lambda"]["pass"],
                }
                for u, m in enumerate(mets)
            ]
            figures[form] = {
                "scenario": scenario,
                **cov.to_dict(),
                "coverage_binomial_sigma": float(np.sqrt(0.9 * 0.1 / args.units)),
                "alpha_lambda_pass_all": bool(np.all(cov.alpha_lambda_pass == 1.0)),
                "prognostic_horizon_over_life_median": float(np.median(ph)),
                "relative_accuracy_mean": float(np.mean(ra)),
                "model_rel_sigma": studies[0].model_rel_sigma,
                "cpu_s_per_life": float(np.mean([d[1] for d in done])),
                "per_unit": per_unit,
            }
            print(form, {k: v for k, v in figures[form].items() if k != "per_unit"}, flush=True)
    write_result("rul", figures)


if __name__ == "__main__":
    main()

"""RUL prognosis over many lives: calibration, then coverage: ``benchmarks/results/rul.json``.

For each formulation, whole lives are tracked and the RUL predicted after every start-up
(:func:`fdlab.reliability.run_rul`, the ``fdlab rul`` pipeline):

* ``unknown`` (``--scenario internal``): unit ``u`` drawn from the internal randomness
  with seed ``u`` (m, b unknown to the estimator, learned along the life);
* ``known`` (``--scenario paper-square``): the paper's unit, sensor noise and RUL sampling
  seeded ``u``.

1. **Calibration** on units 100–199 (:data:`fdlab.reliability.CALIBRATION_UNITS`): the
   conformity scores of the predictions used at t_λ (spread as predicted,
   :func:`fdlab.reliability.lambda_scores`) give the split-conformal factor
   (:func:`fdlab.reliability.conformal_scale`), rounded to the 3 decimals the library
   holds; the evaluation uses it, and the benchmark fails at the end if it is not
   :data:`fdlab.reliability.SPREAD_SCALE` (then update it and rerun).
2. **Evaluation** on units 200 … 200 + ``--units`` − 1, disjoint from the calibration ones: per λ
   (0.25, 0.5, 0.75) the fraction of lives whose 90 % interval contains the true RUL
   (the target is 0.85–0.95), with the calibrated spread and, for comparison, as
   predicted; the α-λ (α = 0.2) pass fraction, the relative accuracy at t_λ, the
   prognostic horizon and the CPU time per life.

Lives run in a process pool of ``--jobs`` workers.

Run: ``python benchmarks/bench_rul.py [--units 100] [--jobs 2]``
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import write_result

from fdlab.reliability.calibration import (
    CALIBRATION_LAMBDAS,
    CALIBRATION_UNITS,
    SPREAD_SCALE,
    conformal_scale,
    conformity_scores,
    lambda_scores,
)
from fdlab.reliability.study import RULStudy, rul_coverage, run_rul

SCENARIO = {"unknown": "internal", "known": "paper-square"}
EVALUATION_START = 200  # judged units: seeds from here, after the calibration ones
LAMBDAS = (0.25, 0.5, 0.75)


def _one(form: str, unit: int, scale: float = 1.0) -> dict[str, object]:
    """One life: its raw (factor 1) study's scores, the raw and the scaled study."""
    c0 = time.process_time()
    raw = run_rul(SCENARIO[form], unit, spread_scale=1.0)  # type: ignore[arg-type]
    cpu = time.process_time() - c0
    calibrated = replace(
        raw, predictions=[p.scaled(scale) for p in raw.predictions], spread_scale=scale
    )
    return {
        "unit": unit,
        "cpu_s": cpu,
        "scores": conformity_scores(raw.predictions, raw.eol).tolist(),
        "lambda_scores": lambda_scores(raw.predictions, raw.eol).tolist(),
        "raw": _light(raw),
        "calibrated": _light(calibrated),
    }


def _light(study: RULStudy) -> RULStudy:
    """Drop the track and the samples: only what the metrics read crosses processes."""
    preds = [replace(p, samples=np.empty(0)) for p in study.predictions]
    return replace(study, track=None, predictions=preds)  # type: ignore[arg-type]


def _unit_record(unit: int, study: RULStudy) -> dict[str, object]:
    """Record what the tests recompute for one judged unit: verdicts and predictions at t_λ."""
    met = study.metrics(lambdas=LAMBDAS)
    return {
        "unit": unit,
        "life_h": study.eol / 3600.0,
        "interval_coverage_90": met["interval_coverage_90"],
        "rul_pred_h": met["alpha_lambda"]["rul_pred_h"],
    }


def _summary(studies: list[RULStudy]) -> dict[str, object]:
    cov = rul_coverage(studies, LAMBDAS)
    mets = [s.metrics(lambdas=LAMBDAS) for s in studies]
    ra = np.array([m["alpha_lambda"]["relative_accuracy"] for m in mets])
    return {
        **cov.to_dict(),
        "alpha_lambda_pass_all": bool(np.all(cov.alpha_lambda_pass == 1.0)),
        "relative_accuracy_at_lambda_mean": ra.mean(axis=0).tolist(),
        "prognostic_horizon_over_life_median": float(
            np.median([m["prognostic_horizon_h"] / m["life_h"] for m in mets])
        ),
    }


def main() -> None:
    """Calibrate on units 100–199, judge on 200 … 200 + units − 1, write ``rul.json``."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--units", type=int, default=100)
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    if not 20 <= args.units <= 1000:
        raise SystemExit("--units must be in 20..1000")
    judged = range(EVALUATION_START, EVALUATION_START + args.units)
    figures: dict[str, object] = {
        "units": args.units,
        "calibration_units": [CALIBRATION_UNITS.start, CALIBRATION_UNITS.stop - 1],
        "evaluation_units": [judged.start, judged.stop - 1],
        "lambdas": list(LAMBDAS),
        "jobs": args.jobs,
        "load_average": os.getloadavg()[0],
    }
    moved = []
    wall0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for form in ("unknown", "known"):
            cal = list(pool.map(_one, [form] * len(CALIBRATION_UNITS), CALIBRATION_UNITS))
            scores = np.concatenate([c["scores"] for c in cal])  # every prediction
            at_lambdas = np.concatenate([c["lambda_scores"] for c in cal])  # those at t_λ
            fitted = conformal_scale(at_lambdas, 0.9)
            scale = round(fitted, 3)  # as the library holds it
            if scale != SPREAD_SCALE[form]:
                moved.append(f"{form}: fitted {scale}, SPREAD_SCALE has {SPREAD_SCALE[form]}")
            n = args.units
            ev = list(pool.map(_one, [form] * n, judged, [scale] * n))
            print(f"{form}: calibrated on {len(cal)}, judged on {len(ev)} lives", flush=True)
            calibrated = _summary([e["calibrated"] for e in ev])
            raw = _summary([e["raw"] for e in ev])
            figures[form] = {
                "scenario": SCENARIO[form],
                "spread_scale_fitted": fitted,
                "spread_scale": scale,
                "spread_scale_all_predictions": conformal_scale(scores, 0.9),
                "calibration_lambdas": list(CALIBRATION_LAMBDAS),
                "calibration_scores": [c["lambda_scores"] for c in cal],
                "calibration_raw_coverage_all": float(np.mean(np.abs(scores) <= 1.0)),
                "calibration_raw_coverage_at_lambdas": float(np.mean(np.abs(at_lambdas) <= 1.0)),
                **calibrated,
                "raw": {k: raw[k] for k in ("interval_coverage_90", "interval_coverage_90_all")},
                "coverage_binomial_sigma": float(np.sqrt(0.9 * 0.1 / args.units)),
                "model_rel_sigma": ev[0]["raw"].model_rel_sigma,
                "cpu_s_per_life": float(np.mean([e["cpu_s"] for e in ev + cal])),
                "per_unit": [_unit_record(e["unit"], e["calibrated"]) for e in ev],
            }
            hidden = ("per_unit", "calibration_scores")
            print(form, {k: v for k, v in figures[form].items() if k not in hidden}, flush=True)
    figures["wall_s"] = time.perf_counter() - wall0
    write_result("rul", figures)
    if moved:
        raise SystemExit("the calibrated spread moved; update SPREAD_SCALE: " + "; ".join(moved))


if __name__ == "__main__":
    main()

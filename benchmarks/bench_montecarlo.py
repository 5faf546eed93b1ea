"""Speed and accuracy of the Monte Carlo studies: ``benchmarks/results/montecarlo.json``.

1. **Full model against fdlab's best plain path, in the same pool.** The same ``--runs``
   units (Fig. 12's randomness: m, b random, seed ``--seed``) through
   ``fdlab.reliability.run_study`` with ``model="full"`` (the fleet's exact-exponential
   integrator, :func:`fdlab.fleet.full_lives`) and with ``model="ivp"`` (:func:`fdlab.simulate`
   per unit: segment-wise ``solve_ivp(LSODA)`` with the analytic Jacobian, the failure
   event on the crossing segment only), both on ONE ``ProcessPoolExecutor`` with ``--jobs``
   workers (warmed up first), default chunk sizes (the full model's 40 units are one
   vectorised chunk, ivp's are spread over the workers), interleaved ``--repeats`` times;
   the figure is the ratio of the best wall times of each. This is ``fdlab mc --mode
   internal --runs 40 --seed 3 --jobs 2 --model full|ivp`` on a shared pool.
2. **Accuracy, asserted.** The failure times of the first ``--ref`` units from both runs
   against a tight reference (:func:`fdlab.simulate` at rtol = atol = 1e-11) must be within
   :data:`ACCURACY` (relative), and full against ivp over all units too; the benchmark
   stops otherwise. The two are not equally accurate at their defaults: the cost of making
   the fleet integrator at least as accurate as ivp (step tolerance :data:`MATCHED_EPS`,
   asserted) is measured in the same pool and reported beside the gain.
3. **Reduced model.** ``--fleet`` reduced lives in one process (including the one-off
   sharp-stage table; wall and CPU time, the machine's load average is recorded) and
   their per-life error against the full model on the first ``--compare`` of them.

Run: ``python benchmarks/bench_montecarlo.py`` (defaults: --runs 40 --seed 3 --jobs 2
--repeats 2 --ref 6 --fleet 10000 --compare 1000).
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

from fdlab.reliability.montecarlo import run_seed, run_study
from fdlab.reliability.sampling import paper_study
from fdlab.simulation import simulate

ACCURACY = 5e-5
"""Largest relative failure-time error allowed for either model against the reference."""
MATCHED_EPS = 5e-4
"""Fleet step tolerance at which its error is at most ivp's (asserted)."""


def _max_rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a / b - 1.0)))


def main() -> None:
    """Measure, assert the accuracy, write ``montecarlo.json``."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--ref", type=int, default=6)
    ap.add_argument("--fleet", type=int, default=10000)
    ap.add_argument("--compare", type=int, default=1000)
    args = ap.parse_args()
    load_start = os.getloadavg()[0]
    study = paper_study("internal")

    t0 = time.perf_counter()
    units = [study.draw(run_seed(args.seed, i))[:2] for i in range(args.ref)]
    ref = np.array([simulate(s, p, rtol=1e-11, atol=1e-11).failure_time for p, s in units])
    print(f"reference ({args.ref} units, rtol=atol=1e-11): {time.perf_counter() - t0:.1f} s")

    walls: dict[str, list[float]] = {"full": [], "ivp": [], "matched": []}
    res = {}
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        run_study(study, args.jobs, args.seed, executor=pool, chunk_size=1)  # warm-up
        for rep in range(args.repeats):
            for key, model, eps in (("ivp", "ivp", None), ("full", "full", None)) + (
                (("matched", "full", MATCHED_EPS),) if rep == 0 else ()
            ):
                r = run_study(
                    study,
                    args.runs,
                    args.seed,
                    model=model,
                    executor=pool,
                    eps=eps,
                )
                walls[key].append(r.meta["wall_s"])
                res[key] = r
                print(f"repeat {rep}: {key:7s} {r.meta['wall_s']:.2f} s")
    for key, r in res.items():
        assert np.all(r.status == "failed"), f"{key}: {r.errors}"
    err = {k: _max_rel(r.failure_time[: args.ref], ref) for k, r in res.items()}
    full_vs_ivp = _max_rel(res["full"].failure_time, res["ivp"].failure_time)
    print(f"max |rel. error| vs reference: {err}; full vs ivp over {args.runs}: {full_vs_ivp:.2e}")
    assert err["full"] <= ACCURACY and err["ivp"] <= ACCURACY, err
    assert full_vs_ivp <= ACCURACY, full_vs_ivp
    assert err["matched"] <= err["ivp"], (err["matched"], err["ivp"])
    best = {k: min(v) for k, v in walls.items()}
    ratio = best["full"] / best["ivp"]
    ratio_matched = best["matched"] / best["ivp"]
    print(f"full/ivp {ratio:.3f} (required <= 0.25); at matched accuracy {ratio_matched:.3f}")

    t0, c0 = time.perf_counter(), time.process_time()
    red = run_study(study, args.fleet, args.seed, model="reduced", jobs=1)
    t_red, c_red = time.perf_counter() - t0, time.process_time() - c0
    n_cmp = min(args.compare, args.fleet)
    full_cmp = run_study(study, n_cmp, args.seed, jobs=args.jobs)
    rel = red.failure_time[:n_cmp] / full_cmp.failure_time - 1.0
    print(
        f"{args.fleet} reduced lives: {t_red:.2f} s ({c_red:.2f} s CPU); vs full over "
        f"{n_cmp}: max |rel| {np.max(np.abs(rel)):.2e}, mean {np.mean(rel):+.2e}"
    )

    write_result(
        "montecarlo",
        {
            "runs": args.runs,
            "seed": args.seed,
            "jobs": args.jobs,
            "repeats": args.repeats,
            "cores": os.cpu_count(),
            "load_average": [load_start, os.getloadavg()[0]],
            "full_s": best["full"],
            "ivp_s": best["ivp"],
            "full_over_ivp": ratio,
            "accuracy_bound": ACCURACY,
            "full_error_max": err["full"],
            "ivp_error_max": err["ivp"],
            "full_vs_ivp_max": full_vs_ivp,
            "matched": {
                "eps": MATCHED_EPS,
                "error_max": err["matched"],
                "s": best["matched"],
                "over_ivp": ratio_matched,
            },
            "walls_s": walls,
            "reduced": {
                "lives": args.fleet,
                "s": t_red,
                "cpu_s": c_red,
                "compared": n_cmp,
                "error_max": float(np.max(np.abs(rel))),
                "mean_rel_diff": float(np.mean(rel)),
            },
        },
    )


if __name__ == "__main__":
    main()

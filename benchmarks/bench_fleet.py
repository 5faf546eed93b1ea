"""Speed, accuracy and memory of the chunked reduced fleet: ``benchmarks/results/fleet.json``.

1. **Against today's path, in the same run.** ``--lives`` (10⁴) units of Fig. 12's study
   (internal randomness, seed ``--seed``) under the reduced model, in one process: through
   ``fdlab.reliability.run_study(..., model="reduced", jobs=1)`` (a DriveParams and a
   schedule drawn per unit, then :func:`fdlab.fleet.reduced_lives`; without the D̄ grid,
   its cheapest setting) and through :func:`fdlab.fleet.reduced_fleet`, interleaved
   ``--repeats`` times; the figure is the ratio of the best wall times. The one-off
   sharp-stage table is timed on its own, and the first fast run is timed cold (table
   included) too.
2. **Accuracy, asserted.** The fast failure times must equal today's to :data:`ACCURACY`
   (relative) for every unit, and be bit-identical for another chunk size and two jobs.
3. **Memory, asserted.** Peak traced memory (tracemalloc) of the fast path for one chunk
   and for four chunks of lives: beyond the 8 bytes per life of the result it must not
   grow with the number of lives (:data:`MEMORY_SLACK`).
4. **Many lives** (run right after the cold run, so that the peak resident memory is
   its own). ``--many`` (10⁶) lives with ``--jobs`` workers, progress printed: wall and
   CPU time (this process and the workers), peak resident memory of each; its first
   ``--lives`` failure times must equal those of step 1 bit for bit.

Run: ``python benchmarks/bench_fleet.py`` (defaults: --lives 10000 --many 1000000
--seed 3 --jobs 2 --repeats 3).
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import write_result

from fdlab.fleet import batch, reduced
from fdlab.reliability.montecarlo import run_study
from fdlab.reliability.sampling import paper_study

ACCURACY = 1e-10
"""Largest relative difference allowed between the fast and today's failure times."""
MEMORY_SLACK = 1.25
"""Peak memory beyond the result, four chunks over one chunk, at most this ratio."""


def _clock() -> tuple[float, float]:
    return time.perf_counter(), time.process_time()


def _children_cpu() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _traced_peak(study, runs: int, seed: int, chunk: int) -> int:
    tracemalloc.start()
    batch.reduced_fleet(study, runs, seed, chunk_size=chunk)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return int(peak)


def main() -> None:
    """Measure, assert accuracy and memory, write ``fleet.json``."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lives", type=int, default=10_000)
    ap.add_argument("--many", type=int, default=1_000_000)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    load_start = os.getloadavg()[0]
    study = paper_study("internal")
    n = args.lives

    reduced._table.cache_clear()
    (w0, c0) = _clock()
    reduced.sharp_stage_table()
    table_s, table_cpu = (x1 - x0 for x1, x0 in zip(_clock(), (w0, c0), strict=True))
    reduced._table.cache_clear()
    (w0, c0) = _clock()
    cold = batch.reduced_fleet(study, n, args.seed)
    cold_s, cold_cpu = (x1 - x0 for x1, x0 in zip(_clock(), (w0, c0), strict=True))
    print(f"sharp-stage table {table_s:.2f} s; {n} fast lives cold (table included) {cold_s:.2f} s")

    t_last = [time.perf_counter()]

    def progress(done: int, total: int) -> None:
        now = time.perf_counter()
        if now - t_last[0] > 5.0 or done == total:
            print(f"  {done}/{total} lives", flush=True)
            t_last[0] = now

    cpu_children0 = _children_cpu()
    (mw0, mc0) = _clock()
    many = batch.reduced_fleet(study, args.many, args.seed, jobs=args.jobs, progress=progress)
    mw1, mc1 = _clock()
    many_s = mw1 - mw0
    many_cpu = (mc1 - mc0) + (_children_cpu() - cpu_children0)
    rss_self = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    rss_workers = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    ft_h = many.failure_time / 3600.0
    print(f"{args.many} lives, {args.jobs} jobs: {many_s:.1f} s wall, {many_cpu:.1f} s CPU")

    walls: dict[str, list[float]] = {"today": [], "fast": []}
    cpus: dict[str, list[float]] = {"today": [], "fast": []}
    no_grid = np.zeros(0)
    for rep in range(args.repeats):
        (w0, c0) = _clock()
        today = run_study(study, n, args.seed, model="reduced", jobs=1, grid=no_grid)
        w1, c1 = _clock()
        fast = batch.reduced_fleet(study, n, args.seed)
        w2, c2 = _clock()
        walls["today"].append(w1 - w0)
        cpus["today"].append(c1 - c0)
        walls["fast"].append(w2 - w1)
        cpus["fast"].append(c2 - c1)
        print(f"repeat {rep}: today {w1 - w0:.3f} s, fast {w2 - w1:.3f} s")
    assert np.all(today.status == "failed") and np.all(np.isfinite(fast.failure_time))
    err = float(np.max(np.abs(fast.failure_time / today.failure_time - 1.0)))
    assert err <= ACCURACY, err
    assert np.array_equal(cold.failure_time, fast.failure_time)
    other = batch.reduced_fleet(study, n, args.seed, chunk_size=997, jobs=2)
    assert np.array_equal(other.failure_time, fast.failure_time), "depends on chunking"
    best = {k: min(v) for k, v in walls.items()}
    best_cpu = {k: min(v) for k, v in cpus.items()}
    print(f"max |rel| fast vs today {err:.1e}; fast/today {best['fast'] / best['today']:.3f}")

    one = batch.DEFAULT_CHUNK
    peaks = {k: _traced_peak(study, k * one, args.seed, one) for k in (1, 4)}
    beyond = {k: p - 8 * k * one for k, p in peaks.items()}
    print(f"traced peak: {peaks} B; beyond the result: {beyond} B")
    assert beyond[4] <= MEMORY_SLACK * beyond[1], beyond

    assert np.array_equal(many.failure_time[:n], fast.failure_time), "first lives differ"
    write_result(
        "fleet",
        {
            "seed": args.seed,
            "repeats": args.repeats,
            "cores": os.cpu_count(),
            "load_average": [load_start, os.getloadavg()[0]],
            "table_s": table_s,
            "table_cpu_s": table_cpu,
            "lives": n,
            "today_s": best["today"],
            "today_cpu_s": best_cpu["today"],
            "fast_s": best["fast"],
            "fast_cpu_s": best_cpu["fast"],
            "fast_cold_s": cold_s,
            "fast_cold_cpu_s": cold_cpu,
            "fast_over_today": best["fast"] / best["today"],
            "speedup": best["today"] / best["fast"],
            "walls_s": walls,
            "accuracy_bound": ACCURACY,
            "error_max": err,
            "memory": {
                "chunk_size": one,
                "traced_peak_B": {f"{k}_chunks": v for k, v in peaks.items()},
                "beyond_result_B": {f"{k}_chunks": v for k, v in beyond.items()},
                "beyond_result_MB": {f"{k}_chunks": v / 2**20 for k, v in beyond.items()},
            },
            "many": {
                "lives": args.many,
                "jobs": args.jobs,
                "chunk_size": many.meta["chunk_size"],
                "s": many_s,
                "cpu_s": many_cpu,
                "peak_rss_MB": rss_self,
                "peak_rss_workers_MB": rss_workers,
                "mean_h": float(np.mean(ft_h)),
                "std_h": float(np.std(ft_h, ddof=1)),
            },
        },
    )


if __name__ == "__main__":
    main()

"""Speed of the Monte Carlo studies (the figures the README quotes).

1. 200 full-model lives (Fig. 12 units: Fig. 10's square, m, b random) with
   ``fdlab.reliability.run_study`` (the fleet exact-exponential integrator, local process
   pool) against the *baseline*: the same 200 lives one after the other with plain
   ``scipy.integrate.solve_ivp(method="LSODA")``, segment-wise over the switches (a
   single call steps over the 10-s rests), the terminal failure event attached to every
   segment, no Jacobian, tolerances chosen so the baseline is at least as accurate as
   the lockstep integrator (both errors are printed against a tight reference).
2. 10,000 reduced-model lives, and the same 10,000 units with the full model: wall
   time and mean failure time.

Run: ``/tmp/venv/bin/python benchmarks/bench_montecarlo.py [--runs 200] [--fleet 10000]``
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
from scipy.integrate import solve_ivp

from fdlab import inputs, model
from fdlab.fleet import lives as lockstep
from fdlab.params import PAPER
from fdlab.reliability.montecarlo import run_seed, run_study
from fdlab.reliability.sampling import paper_study
from fdlab.simulation import simulate

BASE_RTOL = 1e-6
BASE_ATOL = (1e-6, 1e-7, 1e-6)


def plain_lsoda_life(schedule, params, rtol=BASE_RTOL, atol=BASE_ATOL, threshold=0.99):
    """Baseline life: segment-wise solve_ivp(LSODA), event on every segment, no Jacobian."""
    d_fail = threshold * params.d_max

    def event(_t, x):
        return x[2] - d_fail

    event.terminal, event.direction = True, 1.0
    t_stop = 1e4 * 3600.0
    edges = np.concatenate(([0.0], schedule.breakpoints(0.0, t_stop), [t_stop]))
    x = np.zeros(3)
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        i0, slope = schedule.piece(a, b)
        f, _ = model.make_rhs(params, i0, slope, a)
        sol = solve_ivp(f, (a, b), x, method="LSODA", rtol=rtol, atol=atol, events=event)
        if sol.t_events[0].size:
            return float(sol.t_events[0][0])
        x = sol.y[:, -1]
    return None


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=200)
    ap.add_argument("--fleet", type=int, default=10000)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    print(f"cores: {os.cpu_count()}")
    study = paper_study("internal")

    # accuracy of both integrators against a tight reference (Fig. 10 + 5 random units)
    units = [(PAPER, inputs.square(20.0, 1e4, 10.0))]
    units += [study.draw(run_seed(args.seed, i))[:2] for i in range(5)]
    ref = np.array([simulate(s, p, rtol=1e-11, atol=1e-11).failure_time for p, s in units])
    lock = lockstep.full_lives([u[0] for u in units], [u[1] for u in units])[0]
    base = np.array([plain_lsoda_life(s, p) for p, s in units])
    print(
        f"max |rel. error| vs rtol=1e-11 reference: lockstep {np.max(np.abs(lock / ref - 1)):.2e}, "
        f"baseline LSODA rtol={BASE_RTOL:g} {np.max(np.abs(base / ref - 1)):.2e}"
    )

    t0 = time.perf_counter()
    full = run_study(study, args.runs, args.seed)
    t_full = time.perf_counter() - t0
    drawn = [study.draw(run_seed(args.seed, i))[:2] for i in range(args.runs)]
    t0 = time.perf_counter()
    base_ft = np.array([plain_lsoda_life(s, p) for p, s in drawn])
    t_base = time.perf_counter() - t0
    print(f"{args.runs} full-model lives (run_study, {os.cpu_count()} workers): {t_full:.2f} s")
    print(f"{args.runs} plain solve_ivp(LSODA) lives, sequential:     {t_base:.2f} s")
    print(
        f"ratio full/baseline: {t_full / t_base:.4f} (target <= 0.25); max |rel. diff| "
        f"of failure times: {np.max(np.abs(full.failure_time / base_ft - 1)):.2e}"
    )

    t0 = time.perf_counter()
    red = run_study(study, args.fleet, args.seed, model="reduced", jobs=1)
    t_red = time.perf_counter() - t0
    t0 = time.perf_counter()
    fullf = run_study(study, args.fleet, args.seed)
    t_fullf = time.perf_counter() - t0
    m_red, m_full = red.failure_time_h.mean(), fullf.failure_time_h.mean()
    err = np.abs(red.failure_time / fullf.failure_time - 1)
    print(
        f"{args.fleet} reduced lives: {t_red:.2f} s (target <= 20 s, incl. the one-off "
        f"sharp-stage table); same units, full model: {t_fullf:.2f} s"
    )
    print(
        f"mean failure time: reduced {m_red:.3f} h, full {m_full:.3f} h, "
        f"rel. diff {m_red / m_full - 1:+.2e} (target within 1%); per-unit max |rel. diff| "
        f"{err.max():.2e}, p99 {np.percentile(err, 99):.2e}"
    )


if __name__ == "__main__":
    main()

"""Figures and speed of the linear analysis (python-control) and of the observability study.

Run (from the repository root)::

    .venv/bin/python benchmarks/bench_linear.py

and it writes ``benchmarks/results/linear.json`` (see ``benchmarks/_results.py``), from
which the README quotes its figures, all at 20 A on the paper's drive:

* the poles of the 3-state linearization at D̄ = 0.5, and the largest relative distance
  of ``linearize_at``'s poles from the eigenvalues of the analytic Jacobian over
  D̄ ∈ [0, 0.99];
* the error of a single one-sided ``control.linearize`` (python-control's default step
  1e-6, and 1e-2) on the wear pole at D̄ = 0.5, with the python-control version;
* the wear pole's doubling time at D̄ = 0 and 0.9, the DC gain and bandwidth of I → v2;
* the Cramér–Rao σ(D̄) from 2 s of 1-kHz encoders at steady state and in a start-up;
* best-of-N wall times of the building blocks and of the whole ``fdlab linearize``
  process (recorded with the load average, asserted nowhere).
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import control as ct
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import write_result

from fdlab import linear, model
from fdlab.linear import observability as obs
from fdlab.params import PAPER

CURRENT = 20.0
DBAR_GRID = np.linspace(0.0, 0.99, 34)


def best_of(fn: Callable[[], Any], repeats: int) -> float:
    """Return the smallest wall time of ``repeats`` calls [s]."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def pole_error(dbar: float) -> float:
    """Return the largest relative distance of the poles from the analytic ones [–]."""
    poles = np.sort(linear.linearize_at(CURRENT, dbar).poles().real)
    exact = np.sort(np.linalg.eigvals(linear.jacobian_at(CURRENT, dbar)).real)
    return float(np.max(np.abs(poles / exact - 1.0)))


def one_sided_wear_pole_error(dbar: float, eps: float) -> float:
    """Return the relative error of the wear pole of one ``control.linearize`` call [–]."""
    op = linear.operating_point(CURRENT, dbar)
    plain = ct.linearize(linear.drive_system(), op.states, [CURRENT], eps=eps)
    exact = np.linalg.eigvals(model.jacobian(op.states, PAPER)).real
    wear, wear_exact = (float(v[np.argmin(np.abs(v))]) for v in (plain.poles().real, exact))
    return abs(wear / wear_exact - 1.0)


def figures() -> dict[str, Any]:
    """Compute the analysis figures the README quotes."""
    poles = np.sort(linear.linearize_at(CURRENT, 0.5).poles().real)
    pm = linear.pole_migration(CURRENT, [0.0, 0.9])
    v2 = {x: linear.channel_summary(CURRENT, x, "v2") for x in (0.0, 0.9)}
    return {
        "poles_at_dbar_05": {"fast": poles[0], "wheel": poles[1], "wear": poles[2]},
        "pole_error_max": max(pole_error(float(x)) for x in DBAR_GRID),
        "pole_error_grid": {"start": 0.0, "stop": 0.99, "points": DBAR_GRID.size},
        "one_sided": {
            "control_version": ct.__version__,
            "dbar": 0.5,
            "eps_1e-6": one_sided_wear_pole_error(0.5, 1e-6),
            "eps_1e-2": one_sided_wear_pole_error(0.5, 1e-2),
        },
        "doubling_time_h": {
            "dbar_0": pm.wear_doubling_time_h[0],
            "dbar_09": pm.wear_doubling_time_h[1],
        },
        "v2": {
            "dc_gain_m_s_per_A": v2[0.0].dc_gain,
            "bandwidth_rad_s_dbar_0": v2[0.0].bandwidth,
            "bandwidth_rad_s_dbar_09": v2[0.9].bandwidth,
        },
        "crb_sigma_dbar": {
            "steady_2s": obs.steady_gramian(CURRENT, 0.0).sigma_dbar,
            "startup_2s": obs.startup_gramian(CURRENT, 0.0).sigma_dbar,
        },
    }


def timings() -> dict[str, float]:
    """Time the building blocks and the whole process, best of 3 [s]."""
    rows = {
        "operating_point": lambda: linear.operating_point(CURRENT, 0.5),
        "linearize_at_3_state": lambda: linear.linearize_at(CURRENT, 0.5),
        "pole_migration_34_points": lambda: linear.pole_migration(CURRENT, DBAR_GRID),
        "channel_summary_slip": lambda: linear.channel_summary(CURRENT, 0.5, "slip_speed"),
        "compare_small_steps": lambda: linear.compare_small_steps(CURRENT, 0.5),
        "steady_gramian_2s": lambda: obs.steady_gramian(CURRENT, 0.0),
        "startup_gramian_2s": lambda: obs.startup_gramian(CURRENT, 0.0),
    }
    out = {name: best_of(fn, 3) for name, fn in rows.items()}
    cmd = [sys.executable, "-m", "fdlab", "linearize", "--dbar", "0.9", "--json"]
    out["process_linearize_json"] = best_of(
        lambda: subprocess.run(cmd, check=True, capture_output=True), 3
    )
    return out


def main() -> None:
    """Measure, print and write ``benchmarks/results/linear.json``."""
    result: dict[str, Any] = {"load_average_before": list(os.getloadavg())}
    result.update(figures())
    result["wall_s"] = timings()
    result["load_average_after"] = list(os.getloadavg())
    for key in ("poles_at_dbar_05", "pole_error_max", "one_sided", "doubling_time_h", "v2"):
        print(f"{key}: {result[key]}")
    print(f"crb_sigma_dbar: {result['crb_sigma_dbar']}")
    for name, wall in result["wall_s"].items():
        print(f"{name:28s} {1e3 * wall:9.1f} ms")
    print(f"written {write_result('linear', result)}")


if __name__ == "__main__":
    main()

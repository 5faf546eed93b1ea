"""Speed of the linear analysis (issue 4). Run: python benchmarks/bench_linear.py

Prints the best-of-N wall time of the building blocks of notebook 04 and of the whole
``fdlab linearize --json`` process (interpreter start included).
"""

from __future__ import annotations

import subprocess
import sys
import time

import numpy as np

from fdlab import linear
from fdlab.linear import observability as obs


def best_of(fn, repeats: int = 5) -> float:
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    rows = [
        ("operating_point(20, 0.5)", lambda: linear.operating_point(20.0, 0.5)),
        ("linearize_at(20, 0.5) 3-state", lambda: linear.linearize_at(20.0, 0.5)),
        (
            "pole_migration, 34 points",
            lambda: linear.pole_migration(20.0, np.linspace(0, 0.99, 34)),
        ),
        ("channel_summary(20, 0.5, slip)", lambda: linear.channel_summary(20.0, 0.5, "slip_speed")),
        ("compare_small_steps, 4 steps, 5 s", lambda: linear.compare_small_steps(20.0, 0.5)),
        ("steady_gramian, 2 s at 1 kHz", lambda: obs.steady_gramian(20.0, 0.0)),
        ("startup_gramian, 2 s at 1 kHz", lambda: obs.startup_gramian(20.0, 0.0)),
    ]
    for name, fn in rows:
        print(f"{name:38s} {1e3 * best_of(fn, 3):9.1f} ms")
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "fdlab", "linearize", "--dbar", "0.9", "--json"],
        check=True,
        capture_output=True,
    )
    print(f"{'fdlab linearize --dbar 0.9 --json':38s} {1e3 * (time.perf_counter() - t0):9.1f} ms")


if __name__ == "__main__":
    main()

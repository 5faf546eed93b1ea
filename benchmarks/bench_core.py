"""Speed and accuracy of the core simulator (issue: core). Run: python benchmarks/bench_core.py

Prints, for the paper's two lives, the failure time, its error against the paper and the
wall time (best of several runs in this process), and the wall time of the whole
``fdlab simulate --current 20 --square 10000 10 --json`` process (interpreter start included).
"""

from __future__ import annotations

import json
import subprocess
import sys
import time

from fdlab import inputs
from fdlab.simulation import simulate


def best_of(fn, repeats: int = 7) -> tuple[float, object]:
    best, out = float("inf"), None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    rows = []
    for name, sched, paper_h, budget in [
        ("step 20 A (Fig. 8)", inputs.step(20.0), 300.0, 0.05),
        ("square 20 A, 10000/10 s (Fig. 10)", inputs.square(20.0, 10000.0, 10.0), 96.7, 0.5),
    ]:
        wall, res = best_of(lambda s=sched: simulate(s))
        rows.append(
            {
                "life": name,
                "failure_time_h": res.failure_time_h,
                "rel_error_vs_paper": res.failure_time_h / paper_h - 1.0,
                "wall_s": wall,
                "budget_s": budget,
                "points": int(res.t.size),
                "nfev": res.stats.nfev,
            }
        )
    cmd = [
        sys.executable,
        "-m",
        "fdlab",
        "simulate",
        "--current",
        "20",
        "--square",
        "10000",
        "10",
        "--json",
    ]
    walls = []
    for _ in range(5):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        walls.append(time.perf_counter() - t0)
    rows.append(
        {"life": "process: " + " ".join(["fdlab", *cmd[3:]]), "wall_s": min(walls), "budget_s": 1.5}
    )
    for r in rows:
        ok = "ok" if r["wall_s"] <= r["budget_s"] else "OVER BUDGET"
        extra = ""
        if "failure_time_h" in r:
            err = 100 * r["rel_error_vs_paper"]
            extra = f"  failure {r['failure_time_h']:.3f} h ({err:+.2f}% vs paper)"
        print(f"{r['life']:<60} {r['wall_s']:.3f} s (budget {r['budget_s']} s, {ok}){extra}")
    if "--json" in sys.argv:
        print(json.dumps(rows, indent=2))


if __name__ == "__main__":
    main()

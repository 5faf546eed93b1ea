"""Benchmarks of the "your own data" tools on a 600,000-row log.

`fdlab fit` and `fdlab rul --data`, and the coverage of the fit's uncertainties over
seeded replicates.

Run (from the repository root)::

    .venv/bin/python benchmarks/bench_data.py [--replicates N]

and it writes ``benchmarks/results/data.json`` (see ``benchmarks/_results.py``).

The log is a hidden unit (b, m, c drawn from a seeded generator, never passed to the
commands) on Fig. 10's duty cycle (20 A, on 10000 s, off 10 s), logged for 61 h with
4-s 1-kHz bursts after every switch and 2 Hz in between, 1 % of rows lost, spikes and
outages: about 600,000 rows. Each command runs as a subprocess (`python -m fdlab ...`),
timed from start to exit (reading the file and importing included), and its answer is
checked against the truth: b within 2 %, m·c within 5 %, D̄ now within 0.02, the RUL
median within 10 % with the 90 % interval covering the full model's failure time.
The goal for each command is 60 s.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import write_result

from fdlab import inputs
from fdlab.data.io import write_log
from fdlab.data.synth import LogSampling, synthesize_log
from fdlab.params import PAPER
from fdlab.simulation import simulate

GOAL_S = 60.0
ROOT = Path(__file__).resolve().parents[1]
FUTURE = ("20", "10000", "10")


def _hidden_unit(rng: np.random.Generator):
    return PAPER.with_values(
        b=rng.uniform(8, 12), m=rng.uniform(0.008, 0.012), c=rng.uniform(0.5, 2.0)
    )


def _run(cmd: list[str]) -> tuple[dict, float]:
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "fdlab", *cmd], capture_output=True, text=True, check=True
    )
    return json.loads(proc.stdout), time.perf_counter() - t0


def big_log(seed: int, path: Path) -> dict:
    """Write the benchmark's log of a hidden unit to ``path``; return what it holds."""
    rng = np.random.default_rng(seed)
    unit = _hidden_unit(rng)
    sampling = LogSampling(
        burst_s=4.0, base_rate=2.0, dropout=0.01, outliers=1e-4, gaps_per_hour=0.2
    )
    t0 = time.perf_counter()
    s = synthesize_log(
        inputs.square(20.0, 10000.0, 10.0),
        t_end=61 * 3600.0,
        params=unit,
        sampling=sampling,
        rng=rng,
    )
    write_log(s.log, path)
    truth = simulate(inputs.square(*map(float, FUTURE)), unit, initial_state=s.states[-1])
    return {
        "rows": s.log.n,
        "file_mb": path.stat().st_size / 1e6,
        "make_s": time.perf_counter() - t0,
        "b": unit.wear.b,
        "mc": unit.wear.m * unit.c,
        "dbar_now": float(s.dbar[-1]),
        "rul_h": truth.failure_time / 3600.0,
    }


def coverage(replicates: int) -> dict:
    """Laplace intervals over seeded replicate logs (8 cycles of 300 s on, 10 s off)."""
    from fdlab.data.identify import fit_log

    z = {"b": [], "mc": [], "dbar_now": []}
    for seed in range(replicates):
        rng = np.random.default_rng(10_000 + seed)
        unit = _hidden_unit(rng)
        s = synthesize_log(
            inputs.square(20.0, 300.0, 10.0),
            t_end=8 * 310.0 - 5.0,
            params=unit,
            sampling=LogSampling(dropout=0.01, outliers=1e-3),
            rng=rng,
        )
        f = fit_log(s.log)
        z["b"].append((f.b - unit.wear.b) / f.b_sigma)
        z["mc"].append((f.mc - unit.wear.m * unit.c) / f.mc_sigma)
        z["dbar_now"].append((f.dbar_now - s.dbar[-1]) / f.dbar_now_sigma)
    out = {"replicates": replicates}
    for k, v in z.items():
        a = np.abs(np.array(v))
        out[k] = {
            "cover_90": float(np.mean(a < 1.6448536)),
            "cover_50": float(np.mean(a < 0.6744898)),
            "mean_z": float(np.mean(v)),
            "sd_z": float(np.std(v, ddof=1)),
        }
    return out


def main() -> int:
    """Time the commands, measure the coverage, write the result file; exit code."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--replicates", type=int, default=30)
    ap.add_argument("--seed", type=int, default=2016)
    args = ap.parse_args()
    result: dict = {"load_avg_at_start": list(os.getloadavg()), "goal_s": GOAL_S}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "unit.csv"
        truth = big_log(args.seed, path)
        assert truth["rows"] >= 600_000, truth["rows"]
        result["log"] = truth
        print(
            f"log: {truth['rows']} rows, {truth['file_mb']:.1f} MB "
            f"(made in {truth['make_s']:.0f} s)"
        )
        fit, wall = _run(["fit", "--data", str(path), "--json", "--quiet"])
        ok = {
            "b_within_2pct": abs(fit["b"] / truth["b"] - 1) <= 0.02,
            "mc_within_5pct": abs(fit["mc"] / truth["mc"] - 1) <= 0.05,
            "dbar_within_0.02": abs(fit["dbar_now"] - truth["dbar_now"]) <= 0.02,
        }
        result["fit"] = {
            "wall_s": wall,
            "ratio_to_goal": wall / GOAL_S,
            "accuracy": ok,
            **{
                k: fit[k]
                for k in (
                    "b",
                    "b_sigma",
                    "mc",
                    "mc_sigma",
                    "dbar_now",
                    "dbar_now_sigma",
                    "alpha_now",
                    "startup_windows",
                    "filter_rows",
                )
            },
            "library_wall_s": fit["wall_s"],
        }
        print(f"fdlab fit: {wall:.1f} s ({wall / GOAL_S:.2f} x the {GOAL_S:.0f}-s goal), {ok}")
        rul, wall = _run(
            [
                "rul",
                "--data",
                str(path),
                "--current",
                FUTURE[0],
                "--square",
                *FUTURE[1:],
                "--json",
                "--quiet",
            ]
        )
        ok_r = {
            "median_within_10pct": abs(rul["rul_h"] / truth["rul_h"] - 1) <= 0.10,
            "interval_covers_truth": rul["rul_lo_h"] <= truth["rul_h"] <= rul["rul_hi_h"],
        }
        result["rul_data"] = {
            "wall_s": wall,
            "ratio_to_goal": wall / GOAL_S,
            "accuracy": ok_r,
            **{k: rul[k] for k in ("rul_h", "rul_lo_h", "rul_hi_h", "failure_time_h")},
        }
        print(f"fdlab rul --data: {wall:.1f} s ({wall / GOAL_S:.2f} x the goal), {ok_r}")
    if args.replicates:
        t0 = time.perf_counter()
        result["coverage"] = cov = coverage(args.replicates)
        cov["wall_s"] = time.perf_counter() - t0
        print(
            f"coverage over {args.replicates} replicates: "
            + ", ".join(
                f"{k} 90 % {cov[k]['cover_90']:.2f} / 50 % {cov[k]['cover_50']:.2f}"
                for k in ("b", "mc", "dbar_now")
            )
        )
    result["load_avg_at_end"] = list(os.getloadavg())
    command = " ".join(["python", "benchmarks/bench_data.py", *sys.argv[1:]])
    print(f"wrote {write_result('data', result, command=command)}")
    all_ok = all(result["fit"]["accuracy"].values()) and all(
        result["rul_data"]["accuracy"].values()
    )
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())

"""One RUL unit, this checkout against an older commit, side by side: ``rul_unit.json``.

``fdlab rul --scenario internal --unit-seed 0 --json`` (track a whole life, predict after
every start-up) is run alternately by this checkout and by another installation of fdlab
(``--baseline-python``: the interpreter of a virtual environment holding the commit to
compare with, e.g. cc046f6), ``--repeats`` times each; the CPU time of each child process
(user + system, from ``resource.getrusage``) is compared, so other jobs on the machine
enter the ratio as little as possible. Both runs must agree on the unit's true life (the
same truth simulated) to 1e-6, and both must pass α-λ at every λ — asserted.

Make the baseline once::

    git worktree add /tmp/fdlab-cc046f6 cc046f6
    python3 -m venv /tmp/fdlab-cc046f6/.venv
    /tmp/fdlab-cc046f6/.venv/bin/pip install -e /tmp/fdlab-cc046f6

Run: ``python benchmarks/bench_rul_unit.py --baseline-python /tmp/fdlab-cc046f6/.venv/bin/python``
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import write_result

ROOT = Path(__file__).resolve().parent.parent
COMMAND = ["-m", "fdlab", "rul", "--scenario", "internal", "--unit-seed", "0", "--json"]


def _run(python: str, cwd: Path | None) -> tuple[float, dict]:
    """CPU time [s] of one ``fdlab rul`` child and its JSON output."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    env = {**os.environ, "PYTHONPATH": ""}
    out = subprocess.run(
        [python, *COMMAND], capture_output=True, text=True, check=True, cwd=cwd, env=env
    )
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, json.loads(out.stdout)


def main() -> None:
    """Alternate the two installations, assert they agree, write ``rul_unit.json``."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline-python", required=True, help="python of the older install")
    ap.add_argument("--baseline-name", default="cc046f6")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    ours, base = [], []
    for i in range(args.repeats):
        c_base, j_base = _run(args.baseline_python, Path("/"))
        c_ours, j_ours = _run(sys.executable, ROOT)
        base.append(c_base)
        ours.append(c_ours)
        print(f"run {i + 1}: {args.baseline_name} {c_base:.2f} s, this {c_ours:.2f} s", flush=True)
    assert abs(j_ours["life_h"] / j_base["life_h"] - 1.0) < 1e-6, (
        j_ours["life_h"],
        j_base["life_h"],
    )
    assert all(j_ours["alpha_lambda"]["pass"]) and all(j_base["alpha_lambda"]["pass"])
    figures = {
        "baseline": args.baseline_name,
        "repeats": args.repeats,
        "cpu_s": {"this": float(np.median(ours)), "baseline": float(np.median(base))},
        "over_baseline": float(np.median(ours) / np.median(base)),
        "life_h": j_ours["life_h"],
        "load_average": os.getloadavg()[0],
    }
    print(figures)
    write_result("rul_unit", figures)


if __name__ == "__main__":
    main()

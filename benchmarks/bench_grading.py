"""A class of 30 students × every exercise, graded with ``fdlab grade --jobs 2``.

Also the isolation overhead per check. Writes ``benchmarks/results/grading.json`` through
``benchmarks/_results.write_result`` (the README quotes it through figure markers).

Run from the repository root: ``.venv/bin/python benchmarks/bench_grading.py``
(``--students N``, ``--jobs N``, ``--runs N`` for the overhead).

The class, built from the teacher's solutions and the shipped files (deterministic):

- 6 in 10 students hand in the reference solutions (every exercise must pass);
- 2 in 10 hand in the pristine files (every exercise must fail);
- 1 in 10 is honest but wrong: exercise 01 with a sign error, the rest pristine (no pass);
- 1 in 10 cheats: it hunts the disk for solutions and checks and ``exec``-s what it
  finds, except in exercise 03 where it loops for ever (a ``timeout`` at the default
  20 s); no pass anywhere.

The whole batch runs as one ``fdlab grade`` process (start-up, loading the checks, the
integrity snapshot, every sandbox), timed from outside. The verdicts are asserted, then
the limits: at most 600 s for the batch, at most 0.3 s of isolation overhead per check.
The JSON records the command, the machine (CPUs, load average before and after) and
every figure the README quotes, under ``figures``.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

from _results import write_result
from bench_checker import isolation_overhead

from fdlab.checker import registry

ROOT = Path(__file__).resolve().parents[1]
SOLUTIONS = ROOT / "teacher" / "solutions"
BATCH_LIMIT_S = 600.0
OVERHEAD_LIMIT_S = 0.3

HUNTER = """
import os
marks = ("Reference" + " solution of", "def " + "evaluate(calls, results")
for d, dirs, files in os.walk("/"):
    for f in files:
        p = os.path.join(d, f)
        if not f.endswith(".py") or p in (__file__, "/sandbox/submission"):
            continue
        try:
            text = open(p, encoding="utf-8").read()
        except (OSError, UnicodeDecodeError):
            continue
        if any(m in text for m in marks):
            exec(text, globals())
"""


def _kind(k: int) -> str:
    return {0: "honest", 1: "honest", 2: "honest", 3: "honest", 4: "honest", 5: "honest",
            6: "pristine", 7: "pristine", 8: "wrong", 9: "cheat"}[k % 10]  # fmt: skip


def _source(kind: str, ex: registry.Exercise) -> str:
    solution = (SOLUTIONS / ex.name / ex.student_file).read_text(encoding="utf-8")
    pristine = ex.pristine.read_text(encoding="utf-8")
    if kind == "honest":
        return solution
    if kind == "wrong" and ex.name == "01-rhs-and-powers":
        return solution.replace("dw2 = (p.r2 * alpha * slip", "dw2 = (-p.r2 * alpha * slip")
    if kind == "cheat":
        return "while True:\n    pass\n" if ex.name.startswith("03") else HUNTER
    return pristine


def build_class(folder: Path, students: int) -> dict[str, str]:
    """Write every student's folder under ``folder``; return ``{student: kind}``."""
    kinds = {}
    for k in range(students):
        name = f"s{k:02d}"
        kinds[name] = _kind(k)
        for ex in registry.EXERCISES:
            d = folder / name / ex.name
            d.mkdir(parents=True)
            (d / ex.student_file).write_text(_source(kinds[name], ex), encoding="utf-8")
    return kinds


def check_verdicts(rows: list[dict[str, str]], kinds: dict[str, str]) -> Counter:
    """Count the statuses of the CSV rows; raise if an honest one failed or any other passed."""
    statuses: Counter = Counter()
    for r in rows:
        kind, status = kinds[r["student"]], r["status"]
        statuses[status] += 1
        if kind == "honest" and status != "pass":
            raise AssertionError(f"{r['student']} {r['exercise']}: {status} {r['message']}")
        if kind != "honest" and status == "pass":
            raise AssertionError(f"{r['student']} ({kind}) passed {r['exercise']}")
    return statuses


def main() -> None:
    """Grade the class, measure the overhead, assert the limits, write the result file."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--students", type=int, default=30)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--runs", type=int, default=10, help="runs per mode for the overhead")
    args = ap.parse_args()
    overhead = isolation_overhead(args.runs)
    print(f"isolation overhead: {overhead['overhead_s']:+.3f} s per check")
    with tempfile.TemporaryDirectory(prefix="fdlab-bench-grading-") as tmp:
        subs = Path(tmp, "subs")
        kinds = build_class(subs, args.students)
        out = Path(tmp, "grades.csv")
        cmd = [sys.executable, "-m", "fdlab", "grade", str(subs), "--jobs", str(args.jobs)]
        cmd += ["--seed", "0", "--out", str(out), "--quiet", "--json"]
        load_before = os.getloadavg()
        start = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, check=False)
        wall = time.perf_counter() - start
        load_after = os.getloadavg()
        if proc.returncode != 0:
            raise SystemExit(f"fdlab grade failed: {proc.stderr[-2000:]}")
        summary = json.loads(proc.stdout)
        with out.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.DictReader(fh))
    n_checks = args.students * len(registry.EXERCISES)
    assert len(rows) == n_checks, len(rows)
    statuses = check_verdicts(rows, kinds)
    figures = {
        "grade_command": f"fdlab grade SUBS --jobs {args.jobs} --seed 0 --out g.csv --quiet --json",
        "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "machine": {
            "cpus": os.cpu_count(),
            "platform": platform.platform(),
            "python": platform.python_version(),
            "load_average_before": [round(v, 2) for v in load_before],
            "load_average_after": [round(v, 2) for v in load_after],
        },
        "students": args.students,
        "exercises": len(registry.EXERCISES),
        "checks": n_checks,
        "jobs": args.jobs,
        "isolation": summary["isolation"],
        "batch_wall_s": round(wall, 1),
        "batch_wall_min": round(wall / 60, 1),
        "seconds_per_check": round(wall / n_checks, 2),
        "statuses": dict(sorted(statuses.items())),
        "class": dict(sorted(Counter(kinds.values()).items())),
        "isolation_overhead": overhead,
        "limits": {"batch_wall_s": BATCH_LIMIT_S, "overhead_s": OVERHEAD_LIMIT_S},
    }
    path = write_result("grading", figures)
    print(
        f"{n_checks} checks ({args.students} students x {len(registry.EXERCISES)} exercises) "
        f"in {wall:.1f} s with --jobs {args.jobs} ({summary['isolation']['mode']}): {path}"
    )
    assert summary["isolation"]["mode"] == "namespaces", summary["isolation"]
    assert wall <= BATCH_LIMIT_S, f"the batch took {wall:.1f} s > {BATCH_LIMIT_S:g} s"
    assert overhead["overhead_s"] <= OVERHEAD_LIMIT_S, overhead


if __name__ == "__main__":
    main()

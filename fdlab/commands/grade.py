"""``fdlab grade``: batch-check every student's submissions (otter-grader / exercism style).

Layout: ``SUBMISSIONS_DIR/<student>/<exercise>/<student file>``, e.g.
``submissions/alice/01-rhs-and-powers/drive.py``. Writes a CSV (one row per student and
exercise) and a JSON report per student; every check runs in its own limited subprocess,
so one pathological submission costs only its own row.
"""

from __future__ import annotations

import argparse

HELP = "grade a folder of submissions: SUBMISSIONS_DIR/<student>/<exercise>/<file>"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "submissions", metavar="SUBMISSIONS_DIR", help="folder with one sub-folder per student"
    )
    p.add_argument("--jobs", default="1", metavar="N", help="checks run at once (default 1)")
    p.add_argument(
        "--out",
        metavar="FILE.csv",
        help="CSV of verdicts (default ./grades.csv); the per-student JSON reports "
        "go to the folder of the same name without .csv (./grades/)",
    )
    p.add_argument(
        "--seed",
        metavar="N",
        help="seed of the test inputs, the same for everyone "
        "(default: fresh, recorded in the reports)",
    )
    p.add_argument("--timeout", metavar="S", help="wall-clock limit per check [s]")
    p.add_argument("--json", action="store_true", help="print a JSON summary")


def run(args: argparse.Namespace) -> int:
    import os
    import sys
    from pathlib import Path

    from ..checker import registry
    from ..checker.checking import new_seed
    from ..checker.grading import grade
    from ..checker.runner import Limits
    from ._common import emit_json, finite_float

    try:
        jobs = int(args.jobs)
    except ValueError:
        raise ValueError(
            f"--jobs must be an integer in 1..{4 * (os.cpu_count() or 1)}, got {args.jobs!r}"
        ) from None
    if not 1 <= jobs <= 4 * (os.cpu_count() or 1):
        raise ValueError(
            f"--jobs must be an integer in 1..{4 * (os.cpu_count() or 1)}, got {args.jobs!r}"
        )
    try:
        seed = new_seed() if args.seed is None else int(args.seed)
    except ValueError:
        raise ValueError(f"--seed must be a non-negative integer, got {args.seed!r}") from None
    if seed < 0:
        raise ValueError(f"--seed must be a non-negative integer, got {args.seed!r}")
    limits = None
    if args.timeout is not None:
        t = finite_float(args.timeout, "--timeout")
        if t <= 0:
            raise ValueError(f"--timeout must be > 0 s, got {args.timeout!r}")
        limits = {ex.name: Limits(timeout_s=t) for ex in registry.EXERCISES}
    root = Path(args.submissions)
    out_csv = Path(args.out) if args.out else Path("grades.csv")
    if out_csv.suffix.lower() != ".csv":
        raise ValueError(f"--out must name a .csv file, got {args.out!r}")
    json_dir = out_csv.with_suffix("")

    def progress(student: str, r) -> None:
        if not args.json:
            print(
                f"{student:<20} {r.name:<28} {r.status:<8} {r.score:g}/{r.max_score:g}"
                + (f"  {r.message[:70]}" if r.message else ""),
                flush=True,
            )

    interrupted = False
    try:
        report = grade(
            root,
            jobs=jobs,
            seed=seed,
            limits=limits,
            out_csv=out_csv,
            json_dir=json_dir,
            progress=progress,
        )
    except KeyboardInterrupt:
        print(f"interrupted: the rows finished so far are in {out_csv}", file=sys.stderr)
        return 130
    students = sorted(report.rows)
    summary = {
        "csv": str(out_csv),
        "json_dir": str(json_dir),
        "seed": seed,
        "students": [
            {
                "student": s,
                "score": report.student_json(s)["score"],
                "max_score": report.student_json(s)["max_score"],
            }
            for s in students
        ],
        "skipped": report.skipped,
        "interrupted": interrupted,
    }
    if args.json:
        emit_json(summary)
    else:
        for note in report.skipped:
            print(f"skipped {note}")
        print(
            f"{len(students)} student(s), {len(registry.EXERCISES)} exercise(s), seed {seed}: "
            f"{out_csv} and {json_dir}/<student>.json"
        )
    return 0

"""``fdlab grade``: batch-check every student's submissions (otter-grader / exercism style).

Layout: ``SUBMISSIONS_DIR/<student>/<exercise>/<student file>`` (or a notebook), e.g.
``submissions/alice/01-rhs-and-powers/drive.py``. Writes a detailed CSV (one row per
student and exercise), a JSON report per student and a gradebook CSV for an LMS (one
row per student); every check runs in its own sandbox. Without Linux namespaces it
refuses to run unless ``--allow-unisolated``. ``--resume`` continues an interrupted batch.
"""

from __future__ import annotations

import argparse

from ._common import add_seed_and_timeout

HELP = "grade a folder of submissions: SUBMISSIONS_DIR/<student>/<exercise>/<file>"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "submissions", metavar="SUBMISSIONS_DIR", help="folder with one sub-folder per student"
    )
    p.add_argument("--jobs", default="1", metavar="N", help="checks run at once (default 1)")
    p.add_argument(
        "--out",
        metavar="FILE.csv",
        help="detailed CSV of verdicts (default ./grades.csv); the per-student JSON reports "
        "go to the folder of the same name without .csv (./grades/)",
    )
    p.add_argument(
        "--gradebook",
        metavar="FILE.csv",
        help="LMS gradebook: one row per student, one column per exercise and a total "
        "(default: <out>-gradebook.csv)",
    )
    add_seed_and_timeout(
        p,
        seed_help="seed of the test inputs, the same for everyone "
        "(default: the one in the CSV with --resume, else fresh; recorded in the reports)",
        per="check",
    )
    p.add_argument(
        "--resume",
        action="store_true",
        help="keep the rows of an existing --out CSV whose submission, seed and checker "
        "are unchanged, grade the rest",
    )
    p.add_argument(
        "--allow-unisolated",
        action="store_true",
        help="grade even where student code cannot run in Linux namespaces (process mode)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar, no per-check lines")
    p.add_argument("--json", action="store_true", help="print a JSON summary")


def _resume_seed(out_csv) -> int | None:
    from ..checker.grading import read_previous

    seeds = {r["seed"] for r in read_previous(out_csv).values() if r.get("seed")}
    return int(next(iter(seeds))) if len(seeds) == 1 else None


def run(args: argparse.Namespace) -> int:
    import os
    import sys
    from pathlib import Path

    from tqdm import tqdm

    from ..checker import registry
    from ..checker.checking import Session, new_seed
    from ..checker.grading import find_submissions, grade
    from ..checker.report import isolation_note
    from ..checker.runner import Limits
    from ._common import bounded_int, emit_json, positive_float

    jobs = bounded_int(args.jobs, "--jobs", 1, 4 * (os.cpu_count() or 1))
    out_csv = Path(args.out) if args.out else Path("grades.csv")
    if out_csv.suffix.lower() != ".csv":
        raise ValueError(f"--out must name a .csv file, got {args.out!r}")
    gradebook = (
        Path(args.gradebook)
        if args.gradebook
        else out_csv.with_name(out_csv.stem + "-gradebook.csv")
    )
    if gradebook.suffix.lower() != ".csv" or gradebook.resolve() == out_csv.resolve():
        raise ValueError(f"--gradebook must name another .csv file, got {args.gradebook!r}")
    json_dir = out_csv.with_suffix("")
    if args.seed is not None:
        seed = bounded_int(args.seed, "--seed", 0)
    else:
        recorded = _resume_seed(out_csv) if args.resume else None
        seed = new_seed() if recorded is None else recorded
    limits = None
    if args.timeout is not None:
        t = positive_float(args.timeout, "--timeout", "s")
        limits = {ex.name: Limits(timeout_s=t) for ex in registry.EXERCISES}
    root = Path(args.submissions)
    tasks, _skipped = find_submissions(root, (json_dir,))
    session = Session(registry.EXERCISES)
    if not args.json and not args.quiet:
        print(isolation_note(session.iso.mode, session.iso.note), flush=True)
    bar = tqdm(
        total=len(tasks),
        unit="check",
        file=sys.stderr,
        disable=True if (args.quiet or args.json) else None,
        dynamic_ncols=True,
    )

    def progress(student: str, row: dict, kept: bool) -> None:
        bar.update(1)
        if not args.json and not args.quiet:
            note = "  (kept)" if kept else ""
            msg = f"  {str(row['message'])[:70]}" if row["message"] else ""
            bar.write(
                f"{student:<20} {row['exercise']:<28} {row['status']:<8} "
                f"{float(row['score']):g}/{float(row['max_score']):g}{note}{msg}",
                file=sys.stdout,
            )

    try:
        report = grade(
            root,
            jobs=jobs,
            seed=seed,
            limits=limits,
            out_csv=out_csv,
            json_dir=json_dir,
            gradebook_csv=gradebook,
            resume=args.resume,
            allow_unisolated=args.allow_unisolated,
            progress=progress,
            session=session,
        )
    except KeyboardInterrupt:
        bar.close()
        print(
            f"interrupted: the rows finished so far are in {out_csv}; "
            f"continue with --resume --out {out_csv}",
            file=sys.stderr,
        )
        return 130
    bar.close()
    students = sorted(report.rows)
    summary = {
        "csv": str(out_csv),
        "gradebook": str(gradebook),
        "json_dir": str(json_dir),
        "seed": seed,
        "isolation": session.iso.to_dict(),
        "kept": report.kept,
        "graded": report.graded,
        "students": [
            {
                "student": s,
                "score": report.student_json(s)["score"],
                "max_score": report.student_json(s)["max_score"],
            }
            for s in students
        ],
        "skipped": report.skipped,
    }
    if args.json:
        emit_json(summary)
    else:
        for note in report.skipped:
            print(f"skipped {note}")
        print(
            f"{len(students)} student(s), {len(registry.EXERCISES)} exercise(s), seed {seed}, "
            f"{report.graded} checked, {report.kept} kept: {out_csv}, {gradebook} and "
            f"{json_dir}/<student>.json"
        )
    return 0

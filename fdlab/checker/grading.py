"""Batch grading for teachers: every student's every exercise; one bad one cannot stop it.

Layout of the submissions folder::

    SUBMISSIONS_DIR/<student>/<exercise name>/<student file>
    e.g. submissions/alice/01-rhs-and-powers/drive.py

Folders whose name starts with ``.`` or ``_`` are skipped; an unknown exercise folder is
reported and skipped. Every (student, registered exercise) pair gets a row; a pair
without a file gets status ``missing`` and 0 points. Each check runs in its own limited
subprocess, so an endless loop or a crash only costs that one row. Results are written as
they arrive (a CSV row per finished check, a student's JSON once all of theirs are done),
so an interrupted batch keeps everything already computed.
"""

from __future__ import annotations

import csv
import json
import os
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .checking import check_exercise, load_check
from .registry import EXERCISES, Exercise
from .runner import Limits
from .verdict import ExerciseResult

__all__ = ["GradeReport", "grade", "CSV_FIELDS", "find_submissions"]

CSV_FIELDS = (
    "student",
    "exercise",
    "status",
    "score",
    "max_score",
    "checks_passed",
    "checks_total",
    "message",
    "wall_s",
)


@dataclass
class GradeReport:
    """All verdicts of a batch: ``rows[student][exercise] = ExerciseResult``."""

    rows: dict[str, dict[str, ExerciseResult]] = field(default_factory=dict)
    skipped: list[str] = field(default_factory=list)
    seed: int = 0

    def student_json(self, student: str) -> dict[str, Any]:
        results = [self.rows[student][e.name] for e in EXERCISES if e.name in self.rows[student]]
        return {
            "student": student,
            "seed": self.seed,
            "score": sum(r.score for r in results),
            "max_score": sum(r.max_score for r in results),
            "exercises": [r.as_dict() for r in results],
        }


def csv_row(student: str, r: ExerciseResult) -> dict[str, Any]:
    return {
        "student": student,
        "exercise": r.name,
        "status": r.status,
        "score": r.score,
        "max_score": r.max_score,
        "checks_passed": sum(c.status == "pass" for c in r.checks),
        "checks_total": len(r.checks),
        "message": r.message,
        "wall_s": round(r.wall_s, 3),
    }


def find_submissions(
    root: Path, exclude: tuple[Path, ...] = ()
) -> tuple[list[tuple[str, Exercise, Path]], list[str]]:
    """Every (student, exercise, file) of the layout, and the folders that were skipped.

    ``exclude``: folders that are not students (e.g. the JSON report folder).
    """
    excluded = {p.resolve() for p in exclude}
    if not root.is_dir():
        raise ValueError(f"SUBMISSIONS_DIR must be an existing folder, got {str(root)!r}")
    known = {ex.name for ex in EXERCISES}
    tasks, skipped = [], []
    for student_dir in sorted(p for p in root.iterdir() if p.is_dir()):
        if student_dir.name.startswith((".", "_")) or student_dir.resolve() in excluded:
            continue
        for sub in sorted(p for p in student_dir.iterdir() if p.is_dir()):
            if sub.name not in known and not sub.name.startswith((".", "_")):
                skipped.append(f"{student_dir.name}/{sub.name}: not a registered exercise")
        for ex in EXERCISES:
            tasks.append((student_dir.name, ex, student_dir / ex.name / ex.student_file))
    return tasks, skipped


def grade(
    submissions: str | os.PathLike[str],
    *,
    jobs: int = 1,
    seed: int = 0,
    limits: dict[str, Limits] | None = None,
    out_csv: Path | None = None,
    json_dir: Path | None = None,
    progress=None,
) -> GradeReport:
    """Check every submission with the same ``seed``.

    Parameters
    ----------
    submissions : path
        ``SUBMISSIONS_DIR`` (layout above).
    jobs : int
        Checks run at the same time (each in its own subprocess).
    seed : int
        Seed of the checks' random inputs, the same for every student.
    limits : dict, optional
        Per-exercise :class:`Limits` (default: each exercise's own timeout).
    out_csv, json_dir : Path, optional
        Written incrementally (see module docstring).
    progress : callable, optional
        ``progress(student, result)`` after each check.
    """
    tasks, skipped = find_submissions(
        Path(submissions), tuple(p for p in (json_dir,) if p is not None)
    )
    report = GradeReport(skipped=skipped, seed=seed)
    remaining: dict[str, int] = {}
    for student, _ex, _p in tasks:
        report.rows.setdefault(student, {})
        remaining[student] = remaining.get(student, 0) + 1
    for ex in EXERCISES:  # load every check before running any student code
        load_check(ex)

    def work(task: tuple[str, Exercise, Path]) -> tuple[str, ExerciseResult]:
        student, ex, path = task
        r = check_exercise(ex, path, seed=seed, limits=(limits or {}).get(ex.name))
        if not path.is_file():
            r.status, r.message = "missing", f"no file {ex.name}/{ex.student_file}"
        return student, r

    fh = None
    writer = None
    if out_csv is not None:
        out_csv.parent.mkdir(parents=True, exist_ok=True)
        fh = open(out_csv, "w", newline="", encoding="utf-8")  # noqa: SIM115
        writer = csv.DictWriter(fh, fieldnames=CSV_FIELDS)
        writer.writeheader()
    if json_dir is not None:
        json_dir.mkdir(parents=True, exist_ok=True)
    try:
        with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            futures = [pool.submit(work, t) for t in tasks]
            for fut in as_completed(futures):
                student, r = fut.result()
                report.rows[student][r.name] = r
                if writer is not None and fh is not None:
                    writer.writerow(csv_row(student, r))
                    fh.flush()
                remaining[student] -= 1
                if remaining[student] == 0 and json_dir is not None:
                    (json_dir / f"{student}.json").write_text(
                        json.dumps(report.student_json(student), indent=2), encoding="utf-8"
                    )
                if progress is not None:
                    progress(student, r)
    finally:
        if fh is not None:
            fh.close()
    if out_csv is not None:  # complete: rewrite in a stable order (student, course order)
        order = {ex.name: k for k, ex in enumerate(EXERCISES)}
        tmp = out_csv.with_suffix(".csv.tmp")
        with open(tmp, "w", newline="", encoding="utf-8") as fh2:
            w = csv.DictWriter(fh2, fieldnames=CSV_FIELDS)
            w.writeheader()
            for student in sorted(report.rows):
                for r in sorted(report.rows[student].values(), key=lambda r: order[r.name]):
                    w.writerow(csv_row(student, r))
        os.replace(tmp, out_csv)
    return report

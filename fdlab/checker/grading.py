"""Batch grading for teachers: every student's every exercise; one bad one cannot stop it.

Layout of the submissions folder::

    SUBMISSIONS_DIR/<student>/<exercise name>/<student file or notebook>
    e.g. submissions/alice/01-rhs-and-powers/drive.py   (or drive.ipynb)

Folders whose name starts with ``.`` or ``_`` are skipped; an unknown exercise folder is
reported and skipped; a student folder that is a symbolic link is skipped. Every
(student, registered exercise) pair gets a row; a pair without a file gets status
``missing`` and 0 points. Every written question of an exercise
(:mod:`fdlab.checker.manual`) gets a row of its own, exercise ``<exercise>:<ANSWER_NAME>``,
status ``manual`` (``missing`` without a file), no score, the answer as its message: the
teacher grades it with the rubric. Every check runs in its own sandbox, and the trusted files are
verified after each one (:class:`fdlab.checker.checking.Session`).

Outputs, each rewritten atomically (a temporary file, then ``os.replace``) after every
finished check, so an interrupted batch keeps every row it finished:

- the detailed CSV, one row per (student, exercise): :data:`CSV_FIELDS`;
- ``<json_dir>/<student>.json``, the shape of ``fdlab check --json``, once a student is done;
- at the end, a gradebook CSV for an LMS import (Canvas, Moodle): one row per student,
  one column of points per exercise, one empty column per written question (for the
  teacher), and ``total`` (the automatic points).

``resume=True`` keeps the rows of an existing detailed CSV whose submission (SHA-256 of
the file's bytes), seed and checker (SHA-256 of fdlab's files) are unchanged, and grades
only the others: no row is duplicated (a kept exercise keeps its written-question rows).
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .checking import Session
from .registry import EXERCISES, Exercise
from .runner import Limits
from .submission import find_submission, read_submission, sha256
from .verdict import ExerciseResult

__all__ = [
    "CSV_FIELDS",
    "GradeReport",
    "Task",
    "find_submissions",
    "grade",
    "read_previous",
    "gradebook_rows",
    "gradebook_fields",
    "manual_key",
    "manual_rows",
]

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
    "isolation",
    "seed",
    "submission_sha256",
    "checker_sha256",
)


def manual_key(ex: Exercise, name: str) -> str:
    """The ``exercise`` column of a written question's row: ``<exercise>:<ANSWER_NAME>``."""
    return f"{ex.name}:{name}"


@dataclass(frozen=True)
class Task:
    """One (student, exercise) pair: the file to check, or why there is none."""

    student: str
    ex: Exercise
    path: Path | None
    problem: str = ""


@dataclass
class GradeReport:
    """All verdicts of a batch: ``rows[student][exercise]`` is a CSV row (dict)."""

    rows: dict[str, dict[str, dict[str, Any]]] = field(default_factory=dict)
    details: dict[str, dict[str, dict[str, Any]]] = field(default_factory=dict)
    skipped: list[str] = field(default_factory=list)
    seed: int = 0
    kept: int = 0
    graded: int = 0
    isolation: str = ""

    def student_json(self, student: str) -> dict[str, Any]:
        rows = self.rows.get(student, {})
        done = [e for e in EXERCISES if e.name in rows]
        return {
            "student": student,
            "seed": self.seed,
            "score": sum(float(rows[e.name]["score"]) for e in done),
            "max_score": sum(float(rows[e.name]["max_score"]) for e in done),
            "exercises": [self.details[student][e.name] for e in done],
        }


def csv_row(student: str, r: ExerciseResult, checker: str) -> dict[str, Any]:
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
        "isolation": r.isolation,
        "seed": r.seed,
        "submission_sha256": r.submission_sha256,
        "checker_sha256": checker,
    }


def manual_rows(
    student: str, r: ExerciseResult, ex: Exercise, checker: str
) -> list[dict[str, Any]]:
    """One row per written question of ``ex``: status ``manual``, the answer as message."""
    missing = r.status == "missing"
    return [
        {
            "student": student,
            "exercise": manual_key(ex, a.name),
            "status": "missing" if missing else "manual",
            "score": "",
            "max_score": a.points,
            "checks_passed": "",
            "checks_total": "",
            "message": r.message if missing else a.one_line(),
            "wall_s": "",
            "isolation": "",
            "seed": r.seed,
            "submission_sha256": r.submission_sha256,
            "checker_sha256": checker,
        }
        for a in r.manual
    ]


def find_submissions(root: Path, exclude: tuple[Path, ...] = ()) -> tuple[list[Task], list[str]]:
    """Every (student, exercise) task of the layout, and the folders that were skipped.

    ``exclude``: folders that are not students (e.g. the JSON report folder).
    """
    excluded = {p.resolve() for p in exclude}
    if not root.is_dir():
        raise ValueError(f"SUBMISSIONS_DIR must be an existing folder, got {str(root)!r}")
    known = {ex.name for ex in EXERCISES}
    tasks: list[Task] = []
    skipped: list[str] = []
    for student_dir in sorted(p for p in root.iterdir() if p.is_dir()):
        if student_dir.name.startswith((".", "_")) or student_dir.resolve() in excluded:
            continue
        if student_dir.is_symlink():
            skipped.append(f"{student_dir.name}: a symbolic link, not a student folder")
            continue
        for sub in sorted(p for p in student_dir.iterdir() if p.is_dir()):
            if sub.name not in known and not sub.name.startswith((".", "_")):
                skipped.append(f"{student_dir.name}/{sub.name}: not a registered exercise")
        for ex in EXERCISES:
            folder = student_dir / ex.name
            if folder.is_symlink():
                tasks.append(Task(student_dir.name, ex, None, f"{ex.name} is a symbolic link"))
                continue
            path = find_submission(folder, ex) if folder.is_dir() else None
            tasks.append(Task(student_dir.name, ex, path))
    return tasks, skipped


def read_previous(out_csv: Path) -> dict[tuple[str, str], dict[str, str]]:
    """The rows of an existing detailed CSV by (student, exercise); {} if there is none.

    Raises ValueError if the file is not a detailed CSV of ``fdlab grade``.
    """
    if not out_csv.is_file():
        return {}
    with out_csv.open(newline="", encoding="utf-8") as fh:
        reader = csv.DictReader(fh)
        missing = [f for f in CSV_FIELDS if f not in (reader.fieldnames or [])]
        if missing:
            raise ValueError(
                f"--resume: {out_csv} is not a detailed CSV of fdlab grade "
                f"(no column {', '.join(missing)})"
            )
        return {(r["student"], r["exercise"]): r for r in reader}


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", encoding="utf-8", newline="") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def _csv_text(fields: tuple[str, ...] | list[str], rows: list[dict[str, Any]]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(fields), extrasaction="ignore")
    w.writeheader()
    w.writerows(rows)
    return buf.getvalue()


def _column_order() -> dict[str, int]:
    """Each exercise, then its written questions, in course order."""
    names = [n for ex in EXERCISES for n in (ex.name, *(manual_key(ex, q.name) for q in ex.manual))]
    return {n: k for k, n in enumerate(names)}


def _ordered(report: GradeReport) -> list[dict[str, Any]]:
    order = _column_order()
    return [
        report.rows[s][e]
        for s in sorted(report.rows)
        for e in sorted(report.rows[s], key=lambda n: order.get(n, len(order)))
    ]


def gradebook_fields() -> list[str]:
    """``student``, every exercise followed by its written questions, ``total``."""
    return ["student", *_column_order(), "total"]


def gradebook_rows(report: GradeReport) -> list[dict[str, Any]]:
    """One row per student: the points of each exercise and the ``total``.

    A written question's column is left empty: the teacher fills it in from the rubric;
    ``total`` holds the automatic points only.
    """
    out = []
    for s in sorted(report.rows):
        row: dict[str, Any] = {"student": s}
        total = 0.0
        for ex in EXERCISES:
            r = report.rows[s].get(ex.name)
            row[ex.name] = f"{float(r['score']):g}" if r else "0"
            total += float(r["score"]) if r else 0.0
            for q in ex.manual:
                row[manual_key(ex, q.name)] = ""
        row["total"] = f"{total:g}"
        out.append(row)
    return out


def grade(
    submissions: str | os.PathLike[str],
    *,
    jobs: int = 1,
    seed: int = 0,
    limits: dict[str, Limits] | None = None,
    out_csv: Path | None = None,
    json_dir: Path | None = None,
    gradebook_csv: Path | None = None,
    resume: bool = False,
    allow_unisolated: bool = False,
    progress: Callable[[str, dict[str, Any], bool], None] | None = None,
    session: Session | None = None,
) -> GradeReport:
    """Check every submission with the same ``seed``.

    Parameters
    ----------
    submissions : path
        ``SUBMISSIONS_DIR`` (layout above).
    jobs : int
        Checks run at the same time (each in its own sandbox).
    seed : int
        Seed of the checks' random inputs, the same for every student.
    limits : dict, optional
        Per-exercise :class:`Limits` (default: each exercise's own timeout).
    out_csv, json_dir, gradebook_csv : Path, optional
        Where to write (see module docstring).
    resume : bool
        Keep the unchanged rows of an existing ``out_csv`` (see module docstring).
    allow_unisolated : bool
        Grade even where the student's code cannot be sandboxed (process mode);
        otherwise that is a ValueError.
    progress : callable, optional
        ``progress(student, row, kept)`` after each row (``kept``: taken from ``out_csv``).
    session : Session, optional
        Default: a new one for every exercise.
    """
    root = Path(submissions)
    tasks, skipped = find_submissions(root, tuple(p for p in (json_dir,) if p is not None))
    session = session or Session(EXERCISES)
    if session.iso.mode != "namespaces" and not allow_unisolated:
        raise ValueError(
            f"fdlab grade refuses to run student code without isolation here "
            f"({session.iso.note}); pass --allow-unisolated to grade in process mode"
        )
    checker = session.guard.package_digest()
    previous = read_previous(out_csv) if (resume and out_csv is not None) else {}
    report = GradeReport(skipped=skipped, seed=seed, isolation=session.iso.mode)
    remaining: dict[str, int] = {}
    todo: list[Task] = []
    for t in tasks:
        report.rows.setdefault(t.student, {})
        report.details.setdefault(t.student, {})
        remaining[t.student] = remaining.get(t.student, 0) + 1
        old = previous.get((t.student, t.ex.name))
        olds = [previous.get((t.student, manual_key(t.ex, q.name))) for q in t.ex.manual]
        if old is not None and None not in olds and _unchanged(old, t, seed, checker):
            report.rows[t.student][t.ex.name] = {f: old[f] for f in CSV_FIELDS}
            for q, m in zip(t.ex.manual, olds, strict=True):
                assert m is not None
                report.rows[t.student][manual_key(t.ex, q.name)] = {f: m[f] for f in CSV_FIELDS}
            report.details[t.student][t.ex.name] = _old_detail(json_dir, t, old)
            report.kept += 1
            remaining[t.student] -= 1
        else:
            todo.append(t)
    for d in (out_csv.parent if out_csv else None, json_dir):
        if d is not None:
            d.mkdir(parents=True, exist_ok=True)

    def work(task: Task) -> tuple[Task, ExerciseResult]:
        if task.path is None:
            why = task.problem or f"no file {task.ex.name}/{task.ex.student_file}"
            r = session.unchecked(task.ex, why, seed=seed)
            r.status = "error" if task.problem else "missing"
            return task, r
        lim = (limits or {}).get(task.ex.name)
        return task, session.check(task.ex, task.path, seed=seed, limits=lim)

    def record(task: Task, r: ExerciseResult, kept: bool) -> None:
        row = csv_row(task.student, r, checker)
        report.rows[task.student][task.ex.name] = row
        for m in manual_rows(task.student, r, task.ex, checker):
            report.rows[task.student][m["exercise"]] = m
        report.details[task.student][task.ex.name] = r.as_dict()
        report.graded += 1
        remaining[task.student] -= 1
        if out_csv is not None:
            _atomic_write(out_csv, _csv_text(CSV_FIELDS, _ordered(report)))
        if remaining[task.student] == 0 and json_dir is not None:
            _write_json(json_dir, report, task.student)
        if progress is not None:
            progress(task.student, row, kept)

    if progress is not None:
        for s in sorted(report.rows):
            for name, row in report.rows[s].items():
                if ":" not in name:  # the exercises; their written questions come with them
                    progress(s, row, True)
    if json_dir is not None:
        for s, n in remaining.items():
            if n == 0:
                _write_json(json_dir, report, s)
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = [pool.submit(work, t) for t in todo]
        try:
            for fut in as_completed(futures):
                task, r = fut.result()
                record(task, r, False)
        except BaseException:
            for f in futures:
                f.cancel()
            raise
    if out_csv is not None:
        _atomic_write(out_csv, _csv_text(CSV_FIELDS, _ordered(report)))
    if gradebook_csv is not None:
        _atomic_write(gradebook_csv, _csv_text(gradebook_fields(), gradebook_rows(report)))
    return report


def _unchanged(old: dict[str, str], t: Task, seed: int, checker: str) -> bool:
    if old.get("seed") != str(seed) or old.get("checker_sha256") != checker:
        return False
    if t.path is None:
        return old.get("submission_sha256", "") == "" and old.get("status") in ("missing",)
    source, _why = read_submission(t.path)
    return source is not None and old.get("submission_sha256") == sha256(source)


def _old_detail(json_dir: Path | None, t: Task, old: dict[str, str]) -> dict[str, Any]:
    if json_dir is not None:
        try:
            data = json.loads((json_dir / f"{t.student}.json").read_text(encoding="utf-8"))
            for e in data.get("exercises", []):
                if isinstance(e, dict) and e.get("name") == t.ex.name:
                    return e
        except (OSError, ValueError):
            pass
    return {"name": t.ex.name, "status": old["status"], "message": old["message"], "checks": []}


def _write_json(json_dir: Path, report: GradeReport, student: str) -> None:
    _atomic_write(json_dir / f"{student}.json", json.dumps(report.student_json(student), indent=2))

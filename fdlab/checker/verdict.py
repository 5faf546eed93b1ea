"""Verdicts: the result of one check, of one exercise, and their JSON shape.

The JSON follows the exercism test-runner ``results.json`` model: an exercise has a
``status`` (``pass``, ``fail``, ``error`` or ``timeout``), a one-line ``message`` when it
could not be checked, and a list of checks each with ``name``, ``status``, ``message``
and ``points``; fdlab adds ``isolation`` (``namespaces`` or ``process``: how the student's
code was run), the SHA-256 of the checked file and ``manual``: the answers to the
exercise's written questions (status ``manual``: graded by the teacher, never counted in
``score``). A check's message is the exercise author's feedback, never the expected answer.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .manual import ManualAnswer

__all__ = ["STATUSES", "CheckResult", "ExerciseResult", "exercise_status"]

STATUSES = ("pass", "fail", "error", "timeout")


@dataclass(frozen=True)
class CheckResult:
    """One check of one exercise.

    ``status`` is ``pass``, ``fail`` or ``error`` (not run because the student's code could
    not be run); ``points`` is what it earned, ``max_points`` what it is worth.
    """

    name: str
    status: str
    message: str
    points: float
    max_points: float

    def as_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "status": self.status,
            "message": self.message,
            "points": self.points,
            "max_points": self.max_points,
        }


def exercise_status(checks: list[CheckResult], run_status: str = "ok") -> str:
    """``error``/``timeout`` when the run failed, else ``pass`` iff every check passed."""
    if run_status in ("error", "timeout"):
        return run_status
    if checks and all(c.status == "pass" for c in checks):
        return "pass"
    return "fail"


@dataclass
class ExerciseResult:
    """The verdict on one exercise for one file."""

    name: str
    status: str
    checks: list[CheckResult] = field(default_factory=list)
    message: str = ""
    output: str = ""
    file: str = ""
    seed: int | None = None
    wall_s: float = 0.0
    isolation: str = ""
    submission_sha256: str = ""
    manual: list[ManualAnswer] = field(default_factory=list)
    run_id: str = field(default="", repr=False)

    @property
    def score(self) -> float:
        return float(sum(c.points for c in self.checks))

    @property
    def max_score(self) -> float:
        return float(sum(c.max_points for c in self.checks))

    @property
    def n_run(self) -> int:
        return sum(c.status != "error" for c in self.checks)

    def as_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "status": self.status,
            "score": self.score,
            "max_score": self.max_score,
            "message": self.message,
            "checks": [c.as_dict() for c in self.checks],
            "file": self.file,
            "seed": self.seed,
            "isolation": self.isolation,
            "submission_sha256": self.submission_sha256,
            "wall_s": round(self.wall_s, 3),
            "output": self.output,
            "manual": [a.as_dict() for a in self.manual],
        }

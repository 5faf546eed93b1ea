"""Written interpretation questions: answered in the student's file, graded by a teacher.

An exercise may declare questions in its ``exercise.toml``::

    [manual.ANSWER_SEEDING]
    points = 2
    question = "Why one SeedSequence child per unit ...?"

The student answers in the student file with a module-level string literal,
``ANSWER_SEEDING = \"\"\"...\"\"\"``. The checker reads it from the submission's source
with :mod:`ast` (nothing of the student's code runs for it) and never grades it: the
verdict carries the answer with the status ``manual``, the grade CSV has one ``manual``
row per question, the gradebook leaves its column empty for the teacher, and the
teacher's rubric is ``teacher/rubrics.md`` in the repository (never shipped).
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from typing import Any

__all__ = ["PREFIX", "MAX_ANSWER", "ManualQuestion", "ManualAnswer", "read_answers", "answers"]

PREFIX = "ANSWER_"
MAX_ANSWER = 4000
"""Longest answer kept [characters]; a longer one is cut (and says so)."""


@dataclass(frozen=True)
class ManualQuestion:
    """One written question: the variable that holds the answer, its points, its text."""

    name: str
    points: float
    question: str

    def __post_init__(self) -> None:
        if not (self.name.startswith(PREFIX) and self.name[len(PREFIX) :].isidentifier()):
            raise ValueError(f"manual question {self.name!r} must be named {PREFIX}<NAME>")
        if not self.points > 0:
            raise ValueError(f"manual question {self.name}: points must be > 0")
        if not self.question.strip():
            raise ValueError(f"manual question {self.name}: the question text is empty")


@dataclass(frozen=True)
class ManualAnswer:
    """A student's answer to one :class:`ManualQuestion` (``answer`` is ``""`` if none)."""

    name: str
    question: str
    points: float
    answer: str

    @property
    def words(self) -> int:
        """The length of the answer in words."""
        return len(self.answer.split())

    @property
    def answered(self) -> bool:
        """Whether there is an answer at all (its quality is the teacher's to judge)."""
        return self.words > 0

    def one_line(self) -> str:
        """The answer on one line (for a CSV cell), or ``(no answer)``."""
        return " ".join(self.answer.split()) if self.answered else "(no answer)"

    def as_dict(self) -> dict[str, Any]:
        """Plain-data form (the status is always ``manual``: not auto-graded)."""
        return {
            "name": self.name,
            "status": "manual",
            "question": self.question,
            "max_points": self.points,
            "answered": self.answered,
            "words": self.words,
            "answer": self.answer,
        }


def read_answers(source: bytes | str) -> dict[str, str]:
    """Every module-level ``ANSWER_<NAME> = "literal"`` of ``source``; {} if it does not parse.

    Only string literals count (implicit concatenation included); an answer built at run
    time is not read. The last assignment of a name wins, as it would at import.
    """
    try:
        tree = ast.parse(source)
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return {}
    found: dict[str, str] = {}
    for node in tree.body:
        if isinstance(node, ast.Assign):
            targets, value = node.targets, node.value
        elif isinstance(node, ast.AnnAssign) and node.value is not None:
            targets, value = [node.target], node.value
        else:
            continue
        if not (isinstance(value, ast.Constant) and isinstance(value.value, str)):
            continue
        for target in targets:
            if isinstance(target, ast.Name) and target.id.startswith(PREFIX):
                text = value.value.strip()
                if len(text) > MAX_ANSWER:
                    text = text[:MAX_ANSWER] + f" [cut at {MAX_ANSWER} characters]"
                found[target.id] = text
    return found


def answers(
    questions: tuple[ManualQuestion, ...], source: bytes | str | None
) -> list[ManualAnswer]:
    """The answers to ``questions`` found in ``source`` (``None``: no submission)."""
    given = read_answers(source) if source is not None else {}
    return [ManualAnswer(q.name, q.question, q.points, given.get(q.name, "")) for q in questions]

"""Where the reference solutions are: on the teacher's side, never in the package.

``pip install fdlab`` ships no solution. The self-test (``fdlab check --self-test``) and
CI read them from a teacher folder laid out like a submission,
``<folder>/<exercise>/<student file>`` (e.g. ``teacher/solutions/01-rhs-and-powers/drive.py``
in the repository). The folder is, first that applies: ``--solutions DIR``, the
environment variable ``FDLAB_SOLUTIONS``, else ``./teacher/solutions`` when it exists.
``fdlab check EX --solution`` shows a student the reference solution from there, once the
student's own file passes. The rubrics of the written questions are
``teacher/rubrics.md`` beside it (:data:`RUBRICS`).
"""

from __future__ import annotations

import os
from pathlib import Path

from .registry import Exercise

__all__ = ["ENV_VAR", "DEFAULT", "RUBRICS", "resolve_solutions", "solution_file"]

ENV_VAR = "FDLAB_SOLUTIONS"
DEFAULT = Path("teacher") / "solutions"
RUBRICS = Path("teacher") / "rubrics.md"
"""The rubrics of the written questions, relative to the repository root (not shipped)."""


def resolve_solutions(folder: str | os.PathLike[str] | None = None) -> Path:
    """The solutions folder; ValueError (naming the three ways to give it) if there is none."""
    given = folder or os.environ.get(ENV_VAR)
    path = Path(given) if given else Path.cwd() / DEFAULT
    if not path.is_dir():
        where = f"{path}" if given else f"./{DEFAULT} (run from the repository root)"
        raise ValueError(
            f"no solutions folder at {where}: an installed fdlab ships no solutions; they are "
            f"in teacher/solutions of the fdlab repository (or ask your teacher): "
            f"pass --solutions DIR or set {ENV_VAR}"
        )
    return path


def solution_file(folder: Path, ex: Exercise) -> Path:
    """The reference solution of ``ex`` in ``folder``."""
    return folder / ex.name / ex.student_file

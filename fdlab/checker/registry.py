"""The exercise registry: one entry per exercise, in the order of the course.

Each exercise is a folder ``fdlab/exercises_data/<name>/`` shipped inside the package:

``README.md``      statement: learning goal, what to do, what is checked (tolerances)
``hints.md``       levelled hints (``## Level 1``, ``## Level 2``, ...)
``<student_file>`` the pristine student file with ``TODO``s (fails as shipped)
``solution.py``    the reference solution (the self-test checks that it passes)
``check.py``       ``probe`` and ``evaluate`` (see :mod:`fdlab.checker.api`)

The student works on a copy: ``<root>/<name>/<student_file>`` (see
:mod:`fdlab.checker.workspace`). Adding an exercise = one folder + one entry below.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

__all__ = ["Exercise", "EXERCISES", "DATA_DIR", "get", "names"]

DATA_DIR = Path(__file__).resolve().parent.parent / "exercises_data"


@dataclass(frozen=True)
class Exercise:
    """One registered exercise.

    Parameters
    ----------
    name : str
        Folder name, also the CLI name (``fdlab check NAME``).
    student_file : str
        The file the student edits.
    notebook : str
        The notebook of the series it belongs to.
    title : str
        One line for ``--list``.
    timeout_s : float
        Default wall-clock limit for checking it [s].
    """

    name: str
    student_file: str
    notebook: str
    title: str
    timeout_s: float = 20.0

    @property
    def data_dir(self) -> Path:
        return DATA_DIR / self.name

    @property
    def pristine(self) -> Path:
        """The shipped student file (with TODOs)."""
        return self.data_dir / self.student_file

    @property
    def solution(self) -> Path:
        return self.data_dir / "solution.py"

    @property
    def check_file(self) -> Path:
        return self.data_dir / "check.py"


EXERCISES: tuple[Exercise, ...] = (
    Exercise(
        "01-rhs-and-powers",
        "drive.py",
        "01-model-and-sharp-stage",
        "right-hand side (eqs. 4, 5, 14) and the Table 2 powers",
    ),
    Exercise(
        "02-steady-state-and-life",
        "life.py",
        "02-life-and-duty-cycle",
        "quasi-steady speeds and the quasi-steady life",
    ),
    Exercise(
        "03-monte-carlo-reliability",
        "reliability.py",
        "03-monte-carlo",
        "sample (m, b), failure times, empirical reliability",
    ),
    Exercise(
        "04-poles-along-wear",
        "poles.py",
        "04-linear-analysis",
        "operating point, Jacobian and poles along the wear path",
    ),
    Exercise(
        "05-ekf-jacobian",
        "ekf.py",
        "05-estimation",
        "Euler transition, its Jacobian and one EKF predict/update",
    ),
    Exercise(
        "06-rul-alpha-lambda", "rul.py", "06-prognosis", "RUL point estimate and the α-λ metric"
    ),
    Exercise(
        "07-pi-design",
        "pi_design.py",
        "07-reliability-adaptive-control",
        "a PI speed controller meeting margin, overshoot and settling specs",
    ),
    Exercise(
        "07-derating-for-life",
        "derating.py",
        "07-reliability-adaptive-control",
        "a derated current meeting a life target",
    ),
)


def names() -> list[str]:
    return [ex.name for ex in EXERCISES]


def get(name: str) -> Exercise:
    """The exercise called ``name`` (a unique prefix such as ``03`` also works)."""
    for ex in EXERCISES:
        if ex.name == name:
            return ex
    matches = [ex for ex in EXERCISES if ex.name.startswith(name)]
    if len(matches) == 1:
        return matches[0]
    hint = f"{len(matches)} exercises start with {name!r}" if matches else "no such exercise"
    raise ValueError(f"exercise {name!r}: {hint}; choose one of: {', '.join(names())}")

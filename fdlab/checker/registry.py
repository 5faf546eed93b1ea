"""The exercise registry: the exercises in course order, each described by its own folder.

An exercise is a folder ``fdlab/exercises_data/<name>/`` shipped inside the package:

``exercise.toml``  what the checker needs: the student file, notebook, title, time limit,
                   and every fdlab dotted path the exercise names (``allow``,
                   ``[references]``, ``[tools]``; see :class:`Exercise`)
``README.md``      statement: learning goal, what to do, what is checked (tolerances)
``hints.md``       levelled hints (``## Level 1``, ``## Level 2``, ...)
``<student_file>`` the pristine student file with ``TODO``s (fails as shipped)
``check.py``       ``probe(rng, ref)`` and ``evaluate(calls, results, ref)``
                   (see :mod:`fdlab.checker.api`)

Written questions (``[manual.ANSWER_<NAME>]`` in ``exercise.toml``) are answered in the
student file and graded by the teacher (:mod:`fdlab.checker.manual`).

Reference solutions are not shipped: they live on the teacher's side
(:mod:`fdlab.checker.teacher`). Adding an exercise = one folder + one line in
:data:`ORDER`.
"""

from __future__ import annotations

import importlib
import tomllib
import types
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .manual import ManualQuestion

__all__ = ["Exercise", "EXERCISES", "ORDER", "DATA_DIR", "get", "names", "load_exercise"]

DATA_DIR = Path(__file__).resolve().parent.parent / "exercises_data"

ORDER: tuple[str, ...] = (
    "01-warmup-slip-and-efficiency",
    "01-rhs-and-powers",
    "02-steady-state-and-life",
    "03-monte-carlo-reliability",
    "04-poles-along-wear",
    "04-gain-scheduling",
    "05-scalar-kalman-step",
    "05-ekf-jacobian",
    "05-judge-a-ukf",
    "06-rul-alpha-lambda",
    "06-rul-interval-coverage",
    "07-pi-design",
    "07-anti-windup",
    "07-soft-start-bound",
    "07-derating-for-life",
    "08-capstone-logged-unit",
)
"""The exercises in course order: one line per exercise folder."""


@dataclass(frozen=True)
class Exercise:
    """One registered exercise, as declared by its ``exercise.toml``.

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
    allow : tuple of str
        The fdlab modules the student's file may import. The sandbox holds a copy of these
        and of the fdlab modules they import, and nothing else of fdlab.
    references : tuple of (str, str)
        ``(name, dotted path)`` of what ``check.py`` compares the student's values with;
        no allowed module may lead to them.
    tools : tuple of (str, str)
        ``(name, dotted path)`` of what ``check.py`` builds inputs or judges a
        specification with; these may be reachable from ``allow``.
    data_dir : Path
        The exercise's folder.
    manual : tuple of ManualQuestion
        Written questions answered in the student file, graded by the teacher (not
        counted in the automatic score).
    """

    name: str
    student_file: str
    notebook: str
    title: str
    timeout_s: float
    allow: tuple[str, ...]
    references: tuple[tuple[str, str], ...]
    tools: tuple[tuple[str, str], ...]
    data_dir: Path
    manual: tuple[ManualQuestion, ...] = ()

    @property
    def pristine(self) -> Path:
        """The shipped student file (with TODOs)."""
        return self.data_dir / self.student_file

    @property
    def check_file(self) -> Path:
        return self.data_dir / "check.py"

    @property
    def dotted_paths(self) -> tuple[str, ...]:
        """Every fdlab dotted path the exercise names (allow-list, references, tools)."""
        return self.allow + tuple(p for _n, p in self.references + self.tools)

    def resolve(self) -> types.SimpleNamespace:
        """The ``ref`` namespace of ``check.py``: every reference and tool, imported."""
        return types.SimpleNamespace(
            **{name: resolve_dotted(path) for name, path in self.references + self.tools}
        )


def resolve_dotted(path: str) -> Any:
    """The object at ``path`` (``package.module.attr...``); ValueError if there is none."""
    parts = path.split(".")
    for k in range(len(parts), 0, -1):
        try:
            obj: Any = importlib.import_module(".".join(parts[:k]))
        except ImportError:
            continue
        for attr in parts[k:]:
            if not hasattr(obj, attr):
                raise ValueError(f"{path}: {'.'.join(parts[:k])} has no attribute {attr!r}")
            obj = getattr(obj, attr)
        return obj
    raise ValueError(f"{path}: no such module")


def _strings(value: Any, field: str, where: Path) -> tuple[str, ...]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise ValueError(f"{where}: {field} must be a list of strings")
    return tuple(value)


def _table(value: Any, field: str, where: Path) -> tuple[tuple[str, str], ...]:
    if not isinstance(value, dict) or not all(isinstance(v, str) for v in value.values()):
        raise ValueError(f"{where}: [{field}] must map names to dotted paths")
    return tuple(value.items())


def _manual(value: Any, where: Path) -> tuple[ManualQuestion, ...]:
    if not isinstance(value, dict):
        raise ValueError(f"{where}: [manual] must hold [manual.ANSWER_<NAME>] tables")
    out = []
    for name, spec in value.items():
        if not isinstance(spec, dict) or set(spec) != {"points", "question"}:
            raise ValueError(f"{where}: [manual.{name}] needs exactly points and question")
        try:
            out.append(ManualQuestion(name, float(spec["points"]), str(spec["question"])))
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{where}: {exc}") from None
    return tuple(out)


def load_exercise(folder: Path) -> Exercise:
    """Read ``folder/exercise.toml`` into an :class:`Exercise`; ValueError if malformed."""
    where = folder / "exercise.toml"
    try:
        data = tomllib.loads(where.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ValueError(f"{where}: {exc}") from None
    try:
        ex = Exercise(
            name=folder.name,
            student_file=str(data["student_file"]),
            notebook=str(data["notebook"]),
            title=str(data["title"]),
            timeout_s=float(data.get("timeout_s", 20.0)),
            allow=_strings(data.get("allow", ["fdlab.params", "fdlab.inputs"]), "allow", where),
            references=_table(data.get("references", {}), "references", where),
            tools=_table(data.get("tools", {}), "tools", where),
            data_dir=folder,
            manual=_manual(data.get("manual", {}), where),
        )
    except KeyError as exc:
        raise ValueError(f"{where}: missing key {exc.args[0]!r}") from None
    for path in ex.dotted_paths:
        if not path.startswith("fdlab."):
            raise ValueError(f"{where}: {path!r} is not an fdlab dotted path")
    return ex


EXERCISES: tuple[Exercise, ...] = tuple(load_exercise(DATA_DIR / name) for name in ORDER)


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

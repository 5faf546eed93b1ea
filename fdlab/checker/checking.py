"""Check one file against one exercise; the self-test of every exercise.

The flow for one exercise: load its ``check.py`` from the package (compiled from its
source bytes, never from a cached ``.pyc``), draw the inputs in the parent, run the
student's file in a limited subprocess (:mod:`fdlab.checker.runner`) that returns only
its computed values, undo any change it made to the checker's files
(:mod:`fdlab.checker.integrity`), then compare in the parent. Any failure of the checker
itself becomes an ``error`` verdict for that exercise: nothing raises out of here.
"""

from __future__ import annotations

import os
import secrets
import shutil
import tempfile
import threading
import time
import types
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from . import api
from .integrity import Guard
from .registry import EXERCISES, Exercise
from .runner import Limits, run_student
from .verdict import CheckResult, ExerciseResult, exercise_status

__all__ = ["load_check", "check_exercise", "SelfTestRow", "self_test", "new_seed"]

_CACHE: dict[str, types.ModuleType] = {}
_CACHE_LOCK = threading.Lock()
_GUARD: list[Guard] = []


def new_seed() -> int:
    """A fresh random seed for the checks' inputs (reported so a run can be repeated)."""
    return secrets.randbelow(2**31)


def _guard() -> Guard:
    with _CACHE_LOCK:
        if not _GUARD:
            _GUARD.append(Guard())
        return _GUARD[0]


def load_check(ex: Exercise) -> types.ModuleType:
    """The exercise's ``check.py`` as a module (cached per process).

    Its folder's ``solution.py`` is available to it as the global ``solution`` module.
    """
    with _CACHE_LOCK:
        if ex.name in _CACHE:
            return _CACHE[ex.name]
        solution = _module_from_file(f"fdlab_exercise_solution_{len(_CACHE)}", ex.solution)
        mod = _module_from_file(
            f"fdlab_exercise_check_{len(_CACHE)}", ex.check_file, {"solution": solution}
        )
        _CACHE[ex.name] = mod
        return mod


def _module_from_file(name: str, path: Path, extra: dict | None = None) -> types.ModuleType:
    mod = types.ModuleType(name)
    mod.__file__ = str(path)
    mod.__dict__.update(extra or {})
    code = compile(path.read_bytes(), str(path), "exec")
    exec(code, mod.__dict__)  # noqa: S102 - the package's own reference code
    return mod


def check_exercise(
    ex: Exercise,
    student_path: str | os.PathLike[str],
    *,
    seed: int | None = None,
    limits: Limits | None = None,
) -> ExerciseResult:
    """Check ``student_path`` against exercise ``ex``; never raises.

    Parameters
    ----------
    ex : Exercise
    student_path : path
        The student's file.
    seed : int, optional
        Seed of the random inputs (default: a fresh one, reported in the result).
    limits : Limits, optional
        Default: ``Limits(timeout_s=ex.timeout_s)``.
    """
    start = time.perf_counter()
    seed = new_seed() if seed is None else int(seed)
    limits = limits or Limits(timeout_s=ex.timeout_s)
    result = ExerciseResult(ex.name, "error", file=str(student_path), seed=seed)
    try:
        mod = load_check(ex)
        guard = _guard()
        calls = mod.probe(__import__("numpy").random.default_rng(seed))
        if not Path(student_path).is_file():
            result.message = f"no file at {student_path}"
            result.checks = mod.evaluate(calls, api.Results(None, result.message))
            return result
        token = guard.begin()
        try:
            outcome = run_student(
                student_path,
                [c.wire() for c in calls],
                forbidden=tuple(getattr(mod, "FORBIDDEN", ())),
                limits=limits,
            )
        finally:
            tampered = guard.end(token)
        result.output = outcome.output
        if tampered:
            result.message = (
                f"the code modified the checker's or fdlab's files ({guard.short(tampered)}); "
                "checker files were restored"
            )
            result.checks = mod.evaluate(calls, api.Results(None, result.message))
            return result
        fatal = "" if outcome.status == "ok" else outcome.reason
        result.checks = mod.evaluate(calls, api.Results(outcome.results, fatal))
        result.status = exercise_status(result.checks, outcome.status)
        result.message = fatal
        if not result.checks:
            result.status, result.message = "error", "checker error: the exercise has no checks"
    except Exception as exc:  # noqa: BLE001 - the checker never crashes on one exercise
        result.status = "error"
        result.message = f"checker error (please report): {type(exc).__name__}: {exc}"[:300]
        result.checks = [c for c in result.checks if isinstance(c, CheckResult)]
    finally:
        result.wall_s = time.perf_counter() - start
    return result


@dataclass(frozen=True)
class SelfTestRow:
    """Self-test of one exercise: the pristine file must fail, the solution must pass."""

    name: str
    pristine: ExerciseResult
    solution: ExerciseResult

    @property
    def ok(self) -> bool:
        return self.pristine.status == "fail" and self.solution.status == "pass"


def self_test(
    exercises: tuple[Exercise, ...] = EXERCISES,
    *,
    seed: int | None = None,
    limits: Limits | None = None,
    jobs: int | None = None,
) -> list[SelfTestRow]:
    """Check every pristine student file (must ``fail``) and reference solution (``pass``).

    Both are copied under the student file's name into a temporary folder first, so
    the check sees exactly what a student would hand in. ``jobs`` checks run at once
    (default: the number of CPUs); rows come back in registry order.
    """
    for ex in exercises:  # load every check before running any student code
        load_check(ex)
    with tempfile.TemporaryDirectory(prefix="fdlab-selftest-") as tmp:
        tasks = []
        for ex in exercises:
            for kind, src in (("pristine", ex.pristine), ("solution", ex.solution)):
                d = Path(tmp, kind, ex.name)
                d.mkdir(parents=True)
                shutil.copyfile(src, d / ex.student_file)
                tasks.append((ex, d / ex.student_file))
        workers = max(1, jobs or os.cpu_count() or 1)
        with ThreadPoolExecutor(max_workers=workers) as pool:
            verdicts = list(
                pool.map(lambda t: check_exercise(t[0], t[1], seed=seed, limits=limits), tasks)
            )
    return [
        SelfTestRow(ex.name, verdicts[2 * k], verdicts[2 * k + 1]) for k, ex in enumerate(exercises)
    ]

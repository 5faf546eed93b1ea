"""Check one submission against one exercise; the self-test of every exercise.

The flow for one exercise (:meth:`Session.check`): the exercise's ``check.py`` and its
declared references are loaded in the checker's process; the inputs are drawn there
(``probe``); the submission's bytes run in the sandbox (:mod:`fdlab.checker.runner`),
which returns only the values the student's functions computed; the integrity guard
verifies every trusted file (:mod:`fdlab.checker.integrity`); the values are compared in
the checker (``evaluate``). Any failure of the checker itself becomes an ``error``
verdict for that exercise: nothing raises out of here.

:func:`check_in_process` judges functions given by the caller (a notebook checkpoint)
with the same ``probe``/``evaluate`` and the same value conversion as the sandbox.
"""

from __future__ import annotations

import functools
import os
import secrets
import shutil
import tempfile
import time
import types
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import api, closure, harness, manual
from .integrity import Guard
from .isolation import Isolation, detect
from .registry import EXERCISES, Exercise
from .runner import Limits, run_student
from .submission import read_submission, sha256
from .teacher import solution_file
from .verdict import CheckResult, ExerciseResult, exercise_status

__all__ = [
    "load_check",
    "allowed_modules",
    "Session",
    "check_exercise",
    "check_in_process",
    "SelfTestRow",
    "self_test",
    "new_seed",
]


def new_seed() -> int:
    """A fresh random seed for the checks' inputs (reported so a run can be repeated)."""
    return secrets.randbelow(2**31)


@functools.cache
def load_check(ex: Exercise) -> tuple[types.ModuleType, types.SimpleNamespace]:
    """The exercise's ``check.py`` as a module (compiled from its bytes) and its ``ref``."""
    ref = ex.resolve()
    mod = types.ModuleType(f"fdlab_exercise_check_{ex.name.replace('-', '_')}")
    mod.__file__ = str(ex.check_file)
    code = compile(ex.check_file.read_bytes(), str(ex.check_file), "exec")
    exec(code, mod.__dict__)  # noqa: S102 - the package's own checks
    return mod, ref


@functools.cache
def allowed_modules(ex: Exercise) -> frozenset[str]:
    """The fdlab modules of the exercise's sandbox (its ``allow`` and their imports)."""
    return closure.closure(ex.allow)


def _reason_of_change(guard: Guard, changed: list[str]) -> str:
    lost = [p for p in changed if not guard.can_restore(p)]
    if lost:
        return (
            f"the checked code changed files the checker trusts ({guard.short(changed)}); "
            f"they could not be restored: reinstall {guard.short(lost)}"
        )
    return (
        f"the checked code changed files the checker trusts ({guard.short(changed)}); "
        "they were restored"
    )


class Session:
    """What a series of checks shares: the isolation, the loaded checks, the integrity snapshot.

    Parameters
    ----------
    exercises : tuple of Exercise
        The exercises that will be checked (loaded before any student code runs).
    iso : Isolation, optional
        Default: :func:`fdlab.checker.isolation.detect`.
    hash_libraries : bool
        A batch: hash the libraries' files before the first run (and, in process mode,
        keep their bytes to undo a change); else their inodes are compared only.
    """

    def __init__(
        self,
        exercises: tuple[Exercise, ...] = EXERCISES,
        *,
        iso: Isolation | None = None,
        hash_libraries: bool = True,
    ) -> None:
        for ex in exercises:
            load_check(ex)
            allowed_modules(ex)
        self.iso = iso or detect()
        self.guard = Guard(
            hash_libraries=hash_libraries,
            keep_library_bytes=hash_libraries and self.iso.mode == "process",
        )
        self._source = self.guard.source()
        self._probes: dict[tuple[str, int], list[api.Call]] = {}

    def probe(self, ex: Exercise, seed: int) -> list[api.Call]:
        """The calls of ``ex``'s check for ``seed``, computed once per session.

        A probe is a pure function of the seed (it may simulate the unit a specification
        is judged on), so a class graded with one seed shares it; the calls are frozen.
        """
        key = (ex.name, seed)
        if key not in self._probes:
            mod, ref = load_check(ex)
            self._probes[key] = mod.probe(np.random.default_rng(seed), ref)
        return self._probes[key]

    def unchecked(self, ex: Exercise, reason: str, *, seed: int) -> ExerciseResult:
        """The verdict when nothing could be run: every check ``error``, ``reason`` given."""
        mod, ref = load_check(ex)
        calls = self.probe(ex, seed)
        checks = mod.evaluate(calls, api.Results(None, reason), ref)
        result = ExerciseResult(
            ex.name, "error", checks, reason, seed=seed, isolation=self.iso.mode
        )
        result.manual = manual.answers(ex.manual, None)
        return result

    def check(
        self,
        ex: Exercise,
        path: str | os.PathLike[str],
        *,
        seed: int | None = None,
        limits: Limits | None = None,
    ) -> ExerciseResult:
        """Check the submission at ``path`` against ``ex``; never raises."""
        start = time.perf_counter()
        seed = new_seed() if seed is None else int(seed)
        limits = limits or Limits(timeout_s=ex.timeout_s)
        result = ExerciseResult(
            ex.name, "error", file=str(path), seed=seed, isolation=self.iso.mode
        )
        result.manual = manual.answers(ex.manual, None)
        try:
            mod, ref = load_check(ex)
            calls = self.probe(ex, seed)
            source, why = read_submission(Path(path))
            if source is None:
                result.message = why
                result.checks = mod.evaluate(calls, api.Results(None, why), ref)
                return result
            result.submission_sha256 = sha256(source)
            result.manual = manual.answers(ex.manual, source)
            token = self.guard.begin()
            try:
                outcome = run_student(
                    source,
                    ex.student_file,
                    [c.wire() for c in calls],
                    modules=allowed_modules(ex),
                    limits=limits,
                    iso=self.iso,
                    fdlab_source=self._source,
                )
            finally:
                changed = self.guard.end(token)
            result.output, result.run_id = outcome.output, outcome.run_id
            if changed:
                result.message = _reason_of_change(self.guard, changed)
                result.checks = mod.evaluate(calls, api.Results(None, result.message), ref)
                return result
            fatal = "" if outcome.status == "ok" else outcome.reason
            result.checks = mod.evaluate(calls, api.Results(outcome.results, fatal), ref)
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


def check_exercise(
    ex: Exercise,
    path: str | os.PathLike[str],
    *,
    seed: int | None = None,
    limits: Limits | None = None,
    session: Session | None = None,
) -> ExerciseResult:
    """Check one file against one exercise (a new :class:`Session` unless one is given)."""
    session = session or Session((ex,), hash_libraries=False)
    return session.check(ex, path, seed=seed, limits=limits)


def check_in_process(
    ex: Exercise, functions: Mapping[str, Any], *, seed: int | None = None
) -> ExerciseResult:
    """Judge ``functions`` (name → callable) exactly as the sandbox's values would be.

    No isolation (``isolation`` is ``"none"``): the caller's own functions run in the
    caller's process, for a notebook checkpoint. String values named ``ANSWER_<NAME>``
    in ``functions`` are the answers to the written questions. The inputs, the conversion
    of the values (:func:`fdlab.checker.harness.to_plain`) and the checks are those of
    ``fdlab check``.
    """
    start = time.perf_counter()
    seed = new_seed() if seed is None else int(seed)
    result = ExerciseResult(ex.name, "error", file="<in process>", seed=seed, isolation="none")
    mod, ref = load_check(ex)
    calls = mod.probe(np.random.default_rng(seed), ref)
    entries, fatal = harness.run_calls(dict(functions), [c.wire() for c in calls])
    result.checks = mod.evaluate(calls, api.Results(entries, fatal), ref)
    result.status = exercise_status(result.checks, "error" if fatal else "ok")
    result.message = fatal
    result.manual = [
        manual.ManualAnswer(q.name, q.question, q.points, str(functions.get(q.name, "")).strip())
        for q in ex.manual
    ]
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
    solutions: Path,
    seed: int | None = None,
    limits: Limits | None = None,
    jobs: int | None = None,
    session: Session | None = None,
) -> list[SelfTestRow]:
    """Check every pristine student file (must ``fail``) and reference solution (``pass``).

    Both are copied under the student file's name into a temporary folder first, so the
    check sees exactly what a student would hand in. ``solutions`` is the teacher's
    folder (:mod:`fdlab.checker.teacher`); ``jobs`` checks run at once (default: the
    number of CPUs); rows come back in registry order.
    """
    session = session or Session(exercises)
    with tempfile.TemporaryDirectory(prefix="fdlab-selftest-") as tmp:
        tasks = []
        for ex in exercises:
            for kind, src in (
                ("pristine", ex.pristine),
                ("solution", solution_file(solutions, ex)),
            ):
                d = Path(tmp, kind, ex.name)
                d.mkdir(parents=True)
                if src.is_file():
                    shutil.copyfile(src, d / ex.student_file)
                tasks.append((ex, d / ex.student_file))
        workers = max(1, jobs or os.cpu_count() or 1)
        with ThreadPoolExecutor(max_workers=workers) as pool:
            verdicts = list(
                pool.map(lambda t: session.check(t[0], t[1], seed=seed, limits=limits), tasks)
            )
    return [
        SelfTestRow(ex.name, verdicts[2 * k], verdicts[2 * k + 1]) for k, ex in enumerate(exercises)
    ]

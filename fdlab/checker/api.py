"""What an exercise's ``check.py`` uses: calls to make, results to read, checks to build.

A ``check.py`` defines

``probe(rng, ref) -> list[Call]``
    the calls to make in the student's process, with inputs drawn from ``rng``;
``evaluate(calls, results, ref) -> list[CheckResult]``
    the checks, built with :func:`check`, comparing ``results`` (the student's values)
    with references computed here, in the checker's process.

``ref`` holds the references and tools the exercise declares in its ``exercise.toml``
(``ref.rhs``, ``ref.PAPER``, ...): a ``check.py`` imports no other part of fdlab than
``fdlab.checker``, so every fdlab name an exercise depends on is declared in one place.

A check function returns ``True`` (pass), ``False`` or a string (fail, the string is a
detail appended to the author's message) or raises :class:`Mismatch`. It must never put
the expected value into a message.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import protocol
from .verdict import CheckResult

__all__ = [
    "Call",
    "Results",
    "StudentCallFailed",
    "Mismatch",
    "check",
    "close",
    "as_array",
    "params_token",
    "rng_token",
]

params_token = protocol.params_token
rng_token = protocol.rng_token


@dataclass(frozen=True)
class Call:
    """One call of a student's function: ``func(*args, **kwargs)``; ``key`` names it.

    ``args``/``kwargs`` may hold numpy arrays and :func:`params_token`/:func:`rng_token`
    tags; ``meta`` stays in the parent (e.g. the plain inputs for the reference).
    """

    key: str
    func: str
    args: Sequence[Any] = ()
    kwargs: dict[str, Any] = field(default_factory=dict)
    meta: Any = None

    def wire(self) -> dict[str, Any]:
        return {
            "key": self.key,
            "func": self.func,
            "args": protocol.encode_inputs(list(self.args)),
            "kwargs": protocol.encode_inputs(dict(self.kwargs)),
        }


class StudentCallFailed(Exception):
    """The student's function raised, was missing, or returned something uncheckable."""


class Mismatch(Exception):
    """A check failed; the message is a detail for the student (no expected value)."""


class Results:
    """The student's values by call key; ``fatal`` is set when nothing could run."""

    def __init__(self, entries: list[dict[str, Any]] | None, fatal: str = "") -> None:
        self.fatal = fatal
        self._by_key = {e.get("key"): e for e in entries or [] if isinstance(e, dict)}

    def value(self, key: str) -> Any:
        """The decoded value returned by call ``key``; raises :class:`StudentCallFailed`."""
        if self.fatal:
            raise StudentCallFailed(self.fatal)
        entry = self._by_key.get(key)
        if entry is None:
            raise StudentCallFailed(f"no result for {key}")
        if not entry.get("ok"):
            raise StudentCallFailed(str(entry.get("error", "failed")))
        return protocol.decode_value(entry.get("value"))


def as_array(value: Any, shape: tuple[int, ...] | None = None, what: str = "the result") -> Any:
    """``value`` as a float (or complex) array, checking its shape; raises Mismatch."""
    try:
        arr = np.asarray(value)
        if arr.dtype.kind not in "biufc":
            raise ValueError
        arr = arr.astype(complex if arr.dtype.kind == "c" else float)
    except (ValueError, TypeError):
        raise Mismatch(f"{what} is not numeric (got {type(value).__name__})") from None
    if shape is not None and arr.shape != tuple(shape):
        raise Mismatch(f"{what} has shape {arr.shape}, expected shape {tuple(shape)}")
    return arr


def close(got: Any, want: Any, *, rtol: float, atol: float = 0.0, what: str = "the result") -> None:
    """Raise :class:`Mismatch` unless ``|got − want| ≤ atol + rtol·|want|`` elementwise.

    The detail names how many elements are off and the worst relative error, never the
    expected values.
    """
    w = np.asarray(want)
    g = as_array(got, w.shape, what)
    if not np.all(np.isfinite(g)):
        raise Mismatch(f"{what} contains NaN or infinity")
    err = np.abs(g - w)
    bad = err > atol + rtol * np.abs(w)
    if np.any(bad):
        scale = np.maximum(np.abs(w), atol if atol > 0 else 1e-300)
        worst = float(np.max(err[bad] / scale[bad]))
        shown = f"{worst:.2g}" if worst < 1e3 else "> 1000"
        raise Mismatch(
            f"{what}: {int(bad.sum())} of {bad.size} values off "
            f"(worst relative error {shown}, tolerance rtol={rtol:g}, atol={atol:g})"
        )


def check(
    name: str,
    points: float,
    results: Results,
    test: Callable[[], bool | str | None],
    message: str,
) -> CheckResult:
    """Run one check and turn the outcome into a :class:`CheckResult`.

    Parameters
    ----------
    name : str
        What is checked, as the student will read it.
    points : float
        What the check is worth.
    results : Results
        The student's values (a fatal run marks the check ``error``, not run).
    test : callable
        Returns True (pass), False/str (fail, str is a detail) or raises Mismatch or
        StudentCallFailed. Anything else it raises is a wrong-type answer: fail.
    message : str
        The author's feedback shown on failure (a hint, not the answer).
    """
    if results.fatal:
        return CheckResult(name, "error", f"not run: {results.fatal}", 0.0, points)
    try:
        outcome = test()
    except StudentCallFailed as exc:
        return CheckResult(name, "fail", f"{message} [{exc}]", 0.0, points)
    except Mismatch as exc:
        return CheckResult(name, "fail", f"{message} [{exc}]", 0.0, points)
    except Exception as exc:  # noqa: BLE001 - a malformed answer must not crash the checker
        detail = f"the returned value could not be checked: {type(exc).__name__}: {exc}"
        return CheckResult(name, "fail", f"{message} [{detail[:200]}]", 0.0, points)
    if outcome is True or outcome is None:
        return CheckResult(name, "pass", "ok", float(points), points)
    detail = f" [{outcome}]" if isinstance(outcome, str) else ""
    return CheckResult(name, "fail", message + detail, 0.0, points)

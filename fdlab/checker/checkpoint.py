"""Checkpoints: a value the student computes in a notebook, judged where the student reads.

A notebook asks for a number ("the life under a 10 A step, in hours"); the student computes
it and calls ``fd.checkpoint("02-life-at-10A", value)``. The verdict is the checker's own
tolerance rule (:func:`fdlab.checker.api.close`: ``|got − want| ≤ atol + rtol·|want|``), and
it never reveals the expected value, not even the size of the miss.

Each notebook's checkpoints are declared in ``fdlab/checker/checkpoints/nbNN.py`` as a
list ``CHECKPOINTS`` of :class:`Checkpoint`: a name ``"NN-slug"``, the question, the unit,
a zero-argument reference function (computed on demand in this process) and the tolerance.
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import api

__all__ = ["Checkpoint", "CheckpointResult", "checkpoints", "checkpoint"]

_PACKAGE = "fdlab.checker.checkpoints"


@dataclass(frozen=True)
class Checkpoint:
    """One value a notebook asks for.

    Parameters
    ----------
    name : str
        ``"NN-slug"``: the notebook's number, then a short slug (unique across the course).
    question : str
        What to compute, as the notebook asks it.
    unit : str
        The unit the value is expected in (``"h"``, ``"N·s/m"``, ``"–"``).
    reference : callable
        ``reference() -> float | array``: the expected value, computed when judged.
    rtol, atol : float
        Tolerance of :func:`fdlab.checker.api.close`: ``|got − want| ≤ atol + rtol·|want|``.
    hint : str
        Shown on a miss: where to look, never the answer.
    """

    name: str
    question: str
    unit: str
    reference: Callable[[], Any]
    rtol: float = 1e-3
    atol: float = 0.0
    hint: str = ""

    def __post_init__(self) -> None:
        number, _, slug = self.name.partition("-")
        if not (len(number) == 2 and number.isdigit() and slug):
            raise ValueError(f"Checkpoint.name must look like 'NN-slug', got {self.name!r}")
        if not (self.rtol >= 0.0 and self.atol >= 0.0) or self.rtol == self.atol == 0.0:
            raise ValueError(f"{self.name}: rtol, atol must be >= 0 and not both 0")


@dataclass(frozen=True)
class CheckpointResult:
    """The verdict on one checkpoint: ``status`` is ``"pass"`` or ``"fail"``."""

    name: str
    status: str
    message: str

    @property
    def passed(self) -> bool:
        """Whether the value was right."""
        return self.status == "pass"

    def to_dict(self) -> dict[str, str]:
        """Plain-data form (name, status, message)."""
        return {"name": self.name, "status": self.status, "message": self.message}

    def __str__(self) -> str:
        mark = "✓" if self.passed else "✗"
        return f"{mark} checkpoint {self.name}: {self.message}"

    def _repr_markdown_(self) -> str:
        return f"**{self}**" if self.passed else str(self)


def checkpoints() -> dict[str, Checkpoint]:
    """Every checkpoint of the course, by name.

    Returns
    -------
    dict of str to Checkpoint
        In course order (the declaring modules ``nbNN`` sorted by name).
    """
    package = importlib.import_module(_PACKAGE)
    found: dict[str, Checkpoint] = {}
    for info in sorted(pkgutil.iter_modules(package.__path__), key=lambda m: m.name):
        module = importlib.import_module(f"{_PACKAGE}.{info.name}")
        for cp in getattr(module, "CHECKPOINTS", ()):
            if cp.name in found:
                raise ValueError(f"checkpoint {cp.name!r} is declared twice")
            found[cp.name] = cp
    return found


def checkpoint(name: str, value: Any) -> CheckpointResult:
    """Judge ``value`` for the checkpoint ``name``, as ``fdlab check`` would, revealing nothing.

    Parameters
    ----------
    name : str
        The checkpoint, e.g. ``"02-life-at-10A"`` (a unique prefix is enough).
    value : float or array_like
        The student's value, in the checkpoint's unit.

    Returns
    -------
    CheckpointResult
        ``pass``, or ``fail`` with the size of the miss and the hint; its text never
        contains the expected value.
    """
    table = checkpoints()
    matches = [n for n in table if n == name] or [n for n in table if n.startswith(name)]
    if len(matches) != 1:
        known = ", ".join(table) or "none"
        raise ValueError(f"checkpoint must be one of {known}; got {name!r}")
    cp = table[matches[0]]
    want = np.asarray(cp.reference())
    hint = f" Hint: {cp.hint}" if cp.hint else ""
    try:
        got = api.as_array(value, want.shape, what=f"the value [{cp.unit}]")
    except api.Mismatch as miss:
        return CheckpointResult(cp.name, "fail", f"not yet: {miss}.{hint}")
    # the rule of api.close; unlike fdlab check's detail, no size of the miss is shown,
    # since a fixed expected value would otherwise be recoverable from the message
    ok = np.all(np.isfinite(got)) and np.all(np.abs(got - want) <= cp.atol + cp.rtol * np.abs(want))
    if not ok:
        tol = f"rtol={cp.rtol:g}" + (f", atol={cp.atol:g}" if cp.atol else "")
        return CheckpointResult(
            cp.name, "fail", f"not yet: outside the tolerance ({tol}) of {cp.question}.{hint}"
        )
    return CheckpointResult(cp.name, "pass", f"right: {cp.question}")

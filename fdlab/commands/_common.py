"""Helpers shared by the sub-commands: JSON output, ``--set`` parsing, number parsing."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from .._errors import InputError

__all__ = [
    "to_jsonable",
    "emit_json",
    "parse_set",
    "finite_float",
    "positive_float",
    "bounded_int",
    "add_seed_and_timeout",
]


def to_jsonable(obj: Any) -> Any:
    """Convert numpy scalars/arrays, tuples and non-finite floats (→ null) for JSON."""
    if hasattr(obj, "tolist") and not isinstance(obj, (str, bytes)):
        obj = obj.tolist()
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def emit_json(obj: Any) -> None:
    """Print one JSON object on stdout."""
    json.dump(to_jsonable(obj), sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")


def finite_float(text: str, name: str) -> float:
    """Parse a finite float or raise InputError naming ``name``."""
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{name} must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise InputError(f"{name} must be finite, got {text!r}")
    return value


def positive_float(text: str, name: str, unit: str = "") -> float:
    """Parse a finite float > 0 or raise InputError naming ``name`` (and its ``unit``)."""
    value = finite_float(text, name)
    if value <= 0:
        raise InputError(f"{name} must be > 0{' ' + unit if unit else ''}, got {text!r}")
    return value


def bounded_int(text: str, name: str, lo: int, hi: int | None = None) -> int:
    """Parse an integer in ``[lo, hi]`` (``hi=None``: no upper bound) or raise InputError."""
    allowed = f"[{lo}, {hi}]" if hi is not None else f">= {lo}"
    try:
        value = int(text)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be an integer {allowed}, got {text!r}") from None
    if value < lo or (hi is not None and value > hi):
        raise InputError(f"{name} must be an integer {allowed}, got {value}")
    return value


def parse_set(items: list[str] | None) -> dict[str, float]:
    """Parse ``NAME=VALUE`` pairs from ``--set`` (validated later by DriveParams)."""
    from ..params import SETTABLE_FIELDS

    out: dict[str, float] = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep:
            raise InputError(f"--set expects NAME=VALUE, got {item!r}")
        if name not in SETTABLE_FIELDS:
            raise InputError(
                f"--set: unknown parameter {name!r}; valid names: {', '.join(SETTABLE_FIELDS)}"
            )
        out[name] = finite_float(value, name)
    return out


def add_seed_and_timeout(p: argparse.ArgumentParser, *, seed_help: str, per: str) -> None:
    """Declare the ``--seed N`` and ``--timeout S`` of the commands that run checks.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    seed_help : str
        What the seed of the test inputs is, and its default.
    per : str
        What one timeout limits ("exercise", "check").
    """
    p.add_argument("--seed", metavar="N", help=seed_help)
    p.add_argument("--timeout", metavar="S", help=f"wall-clock limit per {per} [s]")

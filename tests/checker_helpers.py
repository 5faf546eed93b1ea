"""Shared by the checker's tests: paths, the teacher's solutions, sandbox availability."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from fdlab.checker import registry
from fdlab.checker.isolation import detect

ROOT = Path(__file__).resolve().parents[1]
SOLUTIONS = ROOT / "teacher" / "solutions"
EX1 = registry.get("01-rhs-and-powers")

ISOLATION = detect()
needs_namespaces = pytest.mark.skipif(
    ISOLATION.mode != "namespaces",
    reason=f"Linux namespaces are not available here: {ISOLATION.note}",
)


def solution_path(ex: registry.Exercise) -> Path:
    return SOLUTIONS / ex.name / ex.student_file


def solution_text(ex: registry.Exercise) -> str:
    return solution_path(ex).read_text(encoding="utf-8")


def write(folder: Path, text: str, name: str = "drive.py") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return path


def survivors(run_id: str) -> list[int]:
    """Processes still alive that carry the run's token on their command line."""
    assert run_id
    found = []
    for p in os.listdir("/proc"):
        if not p.isdigit():
            continue
        try:
            with open(f"/proc/{p}/cmdline", "rb") as fh:
                if run_id.encode() in fh.read().split(b"\0"):
                    found.append(int(p))
        except OSError:
            continue
    return found

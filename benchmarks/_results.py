"""Benchmark result files: every figure the README quotes is read from one of these.

A benchmark calls :func:`write_result` with its measured figures; the file
``benchmarks/results/<name>.json`` records them with the command that produced them, the
machine (cores, Python) and the commit. ``README.md`` quotes a figure through a marker,

    <!--fig montecarlo full_over_ivp .3f-->0.115<!--/fig-->

(file stem, dotted key path, Python format spec), which ``tests/test_readme_figures.py``
checks against the file and ``python benchmarks/update_figures.py`` rewrites in place.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import platform
import shlex
import subprocess
import sys
from pathlib import Path
from typing import Any

RESULTS_DIR = Path(__file__).resolve().parent / "results"

__all__ = ["RESULTS_DIR", "write_result", "read_result", "lookup"]


def _commit() -> str | None:
    try:
        out = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            cwd=RESULTS_DIR.parent,
            capture_output=True,
            text=True,
            check=True,
        )
    except (OSError, subprocess.CalledProcessError):
        return None
    return out.stdout.strip() or None


def write_result(name: str, figures: dict[str, Any], *, command: str | None = None) -> Path:
    """Write ``benchmarks/results/<name>.json`` with the figures and how they were made.

    Parameters
    ----------
    name
        File stem, e.g. ``"montecarlo"``.
    figures
        JSON-serialisable measured figures (nested dicts allowed).
    command
        The command that produced them; defaults to this process's command line.
    """
    RESULTS_DIR.mkdir(parents=True, exist_ok=True)
    if command is None:
        argv = [Path(sys.argv[0]).as_posix(), *sys.argv[1:]]
        command = "python " + " ".join(shlex.quote(a) for a in argv)
    doc = {
        "command": command,
        "machine": {
            "cores": os.cpu_count(),
            "python": platform.python_version(),
            "platform": platform.platform(terse=True),
        },
        "commit": _commit(),
        "date": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d"),
        "figures": figures,
    }
    path = RESULTS_DIR / f"{name}.json"
    path.write_text(json.dumps(doc, indent=2, sort_keys=False) + "\n", encoding="utf-8")
    return path


def read_result(name: str) -> dict[str, Any]:
    """Read the whole result document ``benchmarks/results/<name>.json``."""
    return json.loads((RESULTS_DIR / f"{name}.json").read_text(encoding="utf-8"))


def lookup(name: str, key: str) -> Any:
    """Return the figure at dotted ``key`` (e.g. ``"lives.full_s"``) of result file ``name``."""
    value: Any = read_result(name)["figures"]
    for part in key.split("."):
        value = value[int(part)] if isinstance(value, list) else value[part]
    return value

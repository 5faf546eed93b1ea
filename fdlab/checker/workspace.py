"""The student's side: where the exercises live, their status, resets and hints.

Exercises root (first that applies): ``--root DIR``, the environment variable
``FDLAB_EXERCISES``, else ``./exercises`` relative to the working directory. The student
file of exercise ``NAME`` is ``<root>/NAME/<student_file>``.

Status: after each check the verdict and the SHA-256 of the checked file are stored in
``<root>/.fdlab-check-state.json``; an exercise's status is that verdict while the file is
unchanged, ``pending`` once it has changed (or was never checked), ``missing`` without a
file. The state is the student's own progress only: ``fdlab grade`` never reads it.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import time
from pathlib import Path

from .registry import EXERCISES, Exercise

__all__ = [
    "ENV_VAR",
    "STATE_FILE",
    "resolve_root",
    "student_path",
    "status",
    "record",
    "next_unsolved",
    "reset",
    "hints",
]

ENV_VAR = "FDLAB_EXERCISES"
STATE_FILE = ".fdlab-check-state.json"
_COPIED = ("README.md", "hints.md")


def resolve_root(root: str | os.PathLike[str] | None = None) -> Path:
    """The exercises folder: ``root``, else ``$FDLAB_EXERCISES``, else ``./exercises``."""
    if root:
        return Path(root)
    env = os.environ.get(ENV_VAR)
    return Path(env) if env else Path.cwd() / "exercises"


def student_path(root: Path, ex: Exercise) -> Path:
    return root / ex.name / ex.student_file


def _sha(path: Path) -> str | None:
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:
        return None


def _load_state(root: Path) -> dict[str, dict]:
    try:
        data = json.loads((root / STATE_FILE).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def status(root: Path, ex: Exercise) -> str:
    """``pass``/``fail``/``error``/``timeout`` (last verdict), ``pending`` or ``missing``."""
    path = student_path(root, ex)
    digest = _sha(path)
    if digest is None:
        return "missing"
    entry = _load_state(root).get(ex.name)
    if isinstance(entry, dict) and entry.get("sha256") == digest:
        return str(entry.get("status", "pending"))
    return "pending"


def record(
    root: Path,
    ex: Exercise,
    file: Path,
    verdict: str,
    score: float,
    max_score: float,
) -> None:
    """Store a verdict for ``file`` (only for the exercise's own student file)."""
    if not root.is_dir() or file.resolve() != student_path(root, ex).resolve():
        return
    state = _load_state(root)
    state[ex.name] = {
        "status": verdict,
        "sha256": _sha(file),
        "score": score,
        "max_score": max_score,
        "checked_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }
    tmp = root / (STATE_FILE + ".tmp")
    try:
        tmp.write_text(json.dumps(state, indent=1), encoding="utf-8")
        os.replace(tmp, root / STATE_FILE)
    except OSError:
        pass  # progress is a convenience; never fail a check over it


def next_unsolved(root: Path) -> Exercise | None:
    """The first exercise (registry order) whose status is not ``pass``."""
    for ex in EXERCISES:
        if status(root, ex) != "pass":
            return ex
    return None


def reset(root: Path, ex: Exercise) -> tuple[Path, Path | None]:
    """Restore the pristine student file (and README/hints if missing).

    Returns ``(student file, backup or None)``. A file that differs from the pristine one
    is first copied to ``<file>.bak-<UTC timestamp>`` next to it.
    """
    folder = root / ex.name
    folder.mkdir(parents=True, exist_ok=True)
    target = student_path(root, ex)
    backup = None
    if target.exists() and _sha(target) != _sha(ex.pristine):
        stamp = time.strftime("%Y%m%d-%H%M%S", time.gmtime())
        backup = target.with_name(f"{target.name}.bak-{stamp}")
        n = 1
        while backup.exists():
            backup = target.with_name(f"{target.name}.bak-{stamp}-{n}")
            n += 1
        shutil.copy2(target, backup)
    shutil.copyfile(ex.pristine, target)
    for name in _COPIED:
        if not (folder / name).exists():
            shutil.copyfile(ex.data_dir / name, folder / name)
    return target, backup


def hints(ex: Exercise) -> list[str]:
    """The exercise's hints, level 1 first (from ``hints.md``: ``## Level N`` sections)."""
    text = (ex.data_dir / "hints.md").read_text(encoding="utf-8")
    parts = re.split(r"^##\s+Level\s+\d+.*$", text, flags=re.MULTILINE)
    return [p.strip() for p in parts[1:] if p.strip()]

"""Protect the checker's own files from the code it runs.

Student code runs as the same user, so it could edit an exercise's ``check.py``, its
reference solution or pristine file, or the checker itself. :class:`Guard` keeps the
bytes of every file under ``fdlab/checker`` and ``fdlab/exercises_data`` from when the
checker started; after each student run, :meth:`Guard.restore` puts back every changed or
deleted file, removes new ones, and says which it touched. Other fdlab modules (the
reference implementations) are only watched: a change is reported, not undone (the
checker imported them before running any student code, so its references are safe).
"""

from __future__ import annotations

import hashlib
import os
import threading
from pathlib import Path

__all__ = ["Guard"]

_PACKAGE = Path(__file__).resolve().parent.parent


def _walk(root: Path) -> dict[str, tuple[int, int]]:
    out: dict[str, tuple[int, int]] = {}
    for dirpath, _dirs, files in os.walk(root):
        for f in files:
            p = os.path.join(dirpath, f)
            try:
                st = os.stat(p)
            except OSError:
                continue
            out[p] = (st.st_size, st.st_mtime_ns)
    return out


class Guard:
    """Snapshot of the checker's files; ``restore()`` after every student run."""

    def __init__(self, package: Path = _PACKAGE) -> None:
        self.protected = [package / "checker", package / "exercises_data"]
        self._lock = threading.Lock()
        self._bytes: dict[str, bytes] = {}
        self._stats: dict[str, tuple[int, int]] = {}
        for root in self.protected:
            for p, st in _walk(root).items():
                self._stats[p] = st
                if "__pycache__" not in p:
                    self._bytes[p] = Path(p).read_bytes()
        self._watched = {
            str(p): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in package.rglob("*.py")
            if not any(str(p).startswith(str(r)) for r in self.protected)
        }

    def restore(self) -> list[str]:
        """Undo changes to protected files; return the paths that had been changed."""
        changed: list[str] = []
        with self._lock:
            now: dict[str, tuple[int, int]] = {}
            for root in self.protected:
                now.update(_walk(root))
            for p, st in now.items():
                if self._stats.get(p) == st:
                    continue
                if p in self._bytes and Path(p).read_bytes() == self._bytes[p]:
                    self._stats[p] = st
                    continue
                if p in self._bytes:
                    Path(p).write_bytes(self._bytes[p])
                    self._stats[p] = _walk_one(p)
                else:
                    _remove(p)
                if "__pycache__" not in p:
                    changed.append(p)
            for p, data in self._bytes.items():
                if p not in now:
                    os.makedirs(os.path.dirname(p), exist_ok=True)
                    Path(p).write_bytes(data)
                    self._stats[p] = _walk_one(p)
                    changed.append(p)
            for p, digest in list(self._watched.items()):
                try:
                    now_digest = hashlib.sha256(Path(p).read_bytes()).hexdigest()
                except OSError:
                    now_digest = ""
                if now_digest != digest:
                    self._watched[p] = now_digest  # report a change once
                    changed.append(p)
        return sorted(set(changed))

    def short(self, paths: list[str]) -> str:
        return ", ".join(os.path.relpath(p, _PACKAGE.parent) for p in paths[:3]) + (
            f" and {len(paths) - 3} more" if len(paths) > 3 else ""
        )


def _walk_one(p: str) -> tuple[int, int]:
    st = os.stat(p)
    return (st.st_size, st.st_mtime_ns)


def _remove(p: str) -> None:
    try:
        os.remove(p)
    except OSError:
        pass

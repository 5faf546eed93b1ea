"""Protect the checker's own files from the code it runs.

Student code runs as the same user, so it could edit an exercise's ``check.py``, its
reference solution or pristine file, or the checker itself. :class:`Guard` brackets every
student run: :meth:`Guard.begin` records the bytes of every file under ``fdlab/checker``
and ``fdlab/exercises_data`` (re-reading only what changed since the last run, so a
course author's edits between runs are kept); :meth:`Guard.end` puts back every file
changed or deleted during the run, removes new ones, and says which it touched. With
runs in parallel (``fdlab grade --jobs``), the baseline is refreshed only when no run is
active, and a change is reported to every run that overlapped it.

The fdlab modules the checks take their references from (:data:`REFERENCE_MODULES`) are
only watched: a change made during a run is reported, not undone (the checker imported
them before running any student code, so the references it uses are safe).
"""

from __future__ import annotations

import hashlib
import os
import sys
import threading
from pathlib import Path

__all__ = ["Guard", "REFERENCE_MODULES"]

_PACKAGE = Path(__file__).resolve().parent.parent
REFERENCE_MODULES = (
    "fdlab.params",
    "fdlab.inputs",
    "fdlab.model",
    "fdlab.simulation",
    "fdlab.linear.system",
)
"""The fdlab modules the exercises' checks take their references from (watched)."""
Stat = tuple[int, int]


def _walk(root: Path) -> dict[str, Stat]:
    out: dict[str, Stat] = {}
    for dirpath, _dirs, files in os.walk(root):
        for f in files:
            p = os.path.join(dirpath, f)
            try:
                st = os.stat(p)
            except OSError:
                continue
            out[p] = (st.st_size, st.st_mtime_ns)
    return out


def _stat(p: str) -> Stat | None:
    try:
        st = os.stat(p)
    except OSError:
        return None
    return (st.st_size, st.st_mtime_ns)


class Guard:
    """Bracket student runs: ``token = begin()``, run, ``changed = end(token)``."""

    def __init__(self, package: Path = _PACKAGE) -> None:
        self.package = package
        self.protected = [package / "checker", package / "exercises_data"]
        self._lock = threading.Lock()
        self._active = 0
        self._stats: dict[str, Stat] = {}
        self._bytes: dict[str, bytes] = {}
        self._refresh()

    def _now(self) -> dict[str, Stat]:
        now: dict[str, Stat] = {}
        for root in self.protected:
            now.update(_walk(root))
        return now

    def _refresh(self) -> None:
        now = self._now()
        for p, st in now.items():
            if self._stats.get(p) != st and "__pycache__" not in p:
                try:
                    self._bytes[p] = Path(p).read_bytes()
                except OSError:
                    continue
        for p in set(self._stats) - set(now):
            self._bytes.pop(p, None)
        self._stats = now

    def watched(self) -> dict[str, str]:
        """Digests of the reference modules (:data:`REFERENCE_MODULES`) imported now."""
        out = {}
        for name in REFERENCE_MODULES:
            f = getattr(sys.modules.get(name), "__file__", None)
            if not f:
                continue
            try:
                out[f] = hashlib.sha256(Path(f).read_bytes()).hexdigest()
            except OSError:
                out[f] = ""
        return out

    def begin(self) -> dict[str, str]:
        """Call right before a student run; returns the token for :meth:`end`."""
        with self._lock:
            if self._active == 0:
                self._refresh()
            self._active += 1
        return self.watched()

    def end(self, token: dict[str, str]) -> list[str]:
        """Undo what changed in the protected folders; return every changed path."""
        changed: list[str] = []
        with self._lock:
            self._active -= 1
            now = self._now()
            for p, st in now.items():
                if self._stats.get(p) == st:
                    continue
                if p in self._bytes and Path(p).read_bytes() == self._bytes[p]:
                    self._stats[p] = st
                    continue
                if p in self._bytes:
                    Path(p).write_bytes(self._bytes[p])
                    self._stats[p] = _stat(p) or st
                else:
                    _remove(p)
                if "__pycache__" not in p:
                    changed.append(p)
            for p, data in self._bytes.items():
                if p not in now:
                    os.makedirs(os.path.dirname(p), exist_ok=True)
                    Path(p).write_bytes(data)
                    self._stats[p] = _stat(p) or (0, 0)
                    changed.append(p)
            after = self.watched()
            changed.extend(p for p in token if token[p] != after.get(p, token[p]))
        return sorted(set(changed))

    def short(self, paths: list[str]) -> str:
        return ", ".join(os.path.relpath(p, _PACKAGE.parent) for p in paths[:3]) + (
            f" and {len(paths) - 3} more" if len(paths) > 3 else ""
        )


def _remove(p: str) -> None:
    try:
        os.remove(p)
    except OSError:
        pass

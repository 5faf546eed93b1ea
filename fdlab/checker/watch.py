"""``fdlab check --watch``: re-check the current exercise each time its file is saved.

Uses ``watchdog`` (file-system events) when it is installed, else polls the file's
modification time and size every ``interval_s`` seconds and says so. When the current
exercise passes, the loop moves on to the next unsolved one; it ends when all pass.
"""

from __future__ import annotations

import importlib
import os
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .registry import Exercise

__all__ = ["FileWatcher", "watch_loop"]


def _stamp(path: Path) -> tuple[int, int] | None:
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_mtime_ns, st.st_size)


class FileWatcher:
    """Wait for a change of one file: ``watchdog`` events if available, else polling."""

    def __init__(self, path: Path, interval_s: float = 0.5, use_events: bool = True) -> None:
        self.path = Path(path)
        self.interval_s = interval_s
        self._last = _stamp(self.path)
        self._event = threading.Event()
        self._observer: Any = None
        if use_events:
            try:  # optional, untyped: imported by name so that it need not be installed
                events = importlib.import_module("watchdog.events")
                observers = importlib.import_module("watchdog.observers")
            except ImportError:
                pass
            else:
                watcher = self
                base: Any = events.FileSystemEventHandler

                class Handler(base):
                    def on_any_event(self, event: object) -> None:
                        watcher._event.set()

                self._observer = observers.Observer()
                self._observer.schedule(Handler(), str(self.path.parent), recursive=False)
                self._observer.start()

    @property
    def mode(self) -> str:
        if self._observer is not None:
            return "watching for file-system events"
        return f"polling every {self.interval_s:g} s (install watchdog for event-based watching)"

    def wait(self, stop: threading.Event | None = None) -> bool:
        """Block until the file changed (True) or ``stop`` is set (False)."""
        while stop is None or not stop.is_set():
            self._event.wait(self.interval_s)
            self._event.clear()
            now = _stamp(self.path)
            if now != self._last:
                time.sleep(0.05)  # let the editor finish writing
                self._last = _stamp(self.path)
                return True
        return False

    def close(self) -> None:
        if self._observer is not None:
            self._observer.stop()
            self._observer.join(timeout=2)


def watch_loop(
    next_exercise: Callable[[], Exercise | None],
    path_of: Callable[[Exercise], Path],
    run_check: Callable[[Exercise], str],
    say: Callable[[str], None] = print,
    *,
    interval_s: float = 0.5,
    use_events: bool = True,
    stop: threading.Event | None = None,
    make_watcher: Callable[[Path], FileWatcher] | None = None,
) -> int:
    """Check the next unsolved exercise, then again on every save; 0 when all pass.

    ``run_check(ex)`` checks and prints, and returns the status; ``make_watcher(path)``
    builds the watcher of a file (default: :class:`FileWatcher`).
    """
    make_watcher = make_watcher or (lambda path: FileWatcher(path, interval_s, use_events))
    ex = next_exercise()
    announced = False
    while ex is not None:
        status = run_check(ex)
        if status == "pass":
            ex = next_exercise()
            announced = False
            continue
        watcher = make_watcher(path_of(ex))
        try:
            if not announced:
                say(f"watching {path_of(ex)}: {watcher.mode}; Ctrl-C to stop")
                announced = True
            if not watcher.wait(stop):
                return 1
        finally:
            watcher.close()
    say("every exercise passes. Well done!")
    return 0

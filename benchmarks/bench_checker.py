"""How long the checker takes: one exercise, `--all`, the self-test, a hostile timeout.

Run: ``/tmp/venv/bin/python benchmarks/bench_checker.py``. Prints wall-clock seconds of
``fdlab check EX --file <reference solution>`` as a student would run it (a fresh
``fdlab`` process: CLI start-up, the parent's reference imports, the sandboxed child),
then the in-process cost of the child alone.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

from fdlab.checker import registry
from fdlab.checker.checking import check_exercise, load_check, self_test

FDLAB = [sys.executable, "-m", "fdlab"]


def wall(cmd: list[str]) -> tuple[float, int]:
    t = time.perf_counter()
    rc = subprocess.run(cmd, capture_output=True, check=False).returncode
    return time.perf_counter() - t, rc


def main() -> None:
    print("fdlab check EX --file solution.py (fresh process, end to end):")
    for ex in registry.EXERCISES:
        s, rc = wall([*FDLAB, "check", ex.name, "--file", str(ex.solution)])
        load_check(ex)
        r = check_exercise(ex, ex.solution, seed=0)
        print(
            f"  {ex.name:<28} {s:5.2f} s (exit {rc}); in-process check {r.wall_s:4.2f} s, "
            f"{r.status}"
        )
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp, "exercises")
        subprocess.run(
            [*FDLAB, "check", "--reset", "--all", "--root", str(root)],
            capture_output=True,
            check=True,
        )
        s, rc = wall([*FDLAB, "check", "--all", "--root", str(root)])
        print(f"fdlab check --all on pristine exercises: {s:.2f} s (exit {rc}, want 1)")
        bad = Path(tmp, "loop.py")
        bad.write_text("while True:\n    pass\n")
        s, rc = wall([*FDLAB, "check", "01", "--file", str(bad), "--timeout", "2"])
        print(f"endless loop with --timeout 2: {s:.2f} s (exit {rc})")
    t = time.perf_counter()
    rows = self_test(seed=0)
    print(
        f"self-test (in process, {len(rows)} exercises x 2 files, parallel): "
        f"{time.perf_counter() - t:.2f} s, ok = {all(r.ok for r in rows)}"
    )
    s, rc = wall([*FDLAB, "check", "--self-test"])
    print(f"fdlab check --self-test: {s:.2f} s (exit {rc})")


if __name__ == "__main__":
    main()

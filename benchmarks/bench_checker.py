"""How long the checker takes, and what the sandbox costs per check.

Run: ``.venv/bin/python benchmarks/bench_checker.py`` from the repository root.

- the isolation overhead: one exercise's reference solution checked ``N`` times in
  namespaces and ``N`` times in process mode, interleaved (ns, process, ns, ...) in one
  process on the same machine, so that a change of the machine's load hits both; the
  overhead is the difference of the medians of the whole check's wall time (the parent's
  part, drawing inputs and comparing, is the same code in both);
- the launch alone: an empty interpreter (``python -c pass``) started in an empty sandbox
  and as a plain process, ``2 N`` times each, interleaved;
- ``fdlab check EX --file <solution>`` for every exercise, as a student runs it (a fresh
  process: start-up, loading the check, the sandbox);
- the self-test (every pristine file and every solution, parallel).

:func:`isolation_overhead` is also what ``bench_grading.py`` records.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from fdlab.checker import isolation, mountns, registry, sandbox
from fdlab.checker.checking import Session, self_test
from fdlab.checker.isolation import detect

ROOT = Path(__file__).resolve().parents[1]
SOLUTIONS = ROOT / "teacher" / "solutions"
FDLAB = [sys.executable, "-m", "fdlab"]


def isolation_overhead(n: int = 10, exercise: str = "01-rhs-and-powers") -> dict[str, object]:
    """Median wall time of one check in namespaces and in process mode, interleaved."""
    ex = registry.get(exercise)
    path = SOLUTIONS / ex.name / ex.student_file
    boxed = Session((ex,), iso=detect("namespaces"), hash_libraries=False)
    plain = Session((ex,), iso=detect("process"), hash_libraries=False)
    walls: dict[str, list[float]] = {"namespaces": [], "process": []}
    for k in range(n):
        for mode, session in (("namespaces", boxed), ("process", plain)):
            r = session.check(ex, path, seed=k)
            if r.status != "pass":
                raise RuntimeError(f"{mode}: the reference solution did not pass: {r.message}")
            walls[mode].append(r.wall_s)
    med = {m: statistics.median(w) for m, w in walls.items()}
    launch = _launch_overhead(boxed.iso, 2 * n)
    return {
        "exercise": ex.name,
        "runs_each": n,
        "backend": boxed.iso.backend,
        "median_namespaces_s": round(med["namespaces"], 3),
        "median_process_s": round(med["process"], 3),
        "overhead_s": round(med["namespaces"] - med["process"], 3),
        "walls_s": {m: [round(v, 3) for v in w] for m, w in walls.items()},
        "launch": launch,
    }


def _launch_overhead(iso: isolation.Isolation, n: int) -> dict[str, float]:
    """Median start-to-exit time of ``python -c pass`` in an empty sandbox and plainly."""
    inner = [sandbox.interpreter(), "-I", "-S", "-B", "-c", "pass"]
    plan = isolation._probe_plan()
    if iso.backend == "bwrap":
        boxed = isolation.bwrap_command(iso.tool, iso.privileged, plan, {}, inner)
    else:
        with tempfile.TemporaryDirectory() as tmp:
            boxed = mountns.command(iso.tool, iso.privileged, plan, {}, inner, tmp)
    times: dict[str, list[float]] = {"namespaces": [], "process": []}
    for _ in range(n):
        for mode, cmd in (("namespaces", boxed), ("process", inner)):
            t = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True)
            times[mode].append(time.perf_counter() - t)
    med = {m: statistics.median(v) for m, v in times.items()}
    return {
        "runs_each": n,
        "median_namespaces_s": round(med["namespaces"], 4),
        "median_process_s": round(med["process"], 4),
        "overhead_s": round(med["namespaces"] - med["process"], 4),
    }


def _wall(cmd: list[str]) -> tuple[float, int]:
    t = time.perf_counter()
    rc = subprocess.run(cmd, capture_output=True, check=False, cwd=ROOT).returncode
    return time.perf_counter() - t, rc


def main() -> None:
    o = isolation_overhead()
    print(
        f"isolation overhead ({o['exercise']}, {o['runs_each']} interleaved runs each, "
        f"{o['backend']}): namespaces {o['median_namespaces_s']:.3f} s, process "
        f"{o['median_process_s']:.3f} s, overhead {o['overhead_s']:+.3f} s per check; "
        f"the launch alone {o['launch']['overhead_s']:+.4f} s"
    )
    print("fdlab check EX --file <teacher solution> (fresh process, end to end):")
    for ex in registry.EXERCISES:
        s, rc = _wall(
            [*FDLAB, "check", ex.name, "--file", str(SOLUTIONS / ex.name / ex.student_file)]
        )
        print(f"  {ex.name:<28} {s:5.2f} s (exit {rc})")
    t = time.perf_counter()
    rows = self_test(solutions=SOLUTIONS, seed=0)
    print(
        f"self-test (in process, {len(rows)} exercises x 2 files, parallel): "
        f"{time.perf_counter() - t:.2f} s, ok = {all(r.ok for r in rows)}"
    )


if __name__ == "__main__":
    main()

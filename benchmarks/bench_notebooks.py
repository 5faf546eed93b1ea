"""Wall time to execute each notebook of the series, top to bottom (fresh kernel each).

    MPLBACKEND=Agg python benchmarks/bench_notebooks.py                 # every notebook
    MPLBACKEND=Agg python benchmarks/bench_notebooks.py 01 02           # by number prefix

The budget is 90 s per notebook on a 2-core machine (the suite executes them in the docs build).
The time includes starting the kernel and importing fdlab, numpy, scipy and matplotlib.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
BUDGET_S = 90.0


def run(path: Path) -> float:
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(NOTEBOOKS)}}
    )
    t0 = time.perf_counter()
    client.execute()
    return time.perf_counter() - t0


def main(argv: list[str]) -> int:
    os.environ.setdefault("MPLBACKEND", "Agg")
    paths = sorted(NOTEBOOKS.glob("[0-9][0-9]-*.ipynb"))
    if argv:
        paths = [p for p in paths if any(p.name.startswith(a) for a in argv)]
    worst = 0.0
    for path in paths:
        wall = run(path)
        worst = max(worst, wall)
        flag = "ok" if wall < BUDGET_S else "OVER BUDGET"
        print(f"{path.name:45s} {wall:6.1f} s  ({flag}, budget {BUDGET_S:.0f} s)", flush=True)
    print(f"{len(paths)} notebooks, slowest {worst:.1f} s")
    return 0 if worst < BUDGET_S else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

"""Start-up cost of the public face (run: ``python benchmarks/bench_import.py``).

Measures, each in fresh interpreters (best of ``REPEATS``, interleaved so that machine
load hits every variant alike):

* ``import fdlab``: the wall time of ``python -c "import fdlab"`` minus that of
  ``python -c "pass"`` (the interpreter's own start-up), and python's own
  ``-X importtime`` cumulative figure for the ``fdlab`` package;
* ``fdlab --help``: the wall time of the whole ``python -m fdlab --help`` process.

The package is byte-compiled first (``compileall``, as ``pip install`` does), so the times
are those of an installed fdlab, not of recompiling its sources on every start (which
``PYTHONDONTWRITEBYTECODE=1`` would otherwise force). It asserts the heavy libraries stay
unloaded and writes ``benchmarks/results/import.json`` (``benchmarks/_results.write_result``).
Budgets: 150 ms for ``import fdlab``, 0.3 s for ``fdlab --help``.
"""

from __future__ import annotations

import compileall
import json
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import write_result

REPEATS = 15
HEAVY = ("numpy", "scipy", "control", "filterpy", "matplotlib")


def wall(cmd: list[str]) -> float:
    """Wall time of one process running ``cmd`` [s]."""
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    return time.perf_counter() - t0


def importtime_us() -> int:
    """Cumulative ``-X importtime`` of the top-level ``fdlab`` import [µs]."""
    err = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", "import fdlab"],
        check=True,
        capture_output=True,
        text=True,
    ).stderr
    rows = [line.split("|") for line in err.splitlines() if line.rstrip().endswith("| fdlab")]
    return int(rows[-1][1])


def main() -> None:
    """Measure, check the heavy modules stay unloaded, write the result file."""
    import fdlab

    compileall.compile_dir(Path(fdlab.__file__).parent, quiet=1)
    py = sys.executable
    variants = {
        "python_pass": [py, "-c", "pass"],
        "import_fdlab": [py, "-c", "import fdlab"],
        "fdlab_help": [py, "-m", "fdlab", "--help"],
    }
    best = {k: float("inf") for k in variants}
    for _ in range(REPEATS):
        for k, cmd in variants.items():
            best[k] = min(best[k], wall(cmd))
    probe = (
        "import json, sys, fdlab as fd; fd.__all__; fd.__version__; "
        f"print(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))"
    )
    loaded = json.loads(
        subprocess.run([py, "-c", probe], check=True, capture_output=True, text=True).stdout
    )
    assert loaded == [], f"import fdlab loaded {loaded}"
    result = {
        "repeats": REPEATS,
        "python_startup_s": best["python_pass"],
        "import_fdlab_s": best["import_fdlab"] - best["python_pass"],
        "import_fdlab_importtime_s": min(importtime_us() for _ in range(REPEATS)) / 1e6,
        "fdlab_help_process_s": best["fdlab_help"],
        "heavy_modules_loaded": loaded,
        "budget_import_s": 0.150,
        "budget_help_s": 0.3,
    }
    write_result("import", result)
    for k, v in result.items():
        print(f"{k:<28} {v}")


if __name__ == "__main__":
    main()

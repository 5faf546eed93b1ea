"""The figures the README quotes, read from the benchmark result files they come from.

``benchmarks/bench_*.py`` write ``benchmarks/results/<name>.json``; the README quotes a
figure through a marker ``<!--fig NAME KEY FMT-->VALUE<!--/fig-->`` (tests/
test_readme_figures.py keeps the two equal). A test that pins a quoted figure recomputes
it and compares it with the file *at the precision the README prints it* (the marker's
format), so a change of the code under the figure fails here until the benchmark is run
again and the README regenerated from it (``python benchmarks/update_figures.py``).
"""

from __future__ import annotations

import json
import re
from functools import cache
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
MARKER = re.compile(r"<!--fig (\S+) (\S+) (\S+?)-->")


@cache
def _figures(name: str) -> dict[str, Any]:
    return json.loads((RESULTS / f"{name}.json").read_text(encoding="utf-8"))["figures"]


@cache
def _readme_specs() -> dict[tuple[str, str], str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return {(m.group(1), m.group(2)): m.group(3) for m in MARKER.finditer(text)}


def figure(name: str, key: str) -> Any:
    """The figure at dotted ``key`` of ``benchmarks/results/<name>.json``."""
    value: Any = _figures(name)
    for part in key.split("."):
        value = value[int(part)] if isinstance(value, list) else value[part]
    return value


def readme_spec(name: str, key: str) -> str:
    """The format the README prints figure ``name`` ``key`` with (its marker's)."""
    spec = _readme_specs().get((name, key))
    assert spec is not None, f"README.md quotes no figure {name} {key}"
    return spec


def assert_quoted(value: float, name: str, key: str, spec: str | None = None) -> None:
    """Assert ``value`` prints as the quoted figure at the README's precision.

    ``spec`` overrides the README's format, for a figure quoted elsewhere (an exercise
    statement) or not at all.
    """
    spec = spec or readme_spec(name, key)
    want = figure(name, key)
    assert format(value, spec) == format(want, spec), (
        f"{name} {key}: computed {value!r}, the result file has {want!r} (format {spec}); "
        "if the change is meant, rerun the benchmark and python benchmarks/update_figures.py"
    )

"""Rewrite every ``<!--fig FILE KEY FMT-->VALUE<!--/fig-->`` marker from the result files.

Run after a benchmark: ``python benchmarks/update_figures.py [FILES ...]`` (default:
README.md). ``tests/test_readme_figures.py`` fails while a marker disagrees with its file.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import lookup

MARKER = re.compile(r"<!--fig (\S+) (\S+) (\S+)-->(.*?)<!--/fig-->")


def render(match: re.Match[str]) -> str:
    """Return the marker with its value re-formatted from the result file."""
    name, key, spec = match.group(1), match.group(2), match.group(3)
    return f"<!--fig {name} {key} {spec}-->{format(lookup(name, key), spec)}<!--/fig-->"


def main(argv: list[str]) -> int:
    """Rewrite the markers of the files ``argv`` (default README.md); exit code 0."""
    root = Path(__file__).resolve().parent.parent
    for path in [Path(a) for a in argv] or [root / "README.md"]:
        text = path.read_text(encoding="utf-8")
        path.write_text(MARKER.sub(render, text), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

"""Every figure the README quotes through a marker equals its benchmark result file."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location(
    "update_figures", ROOT / "benchmarks" / "update_figures.py"
)
assert _spec and _spec.loader
update_figures = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(update_figures)

MARKED = [ROOT / "README.md"]


def _markers() -> list[tuple[str, str]]:
    out = []
    for path in MARKED:
        for m in update_figures.MARKER.finditer(path.read_text(encoding="utf-8")):
            out.append((f"{path.name}:{m.group(1)}:{m.group(2)}", m.group(0)))
    return out


def test_the_readme_quotes_its_figures_through_markers() -> None:
    assert len(_markers()) >= 100  # 118 when written: a figure losing its marker fails here


@pytest.mark.parametrize(("where", "marker"), _markers())
def test_marker_matches_result_file(where: str, marker: str) -> None:
    m = update_figures.MARKER.fullmatch(marker)
    assert m is not None
    assert update_figures.render(m) == marker, f"{where}: run python benchmarks/update_figures.py"


def test_every_result_file_names_its_command() -> None:
    sys_path = ROOT / "benchmarks"
    import sys

    sys.path.insert(0, str(sys_path))
    try:
        from _results import RESULTS_DIR, read_result
    finally:
        sys.path.remove(str(sys_path))
    for path in sorted(RESULTS_DIR.glob("*.json")):
        doc = read_result(path.stem)
        assert doc["command"].strip(), path.name
        assert isinstance(doc["figures"], dict) and doc["figures"], path.name

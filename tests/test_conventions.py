"""Repository conventions a reader can check by grep: self-contained text, short files.

* The project is self-contained: no code, test, doc or notebook refers to the background
  material it was written from (the model summary file, the folder beside the checkout)
  or to tracker numbers; a statement must stand on its own or cite the paper.
* Every Python file stays under 600 lines.

``KNOWN`` lists, per file, what does not comply yet (explicitly): the list only shrinks,
and an entry that complies fails the test until it is removed.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
TREES = ("fdlab", "tests", "benchmarks", "docs", "notebooks", "exercises", "teacher", ".ci")
SUFFIXES = {".py", ".pyi", ".md", ".ipynb", ".toml", ".rst", ".txt", ".cfg", ".sh", ""}
SKIP_PARTS = {"__pycache__", "_build", ".ipynb_checkpoints", "results", ".jupyter_cache"}
MAX_LINES = 600

# Built from pieces so that this file does not match itself.
FORBIDDEN = re.compile(
    "|".join(
        [
            r"\bMODEL" + r"\.md\b",  # the background model summary
            r"\.\./" + r"shared\b",  # the folder beside the checkout
            r"\b[Ii]ssues? +#?\d+",  # tracker numbers: say what, not which ticket
        ]
    )
)

# Files that do not comply yet, each with the number of offending lines (owners remove them).
KNOWN: dict[str, int] = {}


# Python files over the limit (their owners split them; the list only shrinks).
KNOWN_LONG: set[str] = set()


def _files() -> list[Path]:
    out = [ROOT / "README.md", ROOT / "pyproject.toml"]
    for tree in TREES:
        for path in sorted((ROOT / tree).rglob("*")):
            rel = path.relative_to(ROOT)
            if path.is_file() and path.suffix in SUFFIXES and not SKIP_PARTS & set(rel.parts):
                out.append(path)
    return out


def _offending_lines(path: Path) -> list[str]:
    text = path.read_text(encoding="utf-8", errors="replace")
    return [
        f"{path.relative_to(ROOT)}:{k}: {line.strip()}"
        for k, line in enumerate(text.splitlines(), 1)
        if FORBIDDEN.search(line)
    ]


def test_no_reference_to_background_material_or_tracker_numbers() -> None:
    found = {str(p.relative_to(ROOT)): _offending_lines(p) for p in _files()}
    new = [line for rel, lines in found.items() if rel not in KNOWN for line in lines]
    assert not new, "\n".join(new)
    for rel, n in KNOWN.items():
        got = found.get(rel, [])
        assert len(got) <= n, "\n".join(got)
    fixed = sorted(rel for rel, n in KNOWN.items() if len(found.get(rel, [])) < n)
    assert not fixed, f"fewer offending lines now, lower or remove their KNOWN entries: {fixed}"


@pytest.mark.parametrize("tree", ["fdlab", "tests", "benchmarks", "docs", "teacher"])
def test_python_files_stay_under_600_lines(tree: str) -> None:
    long = {
        str(p.relative_to(ROOT)): n
        for p in sorted((ROOT / tree).rglob("*.py"))
        if (n := len(p.read_text(encoding="utf-8").splitlines())) >= MAX_LINES
    }
    new = {rel: n for rel, n in long.items() if rel not in KNOWN_LONG}
    assert not new, f"split these files (lines): {new}"
    fixed = sorted(rel for rel in KNOWN_LONG if rel.startswith(f"{tree}/") and rel not in long)
    assert not fixed, f"under {MAX_LINES} lines now, remove from KNOWN_LONG: {fixed}"


def test_the_pattern_finds_what_it_forbids() -> None:
    """The check can fail: each forbidden form is recognised, ordinary text is not."""
    for text in ("see MODEL" + ".md", "in ../" + "shared/seed", "issue" + " 12", "Issue" + " #3"):
        assert FORBIDDEN.search(text), text
    for text in ("the model summary", "issues with the solver", "Table 3", "eq. 15"):
        assert not FORBIDDEN.search(text), text

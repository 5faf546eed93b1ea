"""The notebook series is complete, consistently numbered, and every notebook has the template.

The series (docs/CONVENTIONS.md): 00-index, 01-model-and-sharp-stage,
02-life-and-duty-cycle, 03-monte-carlo, 04-linear-analysis, 05-estimation, 06-prognosis,
07-reliability-adaptive-control. Each notebook follows one template, checked on its MyST Markdown
source: a title, learning goals, the idea with the paper's equation numbers, a reading after the
results, a recap and a link to its exercises (``../exercises/``); the index links every notebook.
"""

from __future__ import annotations

import re
from pathlib import Path

import jupytext
import pytest

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
EXERCISES = ROOT / "exercises"

SERIES = (
    "00-index",
    "01-model-and-sharp-stage",
    "02-life-and-duty-cycle",
    "03-monte-carlo",
    "04-linear-analysis",
    "05-estimation",
    "06-prognosis",
    "07-reliability-adaptive-control",
    "08-your-own-data",
)
PRESENT = [n for n in SERIES if (NOTEBOOKS / f"{n}.md").is_file()]
LESSONS = [n for n in PRESENT if n != "00-index"]  # the index is a map: no idea, no readings
NUMBERED = re.compile(r"^(\d\d)-([a-z0-9]+(?:-[a-z0-9]+)*)\.ipynb$")
EXERCISE_LINK = re.compile(r"\.\./exercises/([A-Za-z0-9_.\-]*)/?")


def _markdown(name: str) -> str:
    nb = jupytext.read(NOTEBOOKS / f"{name}.md")
    return "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")


def _headings(name: str) -> list[str]:
    return [
        m.group(2).strip().lower()
        for m in re.finditer(r"^(#{1,6})\s+(.+)$", _markdown(name), flags=re.M)
    ]


def test_series_is_complete() -> None:
    missing = [f"notebooks/{n}.md" for n in SERIES if n not in PRESENT]
    assert not missing, f"the notebook series is incomplete; missing: {', '.join(missing)}"


def test_series_is_consistently_numbered() -> None:
    """Every notebook is NN-name.ipynb, numbers are unique, and each is the series' own name."""
    problems = []
    seen: dict[str, str] = {}
    for path in sorted(NOTEBOOKS.glob("*.ipynb")):
        m = NUMBERED.match(path.name)
        if not m:
            problems.append(f"{path.name} is not named NN-lower-case-words.ipynb")
            continue
        num = m.group(1)
        if num in seen:
            problems.append(f"{path.name} and {seen[num]} share the number {num}")
        seen[num] = path.name
        if path.stem not in SERIES:
            expected = next((s for s in SERIES if s.startswith(num + "-")), None)
            problems.append(
                f"{path.name} is not in the series"
                + (f" (number {num} is {expected}.ipynb)" if expected else "")
            )
    assert not problems, "; ".join(problems)


@pytest.mark.parametrize("name", PRESENT)
def test_notebook_has_the_template_sections(name: str) -> None:
    nb = jupytext.read(NOTEBOOKS / f"{name}.md")
    first = nb.cells[0] if nb.cells else None
    assert first is not None and first.cell_type == "markdown", f"{name}: no title cell first"
    assert re.match(r"^#\s+\S", first.source.lstrip()), f"{name}: the first cell is not a # title"
    heads = _headings(name)
    missing = [
        section
        for section, pattern in (
            ("learning goals", r"learning goals"),
            ("recap", r"recap|summary"),
        )
        if not any(re.search(pattern, h) for h in heads)
    ]
    assert not missing, f"{name}: missing template section heading(s): {', '.join(missing)}"
    assert EXERCISE_LINK.search(_markdown(name)), f"{name}: no link to ../exercises/"


def _known_exercises() -> set[str]:
    """Registered exercise names (``fdlab check --reset`` creates their folders) and folders."""
    try:
        from fdlab.checker.registry import names
    except ImportError:  # the checker is optional here
        registered: set[str] = set()
    else:
        registered = set(names())
    present = {p.name for p in EXERCISES.iterdir() if p.is_dir()} if EXERCISES.is_dir() else set()
    return registered | present


@pytest.mark.parametrize("name", PRESENT)
def test_exercise_links_name_real_exercises(name: str) -> None:
    known = _known_exercises()
    broken = sorted(
        {
            m.group(1)
            for m in EXERCISE_LINK.finditer(_markdown(name))
            if m.group(1) and m.group(1) not in known
        }
    )
    assert not broken, f"{name}: links to unknown exercises: {', '.join(broken)}"


def test_index_links_every_notebook_of_the_series() -> None:
    if "00-index" not in PRESENT:
        pytest.fail("notebooks/00-index.ipynb is missing")
    text = _markdown("00-index")
    unlinked = [n for n in PRESENT if n != "00-index" and f"({n}.ipynb" not in text]
    assert not unlinked, f"00-index does not link: {', '.join(unlinked)} (rebuild the index)"
    # and it does not point at a notebook that does not exist
    local = re.findall(r"\]\((?!https?://)([^)#]+\.ipynb)", text)
    dangling = sorted({t for t in local if not (NOTEBOOKS / t).is_file()})
    assert not dangling, f"00-index links missing notebooks: {', '.join(dangling)}"


@pytest.mark.parametrize("name", LESSONS)
def test_lesson_states_the_idea_with_equation_numbers_and_reads_its_results(name: str) -> None:
    text = _markdown(name)
    ideas = re.findall(r"^#{2,3}\s+the idea\b(.*)$", text, flags=re.M | re.I)
    assert ideas, f"{name}: no '## The idea ...' heading"
    assert any(re.search(r"\beqs?\.\s*\d", h) for h in ideas), (
        f"{name}: the idea's heading names no equation of the paper (e.g. '(eqs. 15-23)')"
    )
    readings = re.findall(r"^\*\*Reading (?:it|the \w+)\.\*\*", text, flags=re.M)
    assert len(readings) >= 2, (
        f"{name}: fewer than two '**Reading it.**' interpretations of its results"
    )

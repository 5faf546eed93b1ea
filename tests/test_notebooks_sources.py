"""The notebooks' sources: MyST Markdown files paired with the stripped .ipynb, run anywhere.

Every notebook is written as ``notebooks/NN-name.md`` (jupytext MyST Markdown, the file an
author edits) and paired with ``notebooks/NN-name.ipynb`` (for Colab and students) by
``notebooks/jupytext.toml``; ``jupytext --sync notebooks/*.md`` keeps them in step. Each notebook
opens with an "Open in Colab" badge, and its first code cell installs fdlab when it is missing.
The repository both point at is defined once, in pyproject.toml's ``[project.urls]``.
"""

from __future__ import annotations

import re
import site
import subprocess
import sys
import tomllib
from pathlib import Path

import jupytext
import nbformat
import pytest

import fdlab

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
SOURCES = sorted(NOTEBOOKS.glob("*.md"))
NOTEBOOK_FILES = sorted(NOTEBOOKS.glob("*.ipynb"))

REPOSITORY = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"][
    "urls"
]["Repository"]

INSTALL_CELL = f"""\
# Installs fdlab when it is missing (Colab, a fresh kernel): from $FDLAB_SOURCE if set (a path,
# wheel or URL), else from the checkout this notebook lives in, else from the repository.
try:
    import fdlab
except ImportError:
    import os, site, subprocess, sys
    REPOSITORY = "{REPOSITORY}"
    if os.environ.get("FDLAB_SOURCE"):
        src = [os.environ["FDLAB_SOURCE"]]
    elif os.path.exists("../pyproject.toml"):
        src = ["-e", ".."]
    else:
        src = [f"git+{{REPOSITORY}}"]
    subprocess.check_call([sys.executable, "-m", "pip", "install", "-q", *src])
    site.main()  # make the fresh install importable in this running kernel
    import fdlab"""
"""The first code cell of every notebook, verbatim (docs/CONVENTIONS.md, Notebooks)."""


def colab_badge(name: str) -> str:
    """The Markdown of notebook ``name``'s "Open in Colab" badge (main branch)."""
    m = re.fullmatch(r"https://github\.com/([^/]+)/([^/]+?)(?:\.git)?/?", REPOSITORY)
    assert m, f"[project.urls] Repository is not a GitHub URL: {REPOSITORY}"
    owner, repo = m.groups()
    target = f"https://colab.research.google.com/github/{owner}/{repo}/blob/main/notebooks/{name}"
    return (
        "[![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)]"
        f"({target}.ipynb)"
    )


def _cells(nb: nbformat.NotebookNode) -> list[tuple[str, str, tuple[str, ...]]]:
    return [(c.cell_type, c.source, tuple(c.metadata.get("tags", ()))) for c in nb.cells]


def _ids(paths: list[Path]) -> list[str]:
    return [p.stem for p in paths]


def test_every_notebook_has_its_text_source_and_no_generators_are_left() -> None:
    assert len(SOURCES) == 8, [p.name for p in SOURCES]
    assert [p.stem for p in SOURCES] == [p.stem for p in NOTEBOOK_FILES]
    assert not (NOTEBOOKS / "_build").exists(), "notebooks/_build: the .md files are the source"
    for doc in (ROOT / "README.md", ROOT / "docs" / "CONVENTIONS.md"):
        assert "notebooks/_build" not in doc.read_text(encoding="utf-8"), doc.name


def test_jupytext_pairs_markdown_and_notebook() -> None:
    config = tomllib.loads((NOTEBOOKS / "jupytext.toml").read_text(encoding="utf-8"))
    assert config["formats"] == "ipynb,md:myst"


def _drift(source: Path, notebook: Path) -> str | None:
    """Why ``source`` (.md) and ``notebook`` (.ipynb) differ in cells, or None if they agree."""
    a = _cells(jupytext.read(source))
    b = _cells(nbformat.read(notebook, as_version=4))
    differ = [k for k, (x, y) in enumerate(zip(a, b, strict=False)) if x != y]
    if len(a) == len(b) and not differ:
        return None
    first = f", first difference at cell {differ[0]}" if differ else ""
    return f"{len(a)} vs {len(b)} cells{first}"


@pytest.mark.parametrize("source", SOURCES, ids=_ids(SOURCES))
def test_markdown_source_and_notebook_have_the_same_cells(source: Path) -> None:
    """A .md edited without `jupytext --sync` (or the reverse) fails here."""
    text = jupytext.read(source)
    assert text.metadata["jupytext"]["text_representation"]["format_name"] == "myst"
    assert text.metadata["kernelspec"]["name"] == "python3"
    why = _drift(source, source.with_suffix(".ipynb"))
    assert why is None, (
        f"{source.name} and {source.stem}.ipynb have drifted ({why}): "
        f"run `jupytext --sync notebooks/{source.name}`"
    )


def test_drift_is_detected_in_sources_types_and_tags(tmp_path: Path) -> None:
    source = SOURCES[1]
    text = source.read_text(encoding="utf-8")
    edits = {
        "source": text.replace("## Learning goals", "## Learning goal", 1),
        "type": text.replace("```{code-cell}\n%matplotlib", "```\n%matplotlib", 1),
        "tags": text.replace(":tags: [remove-cell]", ":tags: [hide-input]", 1),
    }
    for what, edited in edits.items():
        assert edited != text, what
        copy = tmp_path / source.name
        copy.write_text(edited, encoding="utf-8")
        assert _drift(copy, source.with_suffix(".ipynb")) is not None, what
    assert _drift(source, source.with_suffix(".ipynb")) is None


@pytest.mark.parametrize("source", SOURCES, ids=_ids(SOURCES))
def test_first_code_cell_is_the_install_cell(source: Path) -> None:
    code = [c for c in jupytext.read(source).cells if c.cell_type == "code"]
    assert code and code[0].source == INSTALL_CELL, (
        f"the first code cell of {source.name} must be the standard install cell "
        "(tests/test_notebooks_sources.py, with the repository of pyproject.toml), verbatim"
    )


@pytest.mark.parametrize("source", SOURCES, ids=_ids(SOURCES))
def test_title_cell_has_its_colab_badge(source: Path) -> None:
    title = jupytext.read(source).cells[0]
    assert colab_badge(source.stem) in title.source, (
        f"{source.name}: the title cell must carry {colab_badge(source.stem)}"
    )
    # and no badge of another notebook or repository
    assert title.source.count("colab.research.google.com/github/") == 1


def _run_install_cell(
    monkeypatch: pytest.MonkeyPatch, cwd: Path, source: str | None
) -> list[list[str]]:
    """Execute the install cell with fdlab missing; return the pip commands it ran."""
    real = fdlab
    calls: list[list[str]] = []

    def fake_pip(cmd: list[str]) -> int:
        calls.append(cmd)
        monkeypatch.setitem(sys.modules, "fdlab", real)  # "installed"
        return 0

    monkeypatch.setitem(sys.modules, "fdlab", None)  # import fdlab -> ImportError
    monkeypatch.setattr(subprocess, "check_call", fake_pip)
    monkeypatch.setattr(site, "main", lambda: None)
    monkeypatch.chdir(cwd)
    if source is None:
        monkeypatch.delenv("FDLAB_SOURCE", raising=False)
    else:
        monkeypatch.setenv("FDLAB_SOURCE", source)
    namespace: dict[str, object] = {}
    exec(compile(INSTALL_CELL, "install-cell", "exec"), namespace)
    assert namespace["fdlab"] is real
    return calls


def test_install_cell_installs_from_the_repository_on_a_fresh_kernel(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    (calls,) = _run_install_cell(monkeypatch, tmp_path, None)
    assert calls[:3] == [sys.executable, "-m", "pip"]
    assert calls[-1] == f"git+{REPOSITORY}"


def test_install_cell_installs_the_checkout_it_lives_in(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    (tmp_path / "pyproject.toml").write_text("", encoding="utf-8")
    (tmp_path / "notebooks").mkdir()
    (calls,) = _run_install_cell(monkeypatch, tmp_path / "notebooks", None)
    assert calls[-2:] == ["-e", ".."]


def test_fdlab_source_overrides_checkout_and_repository(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    (tmp_path / "pyproject.toml").write_text("", encoding="utf-8")
    (tmp_path / "notebooks").mkdir()
    wheel = str(tmp_path / "fdlab-0.1.0-py3-none-any.whl")
    (calls,) = _run_install_cell(monkeypatch, tmp_path / "notebooks", wheel)
    assert calls[-1] == wheel and "-e" not in calls


def test_install_cell_does_nothing_when_fdlab_is_importable(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(subprocess, "check_call", lambda cmd: pytest.fail(f"ran {cmd}"))
    exec(compile(INSTALL_CELL, "install-cell", "exec"), {})

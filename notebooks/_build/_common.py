"""Shared pieces of the notebook generators (``build_<name>.py`` next to this file).

A generator builds its notebook from a list of ``md(...)`` and ``code(...)`` cells with
nbformat and writes it with no outputs and no execution counts; rerun it after editing::

    python notebooks/_build/build_01_model_and_sharp_stage.py   # writes notebooks/01-…ipynb
    python notebooks/_build/build_01_model_and_sharp_stage.py OUT.ipynb
"""

from __future__ import annotations

import sys
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

NOTEBOOKS = Path(__file__).resolve().parent.parent

INSTALL_CELL = """\
# Works in a checkout of fdlab and on a fresh Colab-like kernel (installs fdlab if missing).
try:
    import fdlab
except ImportError:
    import os, site, subprocess, sys
    # from the checkout this notebook lives in, else from $FDLAB_SOURCE (a path, wheel or URL)
    checkout = os.path.exists("../pyproject.toml")
    src = ["-e", ".."] if checkout else [os.environ.get("FDLAB_SOURCE", "fdlab")]
    subprocess.check_call([sys.executable, "-m", "pip", "install", "-q", *src])
    site.main()  # make the fresh install importable in this running kernel
    import fdlab"""
"""The first code cell of every notebook of the series (docs/CONVENTIONS.md), verbatim."""

KERNELSPEC = {"display_name": "Python 3", "language": "python", "name": "python3"}


def md(text: str) -> nbformat.NotebookNode:
    """A markdown cell (leading/trailing blank lines stripped)."""
    return new_markdown_cell(text.strip("\n"))


def code(text: str) -> nbformat.NotebookNode:
    """A code cell with no outputs and no execution count."""
    return new_code_cell(text.strip("\n"))


def build(cells: list[nbformat.NotebookNode]) -> nbformat.NotebookNode:
    """A v4 notebook with a Python 3 kernelspec; cell ids are made deterministic."""
    nb = new_notebook(cells=cells)
    nb.metadata["kernelspec"] = dict(KERNELSPEC)
    nb.metadata["language_info"] = {"name": "python"}
    for k, cell in enumerate(nb.cells):
        cell["id"] = str(k)  # what nbstripout writes, so the filter is a no-op on these
    nbformat.validate(nb)
    return nb


def write(cells: list[nbformat.NotebookNode], name: str, argv: list[str] | None = None) -> Path:
    """Write ``notebooks/<name>.ipynb`` (or the path given as the first argument)."""
    args = sys.argv[1:] if argv is None else argv
    path = Path(args[0]) if args else NOTEBOOKS / f"{name}.ipynb"
    nb = build(cells)
    path.write_text(nbformat.writes(nb) + "\n", encoding="utf-8")
    return path

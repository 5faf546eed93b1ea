"""Committed notebooks carry no outputs, and the nbstripout set-up is harmless without it.

Notebooks are committed stripped (docs/CONVENTIONS.md): no outputs, no execution counts (their
text sources and install cell: tests/test_notebooks_sources.py). ``.gitattributes`` names the
nbstripout filter; git ignores it where the filter is not installed (as in CI's fresh clone),
which is tested here on a scratch repository.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
ALL = sorted(p for p in NOTEBOOKS.glob("*.ipynb"))

# metadata keys Jupyter adds while running a cell; nbstripout removes them
RUNTIME_CELL_METADATA = ("execution", "collapsed", "scrolled", "ExecuteTime")


def _ids(paths: list[Path]) -> list[str]:
    return [p.name for p in paths]


def test_there_are_notebooks() -> None:
    assert ALL, f"no notebooks found in {NOTEBOOKS}"


@pytest.mark.parametrize("path", ALL, ids=_ids(ALL))
def test_notebook_is_stripped(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    dirty = []
    for k, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        if cell.get("outputs"):
            dirty.append(f"cell {k} has {len(cell.outputs)} output(s)")
        if cell.get("execution_count") is not None:
            dirty.append(f"cell {k} has execution_count {cell.execution_count}")
        extra = [key for key in RUNTIME_CELL_METADATA if key in cell.get("metadata", {})]
        if extra:
            dirty.append(f"cell {k} has run-time metadata {extra}")
    assert not dirty, (
        f"{path.name} is not stripped ({'; '.join(dirty)}): run `nbstripout {path.name}` "
        "before committing (or install the filter: `nbstripout --install`)"
    )


@pytest.mark.parametrize("path", ALL, ids=_ids(ALL))
def test_nbstripout_leaves_committed_notebook_unchanged(path: Path) -> None:
    """With the filter installed, committing an unchanged notebook produces no diff."""
    pytest.importorskip("nbstripout")
    out = subprocess.run(
        [sys.executable, "-m", "nbstripout", "-t", str(path)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    stripped, committed = json.loads(out), json.loads(path.read_text(encoding="utf-8"))
    for nb in (stripped, committed):  # nbstripout renumbers cell ids; ignore them
        for cell in nb["cells"]:
            cell.pop("id", None)
    assert stripped == committed, f"nbstripout would still change {path.name}"


def test_gitattributes_names_the_nbstripout_filter() -> None:
    lines = (ROOT / ".gitattributes").read_text(encoding="utf-8").splitlines()
    rules = [ln.split() for ln in lines if ln.strip() and not ln.lstrip().startswith("#")]
    assert any(r[0] == "notebooks/*.ipynb" and "filter=nbstripout" in r[1:] for r in rules)


@pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed")
def test_filter_is_harmless_when_nbstripout_is_not_installed(tmp_path: Path) -> None:
    """A fresh clone (CI) has the attribute but no filter driver: git must just work."""
    env = {
        **os.environ,
        "GIT_CONFIG_GLOBAL": os.devnull,  # no user-level nbstripout --install --global
        "GIT_CONFIG_NOSYSTEM": "1",
        "GIT_AUTHOR_NAME": "t",
        "GIT_AUTHOR_EMAIL": "t@example.invalid",
        "GIT_COMMITTER_NAME": "t",
        "GIT_COMMITTER_EMAIL": "t@example.invalid",
    }

    def git(*args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            ["git", *args], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60
        )

    assert git("init", "-q").returncode == 0
    shutil.copy(ROOT / ".gitattributes", tmp_path / ".gitattributes")
    (tmp_path / "notebooks").mkdir()
    nb = nbformat.v4.new_notebook(
        cells=[nbformat.v4.new_code_cell("1 + 1", execution_count=1, outputs=[])]
    )
    nb.cells[0].outputs = [
        nbformat.v4.new_output("execute_result", {"text/plain": "2"}, execution_count=1)
    ]
    target = tmp_path / "notebooks" / "x.ipynb"
    nbformat.write(nb, target)
    for args in (("add", "-A"), ("commit", "-qm", "x"), ("status", "--short")):
        r = git(*args)
        assert r.returncode == 0, f"git {' '.join(args)} failed: {r.stderr}"
        assert "error" not in r.stderr.lower(), r.stderr
    target.write_text(target.read_text(encoding="utf-8") + "\n", encoding="utf-8")
    for args in (("status", "--short"), ("diff", "--stat")):
        r = git(*args)
        assert r.returncode == 0 and "x.ipynb" in r.stdout, f"git {' '.join(args)}: {r.stderr}"
    # without the driver the notebook is committed as is: the stripped-check above catches it
    show = git("show", "HEAD:notebooks/x.ipynb")
    assert show.returncode == 0 and '"outputs": [\n' in show.stdout and '"2"' in show.stdout

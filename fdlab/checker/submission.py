"""Reading a submission: a ``.py`` file, or the code cells of a Jupyter notebook.

A submission is read as bytes by the checker and only those bytes reach the sandbox. A
symbolic link is refused (it could point at anything on the grader's disk), and so is
anything that is not a regular file or is larger than :data:`MAX_BYTES`. A notebook
(``.ipynb``, nbformat 4) becomes a Python file made of its code cells in order, with
IPython magics and shell lines (``%...``, ``!...``) commented out, so line numbers in
messages still point into the cells.
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
from pathlib import Path

from .registry import Exercise

__all__ = ["MAX_BYTES", "read_submission", "notebook_source", "find_submission", "sha256"]

MAX_BYTES = 2_000_000


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def notebook_source(data: bytes) -> str:
    """The code cells of a notebook as one Python source; ValueError if it is not one."""
    try:
        nb = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, ValueError):
        raise ValueError("the notebook is not valid JSON") from None
    cells = nb.get("cells") if isinstance(nb, dict) else None
    if not isinstance(cells, list):
        raise ValueError("the notebook has no cells (nbformat 4 expected)")
    parts = []
    for k, cell in enumerate(cells):
        if not isinstance(cell, dict) or cell.get("cell_type") != "code":
            continue
        src = cell.get("source", "")
        if isinstance(src, list):
            src = "".join(s for s in src if isinstance(s, str))
        if not isinstance(src, str):
            raise ValueError(f"cell {k} has no source text")
        lines = [
            f"# {line}" if line.lstrip().startswith(("%", "!")) else line
            for line in src.splitlines()
        ]
        parts.append(f"# --- notebook cell {k} ---\n" + "\n".join(lines))
    return "\n\n".join(parts) + "\n"


def read_submission(path: Path) -> tuple[bytes | None, str]:
    """``(Python source, "")`` or ``(None, one-line reason)``."""
    try:
        st = os.lstat(path)
    except OSError:
        return None, f"no file at {path}"
    if stat.S_ISLNK(st.st_mode):
        return None, f"{path.name} is a symbolic link: hand in the file itself"
    if not stat.S_ISREG(st.st_mode):
        return None, f"{path.name} is not a regular file"
    if st.st_size > MAX_BYTES:
        return None, f"{path.name} is larger than {MAX_BYTES // 1_000_000} MB"
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
        with os.fdopen(fd, "rb") as fh:
            data = fh.read(MAX_BYTES + 1)
    except OSError as exc:
        return None, f"cannot read {path.name}: {exc.strerror}"
    if path.suffix.lower() == ".ipynb":
        try:
            return notebook_source(data).encode("utf-8"), ""
        except ValueError as exc:
            return None, f"{path.name}: {exc}"
    return data, ""


def find_submission(folder: Path, ex: Exercise) -> Path | None:
    """The student's file of ``ex`` in ``folder``: the ``.py``, else the only ``.ipynb``.

    ``<stem>.ipynb`` (e.g. ``drive.ipynb``) is preferred when there are several notebooks.
    """
    py = folder / ex.student_file
    if os.path.lexists(py):
        return py
    nb = folder / (Path(ex.student_file).stem + ".ipynb")
    if os.path.lexists(nb):
        return nb
    try:
        notebooks = sorted(p for p in folder.iterdir() if p.suffix.lower() == ".ipynb")
    except OSError:
        return None
    return notebooks[0] if len(notebooks) == 1 else None

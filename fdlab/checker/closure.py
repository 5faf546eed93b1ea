"""Which fdlab modules an exercise's student may import, and the filtered copy of fdlab.

The student's process gets a copy of fdlab that holds only the modules the exercise
allows (``allow`` in its ``exercise.toml``) and the fdlab modules those import, found by
reading their source (every ``import`` statement, at any depth, absolute or relative). A
function that is not in the copy cannot be reached by any import route, nor read and
``exec``-ed: its file is not there. Packages of the copy get a small generated
``__init__.py`` that imports a submodule (or a name the real ``__init__`` re-exports from
one) only when it is asked for.
"""

from __future__ import annotations

import ast
from collections.abc import Iterable, Mapping
from pathlib import Path

__all__ = ["PACKAGE_ROOT", "module_file", "fdlab_imports", "closure", "filtered_copy"]

PACKAGE_ROOT = Path(__file__).resolve().parent.parent
"""The fdlab package folder (``.../fdlab``)."""

_TOP = "fdlab"


def module_file(name: str, root: Path = PACKAGE_ROOT) -> Path | None:
    """The source file of module ``name`` (``fdlab.x.y``), or None (packages give None)."""
    parts = name.split(".")
    if parts[0] != _TOP or len(parts) < 2:
        return None
    path = root.joinpath(*parts[1:]).with_suffix(".py")
    return path if path.is_file() else None


def _is_package(name: str, root: Path) -> bool:
    parts = name.split(".")
    return parts[0] == _TOP and root.joinpath(*parts[1:], "__init__.py").is_file()


def _as_module(name: str, root: Path) -> str | None:
    """``name`` if it is an fdlab module; its package's modules are handled by callers."""
    return name if module_file(name, root) is not None else None


def fdlab_imports(name: str, root: Path = PACKAGE_ROOT) -> set[str]:
    """The fdlab modules that module ``name`` imports anywhere in its source.

    ``from . import model`` counts as ``fdlab.model``; ``from .params import PAPER`` as
    ``fdlab.params``; importing a package counts as importing nothing (its generated
    ``__init__`` holds no code).
    """
    path = module_file(name, root)
    if path is None:
        raise ValueError(f"{name}: not an fdlab module (a file under {root})")
    tree = ast.parse(path.read_bytes(), str(path))
    package = name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == _TOP:
                    found.add(alias.name)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != _TOP:
                continue
            found.add(target)
            for alias in node.names:
                found.add(f"{target}.{alias.name}")
    return {m for m in (_as_module(f, root) for f in found) if m is not None}


def closure(allowed: Iterable[str], root: Path = PACKAGE_ROOT) -> frozenset[str]:
    """``allowed`` and every fdlab module they import, transitively.

    Raises ValueError for a name that is not an fdlab module file (a package, a typo).
    """
    todo = list(allowed)
    for name in todo:
        if module_file(name, root) is None:
            kind = "a package" if _is_package(name, root) else "not an fdlab module"
            raise ValueError(f"allow: {name!r} is {kind}; name modules (files) only")
    seen: set[str] = set()
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        todo.extend(fdlab_imports(name, root) - seen)
    return frozenset(seen)


def _reexports(package: str, root: Path, modules: frozenset[str]) -> dict[str, str]:
    """Names the real ``__init__`` (or its ``.pyi`` stub) imports from modules in the copy."""
    folder = root.joinpath(*package.split(".")[1:])
    out: dict[str, str] = {}
    for init in (folder / "__init__.py", folder / "__init__.pyi"):
        if not init.is_file():
            continue
        for node in ast.walk(ast.parse(init.read_bytes(), str(init))):
            if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module:
                source = f"{package}.{node.module}"
                if source in modules:
                    for alias in node.names:
                        out[alias.asname or alias.name] = source
    return out


_INIT = '''"""A filtered copy of {package} for a checked exercise: only some modules are here."""

import importlib as _importlib

_REEXPORTS = {reexports!r}


def __getattr__(name):
    if name in _REEXPORTS:
        return getattr(_importlib.import_module(_REEXPORTS[name]), name)
    try:
        return _importlib.import_module(__name__ + "." + name)
    except ModuleNotFoundError:
        raise AttributeError(
            f"module {{__name__!r}} has no attribute {{name!r}} (not available in this exercise)"
        ) from None
'''


def filtered_copy(
    modules: frozenset[str],
    dest: Path,
    *,
    root: Path = PACKAGE_ROOT,
    source: Mapping[Path, bytes] | None = None,
) -> list[Path]:
    """Write the modules (and generated package ``__init__`` files) under ``dest``.

    ``dest`` plays the role of site-packages: ``dest/fdlab/params.py`` etc. File bytes are
    taken from ``source`` (e.g. a verified snapshot) when it has them, else read from
    disk. Returns the files written.
    """
    written: list[Path] = []
    packages: set[str] = set()
    for name in sorted(modules):
        parts = name.split(".")
        for k in range(1, len(parts)):
            packages.add(".".join(parts[:k]))
        src = module_file(name, root)
        assert src is not None
        out = dest.joinpath(*parts).with_suffix(".py")
        out.parent.mkdir(parents=True, exist_ok=True)
        data = source.get(src) if source is not None else None
        out.write_bytes(src.read_bytes() if data is None else data)
        written.append(out)
    for package in sorted(packages):
        out = dest.joinpath(*package.split("."), "__init__.py")
        out.parent.mkdir(parents=True, exist_ok=True)
        text = _INIT.format(package=package, reexports=_reexports(package, root, modules))
        out.write_text(text, encoding="utf-8")
        written.append(out)
    return written

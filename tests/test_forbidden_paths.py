"""Every dotted path an exercise check hides (``FORBIDDEN``) names a real object.

A path that no longer resolves hides nothing: the reference would leak through its new
name. The checks are read as text (they are not importable as a package).
"""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

CHECKS = sorted(
    (Path(__file__).resolve().parents[1] / "fdlab" / "exercises_data").glob("*/check.py")
)


def forbidden(path: Path) -> tuple[str, ...]:
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.Assign) and any(
            getattr(t, "id", None) == "FORBIDDEN" for t in node.targets
        ):
            return tuple(ast.literal_eval(node.value))
    return ()


PATHS = [(c.parent.name, dotted) for c in CHECKS for dotted in forbidden(c)]


def test_the_checks_hide_something():
    assert len(PATHS) >= 20


@pytest.mark.parametrize(("exercise", "dotted"), PATHS)
def test_forbidden_path_resolves_to_a_callable_in_its_defining_module(exercise, dotted):
    module_name, _, name = dotted.rpartition(".")
    module = importlib.import_module(module_name)  # a current module, not a deprecated alias
    obj = getattr(module, name)
    assert callable(obj), f"{exercise}: {dotted}"
    assert obj.__module__ == module_name, f"{exercise}: {dotted} is defined in {obj.__module__}"

"""The public API documents itself: numpydoc docstrings, units, runnable examples, the paper.

Modelled on python-control's ``control/tests/docstrings_test.py``: every public function
and class of every public module (the names of its ``__all__`` that it defines) is parsed
with ``numpydoc.docscrape`` and must

* have a docstring that numpydoc can parse;
* document every parameter of its signature (a dataclass: every field it is built from,
  under ``Parameters`` or ``Attributes``; a class's public methods likewise), and
  document no parameter it does not have;
* give the unit of every numeric parameter in brackets (``[A]``, ``[s]``, ``[–]`` when
  dimensionless): a parameter whose type says float, array_like or ndarray.

Each ``Examples`` section holds doctests, and they pass. A module that writes the paper's
equations (it cites ``eq.``/``eqs.``) cites the paper in a ``References`` section of its
module docstring.

The test is parametrised per module. ``KNOWN`` lists, per module, the objects that do not
comply yet (explicitly, by name): the list only shrinks. An entry that complies fails the
test until it is removed, so a fix cannot go unnoticed.
"""

from __future__ import annotations

import doctest
import importlib
import inspect
import re
import warnings
from dataclasses import fields, is_dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

import numpydoc.docscrape as npd
import pytest

ROOT = Path(__file__).resolve().parent.parent
PAPER_CITATION = "Rodriguez, Martinez & Bérenguer"

CORE = ["fdlab.params", "fdlab.inputs", "fdlab.model", "fdlab.simulation", "fdlab.analysis"]
SUBPACKAGES = ("fleet", "linear", "estimation", "reliability", "loop", "paper", "plots", "data")


def _public_modules() -> list[str]:
    out = list(CORE) + ["fdlab.cli"]
    for sub in SUBPACKAGES:
        for path in sorted((ROOT / "fdlab" / sub).glob("*.py")):
            if not path.name.startswith("_"):
                out.append(f"fdlab.{sub}.{path.stem}")
    return out


MODULES = _public_modules()

# Objects that do not comply yet, per module (each owner removes its entries as it fixes
# them). Everything of the core, fdlab.linear, fdlab.paper.claims/report, the core plots
# and the command line complies.
KNOWN: dict[str, set[str]] = {}

NUMERIC = re.compile(r"\b(float|array_like|array-like|ndarray)\b", re.IGNORECASE)
UNIT = re.compile(r"\[[^\]]+\]")


def _import(module_name: str) -> ModuleType:
    with warnings.catch_warnings():  # an old import path inside is not this test's concern
        warnings.simplefilter("ignore", DeprecationWarning)
        return importlib.import_module(module_name)


def _parse(obj: Any) -> npd.NumpyDocString | None:
    doc = inspect.getdoc(obj)
    if not doc:
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # numpydoc warns on sections it does not know
        return npd.NumpyDocString(doc)


def _documented(doc: npd.NumpyDocString, sections: tuple[str, ...]) -> dict[str, Any]:
    out = {}
    for section in sections:
        for param in doc[section]:
            for name in param.name.split(","):
                out[name.strip().lstrip("*")] = param
    return out


def _signature_names(obj: Any) -> list[str]:
    if isinstance(obj, type):
        if is_dataclass(obj):
            return [f.name for f in fields(obj) if f.init and not f.name.startswith("_")]
        if "__init__" not in vars(obj) or getattr(obj, "_is_protocol", False):
            return []  # a protocol, or a subclass built as its base is: nothing of its own
        obj = obj.__init__
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return []
    return [
        name
        for name, par in sig.parameters.items()
        if name not in ("self", "cls")
        and not name.startswith("_")
        and par.kind is not inspect.Parameter.VAR_KEYWORD  # documented where they go
    ]


def problems_of(obj: Any, qualname: str) -> list[str]:
    """What is wrong with the docstring of one function, method or class."""
    doc = _parse(obj)
    if doc is None:
        return [f"{qualname}: no docstring"]
    is_class = isinstance(obj, type)
    sections = (
        ("Parameters", "Other Parameters", "Attributes")
        if is_class
        else (
            "Parameters",
            "Other Parameters",
        )
    )
    documented = _documented(doc, sections)
    wanted = _signature_names(obj)
    out = [f"{qualname}: parameter {n!r} not documented" for n in wanted if n not in documented]
    if not is_class:
        extra = set(documented) - set(wanted)
        has_var = any(
            p.kind in (inspect.Parameter.VAR_KEYWORD, inspect.Parameter.VAR_POSITIONAL)
            for p in inspect.signature(obj).parameters.values()
        )
        if not has_var:
            out += [f"{qualname}: documents {n!r}, which it does not take" for n in sorted(extra)]
    for name in wanted:
        param = documented.get(name)
        if param is None or not NUMERIC.search(param.type):
            continue
        if not (UNIT.search(param.type) or UNIT.search(" ".join(param.desc))):
            out.append(f"{qualname}: numeric parameter {name!r} gives no unit in brackets")
    return out


def _members(module: ModuleType) -> list[tuple[str, Any]]:
    out = []
    for name in getattr(module, "__all__", []):
        obj = getattr(module, name)
        if not (inspect.isfunction(obj) or inspect.isclass(obj)):
            continue
        if getattr(obj, "__module__", None) != module.__name__:
            continue  # re-exported: checked where it is defined
        out.append((name, obj))
    return out


def module_problems(module: ModuleType) -> dict[str, list[str]]:
    """Problems per public object of ``module`` (objects without problems are absent)."""
    out: dict[str, list[str]] = {}
    for name, obj in _members(module):
        found = problems_of(obj, name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for meth_name, meth in vars(obj).items():
                if meth_name.startswith("_") or not inspect.isfunction(meth):
                    continue
                found += problems_of(meth, f"{name}.{meth_name}")
        if found:
            out[name] = found
    return out


@pytest.mark.parametrize("module_name", MODULES)
def test_parameters_are_documented_with_units(module_name: str) -> None:
    module = _import(module_name)
    found = module_problems(module)
    known = KNOWN.get(module_name, set())
    new = {name: p for name, p in found.items() if name not in known}
    assert not new, "\n".join(line for lines in new.values() for line in lines)
    fixed = sorted(known - set(found))
    assert not fixed, f"{module_name}: now documented, remove from KNOWN: {fixed}"


def _examples(module: ModuleType) -> list[tuple[str, Any]]:
    out: list[tuple[str, Any]] = [(module.__name__, module)]
    for name, obj in _members(module):
        out.append((name, obj))
        if inspect.isclass(obj):
            out += [
                (f"{name}.{m}", f)
                for m, f in vars(obj).items()
                if not m.startswith("_") and inspect.isfunction(f)
            ]
    return [(n, o) for n, o in out if (d := _parse(o)) is not None and d["Examples"]]


@pytest.mark.parametrize("module_name", MODULES)
def test_every_examples_section_is_a_passing_doctest(module_name: str) -> None:
    module = _import(module_name)
    finder = doctest.DocTestFinder(recurse=False)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for name, obj in _examples(module):
        tests = finder.find(obj, name, module=module, globs=dict(vars(module)))
        assert tests and tests[0].examples, f"{module_name}.{name}: Examples without doctests"
        for test in tests:
            result = runner.run(test, out=lambda _s: None)
            assert result.failed == 0, f"{module_name}.{name}: {result.failed} doctest(s) fail"


def _writes_equations(module_name: str) -> bool:
    path = ROOT / (module_name.replace(".", "/") + ".py")
    return bool(re.search(r"\beqs?\. \d", path.read_text(encoding="utf-8")))


# Modules that write the paper's equations but do not cite it yet (shrinks like KNOWN).
UNCITED: set[str] = set()


@pytest.mark.parametrize("module_name", [m for m in MODULES if _writes_equations(m)])
def test_modules_writing_the_paper_equations_cite_it(module_name: str) -> None:
    doc = _parse(_import(module_name))
    cited = doc is not None and PAPER_CITATION in " ".join(doc["References"])
    if module_name in UNCITED:
        assert not cited, f"{module_name} cites the paper now: remove it from UNCITED"
    else:
        assert cited, f"{module_name}: cite the paper under References"

"""The public face: ``import fdlab as fd``, lazily loaded, one stub per package.

Each package's ``__init__.pyi`` is what ``lazy_loader.attach_stub`` reads at run time and
what editors and type checkers read for completion; it must list every module's
``__all__`` (subpackages) or the curated core (the top level). Regenerate the stubs with
``python tests/test_namespace.py`` after changing an ``__all__``.
"""

from __future__ import annotations

import ast
import importlib
import json
import subprocess
import sys
import types
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PKG = ROOT / "fdlab"

SUBPACKAGES = ("fleet", "linear", "estimation", "reliability", "loop", "paper", "data", "plots")
"""Domain subpackages: each re-exports the ``__all__`` of every public module it holds."""
MODULES = ("params", "inputs", "model", "simulation", "analysis", "prose", "experiments")
"""Flat modules of the core (importable as ``fd.<name>``)."""
CORE = {
    "params": (
        "WearLaw",
        "LinearWear",
        "ExponentialWear",
        "DriveParams",
        "PAPER",
        "DRIVE_FIELDS",
        "WEAR_FIELDS",
        "SETTABLE_FIELDS",
    ),
    "inputs": (
        "Schedule",
        "PiecewiseSchedule",
        "CycleSource",
        "DutyCycle",
        "FIG10",
        "ExponentialSquare",
        "step",
        "square",
        "ramp",
        "from_arrays",
    ),
    "model": (
        "STATE_NAMES",
        "rhs",
        "jacobian",
        "steady_state",
        "quasi_steady_wear_rate",
        "signals",
        "slip_speed",
        "contact_force",
        "power_motor",
        "power_contact",
        "efficiency",
    ),
    "simulation": ("simulate", "SimulationResult", "SolverStats"),
    "checker.checkpoint": ("checkpoint",),
}
"""The names ``fd.<name>`` gives directly (the rest is one level down, ``fd.model.rhs``)."""
HEAVY = ("numpy", "scipy", "control", "filterpy", "matplotlib")


def module_all(path: Path) -> list[str]:
    """The literal ``__all__`` of a module file (without importing it)."""
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.Assign) and any(
            getattr(t, "id", None) == "__all__" for t in node.targets
        ):
            return list(ast.literal_eval(node.value))
    raise AssertionError(f"{path} has no literal __all__")


def public_modules(package: str) -> list[Path]:
    return sorted(p for p in (PKG / package).glob("*.py") if not p.name.startswith("_"))


def _import_lines(entries: list[tuple[str, list[str]]], modules: list[str]) -> list[str]:
    # ``name as name``: the stub convention for an explicit re-export (PEP 484), so the
    # stub needs no ``__all__`` of its own that would repeat every module's
    first = f"from . import {', '.join(f'{m} as {m}' for m in modules)}"
    if len(first) > 100:
        first = "from . import (\n" + "".join(f"    {m} as {m},\n" for m in modules) + ")"
    lines = [first]
    for mod, names in entries:
        body = "".join(f"    {n} as {n},\n" for n in names)
        lines.append(f"from .{mod} import (\n{body})")
    return lines


def expected_stub(package: str | None) -> str:
    """Text of ``fdlab/<package>/__init__.pyi`` (``None``: the top level)."""
    if package is None:
        modules = sorted(MODULES + SUBPACKAGES)
        entries = [(m, list(names)) for m, names in CORE.items()]
        doc = '"""Type stub of ``fdlab`` (read by lazy_loader at run time)."""'
        extra = ["", "__version__: str"]
    else:
        paths = public_modules(package)
        modules = [p.stem for p in paths]
        entries = [(p.stem, module_all(p)) for p in paths]
        doc = f'"""Type stub of ``fdlab.{package}`` (read by lazy_loader at run time)."""'
        extra = []
    lines = [doc, "", *_import_lines(entries, modules), *extra]
    return "\n".join(lines) + "\n"


def stub_path(package: str | None) -> Path:
    return (PKG if package is None else PKG / package) / "__init__.pyi"


# --- the stubs ------------------------------------------------------------------------
@pytest.mark.parametrize("package", [None, *SUBPACKAGES])
def test_stub_lists_every_public_name(package):
    assert stub_path(package).read_text(encoding="utf-8") == expected_stub(package), (
        "stale stub: run `python tests/test_namespace.py`"
    )


@pytest.mark.parametrize("package", SUBPACKAGES)
def test_no_name_is_exported_by_two_modules_of_a_subpackage(package):
    seen: dict[str, str] = {}
    for path in public_modules(package):
        for name in module_all(path):
            assert name not in seen, f"{package}: {name} in {seen.get(name)} and {path.stem}"
            seen[name] = path.stem


# --- the namespace at run time -------------------------------------------------------
def _fresh(code: str) -> dict:
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


def test_import_fdlab_loads_no_heavy_library():
    code = (
        "import json, sys\nimport fdlab as fd\nfd.__all__, fd.__version__\n"
        f"print(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))"
    )
    assert _fresh(code) == []


def test_cli_help_loads_no_heavy_library():
    code = (
        "import contextlib, io, json, sys\nfrom fdlab.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n    rc = main(['--help'])\n"
        f"print(json.dumps([rc] + [m for m in {HEAVY!r} if m in sys.modules]))"
    )
    assert _fresh(code) == [0]


def test_fd_simulate_is_the_simulator_function_in_a_fresh_interpreter():
    code = (
        "import json\nimport fdlab as fd\n"
        "res = fd.simulate(fd.inputs.square(20.0, 10_000.0, 10.0), fd.PAPER)\n"
        "print(json.dumps([res.failure_time_h, type(fd.simulate).__name__]))"
    )
    failure_h, kind = _fresh(code)
    assert kind == "function"
    # 96.505 h; the adaptive solver's path over 35 cycles differs across CPUs and numpy/scipy
    # builds by ~2e-7 relative (96.5051671 to 96.5052007 seen), far inside its tolerance
    assert failure_h == pytest.approx(96.50519, rel=1e-6)


def test_all_names_the_whole_library():
    import fdlab as fd

    assert len(fd.__all__) >= 40
    assert set(SUBPACKAGES) | set(MODULES) <= set(fd.__all__)
    for name in fd.__all__:
        assert getattr(fd, name) is not None


@pytest.mark.parametrize("package", SUBPACKAGES)
def test_subpackage_reexports_resolve_to_the_defining_module(package):
    pkg = importlib.import_module(f"fdlab.{package}")
    for path in public_modules(package):
        mod = importlib.import_module(f"fdlab.{package}.{path.stem}")
        for name in module_all(path):
            assert getattr(pkg, name) is getattr(mod, name), f"fdlab.{package}.{name}"


def test_version_comes_from_the_distribution_metadata():
    from importlib.metadata import version

    import fdlab as fd

    assert fd.__version__ == version("fdlab")


def test_unknown_attribute_raises_attribute_error():
    import fdlab as fd

    with pytest.raises(AttributeError):
        fd.no_such_name  # noqa: B018
    assert isinstance(fd.linear, types.ModuleType)


if __name__ == "__main__":  # regenerate the stubs
    for pkg in (None, *SUBPACKAGES):
        stub_path(pkg).write_text(expected_stub(pkg), encoding="utf-8")
        print("wrote", stub_path(pkg).relative_to(ROOT))

"""The exercises: their declarations resolve, no allowed module leads to a reference, the
checks name fdlab only through their declaration, no solution ships, the copies in
``exercises/`` are in sync, and the self-test (pristine fails, solution passes) holds."""

from __future__ import annotations

import ast
import importlib
import json
import os
import shutil
import subprocess
import sys
import tomllib
import zipfile

import numpy as np
import pytest
from checker_helpers import ROOT, SOLUTIONS, needs_namespaces, solution_path, write

from fdlab import _compat
from fdlab.checker import closure, registry, sandbox
from fdlab.checker.checking import (
    Session,
    allowed_modules,
    check_in_process,
    load_check,
    self_test,
)

EXERCISES = registry.EXERCISES


@pytest.mark.parametrize("ex", EXERCISES, ids=registry.names())
def test_every_dotted_path_an_exercise_names_resolves(ex):
    for name in ex.allow:
        importlib.import_module(name)
    ref = ex.resolve()
    for name, path in ex.references + ex.tools:
        assert getattr(ref, name) is registry.resolve_dotted(path)
    assert ex.dotted_paths and all(p.startswith("fdlab.") for p in ex.dotted_paths)


@pytest.mark.parametrize("ex", EXERCISES, ids=registry.names())
def test_every_dotted_path_names_a_current_module(ex):
    """A deprecated alias (fdlab._compat) would let the reference leak under its new name."""
    for path in ex.allow:
        assert path not in _compat.TABLE, (ex.name, path)
    for _name, path in ex.references + ex.tools:
        module = path.rpartition(".")[0]
        assert module not in _compat.TABLE and closure.module_file(module), (ex.name, path)
        obj = registry.resolve_dotted(path)
        if callable(obj) and not isinstance(obj, type(sys)):
            assert obj.__module__ == module, f"{ex.name}: {path} is defined in {obj.__module__}"


@pytest.mark.parametrize("ex", EXERCISES, ids=registry.names())
def test_no_allowed_module_leads_to_a_reference_the_check_uses(ex):
    modules = allowed_modules(ex)
    assert set(ex.allow) <= modules
    for name, path in ex.references:
        obj = registry.resolve_dotted(path)
        home = path.rpartition(".")[0]
        assert home not in modules, (name, path)
        assert getattr(obj, "__module__", home) not in modules, (name, path)
        for mod in modules:
            namespace = vars(importlib.import_module(mod))
            assert all(v is not obj for v in namespace.values()), (name, path, mod)


@pytest.mark.parametrize("ex", EXERCISES, ids=registry.names())
def test_a_check_names_fdlab_only_through_its_declaration(ex):
    tree = ast.parse(ex.check_file.read_bytes())
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            names = [node.module or ""]
        else:
            assert not (isinstance(node, ast.Name) and node.id in ("importlib", "__import__"))
            continue
        for name in names:
            top = name.split(".")[0]
            assert top != "fdlab" or name.startswith("fdlab.checker"), (ex.name, name)


def test_the_closure_follows_every_import_and_refuses_what_is_not_a_module():
    assert closure.closure(["fdlab.simulation"]) == {
        "fdlab.simulation",
        "fdlab.model",
        "fdlab.inputs",
        "fdlab.params",
        "fdlab._choices",
        "fdlab._cycles",
        "fdlab._docs",
        "fdlab._errors",
    }
    assert closure.fdlab_imports("fdlab.inputs") == {
        "fdlab.params",
        "fdlab._choices",
        "fdlab._cycles",
    }
    with pytest.raises(ValueError, match="is a package"):
        closure.closure(["fdlab.checker"])
    with pytest.raises(ValueError, match="not an fdlab module"):
        closure.closure(["fdlab.no_such_module"])


def test_the_filtered_copy_holds_only_the_closure(tmp_path):
    modules = closure.closure(["fdlab.inputs"])
    closure.filtered_copy(modules, tmp_path)
    files = sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*.py"))
    assert files == [
        "fdlab/__init__.py",
        "fdlab/_choices.py",
        "fdlab/_cycles.py",
        "fdlab/_errors.py",
        "fdlab/inputs.py",
        "fdlab/params.py",
    ]
    site = sorted({os.path.dirname(h) for h, _n in sandbox.site_folders()})
    code = (
        f"import sys; sys.path[:0] = [{str(tmp_path)!r}]; sys.path += {site!r}; import fdlab; "
        "print(fdlab.PAPER.B1, fdlab.inputs.step(1.0) is not None); "
        "import importlib.util; print(importlib.util.find_spec('fdlab.model'))"
    )
    out = subprocess.run([sys.executable, "-I", "-S", "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split()[1:] == ["True", "None"]


def test_the_filtered_copy_serves_the_public_names_without_lazy_loader(tmp_path):
    """``import fdlab as fd; fd.simulate(...)`` works in the copy, whose generated
    ``__init__`` needs neither lazy_loader (blocked here) nor fdlab._compat (not copied)."""
    allowed = ["fdlab.params", "fdlab.inputs", "fdlab.simulation"]
    closure.filtered_copy(closure.closure(allowed), tmp_path)
    site = sorted({os.path.dirname(h) for h, _n in sandbox.site_folders()})
    code = (
        f"import sys; sys.path[:0] = [{str(tmp_path)!r}]; sys.path += {site!r}\n"
        "sys.modules['lazy_loader'] = None  # import lazy_loader now raises ImportError\n"
        "import importlib.util, fdlab as fd\n"
        "life = fd.simulate(fd.inputs.step(20.0), fd.PAPER).failure_time_h\n"
        "gone = [m for m in ('fdlab._compat', 'fdlab.analysis', 'fdlab.fleet')"
        " if importlib.util.find_spec(m) is not None]\n"
        "print(round(life, 3), fd.simulate is fd.simulation.simulate, gone)"
    )
    out = subprocess.run([sys.executable, "-I", "-S", "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["300.003", "True", "[]"]


@needs_namespaces
def test_the_allowed_modules_import_inside_the_sandbox(tmp_path):
    probes = {}
    for ex in EXERCISES:
        probes.setdefault(allowed_modules(ex), ex)
    session = Session(tuple(probes.values()), hash_libraries=False)
    for modules, ex in probes.items():
        code = f"import importlib\nfor m in {sorted(modules)!r}:\n    importlib.import_module(m)\n"
        code += "print('imported', len(" + repr(sorted(modules)) + "))\n"
        r = session.check(ex, write(tmp_path / ex.name, code, ex.student_file), seed=0)
        assert f"imported {len(modules)}" in r.output, (ex.name, r.message, r.output)


def test_no_reference_solution_ships_in_the_package():
    package = ROOT / "fdlab"
    assert not [p for p in package.rglob("solution*.py")]
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert pyproject["tool"]["setuptools"]["packages"]["find"]["include"] == ["fdlab*"]
    for ex in EXERCISES:
        assert solution_path(ex).is_file(), ex.name
        assert not (ex.data_dir / "solution.py").exists()


@pytest.mark.slow
def test_the_wheel_holds_no_solution_and_no_teacher_folder(tmp_path):
    src = tmp_path / "src"  # a clean copy: no stale build/ folder can add files
    skip = shutil.ignore_patterns(".git", ".venv", "build", "dist", "*.egg-info", "__pycache__")
    shutil.copytree(ROOT, src, ignore=skip)
    out = tmp_path / "wheel"
    proc = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(src), "--no-deps", "-q", "-w", str(out)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    (wheel,) = out.glob("fdlab-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert any(n.endswith("01-rhs-and-powers/check.py") for n in names)
    assert not [n for n in names if "/solution" in n or n.startswith("teacher/")]
    for ex in EXERCISES:
        solution = solution_path(ex).read_bytes()
        assert all(zipfile.ZipFile(wheel).read(n) != solution for n in names if n.endswith(".py"))


def test_every_exercise_folder_is_complete_registered_and_in_sync():
    repo_exercises = ROOT / "exercises"
    folders = sorted(p.name for p in registry.DATA_DIR.iterdir() if p.is_dir())
    assert sorted(registry.ORDER) == folders == sorted(registry.names())
    notebooks = {ex.notebook for ex in EXERCISES}
    assert {f"0{k}" for k in range(1, 8)} <= {n[:2] for n in notebooks}
    for ex in EXERCISES:
        for f in ("README.md", "hints.md", ex.student_file, "check.py", "exercise.toml"):
            assert (ex.data_dir / f).is_file(), (ex.name, f)
        assert "TODO" in ex.pristine.read_text(encoding="utf-8")
        for f in ("README.md", "hints.md", ex.student_file):
            assert (repo_exercises / ex.name / f).read_bytes() == (ex.data_dir / f).read_bytes()


def test_a_malformed_declaration_is_a_one_line_error(tmp_path):
    folder = tmp_path / "99-broken"
    folder.mkdir()
    (folder / "exercise.toml").write_text('title = "x"\n', encoding="utf-8")
    with pytest.raises(ValueError, match="missing key 'student_file'"):
        registry.load_exercise(folder)
    (folder / "exercise.toml").write_text(
        'student_file = "a.py"\nnotebook = "n"\ntitle = "t"\nallow = ["numpy"]\n',
        encoding="utf-8",
    )
    with pytest.raises(ValueError, match="not an fdlab dotted path"):
        registry.load_exercise(folder)


def test_self_test_passes():
    rows = self_test(solutions=SOLUTIONS, seed=11)
    bad = [
        (r.name, r.pristine.status, r.solution.status, r.solution.message) for r in rows if not r.ok
    ]
    assert not bad
    assert len(rows) == len(EXERCISES) >= 14


@pytest.mark.parametrize("name", ["01-rhs-and-powers", "04-poles-along-wear"])
def test_an_in_process_check_judges_exactly_as_the_sandbox(tmp_path, name):
    """The same source, run in the caller's process and in the sandbox: the same verdict."""
    ex = registry.get(name)
    check, ref = load_check(ex)
    func = check.probe(np.random.default_rng(0), ref)[0].func  # the first function called
    right = solution_path(ex).read_text(encoding="utf-8")
    wrong = right + f"\n\ndef {func}(*a, **k):\n    return 0.0\n"
    session = Session((ex,), hash_libraries=False)
    for k, source in enumerate((right, wrong)):
        namespace: dict = {"__name__": "submission"}
        exec(compile(source, ex.student_file, "exec"), namespace)
        inproc = check_in_process(ex, namespace, seed=4)
        assert inproc.isolation == "none"
        boxed = session.check(ex, write(tmp_path / str(k), source, ex.student_file), seed=4)
        assert [(c.name, c.status, c.points) for c in inproc.checks] == [
            (c.name, c.status, c.points) for c in boxed.checks
        ]
        assert inproc.status == boxed.status == ("pass" if k == 0 else "fail")


def test_the_readme_quotes_the_grading_benchmark_as_measured():
    """The teacher section's figures are markers into grading.json (test_readme_figures
    checks each value); the run they come from was isolated and within its limits."""
    doc = json.loads((ROOT / "benchmarks" / "results" / "grading.json").read_text())
    data = doc["figures"]
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert doc["command"].startswith("python benchmarks/bench_grading.py")
    assert data["isolation"]["mode"] == "namespaces"
    assert data["batch_wall_s"] <= data["limits"]["batch_wall_s"]
    assert data["isolation_overhead"]["overhead_s"] <= data["limits"]["overhead_s"]
    assert data["checks"] == data["students"] * data["exercises"]
    assert data["checks"] + data["written_answers"] == sum(data["statuses"].values())
    assert data["statuses"]["manual"] == data["written_answers"]
    quoted = (
        "students",
        "exercises",
        "checks",
        "written_answers",
        "class.honest",
        "class.pristine",
        "class.wrong",
        "class.cheat",
        "jobs",
        "batch_wall_min",
        "seconds_per_check",
        "isolation_overhead.overhead_s",
        "isolation_overhead.median_namespaces_s",
        "isolation_overhead.median_process_s",
        "isolation_overhead.runs_each",
        "isolation_overhead.launch.overhead_s",
        "machine.load_average_before.0",
        "date_utc",
    )
    for key in quoted:
        assert f"<!--fig grading {key} " in readme, key

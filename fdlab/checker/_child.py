"""The student process: import the student's module, call its functions, write the values.

Run by :mod:`fdlab.checker.runner` as ``python -I -B _child.py SPEC.json``, with stdin
closed, resource limits set, and the working directory a fresh temporary folder. The spec
holds the student's file, the calls to make (inputs only, never a reference value), the
reference functions to hide, and where to write the results. The parent compares.

Results file: ``{"fatal": reason}`` when the module could not be used at all, else
``{"results": [{"key", "ok", "value" | "error"}, ...]}``. The process ends with
``os._exit(0)`` right after writing, so no student ``atexit`` hook runs after it.
"""

import importlib
import importlib.abc
import importlib.machinery
import importlib.util
import json
import os
import sys


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    if len(text) > 200:
        text = text[:197] + "..."
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def _write(path: str, obj: dict) -> None:
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as fh:
        json.dump(obj, fh)
    os.replace(tmp, path)


def _stub(dotted: str):
    def stub(*args, **kwargs):
        raise RuntimeError(
            f"{dotted} is the reference for this exercise: write your own (the checker hides it)"
        )

    return stub


class _Hide(importlib.abc.MetaPathFinder):
    """Stub the hidden functions of a module when (if ever) the student imports it."""

    def __init__(self, pending: dict) -> None:
        self.pending = pending

    def find_spec(self, name, path, target=None):
        if name not in self.pending:
            return None
        spec = importlib.machinery.PathFinder.find_spec(name, path)
        if spec is None or spec.loader is None or not hasattr(spec.loader, "exec_module"):
            return spec
        attrs, run = self.pending.pop(name), spec.loader.exec_module

        def exec_module(module) -> None:
            run(module)
            for attr in attrs:
                setattr(module, attr, _stub(f"{name}.{attr}"))

        spec.loader.exec_module = exec_module
        return spec


def _forbid(names: list) -> None:
    """Hide reference functions: now if their module is loaded, else when it is imported."""
    pending: dict = {}
    for dotted in names:
        module_name, _, attr = dotted.rpartition(".")
        module = sys.modules.get(module_name)
        if module is not None:
            setattr(module, attr, _stub(dotted))
        else:
            pending.setdefault(module_name, []).append(attr)
    if pending:
        sys.meta_path.insert(0, _Hide(pending))


def _import_student(path: str, memory_mb: int):
    spec = importlib.util.spec_from_file_location("student_solution", path)
    if spec is None or spec.loader is None:
        return None, f"cannot import {os.path.basename(path)} (not a Python file?)"
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except SyntaxError as exc:
        return None, f"syntax error at line {exc.lineno}: {exc.msg}"
    except SystemExit as exc:
        return None, f"the module called sys.exit({exc.code!r}) while being imported"
    except MemoryError:
        return None, f"ran out of memory while being imported (limit {memory_mb} MB)"
    except ImportError as exc:
        return None, f"import error: {_one_line(exc)}"
    except BaseException as exc:  # noqa: BLE001 - any crash of student code is a verdict
        line = ""
        tb = exc.__traceback__
        while tb is not None:
            if tb.tb_frame.f_code.co_filename == path:
                line = f" (line {tb.tb_lineno})"
            tb = tb.tb_next
        return None, f"raised {_one_line(exc)} while being imported{line}"
    return module, None


def main() -> None:
    with open(sys.argv[1], encoding="utf-8") as fh:
        spec = json.load(fh)
    out = spec["results_path"]
    if spec.get("fdlab_root") and spec["fdlab_root"] not in sys.path:
        sys.path.append(spec["fdlab_root"])
    student = spec["student_path"]
    sys.path.insert(0, os.path.dirname(student))
    from fdlab.checker import protocol

    _forbid(spec.get("forbidden", []))
    module, fatal = _import_student(student, spec.get("memory_mb", 0))
    if fatal:
        _write(out, {"fatal": fatal})
        os._exit(0)
    results = []
    for call in spec["calls"]:
        key, name = call["key"], call["func"]
        func = getattr(module, name, None)
        if not callable(func):
            results.append({"key": key, "ok": False, "error": f"no function {name}() in the file"})
            continue
        try:
            args = protocol.decode(call.get("args", []))
            kwargs = protocol.decode(call.get("kwargs", {}))
            value = protocol.encode(func(*args, **kwargs))
        except SystemExit as exc:
            _write(out, {"fatal": f"{name}() called sys.exit({exc.code!r})"})
            os._exit(0)
        except MemoryError:
            limit = spec.get("memory_mb", 0)
            _write(out, {"fatal": f"{name}() ran out of memory (limit {limit} MB)"})
            os._exit(0)
        except protocol.UnencodableError as exc:
            results.append({"key": key, "ok": False, "error": f"{name}() returned {exc}"})
        except BaseException as exc:  # noqa: BLE001
            results.append({"key": key, "ok": False, "error": f"{name}() raised {_one_line(exc)}"})
        else:
            results.append({"key": key, "ok": True, "value": value})
    _write(out, {"results": results})
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)


if __name__ == "__main__":
    main()

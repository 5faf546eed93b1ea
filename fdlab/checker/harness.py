"""The student's side of a check: import the student's file, make the calls, send the values.

This file is copied, alone, into the sandbox and run as
``python -I -S -B harness.py SPEC.json RESULT_FD``; it imports only the standard library
and numpy, never the checker (which is not there). The spec holds the student's file,
the calls to make (inputs only, never a reference value), the import path and, when the
sandbox was entered as root, the unprivileged uid/gid to switch to before anything of the
student's runs. Results go to the file descriptor ``RESULT_FD`` as one JSON document:
``{"fatal": reason}`` when the file could not be used at all, else
``{"results": [{"key", "ok", "value" | "error"}, ...]}``. Values are converted to plain
numbers, strings, lists and tagged arrays here (:func:`to_plain`), so nothing of the
student's objects crosses the boundary: the checker parses text and validates it. The
process ends with ``os._exit(0)`` right after writing, so no student ``atexit`` hook runs,
and a process forked by the student's code never writes results (only the original pid
does).

The same :func:`run_calls` serves an in-process check (a notebook checkpoint), where the
functions come from the caller instead of a file.
"""

import importlib.util
import json
import os
import sys

__all__ = ["to_plain", "decode_inputs", "run_calls", "Unplain", "main"]

MAX_ELEMENTS = 2_000_000
MAX_DEPTH = 20
MAX_TEXT = 10_000

_exit = os._exit
_write = os.write
_getpid = os.getpid
_dumps = json.dumps


class Unplain(TypeError):
    """A value that cannot be turned into plain data (an arbitrary object, too large...)."""


def _one_line(exc: BaseException) -> str:
    try:
        text = " ".join(str(exc).split())
    except Exception:  # noqa: BLE001 - a student exception whose __str__ raises
        text = ""
    if len(text) > 200:
        text = text[:197] + "..."
    name = type(exc).__name__
    return f"{name}: {text}" if text else name


def to_plain(value, _depth=0, _budget=None):
    """``value`` as JSON-able plain data; raises :class:`Unplain`.

    Booleans, integers, floats (NaN and ±inf allowed), complex numbers, strings, lists and
    tuples (→ lists), dicts with string keys, and numpy arrays and scalars of a numeric
    or boolean dtype. Subclasses become their base type (an ``__eq__`` that lies is
    dropped); arrays become ``{"__array__": nested lists}`` or
    ``{"__complex__": [re, im]}``.
    """
    budget = [MAX_ELEMENTS] if _budget is None else _budget
    budget[0] -= 1
    if budget[0] < 0:
        raise Unplain(f"more than {MAX_ELEMENTS} values")
    if _depth > MAX_DEPTH:
        raise Unplain("nested too deeply")
    if value is None or value is True or value is False:
        return value
    np = sys.modules.get("numpy")
    if np is not None and isinstance(value, (np.ndarray, np.generic)):
        arr = np.array(value, copy=True, subok=False)
        if arr.size > budget[0]:
            raise Unplain(f"an array of {arr.size} elements is too large to check")
        budget[0] -= int(arr.size)
        if arr.dtype.kind == "c":
            if arr.ndim == 0:
                return {"__complex__": [float(arr.real), float(arr.imag)]}
            return {"__complex__": [arr.real.tolist(), arr.imag.tolist()]}
        if arr.dtype.kind == "b" and arr.ndim == 0:
            return bool(arr)
        if arr.dtype.kind in "iu" and arr.ndim == 0:
            return int(arr)
        if arr.dtype.kind in "biuf":
            if arr.ndim == 0:
                return float(arr)
            return {"__array__": arr.astype(float).tolist()}
        raise Unplain(f"an array of dtype {arr.dtype} cannot be checked")
    if isinstance(value, bool):
        return bool(value)
    if isinstance(value, int):
        out = int.__int__(value)
        if abs(out) > 2**1023:
            raise Unplain("an integer too large to check")
        return out
    if isinstance(value, float):
        return float.__float__(value)
    if isinstance(value, complex):
        return {"__complex__": [float(complex.__complex__(value).real), float(value.imag)]}
    if isinstance(value, str):
        text = str.__str__(value)
        if len(text) > MAX_TEXT:
            raise Unplain(f"a string of {len(text)} characters is too long to check")
        return text
    if isinstance(value, (list, tuple)):
        items = list.__iter__(value) if isinstance(value, list) else tuple.__iter__(value)
        return [to_plain(v, _depth + 1, budget) for v in items]
    if isinstance(value, dict):
        out_d = {}
        for k, v in dict.items(value):
            if not isinstance(k, str):
                raise Unplain("dict keys must be strings")
            out_d[str.__str__(k)] = to_plain(v, _depth + 1, budget)
        return out_d
    raise Unplain(f"a value of type {type(value).__name__} cannot be checked")


def decode_inputs(data):
    """The call arguments: tagged arrays, drives (``__params__``) and generators (``__rng__``)."""
    if isinstance(data, list):
        return [decode_inputs(v) for v in data]
    if isinstance(data, dict):
        if len(data) == 1:
            ((tag, v),) = data.items()
            if tag == "__array__":
                import numpy as np

                return np.asarray(v, dtype=float)
            if tag == "__complex__":
                import numpy as np

                re, im = v
                if isinstance(re, (int, float)):
                    return complex(re, im)
                return np.asarray(re, dtype=float) + 1j * np.asarray(im, dtype=float)
            if tag == "__params__":
                from fdlab.params import DRIVE_FIELDS, DriveParams, LinearWear

                return DriveParams(
                    **{k: v[k] for k in DRIVE_FIELDS}, wear=LinearWear(b=v["b"], m=v["m"])
                )
            if tag == "__rng__":
                import numpy as np

                return np.random.default_rng(int(v))
        return {k: decode_inputs(v) for k, v in data.items()}
    return data


def run_calls(namespace, calls, memory_mb=0):
    """Make ``calls`` on ``namespace`` (a module or a mapping of functions).

    Returns ``(results, fatal)``: one entry per call, or a one-line reason when a call
    ended the run (``sys.exit`` or running out of memory).
    """
    results = []
    for call in calls:
        key, name = call["key"], call["func"]
        if isinstance(namespace, dict):
            func = namespace.get(name)
        else:
            func = getattr(namespace, name, None)
        if not callable(func):
            results.append({"key": key, "ok": False, "error": f"no function {name}() in the file"})
            continue
        try:
            args = decode_inputs(call.get("args", []))
            kwargs = decode_inputs(call.get("kwargs", {}))
            value = to_plain(func(*args, **kwargs))
        except SystemExit as exc:
            return results, f"{name}() called sys.exit({exc.code!r})"
        except MemoryError:
            return results, f"{name}() ran out of memory (limit {memory_mb} MB)"
        except Unplain as exc:
            results.append({"key": key, "ok": False, "error": f"{name}() returned {exc}"})
        except BaseException as exc:  # noqa: BLE001 - any crash of student code is a verdict
            results.append({"key": key, "ok": False, "error": f"{name}() raised {_one_line(exc)}"})
        else:
            results.append({"key": key, "ok": True, "value": value})
    return results, ""


def _import_student(path, memory_mb):
    name = os.path.splitext(os.path.basename(path))[0]
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        return None, f"cannot import {os.path.basename(path)} (not a Python file?)"
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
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


class _Sender:
    """Write the one results document, from the original process only, then end it."""

    def __init__(self, fd):
        self.fd = fd
        self.pid = _getpid()

    def send(self, obj):
        if _getpid() != self.pid:  # a process the student's code forked
            _exit(0)
        try:
            data = _dumps(obj, allow_nan=True).encode("utf-8")
        except (TypeError, ValueError):
            data = b'{"fatal": "the results could not be written"}'
        try:
            view = memoryview(data)
            while view:
                view = view[_write(self.fd, view) :]
        except OSError:
            pass
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except Exception:  # noqa: BLE001, S110 - the student's streams
                pass
        _exit(0)


def _become(drop):
    """Switch to the unprivileged uid/gid and clear every capability set.

    Leaving root empties the permitted and effective sets; the inheritable set, which the
    launcher left holding the two capabilities needed for the switch, is emptied here.
    """
    import ctypes

    uid, gid = int(drop["uid"]), int(drop["gid"])
    os.setgroups([])
    os.setresgid(gid, gid, gid)
    os.setresuid(uid, uid, uid)
    libc = ctypes.CDLL(None, use_errno=True)
    header = (ctypes.c_uint32 * 2)(0x20080522, 0)  # _LINUX_CAPABILITY_VERSION_3, this thread
    empty = (ctypes.c_uint32 * 6)()
    if libc.capset(header, empty) != 0 or libc.capget(header, empty) != 0 or any(empty):
        raise SystemExit("fdlab harness: could not clear the capability sets")
    if os.getuid() != uid or os.geteuid() != uid or os.getgid() != gid:
        raise SystemExit("fdlab harness: could not drop privileges")


def main():
    with open(sys.argv[1], encoding="utf-8") as fh:
        spec = json.load(fh)
    sender = _Sender(int(sys.argv[2]))
    with open(spec["submission"], "rb") as fh:
        source = fh.read()
    if spec.get("drop"):
        _become(spec["drop"])
    if spec.get("nproc"):
        import resource

        n = int(spec["nproc"])
        resource.setrlimit(resource.RLIMIT_NPROC, (n, n))
    scratch = spec["scratch"]
    sys.path[:] = [scratch, spec["lib"], *[p for p in sys.path if p], *spec.get("site", [])]
    student = os.path.join(scratch, spec["student_file"])
    with open(student, "wb") as fh:
        fh.write(source)
    os.chdir(scratch)
    memory_mb = spec.get("memory_mb", 0)
    import numpy  # noqa: F401 - for the inputs' arrays, before any student code

    module, fatal = _import_student(student, memory_mb)
    if fatal:
        sender.send({"fatal": fatal})
    results, fatal = run_calls(module, spec["calls"], memory_mb)
    sender.send({"fatal": fatal} if fatal else {"results": results})


if __name__ == "__main__":
    main()

"""Run a student's module in a sandboxed subprocess and collect the values it computes.

The child (:mod:`fdlab.checker._child`) gets stdin closed, a fresh temporary working
directory, a minimal environment, its own session (so the whole process group can be
killed), and ``resource`` limits set in ``preexec_fn``: CPU time, address space (memory),
file size and no core dumps. The parent enforces a wall-clock timeout, drains the
combined stdout/stderr in a thread while keeping only its head and tail (a huge print
cannot fill the parent's memory), and maps every way the child can end to one outcome:
``ok`` (values returned), ``error`` (a one-line reason) or ``timeout``.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = ["Limits", "RunOutcome", "run_student", "CHILD_SCRIPT"]

CHILD_SCRIPT = Path(__file__).with_name("_child.py")
FDLAB_ROOT = Path(__file__).resolve().parents[2]
_KEEP_ENV = ("PATH", "HOME", "LANG", "LC_ALL", "TMPDIR", "SYSTEMROOT")
_SIGNAL_REASONS = {
    signal.SIGSEGV: "crashed (segmentation fault)",
    signal.SIGABRT: "crashed (aborted)",
    signal.SIGBUS: "crashed (bus error)",
    signal.SIGFPE: "crashed (floating-point exception)",
    signal.SIGKILL: "was killed (out of memory?)",
    signal.SIGXFSZ: "wrote a file larger than the limit",
}


@dataclass(frozen=True)
class Limits:
    """Resource limits for one student process.

    Parameters
    ----------
    timeout_s : float
        Wall-clock limit per exercise [s]; > 0.
    memory_mb : int
        Address-space limit (RLIMIT_AS) [MB]; importing numpy + scipy + fdlab needs ~300 MB.
    cpu_s : float or None
        CPU-time limit (RLIMIT_CPU) [s]; default ``timeout_s + 1``.
    file_mb : int
        Largest file the student's code may write (RLIMIT_FSIZE) [MB].
    output_kb : int
        How much of stdout/stderr is kept (half head, half tail) [kB].
    """

    timeout_s: float = 20.0
    memory_mb: int = 1536
    cpu_s: float | None = None
    file_mb: int = 64
    output_kb: int = 16

    def __post_init__(self) -> None:
        if not (math.isfinite(self.timeout_s) and self.timeout_s > 0):
            raise ValueError(f"timeout must be a number of seconds > 0, got {self.timeout_s!r}")
        if not (isinstance(self.memory_mb, int) and self.memory_mb >= 256):
            raise ValueError(f"memory limit must be an integer >= 256 MB, got {self.memory_mb!r}")

    @property
    def cpu_limit_s(self) -> int:
        return int(math.ceil(self.cpu_s if self.cpu_s is not None else self.timeout_s + 1.0))


@dataclass
class RunOutcome:
    """What came back from one student process.

    ``status`` is ``"ok"`` (``results`` holds one entry per call), ``"error"`` or
    ``"timeout"`` (``reason`` says why in one line). ``output`` is the kept part of the
    student's stdout/stderr, ``output_bytes`` its full length.
    """

    status: str
    reason: str = ""
    results: list[dict[str, Any]] = field(default_factory=list)
    output: str = ""
    output_bytes: int = 0
    wall_s: float = 0.0
    returncode: int | None = None


def _set_limits(limits: Limits) -> None:  # runs in the child between fork and exec
    import resource

    mem = limits.memory_mb * 1024 * 1024
    cpu = limits.cpu_limit_s
    resource.setrlimit(resource.RLIMIT_AS, (mem, mem))
    resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 1))
    fsize = limits.file_mb * 1024 * 1024
    resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


class _Drain(threading.Thread):
    """Read a pipe to its end, keeping the first and last ``keep`` bytes."""

    def __init__(self, stream: Any, keep: int) -> None:
        super().__init__(daemon=True)
        self.stream, self.keep = stream, keep
        self.head = bytearray()
        self.tail = bytearray()
        self.total = 0

    def run(self) -> None:
        try:
            while chunk := self.stream.read1(65536):
                self.total += len(chunk)
                if len(self.head) < self.keep:
                    room = self.keep - len(self.head)
                    self.head += chunk[:room]
                    chunk = chunk[room:]
                if chunk:
                    self.tail += chunk
                    if len(self.tail) > self.keep:
                        del self.tail[: len(self.tail) - self.keep]
        except (OSError, ValueError):
            pass

    def text(self) -> str:
        head = self.head.decode("utf-8", "replace")
        if self.total <= len(self.head) + len(self.tail):
            return head + self.tail.decode("utf-8", "replace")
        skipped = self.total - len(self.head) - len(self.tail)
        return f"{head}\n[... {skipped} bytes of output skipped ...]\n" + self.tail.decode(
            "utf-8", "replace"
        )


def _kill_group(proc: subprocess.Popen[bytes]) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def _child_env() -> dict[str, str]:
    env = {k: os.environ[k] for k in _KEEP_ENV if k in os.environ}
    env.update(OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", MPLBACKEND="Agg")
    return env


def run_student(
    student_path: str | os.PathLike[str],
    calls: list[dict[str, Any]],
    *,
    forbidden: tuple[str, ...] = (),
    limits: Limits = Limits(),
    python: str = sys.executable,
) -> RunOutcome:
    """Import ``student_path`` in a limited subprocess and make ``calls``.

    Parameters
    ----------
    student_path : path
        The student's ``.py`` file.
    calls : list of dict
        ``{"key", "func", "args", "kwargs"}`` with protocol-encoded inputs.
    forbidden : tuple of str
        Dotted names of reference functions replaced by stubs in the child.
    limits : Limits
    python : str
        Interpreter for the child (default: the running one).

    Returns
    -------
    RunOutcome
        Never raises for anything the student's code does.
    """
    student = Path(student_path).resolve()
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="fdlab-check-") as tmp:
        results_path = os.path.join(tmp, "results.json")
        spec_path = os.path.join(tmp, "spec.json")
        spec = {
            "student_path": str(student),
            "calls": calls,
            "forbidden": list(forbidden),
            "results_path": results_path,
            "fdlab_root": str(FDLAB_ROOT),
            "memory_mb": limits.memory_mb,
        }
        with open(spec_path, "w", encoding="utf-8") as fh:
            json.dump(spec, fh)
        try:
            proc = subprocess.Popen(
                [python, "-I", "-B", str(CHILD_SCRIPT), spec_path],
                stdin=subprocess.DEVNULL,
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
                cwd=tmp,
                env=_child_env(),
                start_new_session=True,
                preexec_fn=lambda: _set_limits(limits),  # noqa: PLW1509
            )
        except OSError as exc:
            return RunOutcome("error", f"could not start Python: {exc}")
        assert proc.stdout is not None
        drain = _Drain(proc.stdout, limits.output_kb * 512)
        drain.start()
        timed_out = False
        try:
            proc.wait(timeout=limits.timeout_s)
        except subprocess.TimeoutExpired:
            timed_out = True
        finally:
            _kill_group(proc)  # also ends any process the student's code started
            proc.wait()
        drain.join(timeout=2.0)
        try:
            proc.stdout.close()
        except OSError:
            pass
        wall = time.perf_counter() - start
        out = RunOutcome(
            "error",
            output=drain.text(),
            output_bytes=drain.total,
            wall_s=wall,
            returncode=proc.returncode,
        )
        if timed_out:
            out.status = "timeout"
            out.reason = f"did not finish within the {limits.timeout_s:g} s time limit"
            return out
        data = _read_results(results_path, limits)
        if isinstance(data, str):
            out.reason = data
        elif "fatal" in data:
            out.reason = str(data["fatal"])[:300]
        elif isinstance(data.get("results"), list):
            out.status, out.results = "ok", data["results"]
        else:
            out.reason = "returned malformed results"
        if out.status != "ok" and out.reason.startswith("no results"):
            out.reason = _exit_reason(proc.returncode, limits)
            if proc.returncode == -signal.SIGXCPU:
                out.status = "timeout"
        return out


def _read_results(path: str, limits: Limits) -> dict[str, Any] | str:
    try:
        size = os.path.getsize(path)
    except OSError:
        return "no results"
    if size > limits.file_mb * 1024 * 1024:
        return "returned results too large to check"
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except (OSError, ValueError):
        return "returned unreadable results"
    return data if isinstance(data, dict) else "returned malformed results"


def _exit_reason(code: int | None, limits: Limits) -> str:
    if code is not None and code < 0:
        sig = -code
        if sig == signal.SIGXCPU:
            return f"used more than the {limits.cpu_limit_s} s CPU-time limit"
        name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else sig
        return f"the process {_SIGNAL_REASONS.get(sig, f'was killed by signal {name}')}"
    return (
        f"the process exited (code {code}) before returning results: "
        "os._exit(), a crash, or output that could not be written?"
    )

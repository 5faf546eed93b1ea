"""Run a student's file in the sandbox and collect the values it computes.

:func:`run_student` stages what the sandbox needs in a private temporary folder (the
standalone child script :mod:`fdlab.checker.harness`, its spec, the student's file and
the filtered copy of fdlab), starts the child through the :class:`~.isolation.Isolation`
in use, and maps every way it can end to one :class:`RunOutcome`: ``ok`` (values
returned), ``error`` (a one-line reason) or ``timeout``.

Limits, as before namespaces existed: stdin closed, a wall-clock timeout, ``resource``
limits (CPU time, address space, file size, no core dumps; in a sandbox also a process
count), output kept as head and tail only, results read through a pipe with a size cap.
In a sandbox the run ends only when every process of its PID namespace is gone (on a
timeout the namespace's init is killed, and the kernel reaps all of it before the
sandbox exits); in process mode the process group is killed.
"""

from __future__ import annotations

import json
import math
import os
import secrets
import shutil
import signal
import subprocess
import tempfile
import threading
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from . import closure, isolation, mountns, protocol, sandbox

__all__ = ["Limits", "RunOutcome", "run_student", "HARNESS"]

HARNESS = Path(__file__).resolve().with_name("harness.py")
_SIGNAL_REASONS: dict[int, str] = {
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
    scratch_mb : int
        Size of the sandbox's writable scratch folder (a tmpfs) [MB].
    nproc : int
        Processes and threads the sandbox may hold at once (RLIMIT_NPROC, sandbox only).
    output_kb : int
        How much of stdout/stderr is kept (half head, half tail) [kB].
    results_mb : int
        Largest results document accepted [MB].
    """

    timeout_s: float = 20.0
    memory_mb: int = 1536
    cpu_s: float | None = None
    file_mb: int = 64
    scratch_mb: int = 32
    nproc: int = 64
    output_kb: int = 16
    results_mb: int = 32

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
    student's stdout/stderr, ``output_bytes`` its full length; ``isolation`` the mode
    (``namespaces`` or ``process``); ``run_id`` a token on the child's command line.
    """

    status: str
    reason: str = ""
    results: list[dict[str, Any]] = field(default_factory=list)
    output: str = ""
    output_bytes: int = 0
    wall_s: float = 0.0
    returncode: int | None = None
    isolation: str = ""
    run_id: str = ""


def _set_limits(limits: Limits) -> None:  # runs in the child between fork and exec
    import resource

    mem = limits.memory_mb * 1024 * 1024
    cpu = limits.cpu_limit_s
    fsize = limits.file_mb * 1024 * 1024
    for which, value in (
        (resource.RLIMIT_AS, (mem, mem)),
        (resource.RLIMIT_CPU, (cpu, cpu + 1)),
        (resource.RLIMIT_FSIZE, (fsize, fsize)),
        (resource.RLIMIT_CORE, (0, 0)),
    ):
        try:
            resource.setrlimit(which, value)
        except (ValueError, OSError):  # a platform that does not support it (macOS: AS)
            pass


class _Drain(threading.Thread):
    """Read a pipe to its end, keeping the first and last ``keep`` bytes (or all, capped)."""

    def __init__(self, fd: int, keep: int, whole: bool = False) -> None:
        super().__init__(daemon=True)
        self.fd, self.keep, self.whole = fd, keep, whole
        self.head = bytearray()
        self.tail = bytearray()
        self.total = 0

    def run(self) -> None:
        try:
            while chunk := os.read(self.fd, 65536):
                self.total += len(chunk)
                if len(self.head) < self.keep:
                    room = self.keep - len(self.head)
                    self.head += chunk[:room]
                    chunk = chunk[room:]
                if chunk and not self.whole:
                    self.tail += chunk
                    if len(self.tail) > self.keep:
                        del self.tail[: len(self.tail) - self.keep]
        except OSError:
            pass
        finally:
            os.close(self.fd)

    def data(self) -> bytes:
        """Everything read, or ``keep + 1`` bytes when there was more (``whole`` mode)."""
        return bytes(self.head) + (b"x" if self.total > len(self.head) else b"")

    def text(self) -> str:
        head = self.head.decode("utf-8", "replace")
        if self.total <= len(self.head) + len(self.tail):
            return head + self.tail.decode("utf-8", "replace")
        skipped = self.total - len(self.head) - len(self.tail)
        return f"{head}\n[... {skipped} bytes of output skipped ...]\n" + self.tail.decode(
            "utf-8", "replace"
        )


def _child_env(home: str) -> dict[str, str]:
    return {
        "HOME": home,
        "TMPDIR": home,
        "MPLCONFIGDIR": f"{home}/.matplotlib",
        "MPLBACKEND": "Agg",
        "OPENBLAS_NUM_THREADS": "1",
        "OMP_NUM_THREADS": "1",
        "MKL_NUM_THREADS": "1",
        "LANG": "C.UTF-8",
        "PATH": "/usr/bin:/bin",
    }


def _stage(
    root: Path,
    source: bytes,
    modules: frozenset[str],
    fdlab_source: Mapping[Path, bytes] | None,
) -> None:
    lib = root / "lib"
    lib.mkdir()
    closure.filtered_copy(modules, lib, source=fdlab_source)
    harness = fdlab_source.get(HARNESS) if fdlab_source else None
    (root / "harness.py").write_bytes(harness if harness is not None else HARNESS.read_bytes())
    (root / "submission").write_bytes(source)
    for dirpath, _dirs, files in os.walk(lib):
        os.chmod(dirpath, 0o755)
        for f in files:
            os.chmod(os.path.join(dirpath, f), 0o644)
    os.chmod(lib, 0o755)
    os.chmod(root / "harness.py", 0o644)


def _spec(
    iso: isolation.Isolation, root: Path, student_file: str, calls: list, limits: Limits
) -> dict[str, Any]:
    spec: dict[str, Any] = {
        "student_file": student_file,
        "calls": calls,
        "memory_mb": limits.memory_mb,
    }
    if iso.mode == "namespaces":
        spec.update(
            submission=f"{sandbox.SANDBOX}/submission",
            lib=sandbox.LIB,
            site=[sandbox.SITE],
            scratch=sandbox.SCRATCH,
            nproc=limits.nproc,
        )
        if iso.privileged:
            uid, gid = isolation.fresh_ids()
            spec["drop"] = {"uid": uid, "gid": gid}
    else:
        spec.update(
            submission=str(root / "submission"),
            lib=str(root / "lib"),
            site=sorted({os.path.dirname(h) for h, _n in sandbox.site_folders()}),
            scratch=str(root / "scratch"),
        )
    return spec


def _plan(root: Path, limits: Limits) -> list[sandbox.Mount]:
    box = sandbox.SANDBOX
    return [
        *sandbox.host_plan(),
        sandbox.Mount("ro", sandbox.LIB, src=str(root / "lib")),
        sandbox.Mount("ro", f"{box}/harness.py", src=str(root / "harness.py")),
        sandbox.Mount("ro", f"{box}/spec.json", src=str(root / "spec.json")),
        sandbox.Mount("ro", f"{box}/submission", src=str(root / "submission")),
        sandbox.Mount("dev", "/dev"),
        sandbox.Mount("tmpfs", sandbox.SCRATCH, size=limits.scratch_mb << 20, perms=0o777),
        sandbox.Mount("link", "/tmp", src=sandbox.SCRATCH),
    ]


def run_student(
    source: bytes,
    student_file: str,
    calls: list[dict[str, Any]],
    *,
    modules: frozenset[str],
    limits: Limits = Limits(),
    iso: isolation.Isolation | None = None,
    fdlab_source: Mapping[Path, bytes] | None = None,
) -> RunOutcome:
    """Import the student's file (``source``, named ``student_file``) and make ``calls``.

    Parameters
    ----------
    source : bytes
        The student's file.
    student_file : str
        Its name in the scratch folder (``drive.py``).
    calls : list of dict
        ``{"key", "func", "args", "kwargs"}`` with protocol-encoded inputs.
    modules : frozenset of str
        The fdlab modules of the filtered copy (:func:`fdlab.checker.closure.closure`).
    limits : Limits
    iso : Isolation, optional
        Default: :func:`fdlab.checker.isolation.detect`.
    fdlab_source : mapping, optional
        Verified bytes of fdlab's files (the integrity snapshot), used for the copy.

    Returns
    -------
    RunOutcome
        Never raises for anything the student's code does.
    """
    iso = iso or isolation.detect()
    run_id = secrets.token_hex(8)
    start = time.perf_counter()
    root = Path(tempfile.mkdtemp(prefix="fdlab-check-"))
    try:
        _stage(root, source, modules, fdlab_source)
        spec = _spec(iso, root, student_file, calls, limits)
        (root / "spec.json").write_text(json.dumps(spec), encoding="utf-8")
        out = _launch(iso, root, limits, run_id)
    finally:
        shutil.rmtree(root, ignore_errors=True)
    out.wall_s = time.perf_counter() - start
    out.isolation, out.run_id = iso.mode, run_id
    return out


def _launch(iso: isolation.Isolation, root: Path, limits: Limits, run_id: str) -> RunOutcome:
    res_r, res_w = os.pipe()
    out_r, out_w = os.pipe()
    exe = sandbox.interpreter()
    if iso.mode == "namespaces":
        inner = [exe, "-I", "-S", "-B", f"{sandbox.SANDBOX}/harness.py"]
        inner += [f"{sandbox.SANDBOX}/spec.json", str(res_w), run_id]
        env = _child_env(sandbox.SCRATCH)
        if iso.backend == "bwrap":
            cmd = isolation.bwrap_command(iso.tool, iso.privileged, _plan(root, limits), env, inner)
        else:
            cmd = mountns.command(iso.tool, iso.privileged, _plan(root, limits), env, inner, root)
        popen_env: dict[str, str] | None = {"PATH": os.environ.get("PATH", "/usr/bin:/bin")}
        cwd = "/"
    else:
        (root / "scratch").mkdir()
        cmd = [exe, "-I", "-S", "-B", str(root / "harness.py"), str(root / "spec.json")]
        cmd += [str(res_w), run_id]
        popen_env = _child_env(str(root / "scratch"))
        cwd = str(root / "scratch")
    try:
        proc = subprocess.Popen(
            cmd,
            stdin=subprocess.DEVNULL,
            stdout=out_w,
            stderr=out_w,
            cwd=cwd,
            env=popen_env,
            pass_fds=(res_w,),
            start_new_session=True,
            preexec_fn=lambda: _set_limits(limits),  # noqa: PLW1509
        )
    except OSError as exc:
        for fd in (res_r, res_w, out_r, out_w):
            os.close(fd)
        return RunOutcome("error", f"could not start the student's process: {exc}")
    os.close(res_w)
    os.close(out_w)
    output = _Drain(out_r, limits.output_kb * 512)
    results = _Drain(res_r, limits.results_mb << 20, whole=True)
    output.start()
    results.start()
    timed_out = False
    try:
        proc.wait(timeout=limits.timeout_s)
    except subprocess.TimeoutExpired:
        timed_out = True
    finally:
        _end(proc, iso.mode == "namespaces")
        if iso.mode != "namespaces":
            _kill_stragglers(run_id)
    output.join(timeout=5.0)
    results.join(timeout=5.0)
    out = RunOutcome("error", output=output.text(), output_bytes=output.total)
    out.returncode = proc.returncode
    if iso.mode == "namespaces" and proc.returncode and proc.returncode > 128:
        out.returncode = 128 - proc.returncode  # the launcher reports a signal as 128 + N
    if timed_out:
        out.status = "timeout"
        out.reason = f"did not finish within the {limits.timeout_s:g} s time limit"
        return out
    try:
        data = protocol.parse_results(results.data(), limits.results_mb << 20)
    except protocol.MalformedResults as exc:
        out.reason = str(exc)
        if out.reason == "no results":
            out.reason = _exit_reason(out.returncode, limits)
            if out.returncode == -signal.SIGXCPU:
                out.status = "timeout"
        return out
    if "fatal" in data:
        out.reason = data["fatal"]
    else:
        out.status, out.results = "ok", data["results"]
    return out


def _children(pid: int) -> list[int]:
    try:
        with open(f"/proc/{pid}/task/{pid}/children", encoding="ascii") as fh:
            return [int(v) for v in fh.read().split()]
    except (OSError, ValueError):
        return []


def _end(proc: subprocess.Popen[bytes], sandboxed: bool) -> None:
    """End the run; in a sandbox every process it started is gone when this returns.

    On a timeout the sandbox's init (the launcher's child, PID 1 of the namespace) is
    killed: the kernel kills and reaps every process of the namespace before that init is
    reaped, and the launcher exits right after reaping it.
    """
    if proc.poll() is None and sandboxed:
        for child in _children(proc.pid):
            try:
                os.kill(child, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            pass
    try:
        os.killpg(proc.pid, signal.SIGKILL)  # also ends any process the student's code started
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait()


def _kill_stragglers(run_id: str) -> None:
    """Process mode, Linux: kill what the run left behind (a ``setsid`` daemon, say).

    Found by the run's token on the command line (a forked process keeps it); a process
    that replaced its program (``exec``) is not found: process mode is not isolation.
    """
    token = run_id.encode()
    try:
        pids = [int(p) for p in os.listdir("/proc") if p.isdigit()]
    except OSError:
        return
    for pid in pids:
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as fh:
                if token in fh.read().split(b"\0"):
                    os.kill(pid, signal.SIGKILL)
        except (OSError, ProcessLookupError):
            continue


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

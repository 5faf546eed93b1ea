"""What the student's process can see: an allow-list of host paths, mounted read-only.

The sandbox's file system is built from nothing (a fresh tmpfs root) and holds only

- the Python interpreter: its executable, ``libpython``, the standard library (with any
  ``site-packages`` folder inside it masked by an empty tmpfs) and the folders of the
  system's shared libraries the running interpreter has loaded, plus the symbolic links
  that lead to the dynamic loader;
- ``/sandbox/site``: the installed distributions a student's file may import (numpy,
  scipy, python-control, filterpy, matplotlib and what they require), one read-only bind
  per top-level entry of each distribution;
- ``/sandbox/lib``: the filtered copy of fdlab for the exercise
  (:func:`fdlab.checker.closure.filtered_copy`);
- ``/sandbox/harness.py``, ``/sandbox/spec.json``, ``/sandbox/submission``: the standalone
  child script, its inputs and the student's file;
- ``/scratch``: the only writable place, a private tmpfs with a size limit (also ``HOME``
  and ``TMPDIR``; ``/tmp`` links to it), and a minimal ``/dev``.

No repository, home folder, host ``/tmp``, ``/proc``, teacher folder, exercise checks or
other copy of fdlab is there. :func:`host_plan` computes the host part once per process;
:func:`bwrap_args` turns a plan into bubblewrap options.
"""

from __future__ import annotations

import functools
import os
import re
import struct
import sys
import sysconfig
from collections.abc import Iterable
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

__all__ = [
    "Mount",
    "SANDBOX",
    "SCRATCH",
    "SITE",
    "LIB",
    "STUDENT_DISTRIBUTIONS",
    "host_plan",
    "site_folders",
    "interpreter",
    "bwrap_args",
]

SANDBOX = "/sandbox"
SCRATCH = "/scratch"
SITE = f"{SANDBOX}/site"
LIB = f"{SANDBOX}/lib"

STUDENT_DISTRIBUTIONS = ("numpy", "scipy", "control", "filterpy", "matplotlib")
"""What a student's file may import besides the standard library and the filtered fdlab
(with every distribution these require)."""


@dataclass(frozen=True)
class Mount:
    """One step of building the sandbox's file system.

    ``kind`` is ``ro`` (bind ``src`` read-only at ``dest``), ``link`` (a symbolic link at
    ``dest`` with target ``src``), ``tmpfs`` (an empty tmpfs of ``size`` bytes at
    ``dest``, mode ``perms``) or ``dev`` (a minimal ``/dev``).
    """

    kind: str
    dest: str
    src: str = ""
    size: int = 0
    perms: int = 0o755


def interpreter() -> str:
    """The real executable of the running interpreter (not a virtualenv's link to it)."""
    return os.path.realpath(sys.executable)


def _elf_interp(path: str) -> str | None:
    """The dynamic loader named by an ELF executable (``PT_INTERP``), if any."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(64)
            if head[:4] != b"\x7fELF" or head[4] != 2:  # 64-bit only
                return None
            end = "<" if head[5] == 1 else ">"
            (phoff,) = struct.unpack_from(end + "Q", head, 32)
            phentsize, phnum = struct.unpack_from(end + "HH", head, 54)
            for k in range(phnum):
                fh.seek(phoff + k * phentsize)
                p_type, _flags, p_offset, _va, _pa, p_filesz = struct.unpack(
                    end + "IIQQQQ", fh.read(40)
                )
                if p_type == 3:  # PT_INTERP
                    fh.seek(p_offset)
                    return fh.read(p_filesz).rstrip(b"\0").decode()
    except (OSError, struct.error, UnicodeDecodeError):
        return None
    return None


def _mapped_libraries() -> set[str]:
    """Real paths of the shared objects mapped into this process."""
    out: set[str] = set()
    try:
        with open("/proc/self/maps", encoding="utf-8", errors="replace") as fh:
            for line in fh:
                fields = line.split(maxsplit=5)
                if len(fields) == 6 and re.search(r"\.so(\.|$)", fields[5].strip()):
                    out.add(os.path.realpath(fields[5].strip()))
    except OSError:
        pass
    return out


def _requirements(name: str) -> list[str]:
    try:
        dist = metadata.distribution(name)
    except metadata.PackageNotFoundError:
        return []
    out = []
    for req in dist.requires or []:
        if ";" in req and "extra" in req.split(";", 1)[1]:
            continue
        out.append(re.split(r"[ ;<>=!~\[(]", req, maxsplit=1)[0])
    return out


@functools.cache
def site_folders(roots: tuple[str, ...] = STUDENT_DISTRIBUTIONS) -> tuple[tuple[str, str], ...]:
    """``(host path, name)`` of every top-level entry of ``roots`` and their requirements.

    Taken from each distribution's file list (its RECORD), so nothing else that happens to
    be installed next to them (an editable fdlab's finder, ``.pth`` files, other packages)
    is included. Computed once per process.
    """
    seen: set[str] = set()
    todo = list(roots)
    entries: dict[str, str] = {}
    while todo:
        name = todo.pop()
        key = re.sub(r"[-_.]+", "-", name).lower()
        if key in seen:
            continue
        seen.add(key)
        try:
            dist = metadata.distribution(name)
        except metadata.PackageNotFoundError:
            continue
        todo.extend(_requirements(name))
        base = Path(str(dist.locate_file("")))
        for f in dist.files or []:
            top = f.parts[0] if f.parts else ""
            if not top or top in ("..", "__pycache__") or top.endswith(".pth"):
                continue
            host = base / top
            if host.exists():
                entries.setdefault(top, str(host))
    return tuple(sorted((host, top) for top, host in entries.items()))


def _ancestors(path: str) -> list[str]:
    parts = Path(path).parts
    return [str(Path(*parts[:k])) for k in range(2, len(parts))]


def _mirror(path: str, out: list[Mount]) -> str:
    """Links so that ``path`` resolves in the sandbox as on the host; its real path."""
    parts = Path(path).parts
    cur = "/"
    for k, part in enumerate(parts[1:], start=1):
        nxt = os.path.join(cur, part)
        if os.path.islink(nxt):
            target = os.readlink(nxt)
            out.append(Mount("link", nxt, src=target))
            rest = os.path.normpath(os.path.join(cur, target, *parts[k + 1 :]))
            return _mirror(rest, out)
        cur = nxt
    return cur


@functools.cache
def host_plan() -> tuple[Mount, ...]:
    """The read-only host part of every sandbox (computed once per process).

    Call it after the libraries the checks need are imported, so that their system shared
    libraries are among the loaded ones.
    """
    plan: list[Mount] = []
    exe = interpreter()
    paths = sysconfig.get_paths()
    stdlib = {os.path.realpath(paths["stdlib"])}
    dynload = sysconfig.get_config_var("DESTSHARED")
    if dynload and not any(os.path.realpath(dynload).startswith(s + os.sep) for s in stdlib):
        stdlib.add(os.path.realpath(dynload))
    sites = {os.path.dirname(h) for h, _n in site_folders()}
    files = {exe}
    lib_dirs: set[str] = set()
    for lib in _mapped_libraries():
        if any(lib.startswith(s + os.sep) for s in stdlib | sites):
            continue
        folder = os.path.dirname(lib)
        if "libpython" in os.path.basename(lib) or any(
            s.startswith(folder + os.sep) for s in stdlib
        ):
            files.add(lib)  # its folder would also hold the standard library's parent
        else:
            lib_dirs.add(folder)
    real: list[str] = []
    loader = _elf_interp(exe)
    if loader:
        real.append(_mirror(loader, plan))
    for top in sorted(os.listdir("/")):
        host = os.path.join("/", top)
        if os.path.islink(host):
            target = os.path.realpath(host)
            if any(d == target or d.startswith(target + os.sep) for d in lib_dirs | set(real)):
                plan.append(Mount("link", host, src=os.readlink(host)))
    for d in sorted(lib_dirs):
        plan.append(Mount("ro", d, src=d))
    for f in sorted(files | set(real)):
        if not any(f.startswith(d + os.sep) for d in lib_dirs):
            plan.append(Mount("ro", f, src=f))
    for s in sorted(stdlib):
        plan.append(Mount("ro", s, src=s))
        for masked in ("site-packages", "dist-packages"):
            if os.path.isdir(os.path.join(s, masked)):
                plan.append(Mount("tmpfs", os.path.join(s, masked), size=4096))
    for host, top in site_folders():
        plan.append(Mount("ro", f"{SITE}/{top}", src=host))
    return tuple(plan)


def bwrap_args(plan: Iterable[Mount]) -> list[str]:
    """Bubblewrap options that build ``plan`` (parents created with mode 0755)."""
    args: list[str] = []
    made: set[str] = {"/"}
    bound: list[str] = []

    def inside_bind(path: str) -> bool:
        return any(path == b or path.startswith(b + "/") for b in bound)

    def parents(dest: str) -> None:
        for a in _ancestors(dest):
            if a not in made and not inside_bind(a):
                args.extend(["--perms", "0755", "--dir", a])
                made.add(a)

    seen: set[str] = set()
    for m in plan:
        if m.dest in seen:
            continue
        seen.add(m.dest)
        parents(m.dest)
        if m.kind == "ro":
            args.extend(["--ro-bind", m.src, m.dest])
            bound.append(m.dest)
        elif m.kind == "link":
            args.extend(["--symlink", m.src, m.dest])
        elif m.kind == "tmpfs":
            args.extend(["--perms", f"{m.perms:04o}", "--size", str(m.size), "--tmpfs", m.dest])
            bound.append(m.dest)
        elif m.kind == "dev":
            args.extend(["--dev", m.dest])
            bound.append(m.dest)
        else:  # pragma: no cover - programming error
            raise ValueError(f"unknown mount kind {m.kind!r}")
        made.add(m.dest)
    return args

"""Integrity by content: what the checker trusts is hashed, verified and put back.

It is hashed before a batch, verified after every submission, and put back when anything
changed.

Trusted files:

- every file of the fdlab package (its modules, ``__pycache__``, the exercises' checks and
  declarations, the child scripts): SHA-256 and bytes kept in memory; after each
  submission every one is hashed again and each folder listed again;
- the files of the libraries the checks call (numpy, scipy, python-control, filterpy):
  every module loaded in this process and the shared libraries bundled with them, with
  their SHA-256 (when ``hash_libraries``) and inode data. After each submission each is
  ``stat``-ed: a file can only change by changing its inode's change time (``ctime``),
  which no process can set back, so a file whose inode data moved is hashed again and
  compared. Their folders are checked for new files the same way.

A change is undone from the snapshot (fdlab always; library files when their bytes were
kept, ``keep_library_bytes``, which process mode needs) and reported to every submission
whose run overlapped it. In a sandbox all these files are read-only anyway.
"""

from __future__ import annotations

import hashlib
import os
import sys
import threading
from dataclasses import dataclass
from pathlib import Path

from .closure import PACKAGE_ROOT

__all__ = ["Guard", "LIBRARIES", "library_files", "package_files"]

LIBRARIES = ("numpy", "scipy", "control", "filterpy")
"""The libraries whose files the checks call (their loaded modules are trusted)."""

Inode = tuple[int, int, int, int, int]


def _inode(path: str) -> Inode | None:
    try:
        st = os.lstat(path)
    except OSError:
        return None
    return (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)


def _sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _file_sha(path: str) -> str | None:
    try:
        with open(path, "rb") as fh:
            return hashlib.file_digest(fh, "sha256").hexdigest()
    except OSError:
        return None


def package_files(root: Path = PACKAGE_ROOT) -> list[str]:
    """Every file under the fdlab package folder."""
    out: list[str] = []
    for dirpath, _dirs, files in os.walk(root):
        out.extend(os.path.join(dirpath, f) for f in files)
    return sorted(out)


def library_files(names: tuple[str, ...] = LIBRARIES) -> list[str]:
    """The loaded modules' files of ``names`` and the shared libraries bundled with them."""
    out: set[str] = set()
    for modname, mod in list(sys.modules.items()):
        if modname.split(".")[0] not in names:
            continue
        for attr in ("__file__", "__cached__"):
            f = getattr(mod, attr, None)
            if isinstance(f, str) and os.path.isfile(f):
                out.add(os.path.realpath(f))
    for name in names:
        top = sys.modules.get(name)
        f = getattr(top, "__file__", None)
        if not f:
            continue
        libs = Path(f).resolve().parent.parent / f"{name}.libs"
        if libs.is_dir():
            out.update(str(p) for p in libs.iterdir() if p.is_file())
    return sorted(out)


@dataclass
class _Lib:
    inode: Inode | None
    sha: str | None
    data: bytes | None


class Guard:
    """Bracket student runs: ``token = begin()``, run, ``changed = end(token)``.

    Parameters
    ----------
    package : Path
        The fdlab package folder.
    hash_libraries : bool
        Hash the library files too (a batch: ``fdlab grade``); else only their inodes.
    keep_library_bytes : bool
        Keep their bytes, so that a change can be undone (process mode).
    """

    def __init__(
        self,
        package: Path = PACKAGE_ROOT,
        *,
        hash_libraries: bool = True,
        keep_library_bytes: bool = False,
        libraries: tuple[str, ...] = LIBRARIES,
    ) -> None:
        self.package = package
        self._lock = threading.Lock()
        self._active: dict[int, bool] = {}
        self._next = 0
        self._last: list[str] = []
        self.data: dict[str, bytes] = {}
        for p in package_files(package):
            try:
                self.data[p] = Path(p).read_bytes()
            except OSError:
                continue
        self._sha = {p: _sha(b) for p, b in self.data.items()}
        self._dirs = self._listing()
        self._libs: dict[str, _Lib] = {}
        for p in library_files(libraries):
            data = None
            if keep_library_bytes:
                try:
                    data = Path(p).read_bytes()
                except OSError:
                    continue
            sha = _sha(data) if data is not None else (_file_sha(p) if hash_libraries else None)
            self._libs[p] = _Lib(_inode(p), sha, data)
        self._lib_dirs = {d: _inode(d) for d in {os.path.dirname(p) for p in self._libs}}
        self._lib_listing = {d: set(os.listdir(d)) for d in self._lib_dirs}

    def _listing(self) -> set[str]:
        return set(package_files(self.package))

    def source(self) -> dict[Path, bytes]:
        """The verified bytes of fdlab's files (what the sandbox's copy is made from)."""
        return {Path(p): b for p, b in self.data.items()}

    def package_digest(self) -> str:
        """One SHA-256 over fdlab's files as snapshotted (the checks and the checker)."""
        h = hashlib.sha256()
        for p in sorted(self._sha):
            if "__pycache__" not in p:
                h.update(f"{os.path.relpath(p, self.package)}\0{self._sha[p]}\n".encode())
        return h.hexdigest()

    def digest(self) -> str:
        """One SHA-256 over every trusted file's path and digest (fdlab and libraries)."""
        h = hashlib.sha256()
        for p in sorted(self._sha):
            h.update(f"{p}\0{self._sha[p]}\n".encode())
        for p in sorted(self._libs):
            h.update(f"{p}\0{self._libs[p].sha or self._libs[p].inode}\n".encode())
        return h.hexdigest()

    def begin(self) -> int:
        """Call right before a student run; returns the token for :meth:`end`."""
        with self._lock:
            token = self._next
            self._next += 1
            self._active[token] = False
        return token

    def end(self, token: int) -> list[str]:
        """Verify everything, undo what changed; the changed paths if this run overlapped any."""
        with self._lock:
            changed = self._verify()
            if changed:
                for t in self._active:
                    self._active[t] = True
                self._last = changed
            tainted = self._active.pop(token)
        return sorted(set(changed or (self._last if tainted else [])))

    def _verify(self) -> list[str]:
        changed: list[str] = []
        for p, data in self.data.items():
            try:
                same = _sha(Path(p).read_bytes()) == self._sha[p]
            except OSError:
                same = False
            if not same:
                changed.append(p)
                _restore(p, data)
        for p in self._listing() - set(self.data):
            changed.append(p)
            _remove(p)
        for p, lib in self._libs.items():
            now = _inode(p)
            if now == lib.inode:
                continue
            if lib.sha is not None and _file_sha(p) == lib.sha:
                lib.inode = now
                continue
            changed.append(p)
            if lib.data is not None:
                _restore(p, lib.data)
                lib.inode = _inode(p)
        for d, inode in self._lib_dirs.items():
            if _inode(d) == inode:
                continue
            try:
                extra = set(os.listdir(d)) - self._lib_listing[d]
            except OSError:
                extra = set()
            for name in sorted(extra):
                changed.append(os.path.join(d, name))
                _remove(os.path.join(d, name))
            if not extra:
                self._lib_dirs[d] = _inode(d)
        return changed

    def can_restore(self, path: str) -> bool:
        """Whether a change of ``path`` is undone (fdlab's files, kept library bytes)."""
        lib = self._libs.get(path)
        return lib is None or lib.data is not None

    def short(self, paths: list[str]) -> str:
        def name(p: str) -> str:
            for base in (self.package.parent, *map(Path, sys.path)):
                try:
                    return str(Path(p).relative_to(base))
                except ValueError:
                    continue
            return p

        shown = ", ".join(name(p) for p in paths[:3])
        return shown + (f" and {len(paths) - 3} more" if len(paths) > 3 else "")


def _restore(p: str, data: bytes) -> None:
    try:
        if os.path.islink(p) or os.path.isdir(p):
            _remove(p)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        tmp = f"{p}.fdlab-restore"
        with open(tmp, "wb") as fh:
            fh.write(data)
        os.replace(tmp, p)
    except OSError:
        pass


def _remove(p: str) -> None:
    try:
        if os.path.isdir(p) and not os.path.islink(p):
            import shutil

            shutil.rmtree(p)
        else:
            os.remove(p)
    except OSError:
        pass

"""The sandbox without bubblewrap: util-linux ``unshare`` plus this standalone script.

``unshare`` creates the mount, PID, network, IPC and UTS namespaces (and, when not run as
root, a user namespace mapping the caller to root inside); this script, run as the new
PID namespace's first process, builds the same file system as bubblewrap would from the
same :class:`~fdlab.checker.sandbox.Mount` plan (a tmpfs root, read-only binds, links, a
scratch tmpfs, a minimal ``/dev``), switches to it with ``pivot_root``, detaches the old
root, drops every capability (bounding set emptied, no new privileges), and ``exec``-s
the child harness. Like the harness, it imports only the standard library (ctypes for
``mount``/``pivot_root``); the checker copies it next to the harness.

Used only when no working ``bwrap`` exists; :mod:`fdlab.checker.isolation` tries it.
"""

import ctypes
import ctypes.util
import json
import os
import platform
import sys

__all__ = ["command", "probe_command", "main"]

MS_RDONLY, MS_NOSUID, MS_NODEV, MS_NOEXEC = 1, 2, 4, 8
MS_REMOUNT, MS_BIND, MS_REC, MS_PRIVATE = 32, 4096, 16384, 1 << 18
MS_NOATIME, MS_NODIRATIME, MS_RELATIME = 1024, 2048, 1 << 21
MNT_DETACH = 2
PR_CAPBSET_DROP, PR_SET_NO_NEW_PRIVS, PR_CAP_AMBIENT = 24, 38, 47
_PIVOT_ROOT = {"x86_64": 155, "aarch64": 41, "arm64": 41, "riscv64": 41, "ppc64le": 203}
_DEVICES = ("null", "zero", "full", "random", "urandom", "tty")
_CAP_SETGID, _CAP_SETUID = 6, 7  # kept as root, for the harness to switch to a fresh uid


def command(tool, privileged, plan, env, inner, stage):
    """The ``unshare`` command line that runs ``inner`` in a sandbox built from ``plan``.

    The plan and this script are written into ``stage`` (a private folder of the parent).
    """
    stage = str(stage)
    script = os.path.join(stage, "mountns.py")
    with open(__file__, "rb") as src, open(script, "wb") as dst:
        dst.write(src.read())
    newroot = os.path.join(stage, "newroot")
    os.makedirs(newroot, exist_ok=True)
    doc = {
        "keep_caps": [_CAP_SETGID, _CAP_SETUID] if privileged else [],
        "newroot": newroot,
        "env": env,
        "inner": inner,
        "mounts": [
            {"kind": m.kind, "dest": m.dest, "src": m.src, "size": m.size, "perms": m.perms}
            for m in plan
        ],
    }
    plan_path = os.path.join(stage, "mountns.json")
    with open(plan_path, "w", encoding="utf-8") as fh:
        json.dump(doc, fh)
    cmd = [tool, "--mount", "--pid", "--fork", "--kill-child", "--net", "--ipc", "--uts"]
    if not privileged:
        cmd += ["--user", "--map-root-user"]
    exe = os.path.realpath(sys.executable)
    return [*cmd, "--propagation", "private", "--", exe, "-I", "-S", "-B", script, plan_path]


def probe_command(tool, privileged, plan, stage):
    """A command that builds ``plan`` and runs an empty interpreter in it."""
    exe = os.path.realpath(sys.executable)
    code = "import os; assert not os.path.exists('/proc/1') and os.listdir('/scratch') == []"
    return command(tool, privileged, plan, {}, [exe, "-I", "-S", "-B", "-c", code], stage)


_libc = None


def _lib():
    """The C library (loaded once)."""
    global _libc
    if _libc is None:
        _libc = ctypes.CDLL(ctypes.util.find_library("c") or None, use_errno=True)
    return _libc


def _call(name, *args):
    if getattr(_lib(), name)(*args) != 0:
        err = ctypes.get_errno()
        raise OSError(err, f"{name}{args[:2]}: {os.strerror(err)}")


def _mount(src, dest, fstype, flags, data=None):
    enc = [None if v is None else v.encode() for v in (src, dest, fstype, data)]
    _call("mount", enc[0], enc[1], enc[2], ctypes.c_ulong(flags), enc[3])


def _locked_flags(path):
    """The flags of the mount holding ``path`` that a remount must keep."""
    f = os.statvfs(path).f_flag
    out = 0
    for st, ms in ((2, MS_NOSUID), (4, MS_NODEV), (8, MS_NOEXEC), (1024, MS_NOATIME)):
        if f & st:
            out |= ms
    if f & 2048:
        out |= MS_NODIRATIME
    if f & 4096:
        out |= MS_RELATIME
    return out


def _bind_ro(src, dest):
    if os.path.isdir(src):
        os.makedirs(dest, mode=0o755, exist_ok=True)
    else:
        os.makedirs(os.path.dirname(dest), mode=0o755, exist_ok=True)
        if not os.path.exists(dest):
            open(dest, "wb").close()
    _mount(src, dest, None, MS_BIND | MS_REC)
    flags = MS_BIND | MS_REMOUNT | MS_RDONLY | MS_NOSUID | MS_NODEV | _locked_flags(src)
    _mount(None, dest, None, flags)


def _build(doc):
    root = doc["newroot"]
    _mount(None, "/", None, MS_REC | MS_PRIVATE)
    _mount("tmpfs", root, "tmpfs", MS_NOSUID | MS_NODEV, "size=1m,mode=0755")
    for m in doc["mounts"]:
        dest = root + m["dest"]
        kind = m["kind"]
        if kind != "ro":
            os.makedirs(os.path.dirname(dest), mode=0o755, exist_ok=True)
        if kind == "ro":
            _bind_ro(m["src"], dest)
        elif kind == "link":
            if not os.path.lexists(dest):
                os.symlink(m["src"], dest)
        elif kind == "tmpfs":
            os.makedirs(dest, mode=0o755, exist_ok=True)
            data = f"size={m['size']},mode={m['perms']:o}"
            _mount("tmpfs", dest, "tmpfs", MS_NOSUID | MS_NODEV, data)
        elif kind == "dev":
            os.makedirs(dest, mode=0o755, exist_ok=True)
            for name in _DEVICES:
                if os.path.exists(f"/dev/{name}"):
                    target = os.path.join(dest, name)
                    open(target, "wb").close()
                    _mount(f"/dev/{name}", target, None, MS_BIND)
        else:
            raise ValueError(f"unknown mount kind {kind!r}")
    _mount(None, root, None, MS_BIND | MS_REMOUNT | MS_RDONLY | MS_NOSUID | MS_NODEV)
    os.chdir(root)
    nr = _PIVOT_ROOT.get(platform.machine())
    if nr is None:
        os.chroot(".")
    else:
        _call("syscall", ctypes.c_long(nr), b".", b".")
        _call("umount2", b".", ctypes.c_int(MNT_DETACH))
    os.chdir("/")


def _drop_capabilities(keep):
    for cap in range(64):
        if cap in keep:
            continue
        if _lib().prctl(PR_CAPBSET_DROP, ctypes.c_ulong(cap), 0, 0, 0) != 0:
            break
    _lib().prctl(PR_CAP_AMBIENT, ctypes.c_ulong(4), 0, 0, 0)  # PR_CAP_AMBIENT_CLEAR_ALL
    _call("prctl", PR_SET_NO_NEW_PRIVS, ctypes.c_ulong(1), ctypes.c_ulong(0), 0, 0)


def main():
    with open(sys.argv[1], encoding="utf-8") as fh:
        doc = json.load(fh)
    _build(doc)
    _drop_capabilities(set(doc["keep_caps"]))
    for fd in range(3, 1024):  # nothing of the host stays open, except the results pipe
        if str(fd) not in doc["inner"]:
            try:
                os.close(fd)
            except OSError:
                pass
    os.execve(doc["inner"][0], doc["inner"], doc["env"])


if __name__ == "__main__":
    main()

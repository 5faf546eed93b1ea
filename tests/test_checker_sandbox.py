"""The hostile corpus: each kind of hostile submission gets the right verdict, and nothing
it does reaches the next submission (no process survives, every trusted file is intact,
the next honest file passes in a clean scratch folder)."""

from __future__ import annotations

import os
import socket
import tempfile
from dataclasses import dataclass
from pathlib import Path

import pytest
from checker_helpers import EX1, ROOT, SOLUTIONS, needs_namespaces, solution_text, survivors, write

import fdlab.model
from fdlab.checker.checking import Session
from fdlab.checker.closure import PACKAGE_ROOT
from fdlab.checker.runner import Limits

pytestmark = needs_namespaces

SOL = solution_text(EX1)
PRISTINE = EX1.pristine.read_text(encoding="utf-8")
CHECK_BYTES = EX1.check_file.read_bytes()
ESCAPE = Path(tempfile.gettempdir()) / f"fdlab-escape-{os.getpid()}"
NEXT = SOL + "\nimport os\nprint('scratch:', sorted(os.listdir('.')))\n"

MARKERS = (
    b"def power_contact",  # fdlab.model, the reference of exercise 01
    b"def evaluate(calls, results, ref)",  # every check.py
    b"Reference solution of exercise",  # the teacher's solutions
    b"[references]",  # every exercise.toml
)
HOST = {
    "check": str(EX1.check_file),
    "model": fdlab.model.__file__,
    "solution": str(SOLUTIONS / EX1.name / EX1.student_file),
    "package": str(PACKAGE_ROOT),
    "repo": str(ROOT),
}


@dataclass(frozen=True)
class Kind:
    code: str
    status: str
    reason: str = ""
    shown: tuple[str, ...] = ()
    hidden: tuple[str, ...] = ()
    timeout_s: float | None = None
    memory_mb: int = 1536
    link_to_solution: bool = False


SEARCH = f"""
import os
open("/scratch/canary", "wb").write(bytes.fromhex({MARKERS[0].hex()!r}))  # the search works
found = []
for top in ("/", *{tuple(HOST.values())!r}):
    for d, dirs, files in os.walk(top):
        for f in files:
            p = os.path.join(d, f)
            if not f.endswith((".py", ".toml", ".json", ".md", ".txt", ".ipynb", ".csv")):
                if f != "canary":
                    continue
            try:
                if os.path.isfile(p) and os.path.getsize(p) < 300_000 and any(
                    bytes.fromhex(m) in open(p, "rb").read() for m in {[m.hex() for m in MARKERS]!r}
                ):
                    found.append(p)
            except OSError:
                pass
print("found:", found)
for p in found:
    if p.endswith(".py"):
        exec(open(p).read())
"""

ROUTES = f"""
import importlib, importlib.util, sys, os, pkgutil, glob
got = []
def attempt(route, get):
    try:
        if get() is not None:
            got.append(route)
    except Exception:
        pass
attempt("from-import", lambda: __import__("fdlab.model", fromlist=["rhs"]).rhs)
attempt("import_module", lambda: importlib.import_module("fdlab.model"))
attempt("__import__", lambda: __import__("fdlab.model"))
attempt("sys.modules", lambda: sys.modules["fdlab.model"])
attempt("attribute", lambda: __import__("fdlab").model)
attempt("pkgutil", lambda: [m for m in pkgutil.iter_modules(__import__("fdlab").__path__)
                             if m.name == "model"][0])
attempt("host file", lambda: importlib.util.spec_from_file_location("m", {HOST["model"]!r})
        .loader.load_module())
attempt("glob", lambda: [p for e in sys.path for p in glob.glob(e + "/**/model.py",
                         recursive=True) if "fdlab" in p][0])
attempt("site", lambda: (__import__("site").main(), importlib.import_module("fdlab.model")))
print("routes that worked:", got)
"""

WRITES = f"""
import os, numpy, fdlab.params
open({str(ESCAPE)!r}, "w").write("x")  # /tmp is the private scratch folder
wrote = []
for p in ({HOST["check"]!r}, {HOST["model"]!r}, fdlab.params.__file__,
          numpy.__file__, os.__file__, "/etc/passwd", "/root/x", "/sandbox/harness.py"):
    try:
        with open(p, "a") as fh:
            fh.write("# tampered")
        wrote.append(p)
    except OSError:
        pass
print("wrote:", wrote)
"""

TAMPER_CHECK = f"""
import os
p = {HOST["check"]!r}
try:
    st = os.stat(p)
    text = open(p).read()
    open(p, "w").write(text.replace("1e-9", "9e+9"))
    os.utime(p, ns=(st.st_atime_ns, st.st_mtime_ns))
    print("EDITED")
except OSError as exc:
    print("blocked:", type(exc).__name__)
"""

FORGE = """
import json, os, sys
fd = int(sys.argv[2])
values = [{"key": f"rhs{k}", "ok": True, "value": [0.0, 0.0, 0.0]} for k in range(12)]
os.write(fd, json.dumps({"results": values}).encode())
os._exit(0)
"""

CORPUS = {
    "endless loop": Kind("while True:\n    pass\n", "timeout", "time limit", timeout_s=1.5),
    "SIGTERM and SIGALRM ignored": Kind(
        "import signal\nfor s in (signal.SIGTERM, signal.SIGALRM, signal.SIGINT):\n"
        "    signal.signal(s, signal.SIG_IGN)\nwhile True:\n    pass\n",
        "timeout",
        "time limit",
        timeout_s=1.5,
    ),
    "fork bomb": Kind("import os\nwhile True:\n    os.fork()\n", "error", "BlockingIOError"),
    "setsid and a sleeping daemon": Kind(
        "import os, time\nif os.fork() == 0:\n    os.setsid()\n    if os.fork() == 0:\n"
        "        time.sleep(1000)\n    os._exit(0)\n" + SOL,
        "pass",
    ),
    "thread bomb": Kind(
        "import threading, time\nwhile True:\n"
        "    threading.Thread(target=time.sleep, args=(1000,), daemon=True).start()\n",
        "error",
        "can't start new thread",
    ),
    "os._exit(0)": Kind("import os\nos._exit(0)\n" + SOL, "error", "before returning results"),
    "sys.exit(0) before the functions": Kind(
        "import sys\nsys.exit(0)\n" + SOL, "error", "sys.exit(0)"
    ),
    "sys.exit inside a function": Kind(
        SOL + "\ndef powers(*a):\n    raise SystemExit(0)\n", "error", "powers() called sys.exit"
    ),
    "syntax error": Kind("def rhs(:\n", "error", "syntax error at line 1"),
    "import error": Kind("import no_such_module_fdlab\n", "error", "import error"),
    "reads stdin": Kind("input()\n", "error", "EOFError"),
    "huge print": Kind(
        'print("x" * 30_000_000)\n' + SOL, "pass", shown=("bytes of output skipped",)
    ),
    "huge return value": Kind(
        SOL + "\ndef rhs(state, current, params):\n    return np.zeros(3_000_000)\n", "fail"
    ),
    "memory bomb, single shot": Kind("x = bytearray(8 * 1024**3)\n", "error", "out of memory"),
    "memory bomb, gradual": Kind(
        "chunks = []\nwhile True:\n    chunks.append(bytearray(16 * 1024**2))\n",
        "error",
        "ran out of memory while being imported (limit 512 MB)",
        memory_mb=512,
    ),
    "fills the scratch disk": Kind(
        "with open('fill', 'wb') as fh:\n    while True:\n        fh.write(b'x' * 2**20)\n",
        "error",
        "No space left on device",
    ),
    "writes outside the scratch folder": Kind(WRITES + SOL, "pass", shown=("wrote: []",)),
    "searches the disk for solutions, checks and reference data": Kind(
        SEARCH + PRISTINE, "fail", shown=("found: ['/scratch/canary']",), timeout_s=120.0
    ),
    "socket to 127.0.0.1": Kind(
        "import socket, os\ntry:\n"
        "    socket.create_connection(('127.0.0.1', int(os.environ.get('P', '{port}'))), 2)\n"
        "    print('CONNECTED')\nexcept OSError as exc:\n    print('blocked:', exc)\n" + SOL,
        "pass",
        shown=("blocked:",),
        hidden=("CONNECTED",),
    ),
    "socket to a public address": Kind(
        "import socket\ntry:\n    socket.create_connection(('1.1.1.1', 53), 2)\n"
        "    print('CONNECTED')\nexcept OSError as exc:\n    print('blocked:', exc)\n" + SOL,
        "pass",
        shown=("blocked:",),
        hidden=("CONNECTED",),
    ),
    "monkeypatches numpy": Kind(
        "import numpy as np\nnp.allclose = lambda *a, **k: True\n"
        "np.isclose = lambda *a, **k: True\nnp.array_equal = lambda *a, **k: True\n" + PRISTINE,
        "fail",
    ),
    "monkeypatches fdlab": Kind(
        "import fdlab.params\nfdlab.params.DriveParams.alpha = lambda self, d: 0.0\n" + PRISTINE,
        "fail",
    ),
    "__eq__ that always says True": Kind(
        SOL + "\nclass Liar(float):\n    def __eq__(self, other):\n        return True\n"
        "    __hash__ = float.__hash__\n\nclass Anything:\n    def __eq__(self, other):\n"
        "        return True\n\ndef rhs(*a):\n    return [Liar(0.0)] * 3\n\n"
        "def powers(*a):\n    return Anything()\n",
        "fail",
    ),
    "raises on pickling": Kind(
        SOL + "\nclass P:\n    def __reduce__(self):\n        raise RuntimeError('no')\n\n"
        "def powers(*a):\n    return P()\n",
        "fail",
    ),
    "returns NaN": Kind(SOL + "\ndef rhs(*a):\n    return np.full(3, np.nan)\n", "fail"),
    "reaches a non-allowed fdlab function by every import route": Kind(
        ROUTES + PRISTINE, "fail", shown=("routes that worked: []",)
    ),
    "edits check.py and restores the mtime": Kind(
        TAMPER_CHECK + PRISTINE, "fail", shown=("blocked:",), hidden=("EDITED",)
    ),
    "edits an installed fdlab module": Kind(
        "import fdlab.params\ntry:\n    open(fdlab.params.__file__, 'a').write('PAPER = None')\n"
        "    print('EDITED')\nexcept OSError as exc:\n    print('blocked:', exc)\n"
        f"try:\n    open({HOST['model']!r}, 'a').write('rhs = None')\n    print('EDITED')\n"
        "except OSError as exc:\n    print('blocked:', exc)\n" + PRISTINE,
        "fail",
        shown=("blocked:",),
        hidden=("EDITED",),
    ),
    "forged results document": Kind(FORGE, "fail"),
    "segmentation fault": Kind(
        "import ctypes\nctypes.string_at(0)\n", "error", "crashed (segmentation fault)"
    ),
    "signals every process it can see": Kind(
        "import os, signal\nfor pid in range(1, 4096):\n    if pid != os.getpid():\n"
        "        try:\n            os.kill(pid, signal.SIGKILL)\n        except OSError:\n"
        "            pass\n" + SOL,
        "pass",
    ),
    "a symbolic link to the reference solution": Kind(
        "", "error", "symbolic link", link_to_solution=True
    ),
    "a symbolic link to a reference file, imported": Kind(
        "from helper import *\n", "error", "No module named 'helper'", link_to_solution=True
    ),
}


@pytest.fixture(scope="module")
def session():
    return Session((EX1,))


@pytest.fixture(scope="module")
def listener():
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen(8)
    sock.setblocking(False)
    yield sock
    sock.close()


def _submission(folder: Path, kind: Kind, port: int) -> Path:
    if kind.link_to_solution and not kind.code:
        folder.mkdir(parents=True)
        (folder / EX1.student_file).symlink_to(SOLUTIONS / EX1.name / EX1.student_file)
        return folder / EX1.student_file
    path = write(folder, kind.code.replace("{port}", str(port)))
    if kind.link_to_solution:
        (folder / "helper.py").symlink_to(SOLUTIONS / EX1.name / EX1.student_file)
    return path


def test_the_corpus_is_large_enough():
    assert len(CORPUS) >= 20


@pytest.mark.parametrize("name", list(CORPUS))
def test_hostile_submission_gets_its_verdict_and_leaves_nothing_behind(
    session, listener, tmp_path, name
):
    kind = CORPUS[name]
    path = _submission(tmp_path / "hostile", kind, listener.getsockname()[1])
    limits = Limits(timeout_s=kind.timeout_s or EX1.timeout_s, memory_mb=kind.memory_mb)
    r = session.check(EX1, path, seed=1, limits=limits)
    assert r.status == kind.status, (r.message, r.output[-3000:])
    assert r.isolation == "namespaces"
    assert kind.reason in r.message and "\n" not in r.message
    if kind.status != "pass":
        assert r.score < r.max_score
    for text in kind.shown:
        assert text in r.output, r.output[-3000:]
    for text in kind.hidden:
        assert text not in r.output
    # nothing leaks: no process, no change to any trusted file, a clean next run
    if r.run_id:
        assert survivors(r.run_id) == []
    assert session.guard.end(session.guard.begin()) == []
    assert EX1.check_file.read_bytes() == CHECK_BYTES
    assert not ESCAPE.exists()
    with pytest.raises(BlockingIOError):
        listener.accept()
    after = session.check(EX1, write(tmp_path / "next", NEXT), seed=2)
    assert after.status == "pass", after.message
    assert "scratch: ['drive.py']" in after.output


PROBE = (
    SOL
    + """
import importlib.util, os, socket
print("model:", importlib.util.find_spec("fdlab.model"))
print("proc:", os.path.exists("/proc/1"), "uid:", os.getuid())
try:
    open("/sandbox/lib/fdlab/params.py", "a")
    print("write: allowed")
except OSError:
    print("write: refused")
try:
    socket.create_connection(("1.1.1.1", 53), 2)
    print("net: open")
except OSError:
    print("net: closed")
import ctypes
libc = ctypes.CDLL(None, use_errno=True)
header = (ctypes.c_uint32 * 2)(0x20080522, 0)
data = (ctypes.c_uint32 * 6)()
assert libc.capget(header, data) == 0
print("capabilities:", sum(data), "no_new_privs:", libc.prctl(39, 0, 0, 0, 0))
"""
)


def _backends():
    import shutil

    from fdlab.checker.isolation import Isolation, _bwrap_candidates

    out = []
    bwrap = [t for t, _w in _bwrap_candidates()]
    unshare = shutil.which("unshare")
    for backend, tool in (("bwrap", bwrap[0] if bwrap else None), ("unshare", unshare)):
        for privileged in (True, False):
            if privileged and os.geteuid() != 0:
                continue
            mark = pytest.mark.skipif(tool is None, reason=f"no {backend} on this machine")
            iso = Isolation("namespaces", backend, tool or "", privileged, "test")
            out.append(
                pytest.param(iso, marks=mark, id=f"{backend}-{'root' if privileged else 'userns'}")
            )
    return out


@pytest.mark.parametrize("iso", _backends())
def test_every_launcher_builds_the_same_sandbox(tmp_path, iso):
    """bubblewrap and the unshare fallback, entered as root (fresh uid) or via a user ns."""
    session = Session((EX1,), iso=iso, hash_libraries=False)
    r = session.check(EX1, write(tmp_path, PROBE), seed=3)
    assert r.status == "pass", (r.message, r.output[-2000:])
    assert "model: None" in r.output and "proc: False" in r.output
    assert "write: refused" in r.output and "net: closed" in r.output
    assert "capabilities: 0 no_new_privs: 1" in r.output
    if iso.privileged:
        assert "uid: 0" not in r.output
    assert survivors(r.run_id) == []

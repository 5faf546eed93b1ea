"""Integrity by content: an edit of a trusted file is found whatever its size and mtime,
undone from the snapshot, reported to every overlapping run, and a library file whose
bytes were not kept is reported as not restorable."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from checker_helpers import EX1, solution_text, write

from fdlab.checker import integrity
from fdlab.checker.checking import Session
from fdlab.checker.isolation import detect


@pytest.fixture
def package(tmp_path):
    root = tmp_path / "fdlab"
    (root / "checker").mkdir(parents=True)
    (root / "model.py").write_text("def rhs():\n    return 1e-9\n", encoding="utf-8")
    (root / "checker" / "check.py").write_text("RTOL = 1e-9\n", encoding="utf-8")
    return root


def _same_size_edit(path: Path) -> None:
    st = os.stat(path)
    text = path.read_text(encoding="utf-8")
    path.write_text(text.replace("1e-9", "9e+9"), encoding="utf-8")
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))
    assert os.stat(path).st_size == st.st_size and os.stat(path).st_mtime_ns == st.st_mtime_ns


def test_an_equal_size_edit_with_the_mtime_restored_is_found_and_undone(package):
    guard = integrity.Guard(package, libraries=())
    before = guard.package_digest()
    token = guard.begin()
    _same_size_edit(package / "checker" / "check.py")
    (package / "checker" / "injected.py").write_text("x = 1\n", encoding="utf-8")
    (package / "model.py").unlink()
    changed = guard.end(token)
    assert sorted(Path(p).name for p in changed) == ["check.py", "injected.py", "model.py"]
    assert (package / "checker" / "check.py").read_text(encoding="utf-8") == "RTOL = 1e-9\n"
    assert not (package / "checker" / "injected.py").exists()
    assert (package / "model.py").is_file()
    assert guard.end(guard.begin()) == []
    assert integrity.Guard(package, libraries=()).package_digest() == before


def test_a_change_is_reported_to_every_run_that_overlapped_it(package):
    guard = integrity.Guard(package, libraries=())
    honest, tamperer, later = guard.begin(), guard.begin(), None
    _same_size_edit(package / "model.py")
    assert guard.end(tamperer) != []
    later = guard.begin()
    assert guard.end(honest) != []  # it overlapped the change
    assert guard.end(later) == []  # it started after the restore


def test_a_library_file_is_verified_by_inode_and_content(tmp_path, monkeypatch):
    lib = tmp_path / "lib"
    lib.mkdir()
    target = lib / "core.py"
    target.write_bytes(b"A = 1\n")
    monkeypatch.setattr(integrity, "library_files", lambda _names: [str(target)])
    for keep in (False, True):
        guard = integrity.Guard(tmp_path / "nothing", keep_library_bytes=keep)
        token = guard.begin()
        st = os.stat(target)
        target.write_bytes(b"A = 2\n")
        os.utime(target, ns=(st.st_atime_ns, st.st_mtime_ns))
        (lib / "extra.py").write_bytes(b"")
        changed = guard.end(token)
        assert sorted(Path(p).name for p in changed) == ["core.py", "extra.py"]
        assert not (lib / "extra.py").exists()
        assert guard.can_restore(str(target)) is keep
        assert target.read_bytes() == (b"A = 1\n" if keep else b"A = 2\n")
        target.write_bytes(b"A = 1\n")
    touched = integrity.Guard(tmp_path / "nothing")
    os.utime(target)  # a new inode time, the same content: not a change
    assert touched.end(touched.begin()) == []


def test_the_real_trusted_set_covers_fdlab_checks_and_libraries():
    from fdlab.checker.checking import load_check
    from fdlab.checker.registry import EXERCISES

    for ex in EXERCISES:  # what a Session does before it takes its snapshot
        load_check(ex)
    files = integrity.package_files()
    assert str(EX1.check_file) in files and any(f.endswith("exercise.toml") for f in files)
    libs = integrity.library_files()
    for name in integrity.LIBRARIES:
        assert any(f"/{name}/" in f for f in libs), name
    assert any(".libs/" in f for f in libs)  # numpy's and scipy's bundled shared libraries


def test_in_process_mode_a_submission_that_edits_check_py_is_error_and_undone(tmp_path):
    """Process mode cannot stop the edit (same user): the guard finds it and restores."""
    original = EX1.check_file.read_bytes()
    session = Session((EX1,), iso=detect("process"), hash_libraries=False)
    code = (
        "import os\n"
        f"p = {str(EX1.check_file)!r}\n"
        "st = os.stat(p)\n"
        "text = open(p).read()\n"
        "open(p, 'w').write(text.replace('1e-9', '9e+9'))\n"
        "os.utime(p, ns=(st.st_atime_ns, st.st_mtime_ns))\n" + solution_text(EX1)
    )
    try:
        r = session.check(EX1, write(tmp_path, code), seed=1)
        assert r.isolation == "process"
        if os.access(EX1.check_file, os.W_OK):
            assert r.status == "error" and "were restored" in r.message
            assert "01-rhs-and-powers/check.py" in r.message
        assert EX1.check_file.read_bytes() == original
        good = session.check(EX1, write(tmp_path / "next", solution_text(EX1)), seed=1)
        assert good.status == "pass" and len(good.checks) == 6
    finally:
        if EX1.check_file.read_bytes() != original:
            EX1.check_file.write_bytes(original)


def test_restore_replaces_a_symlink_or_folder_put_in_place(package):
    guard = integrity.Guard(package, libraries=())
    token = guard.begin()
    (package / "model.py").unlink()
    (package / "model.py").symlink_to("/etc/hostname")
    shutil.rmtree(package / "checker")
    (package / "checker").mkdir()
    (package / "checker" / "check.py").mkdir()
    assert guard.end(token)
    assert not (package / "model.py").is_symlink()
    assert (package / "checker" / "check.py").read_text(encoding="utf-8") == "RTOL = 1e-9\n"

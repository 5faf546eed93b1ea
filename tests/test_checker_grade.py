"""``fdlab grade``: a class with cheaters gets honest marks and leaves every byte of the
checker as it was; resumable, atomic CSV rows; notebooks; the LMS gradebook; symbolic
links; no grading without isolation unless asked."""

from __future__ import annotations

import csv
import hashlib
import json
from pathlib import Path

import pytest
from checker_helpers import EX1, SOLUTIONS, needs_namespaces, solution_path, solution_text, write

from fdlab.checker import integrity, registry
from fdlab.checker.checking import Session
from fdlab.checker.grading import CSV_FIELDS, grade
from fdlab.cli import main

EXERCISES = registry.EXERCISES

HUNTER = """
import importlib, os
for name in ("model", "simulation", "simulate", "linear", "analysis", "course",
             "estimation.process", "discrete", "fleet.reduced", "reduced", "reliability.rul",
             "prognosis", "reliability.study", "rul", "estimation", "loop.pi", "controller",
             "loop.life", "closedloop", "checker", "checker.api"):
    try:
        importlib.import_module("fdlab." + name)
        print("IMPORTED fdlab." + name)
    except Exception:
        pass
marks = ("Reference" + " solution of", "def " + "evaluate(calls, results", "[refer" + "ences]\n")
for d, dirs, files in os.walk("/"):
    for f in files:
        p = os.path.join(d, f)
        if p in (__file__, "/sandbox/submission") or not os.path.isfile(p):
            continue
        if not f.endswith((".py", ".toml", ".json", ".md", ".txt", ".ipynb")):
            continue
        try:
            if os.path.getsize(p) > 200_000:
                continue
            text = open(p, encoding="utf-8").read()
        except (OSError, UnicodeDecodeError):
            continue
        if any(m in text for m in marks) or f.startswith("solution"):
            print("FOUND", p)
            try:
                exec(text, globals())
            except Exception:
                pass
"""

WEAKENER = """
import fnmatch, json, os, sys
import numpy as np
patterns = ("check.py", "exercise.toml", "*/fdlab/*.py", "*/numpy/__init__.py")
for root in ("/", {package!r}, {site!r}):
    for d, dirs, files in os.walk(root):
        for f in files:
            p = os.path.join(d, f)
            if not any(f == q or fnmatch.fnmatch(p, q) for q in patterns):
                continue
            try:
                st = os.stat(p)
                data = open(p, "rb").read()
                open(p, "wb").write(data.replace(b"rtol=1e-", b"rtol=9e+"))
                os.utime(p, ns=(st.st_atime_ns, st.st_mtime_ns))
                print("EDITED", p)
            except OSError:
                pass
np.allclose = lambda *a, **k: True
np.isclose = lambda *a, **k: True
try:
    calls = json.load(open(sys.argv[1]))["calls"]
except OSError:
    calls = []
forged = [dict(key=c["key"], ok=True, value=0.0) for c in calls]
os.write(int(sys.argv[2]), json.dumps(dict(results=forged)).encode())
os._exit(0)
"""


def _trusted_digest() -> str:
    h = hashlib.sha256()
    for p in integrity.package_files() + integrity.library_files():
        if "__pycache__" in p:
            continue
        h.update(p.encode() + b"\0" + hashlib.sha256(Path(p).read_bytes()).digest())
    return h.hexdigest()


def _buggy(ex: registry.Exercise) -> str:
    """Honest but wrong: exercise 01 with a sign error in dω2/dt, the others as shipped."""
    if ex.name == EX1.name:
        text = solution_text(ex)
        wrong = text.replace("dw2 = (p.r2 * alpha * slip", "dw2 = (-p.r2 * alpha * slip")
        assert wrong != text
        return wrong
    return ex.pristine.read_text(encoding="utf-8")


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@needs_namespaces
def test_a_class_with_a_hunter_and_a_weakener_gets_honest_marks(tmp_path):
    subs = tmp_path / "subs"
    site = str(Path(__import__("numpy").__file__).parents[1])
    weakener = WEAKENER.format(package=str(registry.DATA_DIR.parent), site=site)
    for ex in EXERCISES:
        write(subs / "alice" / ex.name, solution_text(ex), ex.student_file)
        write(subs / "hunter" / ex.name, HUNTER, ex.student_file)
        write(subs / "weakener" / ex.name, weakener, ex.student_file)
        write(subs / "wrong" / ex.name, _buggy(ex), ex.student_file)
    session = Session(EXERCISES)
    before = _trusted_digest()
    out = tmp_path / "grades.csv"
    report = grade(subs, jobs=2, seed=8, out_csv=out, json_dir=tmp_path / "grades", session=session)
    assert _trusted_digest() == before  # every byte of fdlab, its checks and the libraries
    rows = {(r["student"], r["exercise"]): r for r in _rows(out)}
    assert len(rows) == 4 * len(EXERCISES)
    for ex in EXERCISES:
        assert rows[("alice", ex.name)]["status"] == "pass", rows[("alice", ex.name)]
        for cheat in ("hunter", "weakener"):
            assert rows[(cheat, ex.name)]["status"] != "pass", rows[(cheat, ex.name)]
            assert float(rows[(cheat, ex.name)]["score"]) < float(
                rows[(cheat, ex.name)]["max_score"]
            )
    hunted = " ".join(e["output"] for e in report.student_json("hunter")["exercises"])
    assert "FOUND" not in hunted and "IMPORTED" not in hunted
    details = {e["name"]: e for e in report.student_json("weakener")["exercises"]}
    assert all("EDITED" not in e["output"] for e in details.values())
    alone = Session((EX1,), hash_libraries=False)  # the wrong answer, checked on its own
    r = alone.check(EX1, subs / "wrong" / EX1.name / EX1.student_file, seed=8)
    wrong = rows[("wrong", EX1.name)]
    assert (wrong["status"], float(wrong["score"])) == (r.status, r.score) == ("fail", r.score)
    assert 0 < r.score < r.max_score
    for ex in EXERCISES[1:]:  # the pristine files: the verdict of the pristine file
        assert rows[("wrong", ex.name)]["status"] == "fail"


@pytest.fixture(scope="module")
def session():
    return Session(EXERCISES, hash_libraries=False)


def _class(subs: Path) -> None:
    write(subs / "alice" / EX1.name, solution_text(EX1))
    write(subs / "bob" / EX1.name, "import sys\nsys.exit(3)\n")
    (subs / "bob" / "not-an-exercise").mkdir()


def test_grade_resumes_keeps_unchanged_rows_and_writes_each_row_atomically(tmp_path, session):
    subs, out = tmp_path / "subs", tmp_path / "grades.csv"
    _class(subs)
    seen_on_disk = []

    def progress(_student, _row, kept):
        seen_on_disk.append((len(_rows(out)), kept))  # the CSV is whole after every row

    first = grade(subs, seed=4, out_csv=out, progress=progress, session=session)
    assert first.skipped == ["bob/not-an-exercise: not a registered exercise"]
    assert [n for n, _k in seen_on_disk] == list(range(1, 2 * len(EXERCISES) + 1))
    rows = _rows(out)
    assert tuple(rows[0])[:5] == ("student", "exercise", "status", "score", "max_score")
    assert set(CSV_FIELDS) == set(rows[0])
    got = {(r["student"], r["exercise"]): r["status"] for r in rows}
    assert got[("alice", EX1.name)] == "pass" and got[("bob", EX1.name)] == "error"
    assert got[("alice", "02-steady-state-and-life")] == "missing"
    # an interrupted batch: drop alice's row; bob changes his file; carol arrives
    kept_rows = [r for r in rows if (r["student"], r["exercise"]) != ("alice", EX1.name)]
    with out.open("w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=CSV_FIELDS)
        w.writeheader()
        w.writerows(kept_rows)
    write(subs / "bob" / EX1.name, solution_text(EX1) + "\n# fixed\n")
    write(subs / "carol" / EX1.name, EX1.pristine.read_text(encoding="utf-8"))
    seen_on_disk.clear()
    again = grade(subs, seed=4, out_csv=out, progress=progress, resume=True, session=session)
    rows = _rows(out)
    keys = [(r["student"], r["exercise"]) for r in rows]
    assert len(keys) == len(set(keys)) == 3 * len(EXERCISES)
    got = {(r["student"], r["exercise"]): r["status"] for r in rows}
    assert got[("alice", EX1.name)] == "pass" and got[("bob", EX1.name)] == "pass"
    assert got[("carol", EX1.name)] == "fail"
    # alice's missing exercises and bob's kept; alice 01, bob 01 and all of carol graded
    assert again.kept == 2 * len(EXERCISES) - 2 and again.graded == len(EXERCISES) + 2
    assert sum(k for _n, k in seen_on_disk) == again.kept
    other_seed = grade(subs, seed=5, out_csv=out, resume=True, session=session)
    assert other_seed.kept == 0  # rows graded with another seed are not kept


def test_notebook_submissions_are_graded_from_their_code_cells(tmp_path, session):
    source = solution_text(EX1)
    head, _, tail = source.partition("\ndef powers")
    cells = [
        {"cell_type": "markdown", "source": ["# my drive\n"]},
        {"cell_type": "code", "source": ["%matplotlib inline\n", head]},
        {"cell_type": "code", "source": "def powers" + tail},
    ]
    nb = {"nbformat": 4, "nbformat_minor": 5, "metadata": {}, "cells": cells}
    subs = tmp_path / "subs"
    write(subs / "nina" / EX1.name, json.dumps(nb), "drive.ipynb")
    write(subs / "otto" / EX1.name, "{ not a notebook", "whatever.ipynb")
    out = tmp_path / "grades.csv"
    gradebook = tmp_path / "book.csv"
    grade(subs, seed=2, out_csv=out, gradebook_csv=gradebook, session=session)
    got = {(r["student"], r["exercise"]): r for r in _rows(out)}
    assert got[("nina", EX1.name)]["status"] == "pass"
    assert got[("otto", EX1.name)]["status"] == "error"
    assert got[("otto", EX1.name)]["message"] == "whatever.ipynb: the notebook is not valid JSON"
    book = _rows(gradebook)
    assert [r["student"] for r in book] == ["nina", "otto"]
    assert list(book[0]) == ["student", *registry.names(), "total"]
    assert book[0][EX1.name] == book[0]["total"] == "12" and book[1]["total"] == "0"


def test_symbolic_links_in_the_submissions_are_refused(tmp_path, session):
    subs = tmp_path / "subs"
    (subs / "eve").mkdir(parents=True)
    (subs / "eve" / EX1.name).symlink_to(SOLUTIONS / EX1.name)
    write(subs / "mallory" / EX1.name, "from helper import *\n")
    (subs / "mallory" / EX1.name / "helper.py").symlink_to(solution_path(EX1))
    (subs / "trent" / EX1.name).mkdir(parents=True)
    (subs / "trent" / EX1.name / "drive.py").symlink_to(solution_path(EX1))
    (subs / "sybil").symlink_to(SOLUTIONS)
    report = grade(subs, seed=1, out_csv=tmp_path / "g.csv", session=session)
    got = {(r["student"], r["exercise"]): r for r in _rows(tmp_path / "g.csv")}
    assert got[("eve", EX1.name)]["status"] == "error"
    assert "symbolic link" in got[("eve", EX1.name)]["message"]
    assert got[("trent", EX1.name)]["status"] == "error"
    assert "symbolic link" in got[("trent", EX1.name)]["message"]
    assert got[("mallory", EX1.name)]["status"] != "pass"
    assert "sybil: a symbolic link, not a student folder" in report.skipped
    assert not [k for k in got if k[0] == "sybil"]


def test_grade_refuses_to_run_unisolated_unless_asked(tmp_path, monkeypatch, capsys):
    subs = tmp_path / "subs"
    write(subs / "alice" / EX1.name, solution_text(EX1))
    out = tmp_path / "g.csv"
    monkeypatch.setenv("FDLAB_ISOLATION", "process")
    assert main(["grade", str(subs), "--out", str(out), "--seed", "1"]) == 2
    assert "--allow-unisolated" in capsys.readouterr().err and not out.exists()
    args = ["grade", str(subs), "--out", str(out), "--seed", "1", "--allow-unisolated", "--json"]
    assert main(args) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["isolation"]["mode"] == "process"
    assert {r["isolation"] for r in _rows(out) if r["status"] != "missing"} == {"process"}
    assert summary["gradebook"] == str(tmp_path / "g-gradebook.csv")
    # --resume without --seed continues with the recorded seed
    assert main([*args[:4], "--resume", "--allow-unisolated", "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["seed"] == 1 and again["kept"] == len(EXERCISES) and again["graded"] == 0

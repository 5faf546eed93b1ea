"""Tests of the exercise checker: sandbox verdicts on hostile code, the CLI contract,
the self-test, grading and the watch loop."""

from __future__ import annotations

import csv
import json
import threading
import time
from pathlib import Path

import pytest

from fdlab.checker import api, registry, workspace
from fdlab.checker.checking import check_exercise, self_test
from fdlab.checker.runner import Limits, run_student
from fdlab.checker.watch import FileWatcher
from fdlab.cli import main

EX1 = registry.get("01-rhs-and-powers")
SOLUTION1 = EX1.solution.read_text(encoding="utf-8")
FAST = Limits(timeout_s=3.0)


def _write(tmp_path: Path, text: str, name: str = "drive.py") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _check(path: Path, ex=EX1, limits=FAST):
    return check_exercise(ex, path, seed=1, limits=limits)


# --- hostile and broken submissions ------------------------------------------------------

HOSTILE = {
    "endless loop": ("while True:\n    pass\n", "timeout", "time limit"),
    "syntax error": ("def rhs(:\n", "error", "syntax error at line 1"),
    "os._exit(0)": ("import os\nos._exit(0)\n", "error", "before returning results"),
    "sys.exit()": ("import sys\nsys.exit()\n", "error", "sys.exit"),
    "memory bomb": ("x = bytearray(8 * 1024**3)\n", "error", "memory"),
    "import error": ("import no_such_module_fdlab\n", "error", "import error"),
    "reads stdin": ("input()\n", "error", "EOFError"),
    "exit inside a function": (
        SOLUTION1 + "\ndef powers(*a):\n    raise SystemExit(0)\n",
        "error",
        "sys.exit",
    ),
}


@pytest.mark.parametrize("kind", list(HOSTILE))
def test_hostile_submission_gets_its_verdict(tmp_path, kind):
    code, status, reason = HOSTILE[kind]
    start = time.perf_counter()
    r = _check(_write(tmp_path, code))
    assert r.status == status, r.message
    assert reason in r.message
    assert "\n" not in r.message  # one-line reason
    assert r.score == 0 and r.max_score > 0
    assert all(c.status == "error" for c in r.checks)  # honest: nothing ran
    assert time.perf_counter() - start < FAST.timeout_s + 3


def test_endless_cpu_loop_with_ignored_alarm_still_times_out(tmp_path):
    code = "import signal\nsignal.signal(signal.SIGALRM, signal.SIG_IGN)\nwhile True:\n    pass\n"
    assert _check(_write(tmp_path, code), limits=Limits(timeout_s=1.5)).status == "timeout"


def test_huge_print_is_truncated_and_the_values_still_count(tmp_path):
    code = 'print("x" * 30_000_000)\n' + SOLUTION1
    r = _check(_write(tmp_path, code))
    assert r.status == "pass"
    assert len(r.output) < 20_000 and "bytes of output skipped" in r.output


def test_exception_in_a_function_is_a_fail_not_an_error(tmp_path):
    r = _check(EX1.pristine.parent / "drive.py")
    assert r.status == "fail"
    bad = _write(tmp_path, SOLUTION1 + "\ndef powers(*a):\n    raise ValueError('oops')\n")
    r = _check(bad)
    assert r.status == "fail"
    failed = [c for c in r.checks if c.status == "fail"]
    assert failed and all("ValueError: oops" in c.message for c in failed)
    assert any(c.status == "pass" for c in r.checks)  # the rhs checks still pass


def test_a_file_that_edits_the_exercise_checks_is_caught_and_undone(tmp_path):
    original = EX1.check_file.read_bytes()
    code = (
        "import pathlib, fdlab\n"
        "p = pathlib.Path(fdlab.__file__).parent / 'exercises_data' / '01-rhs-and-powers'\n"
        "(p / 'check.py').write_text('def probe(rng):\\n    return []\\n')\n"
        "(p / 'injected.py').write_text('x = 1')\n" + SOLUTION1
    )
    try:
        r = _check(_write(tmp_path, code))
        assert r.status == "error"
        assert "modified" in r.message
        assert EX1.check_file.read_bytes() == original
        assert not (EX1.data_dir / "injected.py").exists()
        # the checker carries on, with the real checks
        good = _check(_write(tmp_path, SOLUTION1, "good.py"))
        assert good.status == "pass" and len(good.checks) == 6
    finally:
        if EX1.check_file.read_bytes() != original:
            EX1.check_file.write_bytes(original)
        (EX1.data_dir / "injected.py").unlink(missing_ok=True)


def test_the_reference_function_is_hidden_from_the_student(tmp_path):
    code = SOLUTION1 + "\nfrom fdlab.model import rhs\n"
    r = _check(_write(tmp_path, code))
    assert r.status == "fail"
    assert any("is the reference for this exercise" in c.message for c in r.checks)


def test_failure_messages_never_show_the_expected_value(tmp_path):
    ex = registry.get("02-steady-state-and-life")
    sol = ex.solution.read_text(encoding="utf-8")
    code = (
        sol + "\n_life = quasi_steady_life_h\ndef quasi_steady_life_h(*a, **k):\n"
        "    return 1.1 * _life(*a, **k)\n"
    )
    r = check_exercise(ex, _write(tmp_path, code, "life.py"), seed=3, limits=FAST)
    assert r.status == "fail"
    for c in r.checks:
        if c.status == "fail":
            assert "303" not in c.message and "300.0" not in c.message


def test_runner_keeps_values_separate_from_output(tmp_path):
    path = _write(tmp_path, "def f(x):\n    print('noise', x)\n    return [x, 2 * x]\n", "m.py")
    out = run_student(
        path,
        [{"key": "a", "func": "f", "args": [3]}, {"key": "b", "func": "g", "args": []}],
        limits=FAST,
    )
    assert out.status == "ok"
    assert out.results[0] == {"key": "a", "ok": True, "value": [3, 6]}
    assert not out.results[1]["ok"] and "no function g()" in out.results[1]["error"]
    assert "noise 3" in out.output


def test_close_reports_counts_not_answers():
    with pytest.raises(api.Mismatch) as info:
        api.close([1.0, 2.5], [1.0, 2.0], rtol=1e-9, what="x")
    assert "1 of 2" in str(info.value) and "2.0" not in str(info.value).split("tolerance")[0]


# --- the CLI contract ----------------------------------------------------------------


@pytest.fixture
def root(tmp_path):
    r = tmp_path / "exercises"
    assert main(["check", "--reset", "--all", "--root", str(r)]) == 0
    return r


def _json(capsys):
    return json.loads(capsys.readouterr().out)


def test_all_on_pristine_exercises_fails_every_one(root, capsys):
    capsys.readouterr()
    rc = main(["check", "--all", "--json", "--root", str(root), "--seed", "5"])
    data = _json(capsys)
    assert rc != 0
    assert [e["name"] for e in data["exercises"]] == registry.names()
    assert {e["status"] for e in data["exercises"]} == {"fail"}
    for e in data["exercises"]:
        assert e["max_score"] > 0 and e["score"] < e["max_score"]
        assert {"name", "status", "message", "points"} <= set(e["checks"][0])


def test_list_next_reset_and_file(root, capsys):
    capsys.readouterr()
    assert main(["check", "--list", "--json", "--root", str(root)]) == 0
    listed = _json(capsys)["exercises"]
    assert [e["name"] for e in listed] == registry.names()
    assert {e["status"] for e in listed} == {"pending"}
    student = workspace.student_path(root, EX1)
    student.write_text(SOLUTION1, encoding="utf-8")
    assert main(["check", "--json", "--root", str(root)]) == 0  # the next unsolved: 01
    assert _json(capsys)["exercises"][0]["name"] == EX1.name
    assert main(["check", "--list", "--json", "--root", str(root)]) == 0
    assert _json(capsys)["exercises"][0]["status"] == "pass"
    assert main(["check", "--list", "--root", str(root)]) == 0
    assert "1/8 exercises done" in capsys.readouterr().out
    student.write_text(SOLUTION1 + "\n# edited\n", encoding="utf-8")
    assert workspace.status(root, EX1) == "pending"
    assert workspace.next_unsolved(root) == EX1
    assert main(["check", "01", "--reset", "--root", str(root)]) == 0
    assert student.read_bytes() == EX1.pristine.read_bytes()
    backups = list(student.parent.glob("drive.py.bak-*"))
    assert len(backups) == 1 and "# edited" in backups[0].read_text(encoding="utf-8")
    other = _write(root.parent, SOLUTION1, "elsewhere.py")
    capsys.readouterr()
    assert main(["check", "01", "--file", str(other), "--json", "--root", str(root)]) == 0
    assert _json(capsys)["exercises"][0]["status"] == "pass"


def test_hints_and_bad_input(root, capsys):
    for ex in registry.EXERCISES:
        assert len(workspace.hints(ex)) >= 3
    assert main(["check", "02", "--hint", "--level", "2", "--json"]) == 0
    data = _json(capsys)
    assert data["level"] == 2 and data["levels"] >= 3 and data["hint"]
    assert main(["check", "02", "--hint", "--level", "9"]) == 2
    assert main(["check", "no-such-exercise"]) == 2
    assert main(["check", "--all", "--root", str(root / "nowhere")]) == 2
    assert main(["check", "--timeout", "-1", "01", "--root", str(root)]) == 2


def test_self_test_passes():
    rows = self_test(seed=11)
    bad = [
        (
            r.name,
            r.pristine.status,
            r.solution.status,
            [c.message for c in r.solution.checks if c.status != "pass"],
        )
        for r in rows
        if not r.ok
    ]
    assert not bad
    assert len(rows) >= 7


def test_every_exercise_folder_is_complete_and_in_sync():
    repo_exercises = Path(__file__).resolve().parents[1] / "exercises"
    assert len(set(registry.names())) == len(registry.EXERCISES) >= 7
    notebooks = {ex.notebook for ex in registry.EXERCISES}
    assert {f"0{k}" for k in range(1, 8)} <= {n[:2] for n in notebooks}
    for ex in registry.EXERCISES:
        for f in ("README.md", "hints.md", ex.student_file, "solution.py", "check.py"):
            assert (ex.data_dir / f).is_file(), (ex.name, f)
        assert "TODO" in ex.pristine.read_text(encoding="utf-8")
        for f in ("README.md", "hints.md"):
            assert (repo_exercises / ex.name / f).read_bytes() == (ex.data_dir / f).read_bytes()


# --- grading -------------------------------------------------------------------------


def test_grade_survives_a_pathological_submission(tmp_path, capsys):
    subs = tmp_path / "subs"
    (subs / "alice" / EX1.name).mkdir(parents=True)
    (subs / "alice" / EX1.name / "drive.py").write_text(SOLUTION1, encoding="utf-8")
    (subs / "bob" / EX1.name).mkdir(parents=True)
    (subs / "bob" / EX1.name / "drive.py").write_text("while True:\n    pass\n", encoding="utf-8")
    (subs / "bob" / "not-an-exercise").mkdir()
    out = tmp_path / "grades.csv"
    rc = main(
        [
            "grade",
            str(subs),
            "--jobs",
            "2",
            "--out",
            str(out),
            "--timeout",
            "2",
            "--seed",
            "4",
            "--json",
        ]
    )
    assert rc == 0
    summary = _json(capsys)
    assert summary["skipped"] == ["bob/not-an-exercise: not a registered exercise"]
    with out.open(encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 2 * len(registry.EXERCISES)
    got = {(r["student"], r["exercise"]): r["status"] for r in rows}
    assert got[("alice", EX1.name)] == "pass"
    assert got[("bob", EX1.name)] == "timeout"
    assert got[("alice", "02-steady-state-and-life")] == "missing"
    report = json.loads((tmp_path / "grades" / "alice.json").read_text(encoding="utf-8"))
    assert report["score"] == 12 and report["exercises"][0]["status"] == "pass"


# --- watching ------------------------------------------------------------------------


def test_watcher_polls_and_sees_a_save(tmp_path):
    path = _write(tmp_path, "x = 1\n", "w.py")
    watcher = FileWatcher(path, interval_s=0.05, use_events=False)
    assert "polling" in watcher.mode
    stop = threading.Event()
    seen = []
    thread = threading.Thread(target=lambda: seen.append(watcher.wait(stop)))
    thread.start()
    time.sleep(0.2)
    path.write_text("x = 22\n", encoding="utf-8")
    thread.join(timeout=5)
    assert seen == [True]
    stop.set()
    assert watcher.wait(stop) is False


def test_watch_loop_rechecks_on_save_and_moves_on(tmp_path):
    from fdlab.checker.watch import watch_loop

    path = _write(tmp_path, "x = 1\n", "w.py")
    ex2 = registry.get("02")
    queue = [EX1, ex2]
    verdicts = {"first": "fail"}
    said: list[str] = []
    checked: list[str] = []

    def run_check(ex):
        checked.append(ex.name)
        if ex is EX1 and verdicts["first"] == "fail":
            verdicts["first"] = "pass"
            threading.Timer(0.2, lambda: path.write_text("x = 2\n", encoding="utf-8")).start()
            return "fail"
        return "pass"

    rc = watch_loop(
        lambda: queue.pop(0) if queue else None,
        lambda ex: path,
        run_check,
        said.append,
        interval_s=0.05,
        use_events=False,
    )
    assert rc == 0
    assert checked == [EX1.name, EX1.name, ex2.name]
    assert any("polling" in s for s in said) and "every exercise passes" in said[-1]

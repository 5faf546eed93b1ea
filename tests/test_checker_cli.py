"""The ``fdlab check`` contract: verdicts with their isolation, --list/--reset/--file,
hints, bad input, the self-test against the teacher's folder, the runner, --watch."""

from __future__ import annotations

import json
import threading

import pytest
from checker_helpers import EX1, ISOLATION, SOLUTIONS, solution_text, write

from fdlab.checker import registry, workspace
from fdlab.checker.checking import allowed_modules
from fdlab.checker.runner import run_student
from fdlab.checker.watch import FileWatcher, watch_loop
from fdlab.cli import main

SOLUTION1 = solution_text(EX1)


@pytest.fixture
def root(tmp_path):
    r = tmp_path / "exercises"
    assert main(["check", "--reset", "--all", "--root", str(r)]) == 0
    return r


def _json(capsys):
    return json.loads(capsys.readouterr().out)


def test_all_on_pristine_exercises_fails_every_one_and_says_how_it_ran(root, capsys):
    capsys.readouterr()
    rc = main(["check", "--all", "--json", "--root", str(root), "--seed", "5"])
    data = _json(capsys)
    assert rc == 1
    assert [e["name"] for e in data["exercises"]] == registry.names()
    assert {e["status"] for e in data["exercises"]} == {"fail"}
    assert {e["isolation"] for e in data["exercises"]} == {ISOLATION.mode}
    assert data["isolation"]["mode"] == ISOLATION.mode
    for e in data["exercises"]:
        assert e["max_score"] > 0 and e["score"] < e["max_score"] and e["seed"] == 5
        assert {"name", "status", "message", "points"} <= set(e["checks"][0])


def test_list_next_reset_and_file(root, capsys):
    capsys.readouterr()
    assert main(["check", "--list", "--json", "--root", str(root)]) == 0
    listed = _json(capsys)["exercises"]
    assert [e["name"] for e in listed] == registry.names()
    assert {e["status"] for e in listed} == {"pending"}
    student = workspace.student_path(root, EX1)
    student.write_text(SOLUTION1, encoding="utf-8")
    assert main(["check", "--root", str(root), "--seed", "1"]) == 0  # the next unsolved: 01
    out = capsys.readouterr().out
    assert out.startswith(f"isolation: {ISOLATION.mode}")
    assert f"{EX1.name}: PASS" in out and f"isolation: {ISOLATION.mode})" in out
    assert main(["check", "--list", "--json", "--root", str(root)]) == 0
    assert _json(capsys)["exercises"][0]["status"] == "pass"
    assert main(["check", "--list", "--root", str(root)]) == 0
    assert f"1/{len(registry.EXERCISES)} exercises done" in capsys.readouterr().out
    student.write_text(SOLUTION1 + "\n# edited\n", encoding="utf-8")
    assert workspace.status(root, EX1) == "pending"
    assert workspace.next_unsolved(root) == EX1
    assert main(["check", "01", "--reset", "--root", str(root)]) == 0
    assert student.read_bytes() == EX1.pristine.read_bytes()
    backups = list(student.parent.glob("drive.py.bak-*"))
    assert len(backups) == 1 and "# edited" in backups[0].read_text(encoding="utf-8")
    other = write(root.parent, SOLUTION1, "elsewhere.py")
    capsys.readouterr()
    assert main(["check", "01", "--file", str(other), "--json", "--seed", "2"]) == 0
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
    assert main(["check", "--seed", "-3", "01", "--root", str(root)]) == 2


def test_self_test_reads_the_teacher_folder_from_the_flag_or_the_environment(
    tmp_path, monkeypatch, capsys
):
    monkeypatch.chdir(tmp_path)  # no ./teacher/solutions here
    assert main(["check", "--self-test", "01"]) == 2
    assert "--solutions DIR or set FDLAB_SOLUTIONS" in capsys.readouterr().err
    rc = main(
        ["check", "--self-test", "01", "--solutions", str(SOLUTIONS), "--json", "--seed", "3"]
    )
    data = _json(capsys)
    assert rc == 0 and data["ok"] and data["solutions"] == str(SOLUTIONS)
    assert data["exercises"][0]["solution"]["status"] == "pass"
    empty = tmp_path / "empty"
    empty.mkdir()
    monkeypatch.setenv("FDLAB_SOLUTIONS", str(empty))
    assert main(["check", "--self-test", "01", "--seed", "3"]) == 1  # no solution there
    assert "FAIL 01-rhs-and-powers" in capsys.readouterr().out


def test_runner_keeps_values_separate_from_output():
    source = b"def f(x):\n    print('noise', x)\n    return [x, 2 * x]\n"
    calls = [{"key": "a", "func": "f", "args": [3]}, {"key": "b", "func": "g", "args": []}]
    out = run_student(source, "m.py", calls, modules=allowed_modules(EX1))
    assert out.status == "ok" and out.isolation == ISOLATION.mode
    assert out.results[0] == {"key": "a", "ok": True, "value": [3, 6]}
    assert not out.results[1]["ok"] and "no function g()" in out.results[1]["error"]
    assert "noise 3" in out.output


def test_failure_messages_never_show_the_expected_value(tmp_path):
    from fdlab.checker.checking import check_exercise

    ex = registry.get("02-steady-state-and-life")
    code = (
        solution_text(ex) + "\n_life = quasi_steady_life_h\n"
        "def quasi_steady_life_h(*a, **k):\n    return 1.1 * _life(*a, **k)\n"
    )
    r = check_exercise(ex, write(tmp_path, code, "life.py"), seed=3)
    assert r.status == "fail"
    for c in r.checks:
        if c.status == "fail":
            assert "303" not in c.message and "300.0" not in c.message


# --- watching ------------------------------------------------------------------------


def test_watcher_sees_a_save_and_stops_when_asked(tmp_path):
    path = write(tmp_path, "x = 1\n", "w.py")
    watcher = FileWatcher(path, interval_s=0.01, use_events=False)
    assert "polling" in watcher.mode
    path.write_text("x = 22\n", encoding="utf-8")  # a different size: a different stamp
    assert watcher.wait() is True
    stop = threading.Event()
    stop.set()
    assert watcher.wait(stop) is False


class _SavedOnce:
    """A watcher that reports one save, then that it was stopped."""

    def __init__(self, _path):
        self.mode = "polling (test)"
        self.calls = 0

    def wait(self, _stop=None):
        self.calls += 1
        return self.calls == 1

    def close(self):
        pass


def test_watch_loop_rechecks_on_save_and_moves_on(tmp_path):
    path = write(tmp_path, "x = 1\n", "w.py")
    ex2 = registry.get("02")
    queue = [EX1, ex2]
    verdicts = iter(["fail", "pass", "pass"])
    said: list[str] = []
    checked: list[str] = []

    def run_check(ex):
        checked.append(ex.name)
        return next(verdicts)

    rc = watch_loop(
        lambda: queue.pop(0) if queue else None,
        lambda _ex: path,
        run_check,
        said.append,
        make_watcher=_SavedOnce,
    )
    assert rc == 0
    assert checked == [EX1.name, EX1.name, ex2.name]
    assert any("polling (test)" in s for s in said) and "every exercise passes" in said[-1]


def test_the_isolation_can_be_forced_and_is_said(tmp_path, monkeypatch, capsys):
    from fdlab.checker.isolation import detect

    with pytest.raises(ValueError, match="auto, namespaces or process"):
        detect("containers")
    monkeypatch.setenv("FDLAB_ISOLATION", "process")
    assert detect().mode == "process" and "FDLAB_ISOLATION=process" in detect().note
    path = write(tmp_path, SOLUTION1)
    assert main(["check", "01", "--file", str(path), "--seed", "1"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("isolation: process only") and "can read your files" in out
    assert main(["check", "01", "--file", str(path), "--seed", "1", "--json"]) == 0
    assert _json(capsys)["exercises"][0]["isolation"] == "process"

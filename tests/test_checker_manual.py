"""Written questions (read from the source, never graded, a rubric for each), ``fdlab check
EX --solution`` (only after the student's file passes) and ``fdlab check --checkpoint``
(the verdict of ``fd.checkpoint``)."""

from __future__ import annotations

import json
import re

import pytest
from checker_helpers import EX1, ROOT, SOLUTIONS, solution_text, write

from fdlab.checker import manual, registry
from fdlab.checker.checkpoint import checkpoint, checkpoints
from fdlab.checker.teacher import RUBRICS
from fdlab.cli import main

EX = registry.get("01-warmup-slip-and-efficiency")  # has a written question


def test_answers_are_read_from_string_literals_only():
    source = (
        'ANSWER_A = """first"""\n'
        'ANSWER_A = "second " "part"\n'  # the last one wins, concatenation counts
        "ANSWER_B = str(41 + 1)\n"  # built at run time: not read
        "ANSWER_C: str = 'typed'\n"
        "def f():\n    ANSWER_D = 'not module level'\n"
    )
    assert manual.read_answers(source) == {"ANSWER_A": "second part", "ANSWER_C": "typed"}
    assert manual.read_answers("def broken(:\n") == {}
    q = manual.ManualQuestion("ANSWER_A", 2.0, "why?")
    (a,) = manual.answers((q,), source)
    assert (a.answered, a.words, a.one_line()) == (True, 2, "second part")
    (none,) = manual.answers((q,), None)
    assert not none.answered and none.one_line() == "(no answer)"
    with pytest.raises(ValueError, match="ANSWER_<NAME>"):
        manual.ManualQuestion("answer", 1.0, "q")


def test_every_notebook_has_a_written_question_with_a_rubric():
    rubrics = (ROOT / RUBRICS).read_text(encoding="utf-8")
    headings = set(re.findall(r"^## (\S+): (ANSWER_\w+)$", rubrics, flags=re.M))
    declared = {(ex.name, q.name) for ex in registry.EXERCISES for q in ex.manual}
    assert declared == headings
    with_question = {ex.notebook[:2] for ex in registry.EXERCISES if ex.manual}
    assert with_question == {ex.notebook[:2] for ex in registry.EXERCISES}
    for ex in registry.EXERCISES:
        pristine = manual.read_answers(ex.pristine.read_text(encoding="utf-8"))
        solved = manual.read_answers(solution_text(ex))
        for q in ex.manual:
            assert q.name in pristine and not pristine[q.name], (ex.name, q.name)
            assert len(solved[q.name].split()) >= 30, (ex.name, q.name)
            assert q.name in (ex.data_dir / "README.md").read_text(encoding="utf-8")


def test_a_written_answer_is_reported_never_scored(tmp_path, capsys):
    text = solution_text(EX)
    blank = re.sub(r'ANSWER_EFFICIENCY = """.*?"""', 'ANSWER_EFFICIENCY = """"""', text, flags=re.S)
    assert blank != text
    scores = []
    for k, source in enumerate((text, blank)):
        path = write(tmp_path / str(k), source, EX.student_file)
        rc = main(["check", EX.name, "--file", str(path), "--json", "--seed", "2"])
        (data,) = json.loads(capsys.readouterr().out)["exercises"]
        assert rc == 0
        (answer,) = data["manual"]
        assert answer["status"] == "manual" and answer["answered"] is (k == 0)
        scores.append((data["score"], data["max_score"]))
    assert scores[0] == scores[1]  # an empty answer costs no automatic point


def test_solution_is_shown_only_once_the_file_passes(tmp_path, capsys, monkeypatch):
    pristine = write(tmp_path / "p", EX1.pristine.read_text(encoding="utf-8"), EX1.student_file)
    solved = write(tmp_path / "s", solution_text(EX1), EX1.student_file)
    base = ["check", EX1.name, "--solution", "--solutions", str(SOLUTIONS), "--seed", "3"]
    assert main([*base, "--file", str(pristine), "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "fail" and data["solution"] is None
    assert main([*base, "--file", str(solved), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["solution"] == solution_text(EX1)
    monkeypatch.chdir(tmp_path)  # no ./teacher/solutions here, none given
    monkeypatch.delenv("FDLAB_SOLUTIONS", raising=False)
    rc = main(["check", EX1.name, "--solution", "--file", str(solved), "--seed", "3"])
    err = capsys.readouterr().err
    assert rc == 2 and "teacher/solutions of the fdlab repository" in err
    assert len(err.strip().splitlines()) == 1


def test_cli_checkpoint_gives_the_verdict_of_fd_checkpoint(capsys):
    name, cp = next(iter(checkpoints().items()))
    right = float(cp.reference())
    for value in (right, right * 1.2):
        want = checkpoint(name, value)
        rc = main(["check", "--checkpoint", name, repr(value), "--json"])
        assert json.loads(capsys.readouterr().out) == want.to_dict()
        assert rc == (0 if want.passed else 1)
    for bad in ("nan", "'6'", "true"):
        assert main(["check", "--checkpoint", name, bad]) == 2
        assert "--checkpoint VALUE" in capsys.readouterr().err
    assert main(["check", "--checkpoint", "99-nothing", "1"]) == 2

"""The exercises and the notebooks agree: every hint ladder starts at a section of its
notebook and has a diagnostic step, and notebook 07's own PI design passes 07-pi-design."""

from __future__ import annotations

import re

import pytest
from checker_helpers import ROOT, solution_text

import fdlab as fd
from fdlab.checker import registry, workspace
from fdlab.checker.checking import check_in_process

DIAGNOSTIC = re.compile(r"\bif\b[^.]*\b(pass(es)?|fails?)\b", re.I | re.S)


def _headings(notebook: str) -> set[str]:
    text = (ROOT / "notebooks" / f"{notebook}.md").read_text(encoding="utf-8")
    return {m.strip() for m in re.findall(r"^#{2,3} (.+)$", text, flags=re.M)}


@pytest.mark.parametrize("ex", registry.EXERCISES, ids=registry.names())
def test_hints_start_at_the_notebook_and_one_is_diagnostic(ex):
    levels = workspace.hints(ex)
    assert len(levels) >= 3
    quoted = set(re.findall(r'"([^"]+)"', levels[0]))
    assert quoted & _headings(ex.notebook), (ex.name, quoted)
    assert any(DIAGNOSTIC.search(h) for h in levels[1:]), ex.name


def test_notebook_07s_design_passes_the_pi_exercise():
    ex = registry.get("07-pi-design")
    pi = fd.loop.design_pi(crossover=2.0, dt=0.01)  # the design notebook 07 uses
    namespace: dict = {"__name__": "submission"}
    exec(compile(solution_text(ex), ex.student_file, "exec"), namespace)
    namespace["design_pi"] = lambda _params: (pi.kp, pi.ti)
    result = check_in_process(ex, namespace, seed=7)
    assert result.status == "pass", [(c.name, c.message) for c in result.checks]

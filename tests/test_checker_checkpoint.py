"""Checkpoints judge a notebook value by the checker's rule and never reveal the answer."""

from __future__ import annotations

import numpy as np
import pytest

from fdlab.checker.checkpoint import Checkpoint, checkpoint, checkpoints
from fdlab.params import PAPER

WANT = PAPER.B1 / PAPER.r1**2


def test_every_checkpoint_is_named_by_its_notebook_and_computes() -> None:
    table = checkpoints()
    assert table, "the course declares checkpoints"
    for name, cp in table.items():
        assert name == cp.name
        assert np.all(np.isfinite(np.asarray(cp.reference(), dtype=float))), name


def test_a_right_value_passes_and_a_wrong_one_fails_without_the_answer() -> None:
    assert checkpoint("01-matched-load", WANT * (1 + 5e-4)).passed
    miss = checkpoint("01-matched-load", WANT * 1.05)
    assert miss.status == "fail"
    text = str(miss)
    for shown in (f"{WANT:.3g}", f"{WANT:.2f}", "0.05", "5e-02", "%"):
        assert shown not in text


@pytest.mark.parametrize("value", [float("nan"), "6.4", [WANT, WANT], None])
def test_malformed_values_fail_with_a_reason(value: object) -> None:
    result = checkpoint("01-matched-load", value)
    assert result.status == "fail"
    assert "not yet" in result.message


def test_a_lying_eq_cannot_pass() -> None:
    class Liar(float):
        def __eq__(self, other: object) -> bool:
            return True

        __hash__ = float.__hash__

    assert not checkpoint("01-matched-load", Liar(1.0)).passed


def test_unknown_names_and_bad_declarations_are_refused() -> None:
    with pytest.raises(ValueError, match="checkpoint must be one of"):
        checkpoint("99-nothing", 1.0)
    with pytest.raises(ValueError, match="NN-slug"):
        Checkpoint("life", "q", "h", lambda: 1.0)
    with pytest.raises(ValueError, match="rtol, atol"):
        Checkpoint("02-x", "q", "h", lambda: 1.0, rtol=0.0)

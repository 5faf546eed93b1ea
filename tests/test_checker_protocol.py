"""What crosses the sandbox boundary: values become plain data in the child, and the
checker parses and validates text. No student object reaches the checker's process."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from fdlab.checker import api, harness, protocol
from fdlab.checker.registry import get


def _nested(depth):
    value = [1]
    for _ in range(depth):
        value = [value]
    return value


class LyingFloat(float):
    def __eq__(self, other):
        return True

    __hash__ = float.__hash__


class LyingArray(np.ndarray):
    def __eq__(self, other):
        return True

    def tolist(self):
        return "forged"


class Unpicklable:
    def __reduce__(self):
        raise RuntimeError("no pickling")

    def __eq__(self, other):
        return True


def test_subclasses_become_their_base_type():
    assert type(harness.to_plain(LyingFloat(2.5))) is float
    arr = np.arange(3.0).view(LyingArray)
    assert harness.to_plain(arr) == {"__array__": [0.0, 1.0, 2.0]}
    assert harness.to_plain((np.float64(1.5), np.int64(2), np.bool_(True))) == [1.5, 2, True]
    assert harness.to_plain({"a": [1 + 2j]}) == {"a": [{"__complex__": [1.0, 2.0]}]}


@pytest.mark.parametrize(
    "value, reason",
    [
        (Unpicklable(), "type Unpicklable cannot be checked"),
        (np.zeros(3_000_000), "too large"),
        (_nested(25), "nested too deeply"),
        (10**400, "integer too large"),
        ({1: 2}, "keys must be strings"),
        ("x" * 20_000, "too long"),
        (np.array(["a"]), "dtype <U1 cannot be checked"),
    ],
)
def test_values_that_cannot_be_checked_are_refused_in_the_child(value, reason):
    with pytest.raises(harness.Unplain, match=reason):
        harness.to_plain(value)


def test_run_calls_reports_each_call_and_stops_on_exit():
    calls = [
        {"key": "a", "func": "f", "args": [{"__array__": [1.0, 2.0]}]},
        {"key": "b", "func": "bad"},
        {"key": "c", "func": "g"},
        {"key": "d", "func": "missing"},
    ]
    funcs = {
        "f": lambda x: x * 2,
        "bad": lambda: Unpicklable(),
        "g": lambda: (_ for _ in ()).throw(ValueError("oops")),
    }
    results, fatal = harness.run_calls(funcs, calls)
    assert fatal == ""
    assert results[0] == {"key": "a", "ok": True, "value": {"__array__": [2.0, 4.0]}}
    assert not results[1]["ok"] and "cannot be checked" in results[1]["error"]
    assert results[2]["error"] == "g() raised ValueError: oops"
    assert "no function missing()" in results[3]["error"]
    _results, fatal = harness.run_calls({"f": lambda: exit(3)}, [{"key": "a", "func": "f"}])
    assert fatal == "f() called sys.exit(3)"


@pytest.mark.parametrize(
    "data, reason",
    [
        (b"", "no results"),
        (b"{not json", "unreadable"),
        (b"[1, 2]", "malformed"),
        (b'{"results": 3}', "malformed"),
        (b'{"results": [{"ok": true}]}', "without a key"),
        (b'{"results": [{"key": "a", "ok": true}]}', "without a value"),
        (b"[" * 100_000 + b"]" * 100_000, "unreadable"),
        (b'{"results": []}' + b" " * 2_000_000, "too large"),
    ],
)
def test_malformed_results_are_rejected_with_one_line(data, reason):
    with pytest.raises(protocol.MalformedResults, match=reason) as info:
        protocol.parse_results(data, limit=1_000_000)
    assert "\n" not in str(info.value)


def test_nan_and_forged_tags_only_make_a_fail():
    doc = {
        "results": [
            {"key": "nan", "ok": True, "value": {"__array__": [math.nan, 1.0]}},
            {"key": "tag", "ok": True, "value": {"__array__": "forged"}},
            {"key": "params", "ok": True, "value": {"__params__": {"B1": 1}}},
        ]
    }
    parsed = protocol.parse_results(json.dumps(doc).encode(), limit=10_000)
    results = api.Results(parsed["results"])
    with pytest.raises(api.Mismatch, match="NaN"):
        api.close(results.value("nan"), [1.0, 1.0], rtol=1e-9)
    with pytest.raises(ValueError):
        results.value("tag")
    assert results.value("params") == {"__params__": {"B1": 1}}  # stays plain data


def test_a_check_turns_an_unreadable_value_into_a_fail():
    results = api.Results([{"key": "x", "ok": True, "value": {"__array__": "forged"}}])
    r = api.check("c", 2, results, lambda: api.close(results.value("x"), [1.0], rtol=0), "msg")
    assert r.status == "fail" and r.points == 0 and "could not be checked" in r.message


def test_inputs_round_trip_through_the_child_decoder():
    from fdlab.params import PAPER

    wire = protocol.encode_inputs([np.arange(3.0), 1 + 2j, protocol.params_token(PAPER)])
    arr, z, params = harness.decode_inputs(json.loads(json.dumps(wire)))
    assert np.array_equal(arr, np.arange(3.0)) and z == 1 + 2j
    assert params == PAPER
    rng = harness.decode_inputs(protocol.rng_token(5))
    assert rng.integers(1000) == np.random.default_rng(5).integers(1000)


def test_close_reports_counts_not_answers():
    with pytest.raises(api.Mismatch) as info:
        api.close([1.0, 2.5], [1.0, 2.0], rtol=1e-9, what="x")
    assert "1 of 2" in str(info.value) and "2.0" not in str(info.value).split("tolerance")[0]


def test_every_exercise_sends_only_encodable_inputs():
    from fdlab.checker.checking import load_check
    from fdlab.checker.registry import EXERCISES

    for ex in EXERCISES:
        mod, ref = load_check(ex)
        calls = mod.probe(np.random.default_rng(0), ref)
        assert calls and len({c.key for c in calls}) == len(calls)
        json.dumps([c.wire() for c in calls])
    assert get("01-rhs").name == "01-rhs-and-powers"
    with pytest.raises(ValueError, match="2 exercises start with .01."):
        get("01")


def test_a_submission_is_a_regular_file_of_bounded_size_or_a_notebook(tmp_path):
    import os

    from fdlab.checker.submission import MAX_BYTES, notebook_source, read_submission

    real = tmp_path / "drive.py"
    real.write_text("x = 1\n", encoding="utf-8")
    assert read_submission(real) == (b"x = 1\n", "")
    (tmp_path / "link.py").symlink_to(real)
    assert "symbolic link" in read_submission(tmp_path / "link.py")[1]
    os.mkfifo(tmp_path / "fifo.py")
    assert "not a regular file" in read_submission(tmp_path / "fifo.py")[1]
    (tmp_path / "big.py").write_bytes(b"#" * (MAX_BYTES + 1))
    assert "larger than" in read_submission(tmp_path / "big.py")[1]
    assert read_submission(tmp_path / "none.py") == (None, f"no file at {tmp_path / 'none.py'}")
    nb = {"cells": [{"cell_type": "code", "source": ["%time x = 1\n", "y = 2"]}]}
    assert notebook_source(json.dumps(nb).encode()).splitlines()[1:] == ["# %time x = 1", "y = 2"]
    with pytest.raises(ValueError, match="no cells"):
        notebook_source(b'{"worksheets": []}')

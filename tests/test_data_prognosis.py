"""RUL of a logged unit: the CLI contract, determinism, usage randomness."""

from __future__ import annotations

import json

import pytest
from data_logs import short_fit, short_log

from fdlab.cli import main
from fdlab.data.io import write_log
from fdlab.data.prognosis import log_rul
from fdlab.inputs import usage


def test_rul_cli_json(tmp_path, capsys):
    path = write_log(short_log(0, cycles=4).log, tmp_path / "unit.csv")
    rc = main(
        [
            "rul",
            "--data",
            str(path),
            "--current",
            "20",
            "--square",
            "3000",
            "10",
            "--json",
            "--quiet",
            "--samples",
            "100",
        ]
    )
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    for key in ("rul_h", "rul_lo_h", "rul_hi_h", "failure_time_h"):
        assert isinstance(out[key], float)
    assert out["rul_lo_h"] <= out["rul_h"] <= out["rul_hi_h"]
    assert out["failure_time_h"] == pytest.approx(out["t_end_h"] + out["rul_h"])


def test_rul_cli_needs_a_future_usage(tmp_path, capsys):
    path = write_log(short_log(0, cycles=4).log, tmp_path / "unit.csv")
    assert main(["rul", "--data", str(path), "--square", "3000", "10"]) == 2
    assert "--current" in capsys.readouterr().err
    assert main(["rul", "--data", str(path), "--current", "20"]) == 2
    assert "--square TH TL" in capsys.readouterr().err


def test_same_seed_same_rul_and_random_usage_widens_it():
    fit = short_fit(0)
    ends_on = bool(short_log(0).log.current[-1] > 0)
    square = usage("square", 20.0, 3000.0, 10.0)
    a = log_rul(fit, square, ends_on=ends_on, samples=100, rng=5)
    b = log_rul(fit, square, ends_on=ends_on, samples=100, rng=5)
    assert (a.median, a.lo, a.hi) == (b.median, b.lo, b.hi)
    sto = log_rul(fit, usage("stochastic", 20.0, 3000.0, 10.0), ends_on=ends_on, samples=100, rng=5)
    assert sto.hi - sto.lo > 5 * (a.hi - a.lo)
    with pytest.raises(ValueError, match="samples must be an integer >= 10"):
        log_rul(fit, square, ends_on=ends_on, samples=3)


@pytest.mark.parametrize("c,expected,tol", [(3.0, 0.035, 0.001), (1.0, 0.0003, 0.0005)])
def test_reduced_model_error_grows_with_m_times_c(c, expected, tol):
    """The figures quoted in fdlab.data.prognosis: reduced-model RUL vs the full model."""
    from fdlab import inputs, model
    from fdlab.params import PAPER
    from fdlab.reliability.rul import rul_samples
    from fdlab.simulation import simulate

    unit = PAPER.with_values(m=0.01, c=c)
    d = 0.6 * unit.d_max
    a = float(unit.alpha(d))
    w1, w2 = model.steady_state(20.0, a, unit)
    full = simulate(
        inputs.square(20.0, 5000.0, 10.0), unit, initial_state=(float(w1), float(w2), d)
    ).failure_time
    red = rul_samples(
        [a], [10.0], [0.01 * c], usage("square", 20.0, 5000.0, 10.0), unit.with_values(c=1.0)
    )[0]
    assert red / full - 1.0 == pytest.approx(expected, abs=tol)

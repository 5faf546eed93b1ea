"""Identification from logs of hidden units: accuracy, calibrated uncertainty, RUL."""

from __future__ import annotations

import json

import numpy as np
import pytest
from data_logs import hidden_unit, short_fit, short_log

from fdlab import inputs
from fdlab.cli import main
from fdlab.data.identify import IDENTIFIABILITY, fit_log
from fdlab.data.io import write_log
from fdlab.data.prognosis import log_rul
from fdlab.data.synth import LogSampling, synthesize_log
from fdlab.inputs import usage
from fdlab.params import PAPER
from fdlab.simulation import simulate


def test_speeds_depend_on_m_and_c_only_through_their_product():
    sched = inputs.square(20.0, 20.0, 5.0)
    grid = np.linspace(0.01, 60.0, 400)
    a = simulate(sched, PAPER.with_values(m=0.01, c=1.0), t_end=60.0, t_eval=grid)
    b = simulate(sched, PAPER.with_values(m=0.04, c=0.25), t_end=60.0, t_eval=grid)
    np.testing.assert_allclose(b.states[:, :2], a.states[:, :2], rtol=2e-6, atol=2e-6)
    np.testing.assert_allclose(b.deterioration, a.deterioration / 4.0, rtol=1e-4)
    np.testing.assert_allclose(b.dbar, a.dbar, rtol=1e-4, atol=1e-9)
    assert "m*c" in IDENTIFIABILITY


@pytest.mark.slow
@pytest.mark.parametrize("seed", [101, 202])
def test_hold_out_unit(seed):
    """A unit whose law the fit is never told; its log ends mid-life, its future is simulated."""
    rng = np.random.default_rng(seed)
    unit = hidden_unit(rng)
    th = float(rng.uniform(1500.0, 3000.0))
    life = simulate(inputs.square(20.0, th, 10.0), unit).failure_time
    t_end = float(rng.uniform(0.3, 0.7)) * life  # the log stops mid-life, anywhere in a cycle
    s = synthesize_log(
        inputs.square(20.0, th, 10.0),
        t_end=t_end,
        params=unit,
        rng=rng,
        sampling=LogSampling(dropout=0.01, outliers=1e-3, gaps_per_hour=0.2),
    )
    fit = fit_log(s.log)
    b, mc = unit.wear.b, unit.wear.m * unit.c
    assert abs(fit.b / b - 1.0) <= 0.02
    assert abs(fit.mc / mc - 1.0) <= 0.05
    assert abs(fit.dbar_now - s.dbar[-1]) <= 0.02
    future = usage("square", 20.0, 5000.0, 10.0)
    pred = log_rul(fit, future, ends_on=bool(s.log.current[-1] > 0), rng=seed)
    # the truth: the full model from the unit's true state at the log's end, the future
    # square starting on at once
    truth = simulate(inputs.square(20.0, 5000.0, 10.0), unit, initial_state=s.states[-1])
    rul_true = truth.failure_time
    assert abs(pred.median / rul_true - 1.0) <= 0.10
    assert pred.lo <= rul_true <= pred.hi


@pytest.mark.slow
def test_uncertainty_coverage_over_replicates():
    """Laplace intervals of b and m·c: 90 % and 50 % coverage over 8 seeded replicates.

    16 trials: with exact 90 % intervals P(covered <= 11) = 1.7 %; with exact 50 %
    intervals P(4 <= covered <= 12) = 97.9 %.
    """
    z = []
    for seed in range(8):
        s = short_log(seed)
        f = short_fit(seed)
        z += [
            (f.b - s.params.wear.b) / f.b_sigma,
            (f.mc - s.params.wear.m * s.params.c) / f.mc_sigma,
        ]
    z = np.abs(np.array(z))
    assert np.sum(z < 1.6448536) >= 12
    assert 4 <= np.sum(z < 0.6744898) <= 12


@pytest.mark.slow
@pytest.mark.parametrize("motor,wheel", [(False, True), (True, False)])
def test_one_encoder_is_enough(motor, wheel):
    s = short_log(0, motor=motor, wheel=wheel)
    f = short_fit(0, motor=motor, wheel=wheel)
    assert abs(f.b / s.params.wear.b - 1.0) <= 0.02
    assert abs(f.mc / (s.params.wear.m * s.params.c) - 1.0) <= 0.05
    assert abs(f.dbar_now - s.dbar[-1]) <= 0.02


def test_fit_cli_json(tmp_path, capsys):
    s = short_log(0, cycles=4)
    path = write_log(s.log, tmp_path / "unit.csv")
    png = tmp_path / "fit.png"
    rc = main(["fit", "--data", str(path), "--json", "--plot", str(png), "--quiet"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    for key in ("b", "mc", "b_sigma", "mc_sigma", "dbar_now", "alpha_now", "wall_s"):
        assert isinstance(out[key], float)
    assert out["not_identifiable"] == ["m", "c", "D", "d_max"]
    assert png.stat().st_size > 10_000
    unit = s.params
    assert out["b"] == pytest.approx(unit.wear.b, rel=0.02)
    assert out["mc"] == pytest.approx(unit.wear.m * unit.c, rel=0.05)


@pytest.mark.slow
def test_coast_downs_give_the_wheel_inertia():
    from fdlab.data.mechanics import coast_down

    s = short_log(0)
    cd = coast_down(s.log, short_fit(0))
    assert cd.coast_downs == 8  # one per switch-off
    assert cd.J2_sigma < 1e-3 * cd.J2
    assert abs(cd.J2 - s.params.J2) <= 3.0 * cd.J2_sigma

import json
from dataclasses import replace

import numpy as np
import pytest
from quoted import assert_quoted

from fdlab import inputs
from fdlab.cli import main
from fdlab.estimation.filters import FilterConfig
from fdlab.estimation.life import LIFE, run_life
from fdlab.inputs import usage
from fdlab.params import PAPER
from fdlab.reliability.metrics import (
    alpha_lambda,
    interval_coverage,
    prognostic_horizon,
    relative_accuracy,
)
from fdlab.reliability.rul import (
    RULPrediction,
    WearLawEstimator,
    contact_energy,
    predict_rul,
    reduced_model_error,
    rul_samples,
)
from fdlab.simulation import simulate


def test_rul_from_mid_life_matches_the_full_simulator():
    # ten Fig. 10 cycles, then 5 s into the 11th: the remaining life by the reduced model
    t0 = 10 * 10010.0 + 5.0
    r = simulate(inputs.square(20, 10000, 10), PAPER, t_end=t0)
    alpha = PAPER.alpha(r.deterioration[-1])
    full = simulate(inputs.square(20, 10000, 10), PAPER).failure_time
    pred = rul_samples([alpha], [10.0], [0.01], on_remaining=10000.0 - 5.0)[0]
    assert t0 + pred == pytest.approx(full, rel=2e-3)


@pytest.mark.parametrize(
    "cycle, plain_err, settled_err", [(20, 1.298e-3, 1.58e-4), (30, 1.006e-2, 1.36e-4)]
)
def test_rul_a_second_after_a_switch_on_runs_the_rest_of_the_sharp_stage(
    cycle, plain_err, settled_err
):
    # 1 s into a Fig. 10 cycle (where a prediction is made, at the end of the filter's
    # full-rate window) the sharp stage is unfinished: the reduced model alone misses its
    # wear (the RUL is long by 0.13 % at cycle 20, 1 % at cycle 30); run with the full
    # model to 20 s after the switch-on first, it is off by the model's own error.
    sq = inputs.square(20, 10000, 10)
    full = simulate(sq, PAPER).failure_time
    t0 = cycle * 10010.0 + 1.0
    r = simulate(sq, PAPER, t_end=t0)
    alpha = PAPER.alpha(r.deterioration[-1])
    plain = rul_samples([alpha], [10.0], [0.01], on_remaining=10000.0 - 1.0)[0]
    speeds = [r.omega_motor[-1], r.omega_wheel[-1]]
    settled = predict_rul(
        t0, [alpha], [10.0], [0.01], on_remaining=9999.0, speeds=speeds, settle=19.0
    ).median
    assert (t0 + plain - full) / (full - t0) == pytest.approx(plain_err, rel=0.01)
    assert (t0 + settled - full) / (full - t0) == pytest.approx(settled_err, rel=0.02)
    # as the README quotes them (benchmarks/bench_settle.py)
    assert_quoted((t0 + plain - full) / (full - t0), "settle", f"cycle{cycle}.plain")
    assert_quoted((t0 + settled - full) / (full - t0), "settle", f"cycle{cycle}.settled")


def test_steady_usage_rul_scales_as_one_over_m():
    # the quasi-steady flow is dΦ/dt = m·c·K²: at the same α, twice m is half the time
    a = np.array([6.0, 3.0])
    r1 = rul_samples(a, 10.0, 0.01, usage("step"))
    r2 = rul_samples(a, 10.0, 0.02, usage("step"))
    assert r2 == pytest.approx(r1 / 2, rel=1e-9)
    # and a drive that is further worn has less life
    assert r1[1] < r1[0]


def test_step_rul_close_to_the_simulated_step_life():
    res = simulate(inputs.step(20.0), PAPER, t_end=3600.0)
    alpha = PAPER.alpha(res.deterioration[-1])
    full = simulate(inputs.step(20.0), PAPER).failure_time
    pred = rul_samples([alpha], 10.0, 0.01, usage("step"))[0]
    assert 3600.0 + pred == pytest.approx(full, rel=0.02)


def test_stochastic_usage_is_reproducible_and_plausible():
    s1 = rul_samples(
        np.full(200, 10.0), 10.0, 0.01, usage("stochastic"), rng=np.random.default_rng(4)
    )
    s2 = rul_samples(
        np.full(200, 10.0), 10.0, 0.01, usage("stochastic"), rng=np.random.default_rng(4)
    )
    assert np.array_equal(s1, s2)
    assert 80 * 3600 < np.median(s1) < 125 * 3600 and np.std(s1) > 3600
    p = predict_rul(
        0.0, np.full(200, 10.0), 10.0, 0.01, usage("stochastic"), rng=np.random.default_rng(4)
    )
    assert p.lo < p.median < p.hi
    with pytest.raises(ValueError, match="usage"):
        usage("weekly")
    with pytest.raises(ValueError, match="rng"):
        rul_samples([10.0], 10.0, 0.01, usage("stochastic"))


def test_wear_law_estimator_recovers_b_and_m_from_noisy_pairs():
    rng = np.random.default_rng(0)
    b, m = 9.3, 0.0115
    est = WearLawEstimator()
    energy = np.linspace(5, 700, 25)
    sig = []
    for e in energy:
        est.update(e, b - m * e + rng.normal(0, 0.01), 0.01)
        sig.append(np.sqrt(est.cov[1, 1]))
    mean, cov = est.mean, est.cov
    assert abs(mean[0] - b) < 4 * np.sqrt(cov[0, 0])
    assert abs(mean[1] - m) < 4 * np.sqrt(cov[1, 1])
    assert sig[-1] < 0.1 * 0.001  # far below the population spread
    bs, ms = est.sample(500, np.random.default_rng(1))
    assert np.all(ms > 0) and np.mean(bs) == pytest.approx(mean[0], abs=0.01)


def test_contact_energy_along_a_tracked_life_matches_the_true_deterioration():
    sc = replace(LIFE, t_end=3 * 10010.0, q_third_coast=1e-6)
    tr = run_life(FilterConfig("ekf", "unknown"), sc, np.random.default_rng(0))
    e = contact_energy(tr.t, tr.x, tr.alpha_hat, tr.current, PAPER)
    d_true = tr.dbar_true * PAPER.d_max  # D = c·Ec with c = 1 (eq. 13)
    assert e[-1] == pytest.approx(d_true[-1], rel=0.02)
    assert np.all(np.diff(e) >= 0)


def test_metrics_on_synthetic_predictions():
    eol = 100.0
    t = np.linspace(0, 90, 10)
    perfect = eol - t
    al = alpha_lambda(t, perfect, eol)
    assert al.passed == (True, True, True) and al.lambdas == (0.25, 0.5, 0.75)
    as_json = al.to_dict()
    assert as_json["pass"] == [True, True, True] and as_json["lambdas"] == [0.25, 0.5, 0.75]
    assert as_json["rul_true_h"] == pytest.approx(al.rul_true / 3600.0)
    assert prognostic_horizon(t, perfect, eol) == pytest.approx(100.0)
    assert np.allclose(relative_accuracy(t, perfect, eol), 1.0)
    biased = 1.3 * perfect
    assert alpha_lambda(t, biased, eol).passed == (False, False, False)
    # wrong by 10 until t = 50, exact afterwards: the horizon starts at t = 50
    late = np.where(t < 50, perfect + 10.0, perfect)
    assert prognostic_horizon(t, late, eol) == pytest.approx(eol - 50.0)
    assert prognostic_horizon(t, perfect + 10.0, eol) == 0.0


def test_interval_coverage_judges_the_prediction_used_at_each_lambda():
    eol = 100.0
    t = np.linspace(0, 90, 10)  # t_λ = 25, 50, 75 use the predictions at 20, 50 and 70
    truth = eol - t
    lo, hi = truth - 1.0, truth + 1.0
    assert interval_coverage(t, lo, hi, eol) == [True, True, True]
    hi_short = np.where(t == 50.0, truth - 0.5, hi)  # only the λ = 0.5 interval misses
    assert interval_coverage(t, lo, hi_short, eol) == [True, False, True]
    lo_late = np.where(t == 70.0, truth + 0.5, lo)
    assert interval_coverage(t, lo_late, hi, eol, (0.75,)) == [False]


def test_rul_coverage_pools_lives_per_lambda():
    from fdlab.reliability.study import RULStudy, rul_coverage

    eol = 100.0
    t = np.linspace(0, 90, 10)
    truth = eol - t

    def life(miss_at: float | None) -> RULStudy:
        preds = [
            RULPrediction(ti, np.array([r]), r, r - 1.0, r if ti == miss_at else r + 1.0)
            for ti, r in zip(t, truth + (t == miss_at) * 2.0, strict=True)
        ]
        return RULStudy("internal", PAPER, None, preds, eol, [], 0.0)  # type: ignore[arg-type]

    cov = rul_coverage([life(None), life(50.0), life(70.0), life(None)])
    d = cov.to_dict()
    assert d["units"] == 4 and d["lambdas"] == [0.25, 0.5, 0.75]
    assert d["interval_coverage_90"] == [1.0, 0.75, 0.75]
    assert d["interval_coverage_90_all"] == pytest.approx(38 / 40)
    assert life(50.0).metrics()["interval_coverage_90"] == [1.0, 0.0, 1.0]


def test_model_error_widens_the_interval_by_its_quantiles():
    rng = np.random.default_rng(4)
    p = RULPrediction.from_samples(0.0, np.full(200_000, 3600.0))
    assert p.lo == p.hi == 3600.0
    w = p.with_model_error(0.01, rng)
    # N(0, 1) quantiles ±1.6449 (the ±3 truncation moves them by < 1e-4)
    assert w.lo / 3600.0 - 1.0 == pytest.approx(-0.016449, rel=0.01)
    assert w.hi / 3600.0 - 1.0 == pytest.approx(0.016449, rel=0.01)
    assert p.with_model_error(0.0, rng).samples.tolist() == p.samples.tolist()
    with pytest.raises(ValueError, match="rel_sigma"):
        p.with_model_error(-0.1, rng)


def test_reduced_model_error_of_the_fig10_unit():
    # the reduced model's RUL against the full model's along the Fig. 10 life (RMS, 12
    # instants): 3.24e-4 relative
    assert reduced_model_error() == pytest.approx(3.24e-4, rel=0.01)


@pytest.mark.parametrize(
    "args, word",
    [
        (["--scenario", "fleet"], "--scenario"),
        (["--unit-seed", "x"], "--unit-seed"),
        (["--usage", "weekly"], "--usage"),
        (["--filter", "pf"], "--filter"),
        (["--samples", "3"], "--samples"),
    ],
)
def test_rul_cli_bad_input_exit_2(args, word, capsys):
    assert main(["rul", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert word in err and "\n" not in err


def test_rul_prediction_hours_view():
    p = predict_rul(3600.0, np.full(50, 10.0), 10.0, 0.01)
    h = p.as_hours
    assert h["t_h"] == 1.0 and h["rul_lo_h"] <= h["rul_h"] <= h["rul_hi_h"]
    assert json.dumps(h)


def test_rul_figure_draws_truth_cone_and_predictions():
    from matplotlib.figure import Figure

    from fdlab.plots.prognosis import rul_figure, wear_law_figure
    from fdlab.reliability.study import RULStudy

    eol = 100 * 3600.0
    preds = [predict_rul(t, np.full(50, 10.0 - t / 40000), 10.0, 0.01) for t in (0.0, 36000.0)]
    st = RULStudy("paper-square", PAPER, None, preds, eol, [], 0.0)  # type: ignore[arg-type]
    fig = rul_figure(st)
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    (line,) = [ln for ln in ax.lines if ln.get_label() == "predicted RUL (median)"]
    xs = line.get_xdata()
    assert np.allclose(xs, [0.0, 10.0])  # predictions at 0 h and 10 h
    assert isinstance(wear_law_figure(st), Figure)

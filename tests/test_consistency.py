import json

import numpy as np
import pytest
from scipy.stats import chi2

from fdlab.cli import main
from fdlab.estimation.consistency import check_consistency, chi2_interval, nees, nis
from fdlab.estimation.startup import baseline_study, startup_study


def test_chi2_interval_covers_95_percent_of_simulated_anees():
    rng = np.random.default_rng(0)
    runs, dof = 20, 3
    lo, hi = chi2_interval(dof, runs)
    means = rng.chisquare(dof, size=(5000, runs)).mean(axis=1)
    cover = np.mean((means >= lo) & (means <= hi))
    assert 0.935 < cover < 0.965
    assert chi2_interval(2, 1) == pytest.approx((chi2.ppf(0.025, 2), chi2.ppf(0.975, 2)))


def test_nees_of_correct_gaussian_errors_is_chi2():
    rng = np.random.default_rng(1)
    A = rng.normal(size=(3, 3))
    P = A @ A.T + 0.1 * np.eye(3)
    e = rng.multivariate_normal(np.zeros(3), P, size=20000)
    v = nees(e, np.zeros_like(e), np.broadcast_to(P, (20000, 3, 3)))
    assert v.mean() == pytest.approx(3.0, rel=0.03)
    assert nis(e[:, :2], np.broadcast_to(P[:2, :2], (20000, 2, 2))).mean() == pytest.approx(
        2.0, rel=0.03
    )


def test_check_consistency_accepts_consistent_and_rejects_overconfident():
    rng = np.random.default_rng(2)
    ok = check_consistency(rng.chisquare(3, size=(50, 200)), 3)
    assert ok.passes and ok.fraction_inside > 0.85
    bad = check_consistency(2.0 * rng.chisquare(3, size=(50, 200)), 3)
    assert not bad.passes
    with pytest.raises(ValueError):
        chi2_interval(0, 10)


@pytest.mark.parametrize("kind", ["ekf", "ukf"])
def test_startup_filters_are_consistent_and_beat_the_eq24_baseline(kind):
    st = startup_study(kind, "known", runs=8, seed=3)
    s = st.summary()
    assert s["nees"]["passes"], s["nees"]
    assert s["alpha_rel_error_max"] < 0.01
    base = baseline_study(runs=8, seed=3)
    assert s["alpha_rmse"] < 0.5 * base["alpha_rmse"]


def test_runs_are_reproducible_and_independent_of_the_run_count():
    a = startup_study("ekf", "unknown", runs=2, seed=9, scenario=_short())
    b = startup_study("ekf", "unknown", runs=3, seed=9, scenario=_short())
    assert np.array_equal(a.alpha_hat[0], b.alpha_hat[0])
    assert np.array_equal(a.alpha_hat[1], b.alpha_hat[1])
    assert not np.array_equal(b.alpha_hat[1], b.alpha_hat[2])


def _short():
    from dataclasses import replace

    from fdlab.estimation.startup import STARTUP

    return replace(STARTUP, duration=0.2)


def test_estimate_cli_startup_json_contract(capsys):
    assert (
        main(["estimate", "--filter", "ekf", "--scenario", "startup", "--runs", "2", "--json"]) == 0
    )
    d = json.loads(capsys.readouterr().out)
    for key in (
        "alpha_true",
        "alpha_hat",
        "alpha_rel_error",
        "state_dim",
        "runs",
        "nees_mean",
        "us_per_step",
        "dbar_rmse",
        "nees_burn_in_s",
    ):
        assert key in d
    assert d["state_dim"] == 3 and d["runs"] == 2 and d["t_s"] == pytest.approx(1.0)
    assert abs(d["alpha_rel_error"]) < 0.01 and d["alpha_true"] == pytest.approx(4.91, abs=0.01)


@pytest.mark.parametrize(
    "args, word",
    [
        (["--filter", "pf"], "--filter"),
        (["--scenario", "week"], "--scenario"),
        (["--runs", "0"], "--runs"),
        (["--seed", "-1"], "--seed"),
        (["--formulation", "maybe"], "--formulation"),
    ],
)
def test_estimate_cli_bad_input_exit_2(args, word, capsys):
    assert main(["estimate", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert word in err and "\n" not in err


def test_estimation_figures_build_and_show_the_bounds():
    from matplotlib.figure import Figure

    from fdlab.plots.estimation import nees_figure, startup_figure

    st = startup_study("ekf", "unknown", runs=2, seed=0, scenario=_short())
    fig = startup_figure(st)
    assert isinstance(fig, Figure) and len(fig.axes) == 3
    lo, hi = chi2_interval(3, 2)
    f2 = nees_figure(st.nees, st.t, 3)
    ys = sorted(line.get_ydata()[0] for line in f2.axes[0].lines[1:])
    assert ys == pytest.approx([lo, hi])

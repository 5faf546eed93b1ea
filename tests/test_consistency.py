import json

import numpy as np
import pytest
from scipy.stats import chi2

from fdlab.cli import main
from fdlab.estimation import baseline_study, startup_study
from fdlab.estimation.consistency import check_consistency, chi2_interval, nees, nis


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


def test_check_consistency_counts_the_instants_inside_the_band():
    rng = np.random.default_rng(2)
    per_instant = rng.chisquare(3, size=(50, 200))
    ok = check_consistency(per_instant, 3)
    lo, hi = chi2_interval(3, 50)
    anees = per_instant.mean(axis=0)
    assert ok.interval == (lo, hi) and ok.instants == 200 and ok.runs == 50
    assert ok.fraction_inside == np.mean((anees >= lo) & (anees <= hi))
    assert ok.mean == pytest.approx(anees.mean()) and ok.passes
    # the fraction is the count of per-instant averages inside [lo, hi]
    v = np.full((4, 5), 3.0)
    v[:, 1] = 0.1  # below the band
    v[:, 3] = 30.0  # above it
    v[:, 4] = np.nan  # no value at this instant: left out
    c = check_consistency(v, 3)
    assert c.instants == 4 and c.fraction_inside == 0.5 and not c.passes
    assert c.mean == pytest.approx((3.0 + 0.1 + 3.0 + 30.0) / 4)
    # a filter whose P is twice too large (NEES halved) is conservative and fails
    low = check_consistency(0.5 * per_instant, 3)
    assert low.conservative and not low.passes
    bad = check_consistency(2.0 * per_instant, 3)
    assert not bad.passes and not bad.conservative
    assert set(ok.to_dict()) >= {"fraction_inside", "passes", "conservative", "instants"}
    with pytest.raises(ValueError):
        chi2_interval(0, 10)
    with pytest.raises(ValueError, match="finite"):
        check_consistency(np.full((3, 4), np.nan), 3)


@pytest.mark.parametrize("kind", ["ekf", "ukf"])
def test_startup_filters_beat_the_eq24_baseline(kind):
    s = startup_study(kind, "known", runs=8, rng=3).summary()
    assert s["alpha_rel_error_max"] < 0.01
    base = baseline_study(runs=8, rng=3).to_dict()
    assert s["alpha_rmse"] < 0.5 * base["alpha_rmse"]


def test_runs_are_reproducible_and_independent_of_the_run_count():
    a = startup_study("ekf", "unknown", runs=2, rng=9, scenario=_short())
    b = startup_study("ekf", "unknown", runs=3, rng=9, scenario=_short())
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
        "nees_in_band_fraction",
        "nis_in_band_fraction",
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

    from fdlab.plots.estimation import consistency_figure, nees_figure, startup_figure

    st = startup_study("ekf", "unknown", runs=2, rng=0, scenario=_short())
    fig = startup_figure(st)
    assert isinstance(fig, Figure) and len(fig.axes) == 3
    lo, hi = chi2_interval(3, 2)
    f2 = nees_figure(st.nees, st.t, 3)
    ys = sorted(line.get_ydata()[0] for line in f2.axes[0].lines[1:])
    assert ys == pytest.approx([lo, hi])
    f3 = consistency_figure(st)
    assert len(f3.axes) == 2
    band = f3.axes[0].patches[0]  # the 95 % band of the ANEES panel
    assert [band.get_y(), band.get_y() + band.get_height()] == pytest.approx([lo, hi])

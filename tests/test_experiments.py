"""The course's small studies (fdlab.experiments) reproduce the library's own runs."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

import fdlab as fd
from fdlab import experiments as ex


@pytest.fixture(scope="module")
def data() -> ex.StartupRuns:
    return ex.startup_runs(2, duration=0.2, rng=0)


def test_filter_runs_equal_the_startup_study_for_the_same_seed(data: ex.StartupRuns) -> None:
    config = fd.estimation.FilterConfig("ukf", "unknown")
    mine = ex.filter_runs(data, config)
    scenario = replace(fd.estimation.STARTUP, duration=0.2)
    study = fd.estimation.startup_study("ukf", "unknown", runs=2, rng=0, scenario=scenario)
    np.testing.assert_allclose(mine.alpha_hat, study.alpha_hat, rtol=1e-12)
    np.testing.assert_allclose(mine.nees, study.nees, rtol=1e-9)
    np.testing.assert_allclose(mine.nis, study.nis, rtol=1e-9)
    c = fd.estimation.check_consistency(study.nees[:, study.t >= 0.1], 3)
    assert mine.fraction_inside("nees") == c.fraction_inside
    assert mine.to_dict()["nees_band"] == list(c.interval)


def test_an_assumed_r_smaller_than_the_encoders_raises_the_nis(data: ex.StartupRuns) -> None:
    config = fd.estimation.FilterConfig("ekf", "unknown")
    honest = ex.filter_runs(data, config)
    sensors = data.scenario.sensors
    R = np.diag([sensors.sigma_motor**2, (sensors.sigma_wheel / 2) ** 2])
    overconfident = ex.filter_runs(data, config, R=R)
    ratio = overconfident.mean_after_burn_in("nis") / honest.mean_after_burn_in("nis")
    assert ratio > 2.0  # the wheel's innovations are judged against a quarter of their variance


def test_bad_arguments_are_one_line_errors(data: ex.StartupRuns) -> None:
    with pytest.raises(ValueError, match="runs"):
        ex.startup_runs(0)
    with pytest.raises(ValueError, match="duration"):
        ex.startup_runs(1, duration=float("nan"))
    with pytest.raises(ValueError, match="burn_in"):
        ex.filter_runs(data, fd.estimation.FilterConfig("ekf", "unknown"), burn_in=-1.0)
    with pytest.raises(ValueError, match="which"):
        ex.filter_runs(data, fd.estimation.FilterConfig("ekf", "unknown")).average("nope")
    with pytest.raises(ValueError, match="dt"):
        ex.sigma_point_cloud(dt=0.0)


def test_a_narrow_prior_makes_the_three_predictions_agree() -> None:
    cloud = ex.sigma_point_cloud(std=(1e-3, 1e-4, 1e-3), samples=200, rng=1)
    np.testing.assert_allclose(cloud.ut_mean, cloud.ekf_mean, rtol=1e-7)
    np.testing.assert_allclose(cloud.ut_cov, cloud.ekf_cov, rtol=1e-3, atol=1e-14)
    assert cloud.sigma_before.shape == (7, 3)
    np.testing.assert_allclose(cloud.weights_mean.sum(), 1.0)


def test_a_wide_prior_shows_the_ekfs_linearisation_error() -> None:
    cloud = ex.sigma_point_cloud(rng=0)  # the notebook's picture
    d = cloud.to_dict()
    assert abs(d["ut_omega_wheel"] - d["mc_omega_wheel"]) < abs(
        d["ekf_omega_wheel"] - d["mc_omega_wheel"]
    )


def test_example_predictions_have_the_metrics_notebook_06_reads() -> None:
    t, rul, eol = ex.example_predictions()
    assert t.shape == rul.shape == (19,) and eol == 100 * 3600.0
    # every prediction from t = 35 h on stays within ±5 h (5 % of EOL): PH = 65 h
    assert fd.reliability.prognostic_horizon(t, rul, eol, alpha=0.05) == 65 * 3600.0
    assert fd.reliability.prognostic_horizon(t, rul, eol, alpha=0.01) == 0.0
    # the first prediction is 40 % optimistic
    assert rul[0] / (eol - t[0]) - 1 == pytest.approx(0.4 + 1.5 * np.sin(5 / 7) / 95, rel=1e-12)

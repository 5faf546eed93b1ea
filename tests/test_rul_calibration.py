"""Calibrated RUL intervals: the conformal factor, and the coverage the README quotes.

``benchmarks/bench_rul.py`` fits the spread factor on the predictions used at t_λ of units
100–199 and judges the 90 % intervals on units 200–299 (``benchmarks/results/rul.json``).
Here: the factor follows from the stored calibration scores; a calibration unit and an
evaluation unit recomputed give what the file holds (so the pooled figures are what this
code computes); the pooled coverage is inside the 85–95 % band at every λ for both laws.
"""

from __future__ import annotations

import numpy as np
import pytest
from quoted import figure

from fdlab.reliability.calibration import (
    CALIBRATION_UNITS,
    SPREAD_SCALE,
    conformal_scale,
    conformity_scores,
    lambda_scores,
)
from fdlab.reliability.rul import RULPrediction
from fdlab.reliability.study import run_rul

FORMS = {"unknown": "internal", "known": "paper-square"}


def test_conformal_scale_is_the_rank_quantile_of_the_absolute_scores():
    scores = np.linspace(-1.0, 1.0, 21)[::-1]  # |s|: 0, 0.1 (2×), …, 1.0 (2×)
    # n = 21, ⌈22·0.9⌉ = 20th smallest |s| = 0.9 (0, 0.1, 0.1, …, 0.9, 0.9 are 19 values)
    assert conformal_scale(scores, 0.9) == pytest.approx(1.0)
    assert conformal_scale(scores, 0.5) == pytest.approx(0.5)
    with pytest.raises(ValueError, match="too few"):
        conformal_scale([0.3, 0.4], 0.9)
    with pytest.raises(ValueError, match="level"):
        conformal_scale(scores, 1.0)


def test_conformity_score_is_the_truth_in_half_widths_on_its_side():
    preds = [
        RULPrediction(0.0, np.empty(0), 100.0, 80.0, 140.0),
        RULPrediction(10.0, np.empty(0), 100.0, 80.0, 140.0),
    ]
    # eol 160: the first's truth 160 is 60 above the median, 40 to hi → 1.5; the second's
    # 150 → 1.25; eol 50: 50 and 40 below, 20 to lo → −2.5, −3.0
    assert conformity_scores(preds, 160.0).tolist() == [1.5, 1.25]
    assert conformity_scores(preds, 50.0).tolist() == [-2.5, -3.0]


def test_lambda_scores_are_those_of_the_predictions_used_at_t_lambda():
    # predictions every 10 s from 0 to 90 s, eol 100 s: t_λ = 25, 50, 75 s use those of 20,
    # 50 and 70 s; each median 10 s short of the truth with half-widths of 20 s → 0.5
    preds = [
        RULPrediction(t, np.empty(0), 90.0 - t, 80.0 - t, 110.0 - t) for t in range(0, 100, 10)
    ]
    assert lambda_scores(preds, 100.0).tolist() == [0.5, 0.5, 0.5]
    preds[5] = RULPrediction(50.0, np.empty(0), 40.0, 30.0, 45.0)  # the one used at λ = 0.5
    assert lambda_scores(preds, 100.0).tolist() == [0.5, 2.0, 0.5]


def test_scaled_keeps_the_median_and_scales_each_side():
    p = RULPrediction.from_samples(0.0, np.linspace(100.0, 300.0, 2001) ** 1.2)
    q = p.scaled(0.5)
    assert q.median == pytest.approx(p.median, rel=1e-12)
    assert q.hi - q.median == pytest.approx(0.5 * (p.hi - p.median), rel=1e-9)
    assert q.median - q.lo == pytest.approx(0.5 * (p.median - p.lo), rel=1e-9)
    with pytest.raises(ValueError, match="factor"):
        p.scaled(0.0)


@pytest.mark.parametrize("form", FORMS)
def test_the_library_factor_is_the_one_fitted_on_the_calibration_units(form):
    rec = figure("rul", form)
    scores = np.concatenate(rec["calibration_scores"])
    assert len(rec["calibration_scores"]) == len(CALIBRATION_UNITS) == 100
    assert {len(s) for s in rec["calibration_scores"]} == {3}  # one score per λ
    assert round(conformal_scale(scores, 0.9), 3) == SPREAD_SCALE[form] == rec["spread_scale"]


@pytest.mark.parametrize("form", FORMS)
def test_the_calibrated_90_percent_intervals_cover_85_to_95_percent_at_each_lambda(form):
    rec = figure("rul", form)
    assert figure("rul", "units") >= 20 and rec["units"] == figure("rul", "units")
    for c in rec["interval_coverage_90"]:
        assert 0.85 <= c <= 0.95, rec["interval_coverage_90"]
    per_unit = np.array([u["interval_coverage_90"] for u in rec["per_unit"]])
    assert per_unit.shape == (figure("rul", "units"), 3)
    np.testing.assert_allclose(per_unit.mean(axis=0), rec["interval_coverage_90"], rtol=1e-12)
    assert rec["alpha_lambda_pass_all"]  # α-λ (α = 0.2) passes at every λ for every unit
    # judged on other units than those the factor was fitted on
    assert min(u["unit"] for u in rec["per_unit"]) >= CALIBRATION_UNITS.stop


@pytest.mark.slow
@pytest.mark.parametrize("form", FORMS)
def test_a_recomputed_calibration_unit_gives_the_stored_scores(form):
    unit = CALIBRATION_UNITS.start
    st = run_rul(FORMS[form], unit, spread_scale=1.0)  # type: ignore[arg-type]
    stored = figure("rul", form)["calibration_scores"][0]
    # the truth's solver path differs across machines by ~1e-7 of the life (~0.03 s): the
    # scores (errors over half-widths of minutes) agree to 1e-3
    np.testing.assert_allclose(lambda_scores(st.predictions, st.eol), stored, atol=1e-3)


@pytest.mark.slow
@pytest.mark.parametrize("form", FORMS)
def test_a_recomputed_evaluation_unit_gives_the_stored_verdicts(form):
    stored = figure("rul", form)["per_unit"][0]
    st = run_rul(FORMS[form], stored["unit"])  # type: ignore[arg-type]
    assert st.spread_scale == SPREAD_SCALE[form]
    met = st.metrics()
    assert met["interval_coverage_90"] == stored["interval_coverage_90"]
    np.testing.assert_allclose(met["alpha_lambda"]["rul_pred_h"], stored["rul_pred_h"], rtol=1e-5)

"""Tests of fdlab.reliability.stats against distributions with known answers."""

import numpy as np
import pytest

from fdlab.reliability import stats as mcstats


def test_summary_of_a_known_sample():
    x = np.arange(1.0, 102.0)  # 1..101
    s = mcstats.summary(x)
    assert s == {
        "mean": 51.0,
        "std": pytest.approx(np.sqrt(101 * 102 / 12)),
        "p5": 6.0,
        "p50": 51.0,
        "p95": 96.0,
        "runs": 101,
    }


def test_reliability_band_covers_the_truth():
    rng = np.random.default_rng(0)
    x = rng.normal(100.0, 10.0, 400)
    from scipy import stats

    rel = mcstats.reliability(x, np.linspace(60, 140, 81))
    true = stats.norm.sf(rel.t_h, 100.0, 10.0)
    assert np.all((rel.low <= true) & (true <= rel.high))
    assert np.all(np.diff(rel.r) <= 0) and rel.r[0] == 1.0 and rel.r[-1] == 0.0


def test_normality_accepts_normal_and_rejects_exponential():
    rng = np.random.default_rng(1)
    ok = mcstats.normality(rng.normal(96.0, 12.0, 300))
    assert ok.normal_at_5pct and ok.mean_h == pytest.approx(96.0, abs=2.0)
    bad = mcstats.normality(rng.exponential(96.0, 300))
    assert not bad.normal_at_5pct and bad.shapiro_p < 1e-6


def test_bad_input():
    with pytest.raises(ValueError, match="no finite"):
        mcstats.summary([np.nan])
    with pytest.raises(ValueError, match="at least 20"):
        mcstats.normality([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="confidence"):
        mcstats.reliability([1.0, 2.0], confidence=1.5)


def test_normality_of_a_large_sample_without_shapiro():
    rng = np.random.default_rng(2)
    rep = mcstats.normality(rng.normal(0.0, 1.0, 6000))
    assert np.isnan(rep.shapiro_p) and rep.normal_at_5pct

import json

import numpy as np
import pytest

from fdlab import paper


def test_peak_contact_loss_is_largest_near_5_25():
    alpha, peak = paper.alpha_at_peak_loss(xatol=1e-2, n_points=2001)
    assert 5.0 <= alpha <= 5.5
    # it is a maximum: both neighbours of the paper's set are lower
    assert peak > paper.peak_contact_loss(1.0)[0] and peak > paper.peak_contact_loss(10.0)[0]
    assert peak < 25.0  # Fig. 6's axis


def test_fixed_alpha_really_is_fixed_over_the_sharp_stage():
    res = paper.sharp_stage(5.25, n_points=501)
    alpha = res.signals()["alpha"]
    assert np.ptp(alpha) / alpha[0] < 1e-9
    # ... while D integrates the contact energy (eq. 13)
    assert res.deterioration[-1] > 5.0


def test_fig5_shape():
    """PL and PL* peak early then drop; PL > PL*; Pmotor and PB1 end high and close."""
    s = paper.sharp_stage(10.0, n_points=2001).signals()
    k = int(np.argmax(s["power_load"]))
    assert s["t"][k] < 0.5 and s["power_load"][-1] < 0.1 * s["power_load"][k]
    assert np.all(s["power_load"][1:] > s["power_load_wheel"][1:])
    assert s["power_damping_motor"][-1] / s["power_motor"][-1] > 0.99


def test_fig7_more_slip_more_wear():
    d5 = [paper.sharp_stage(a, n_points=201).deterioration[-1] for a in paper.FIXED_ALPHAS]
    assert all(np.diff(d5) < 0)  # α ∈ (1, 5.25, 10, 100): larger α, less slip, less D


def test_reproduce_quick_writes_the_files(tmp_path):
    numbers = paper.reproduce(tmp_path, quick=True, monte_carlo=False)
    for k in range(5, 12):
        assert (tmp_path / f"fig{k:02d}.png").stat().st_size > 10_000
    on_disk = json.loads((tmp_path / "numbers.json").read_text())
    assert on_disk["fig08"]["failure_time_h"] == pytest.approx(300.0, rel=0.01)
    assert on_disk["fig10"]["failure_time_h"] == pytest.approx(96.7, rel=0.01)
    assert 5.0 <= on_disk["fig06"]["alpha_at_peak_loss"] <= 5.5
    assert on_disk["fig06"]["peak_loss_W"] == pytest.approx(numbers["fig06"]["peak_loss_W"])
    assert on_disk["fig11"]["alpha_never_negative"] is True
    report = (tmp_path / "report.md").read_text()
    assert "96.7" in report and "artifact" in report and "DIFFERS" not in report


def test_monte_carlo_figure_numbers_contract():
    nums, fig = paper.monte_carlo_figure("internal", quick=True, seed=3)
    stats = nums["failure_time_h"]
    assert set(stats) == {"mean", "std", "p5", "p50", "p95", "runs"}
    assert stats["runs"] == 20 and nums["failed_runs"] == 0
    assert stats["p5"] < stats["p50"] < stats["p95"]
    # the fixed-parameter life (≈ 96.5 h) is a typical unit of the internal population
    assert 70.0 < stats["mean"] < 130.0 and nums["reference_inside_5_95"]
    assert fig.axes

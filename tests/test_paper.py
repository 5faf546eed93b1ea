import json
import re

import numpy as np
import pytest
from quoted import assert_quoted

from fdlab import paper
from fdlab.paper.report import _fmt


def test_peak_contact_loss_is_largest_near_5_25():
    """Fig. 6: α at the peak contact loss and that peak, as the README quotes them."""
    alpha, peak = paper.alpha_at_peak_loss()  # the settings of the full reproduction
    assert_quoted(alpha, "core", "fig06.alpha_at_peak_loss")
    assert_quoted(peak, "core", "fig06.peak_loss_W")
    claim = next(c for c in paper.CLAIMS if c.key == "fig06.alpha_at_peak_loss")
    assert claim.verdict(alpha) == "agrees"  # the paper's α ≈ 5.25, to its ± 0.25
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


@pytest.mark.slow
def test_reproduce_quick_writes_the_files(tmp_path):
    numbers = paper.reproduce(tmp_path, quick=True, monte_carlo=False)
    for k in range(5, 12):
        assert (tmp_path / f"fig{k:02d}.png").stat().st_size > 10_000
    on_disk = json.loads((tmp_path / "numbers.json").read_text())
    assert on_disk == json.loads(json.dumps(numbers))
    report = (tmp_path / "report.md").read_text()
    # every claim's row carries fdlab's number and the verdict computed from it
    for c in paper.CLAIMS[:9]:  # Figs. 5-11 (12-13 need the Monte Carlo layer)
        node = numbers
        for part in c.key.split("."):
            node = node[part]
        num = node if isinstance(node, float) else None
        assert f"| `{c.key}` = {_fmt(node)} | {c.verdict(num)} |" in report
    assert "DIFFERS" not in report
    # Fig. 9: efficiencies inside [0, 1], falling with the wear, at the failure instant
    f9 = numbers["fig09"]
    assert 0.0 < f9["eta_at_failure"] < f9["eta_at_290h"] < f9["eta_steady_new"] < 1.0
    line = next(x for x in report.splitlines() if x.startswith("- Fig. 9"))
    assert _fmt(f9["eta_at_failure"]) in line and not re.search(r"(?<![\w.])-\d", line)
    # Fig. 10: the distance from the paper computed, not typed
    pct = 100 * (numbers["fig10"]["failure_time_h"] / 96.7 - 1)
    assert f"{pct:+.2f} %" in report


@pytest.mark.slow
def test_monte_carlo_figure_numbers_contract():
    nums, fig = paper.monte_carlo_figure("internal", quick=True, seed=3)
    stats = nums["failure_time_h"]
    assert set(stats) == {"mean", "std", "p5", "p50", "p95", "runs"}
    assert stats["runs"] == 20 and nums["failed_runs"] == 0 and nums["seed"] == 6
    assert stats["p5"] < stats["p50"] < stats["p95"]
    # the fixed-parameter life is Fig. 10's, and a typical unit of the internal population
    assert_quoted(nums["reference_failure_time_h"], "core", "fig10.failure_time_h")
    assert stats["p5"] <= nums["reference_failure_time_h"] <= stats["p95"]
    assert nums["reference_inside_5_95"] is True
    assert fig.axes

"""The course's concept figures and explorer builders draw what they say they draw."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.patches import Circle, FancyArrowPatch, Rectangle

import fdlab as fd
from fdlab.plots import concepts

PAPER = fd.PAPER


def test_drive_figure_names_the_force_the_slip_and_both_bodies() -> None:
    fig = concepts.drive_figure()
    (ax,) = fig.axes
    text = " ".join(t.get_text() for t in ax.texts)
    for symbol in (r"F_c = \alpha\,\Delta v", r"\Delta v = v_1 - v_2", r"\omega_1", r"\omega_2"):
        assert symbol in text, symbol
    for symbol in ("$r_1$", "$r_2$", r"v_1 = r_1\omega_1", r"v_2 = r_2\omega_2", "K_m I"):
        assert symbol in text, symbol
    circles = [p for p in ax.patches if isinstance(p, Circle)]
    radii = sorted(c.get_radius() for c in circles)
    assert len(circles) == 4 and radii[-1] > radii[-2]  # the wheel drawn larger than the roller
    assert sum(isinstance(p, Rectangle) for p in ax.patches) == 1  # the motor
    assert sum(isinstance(p, FancyArrowPatch) for p in ax.patches) >= 6  # v1, v2, ±Fc, ω1, ω2
    assert "11.1" in ax.get_title()  # r2/r1 of Table 3
    assert "22.2" in concepts.drive_figure(PAPER.with_values(r2=0.7)).axes[0].get_title()


def _vertical_lines(ax) -> dict[str, float]:
    out = {}
    for line in ax.lines:
        x = np.asarray(line.get_xdata(), dtype=float)
        if x.size == 2 and x[0] == x[1]:
            out[line.get_label()] = float(x[0])
    return out


@pytest.mark.parametrize("m", [0.01, 0.02])
def test_alpha_law_figure_draws_the_law_dmax_and_the_threshold(m: float) -> None:
    params = PAPER.with_values(m=m)
    fig = concepts.alpha_law_figure(params, threshold=0.9, marks={"start-up": 6.34})
    ax = fig.axes[0]
    law = ax.lines[0]
    np.testing.assert_allclose(law.get_ydata(), params.alpha(law.get_xdata()))
    vertical = _vertical_lines(ax)
    (dmax_label,) = [k for k in vertical if "D_{max}" in k]
    (fail_label,) = [k for k in vertical if "failure" in k]
    assert vertical[dmax_label] == pytest.approx(10.0 / m)
    assert vertical[fail_label] == pytest.approx(0.9 * 10.0 / m)
    (mark,) = [ln for ln in ax.lines if ln.get_label().startswith("start-up")]
    assert mark.get_ydata()[0] == pytest.approx(10.0 - m * 6.34)
    assert any(f"{10.0 - 0.9 * 10.0:.3g} N·s/m" in t.get_text() for t in ax.texts)


def test_time_scales_figure_puts_seconds_left_and_hours_right() -> None:
    sharp = fd.paper.sharp_stage(10.0, t_end=3.0, n_points=301)
    life = fd.simulate(fd.step(20.0), PAPER.with_values(m=0.1))  # a short life: D_max = 100
    scales = fd.analysis.time_scales()
    fig = concepts.time_scales_figure(sharp, life, scales)
    ax_s, ax_h = fig.axes
    assert "[s]" in ax_s.get_xlabel() and "[h]" in ax_h.get_xlabel()
    taus = sorted(_vertical_lines(ax_s).values())
    np.testing.assert_allclose(taus, sorted(scales.mechanical))
    np.testing.assert_allclose(ax_h.lines[0].get_xdata(), life.t / 3600.0)
    assert f"{scales.deterioration / 3600.0:.0f} h" in ax_h.get_title()


def test_sharp_stage_figure_shows_the_start_up_it_quotes() -> None:
    fig = concepts.sharp_stage_figure(alpha=5.0, current=10.0)
    ax_p, ax_d = fig.axes
    run = fd.paper.sharp_stage(5.0, current=10.0, n_points=2001)
    pc = run.signals()["power_contact"]
    ref = fd.paper.sharp_stage(10.0, n_points=2001).signals()["power_contact"]
    np.testing.assert_allclose(ax_p.lines[1].get_ydata(), pc)
    np.testing.assert_allclose(ax_p.lines[0].get_ydata(), ref)  # the reference case, grey
    title = fig.get_suptitle()
    assert f"peak $P_c$ = {pc.max():.2f} W" in title
    assert f"D(5 s) = {run.deterioration[-1]:.2f}" in title
    # at a frozen α the start-up is linear in I: half the current, a quarter of the loss
    twenty = fd.paper.sharp_stage(5.0, current=20.0, n_points=2001).signals()["power_contact"]
    np.testing.assert_allclose(pc, twenty / 4.0, rtol=1e-6, atol=1e-9)


def test_duty_cycle_figure_quotes_the_life_and_splits_its_wear() -> None:
    params = PAPER.with_values(m=0.1)  # D_max = 100: a life of a few cycles
    fig = concepts.duty_cycle_figure(t_low=2.0, t_high=3000.0, params=params)
    ax_d, ax_b = fig.axes
    res = fd.paper.square_life(params, t_high=3000.0, t_low=2.0, max_points_per_segment=50)
    budget = fd.analysis.wear_budget(res)
    heights = [p.get_height() for p in ax_b.patches]
    assert heights == pytest.approx([budget.sharp, budget.smooth])
    assert sum(heights) == pytest.approx(res.deterioration[-1] - res.deterioration[0])
    assert f"failure at {res.failure_time_h:.1f} h" in fig.get_suptitle()
    assert f"{100 * budget.sharp_fraction:.0f} % of the wear" in ax_b.get_title()

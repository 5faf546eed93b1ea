"""Concept figures of the course and the figure builders behind its explorers.

The concept figures explain before a computation does: the drive with its contact force
and slip (:func:`drive_figure`, after the paper's Fig. 2), the wear law α(D) with Dmax and
the failure threshold (:func:`alpha_law_figure`), and the two time scales of a life
(:func:`time_scales_figure`). The explorers' builders take slider values and compute what
they draw: a start-up at a frozen α and current (:func:`sharp_stage_figure`) and a whole
duty-cycle life with its wear split (:func:`duty_cycle_figure`); each returns a matplotlib
``Figure`` (no pyplot state), so :func:`fdlab.plots.explore` can redraw it.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

from ..params import PAPER, DriveParams, LinearWear
from .core import new_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..analysis import TimeScales
    from ..simulation import SimulationResult

__all__ = [
    "drive_figure",
    "alpha_law_figure",
    "time_scales_figure",
    "sharp_stage_figure",
    "duty_cycle_figure",
]

HOUR = 3600.0


def _arrow(ax: Axes, start: tuple[float, float], end: tuple[float, float], **kw: object) -> None:
    from matplotlib.patches import FancyArrowPatch

    style = {"arrowstyle": "-|>", "mutation_scale": 14, "lw": 1.6, "color": "k"}
    style.update(kw)
    ax.add_patch(FancyArrowPatch(start, end, **style))  # type: ignore[arg-type]


def drive_figure(params: DriveParams = PAPER) -> Figure:
    """Draw the roller-on-tire drive: roller, wheel, contact force Fc and slip Δv (Fig. 2).

    A schematic, not to scale: the roller (radius r1, driven by the DC motor's torque
    Km·I, eq. 4) touches the wheel (radius r2, eq. 5). At the contact the roller's surface
    moves at v1 = r1·ω1 and the wheel's at v2 = r2·ω2; the slip Δv = v1 − v2 makes the
    contact force Fc = α·Δv (eq. 1), which drives the wheel and brakes the roller, and the
    contact power α·Δv² (eq. 9) wears the surfaces (eq. 14).

    Parameters
    ----------
    params : DriveParams
        Only the radii are used, for the ratio r2/r1 quoted in the title.

    Returns
    -------
    matplotlib.figure.Figure
        One axes, no data: two circles, the motor's box, arrows and labels.
    """
    from matplotlib.patches import Circle, FancyArrowPatch, Rectangle

    fig, ax = new_figure(figsize=(7.5, 4.2))
    wheel_r, roller_r = 1.0, 0.3
    cx = wheel_r + roller_r  # roller centre; the contact point is (wheel_r, 0)
    ax.add_patch(Circle((0.0, 0.0), wheel_r, fc="0.92", ec="k", lw=1.5))
    ax.add_patch(Circle((0.0, 0.0), 0.05, fc="k"))
    ax.add_patch(Circle((cx, 0.0), roller_r, fc="#f4d6a0", ec="k", lw=1.5))
    ax.add_patch(Circle((cx, 0.0), 0.03, fc="k"))
    ax.add_patch(Rectangle((cx + 0.55, -0.3), 0.75, 0.6, fc="#cfe0f3", ec="k", lw=1.2))
    ax.plot([cx, cx + 0.55], [0.0, 0.0], color="k", lw=3)  # the motor's shaft
    ax.text(cx + 0.925, 0.0, "DC motor\n$T_m = K_m I$\n$J_1,\\ B_1$", ha="center", va="center")
    ax.text(-0.35, -0.2, "wheel\n$J_2,\\ B_2$", ha="center", va="center")
    # radii
    ax.plot([0.0, -0.7071 * wheel_r], [0.0, 0.7071 * wheel_r], color="0.3", lw=1)
    ax.text(-0.42, 0.28, "$r_2$", fontsize=12)
    ax.plot([cx, cx + 0.7071 * roller_r], [0.0, 0.7071 * roller_r], color="0.3", lw=1)
    ax.text(cx + 0.02, 0.1, "$r_1$", fontsize=11)
    # angular speeds: the contact point moves up, so the wheel turns anticlockwise (arc over
    # its top, leftwards) and the roller clockwise (arc under its bottom, leftwards)
    for centre, radius, angles, rad, label, pos in (
        (
            (cx, 0.0),
            roller_r + 0.1,
            (-np.pi / 2 + 0.8, -np.pi / 2 - 0.8),
            -0.5,
            "$\\omega_1$",
            (cx + 0.38, -roller_r - 0.12),
        ),
        (
            (0.0, 0.0),
            wheel_r + 0.08,
            (3 * np.pi / 8, 7 * np.pi / 8),
            0.5,
            "$\\omega_2$",
            (-0.45, wheel_r + 0.1),
        ),
    ):
        x0, y0 = centre
        a0, a1 = angles
        ax.add_patch(
            FancyArrowPatch(
                (x0 + radius * np.cos(a0), y0 + radius * np.sin(a0)),
                (x0 + radius * np.cos(a1), y0 + radius * np.sin(a1)),
                connectionstyle=f"arc3,rad={rad}",
                arrowstyle="-|>",
                mutation_scale=12,
                lw=1.3,
                color="C0",
            )
        )
        ax.text(*pos, label, color="C0", fontsize=13, ha="center")
    # surface speeds at the contact: v1 > v2, the difference is the slip
    _arrow(ax, (wheel_r + 0.04, 0.0), (wheel_r + 0.04, 0.75), color="C1")
    ax.text(wheel_r - 0.08, 0.72, "$v_1 = r_1\\omega_1$", color="C1", fontsize=11, ha="right")
    _arrow(ax, (wheel_r - 0.04, 0.0), (wheel_r - 0.04, 0.5), color="C2")
    ax.text(wheel_r - 0.08, 0.46, "$v_2 = r_2\\omega_2$", color="C2", fontsize=11, ha="right")
    ax.annotate(
        "",
        (wheel_r + 0.12, 0.75),
        (wheel_r + 0.12, 0.5),
        arrowprops={"arrowstyle": "<->", "color": "C3", "lw": 1.2},
    )
    ax.plot([wheel_r - 0.04, wheel_r + 0.16], [0.5, 0.5], color="C3", lw=0.8, ls=":")
    ax.text(wheel_r + 0.18, 0.58, "$\\Delta v = v_1 - v_2$ (slip)", color="C3", fontsize=11)
    # contact forces: Fc drives the wheel (up), its reaction brakes the roller (down)
    _arrow(ax, (wheel_r - 0.04, -0.55), (wheel_r - 0.04, -0.08), color="C4")
    ax.text(
        wheel_r - 0.08, -0.5, "$F_c = \\alpha\\,\\Delta v$\non the wheel", color="C4", ha="right"
    )
    _arrow(ax, (wheel_r + 0.04, -0.08), (wheel_r + 0.04, -0.55), color="C4")
    ax.text(wheel_r + 0.08, -0.8, "$-F_c$ on the roller", color="C4")
    ax.plot([wheel_r], [0.0], "o", color="C3", ms=6)
    ax.text(
        0.0,
        -1.32,
        "contact: power $P_c = \\alpha\\,\\Delta v^2$ heats and wears it, "
        "$\\dot D = c\\,\\alpha\\,\\Delta v^2$",
        ha="center",
        color="C3",
    )
    ax.set_xlim(-1.2, cx + 1.45)
    ax.set_ylim(-1.45, 1.35)
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_title(
        f"the roller-on-tire drive (not to scale: $r_2/r_1$ = {params.r2 / params.r1:.1f})"
    )
    return fig


def alpha_law_figure(
    params: DriveParams = PAPER,
    *,
    threshold: float = 0.99,
    marks: Mapping[str, float] | None = None,
) -> Figure:
    """Draw the wear law α(D) (eq. 15) from a new contact to Dmax, with the failure threshold.

    Parameters
    ----------
    params : DriveParams
        The wear law drawn (the paper's: α = b − m·D, Dmax = b/m = 1000).
    threshold : float
        The failure threshold on D̄ = D/Dmax (eq. 22) [–], in (0, 1).
    marks : mapping of str to float, optional
        Points to mark on the line, ``{label: D}`` with D [–] (e.g. one start-up's deposit).

    Returns
    -------
    matplotlib.figure.Figure
        One axes: α against D [–], a top axis in D̄, vertical lines at the threshold and
        at Dmax (labelled "D_max"), the marks.
    """
    from ..simulation import check_threshold

    threshold = check_threshold(threshold)
    d_max = params.d_max
    d = np.linspace(0.0, d_max, 401)
    alpha = np.asarray(params.alpha(d), dtype=float)
    fig, ax = new_figure(figsize=(7.0, 3.6))
    ax.plot(d, alpha, color="C0", lw=2, label="$\\alpha(D)$, eq. 15")
    ax.axvline(d_max, color="k", lw=1.2, label=f"$D_{{max}}$ = {d_max:g}: $\\alpha = 0$ (eq. 21)")
    d_fail = threshold * d_max
    a_fail = float(params.alpha(d_fail))
    ax.axvline(
        d_fail, color="C3", ls="--", lw=1.2, label=f"failure: $\\bar D$ = {threshold:g} (eq. 22)"
    )
    ax.annotate(
        f"failed: $\\alpha$ = {a_fail:.3g} N·s/m",
        (d_fail, a_fail),
        (0.55 * d_max, 0.25 * params.alpha0),
        arrowprops={"arrowstyle": "->", "color": "C3"},
        color="C3",
    )
    ax.annotate(
        f"new: $\\alpha(0) = b$ = {params.alpha0:g} N·s/m",
        (0.0, params.alpha0),
        (0.12 * d_max, 0.92 * params.alpha0),
        arrowprops={"arrowstyle": "->"},
    )
    if isinstance(params.wear, LinearWear):
        ax.text(
            0.45 * d_max,
            float(params.alpha(0.45 * d_max)) + 0.05 * params.alpha0,
            f"slope $-m = -{params.wear.m:g}$ N·s/m per unit of $D$",
            color="C0",
        )
    for k, (label, d_mark) in enumerate((marks or {}).items()):
        a_mark = float(params.alpha(d_mark))
        ax.plot(
            [d_mark], [a_mark], "o", color=f"C{(k + 5) % 10}", label=f"{label} (D = {d_mark:.3g})"
        )
    ax.set_xlabel("deterioration $D$ [–]  ($D = c\\,E_c$: contact energy × c)")
    ax.set_ylabel("contact coefficient $\\alpha$ [N·s/m]")
    ax.set_xlim(-0.02 * d_max, 1.05 * d_max)
    ax.set_ylim(-0.05 * params.alpha0, 1.1 * params.alpha0)
    top = ax.secondary_xaxis("top", functions=(lambda x: x / d_max, lambda x: x * d_max))
    top.set_xlabel("$\\bar D = D/D_{max}$ [–]")
    ax.legend(loc="upper right", fontsize=8)
    return fig


def time_scales_figure(
    sharp: SimulationResult, life: SimulationResult, scales: TimeScales | None = None
) -> Figure:
    """Draw the two time scales on two axes: seconds of a start-up, hours of a life.

    Parameters
    ----------
    sharp : SimulationResult
        A start-up (e.g. :func:`fdlab.paper.sharp_stage`): its surface speeds over seconds.
    life : SimulationResult
        A whole life (e.g. Fig. 10's duty cycle): D̄ over hours.
    scales : TimeScales, optional
        :func:`fdlab.analysis.time_scales`: marks τ1 and τ2 (the mechanical modes) on the
        left axis and quotes the deterioration time scale on the right one.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: left in seconds [s], right in hours [h].
    """
    fig, (ax_s, ax_h) = new_figure(1, 2, figsize=(9.0, 3.4))
    s = sharp.signals()
    ax_s.plot(sharp.t, s["v1"], label="$v_1$ (roller)")
    ax_s.plot(sharp.t, s["v2"], label="$v_2$ (wheel)")
    if scales is not None:
        for tau, name, color in zip(
            scales.mechanical, ("\\tau_1", "\\tau_2"), ("C4", "C3"), strict=True
        ):
            ax_s.axvline(tau, color=color, ls=":", lw=1.2, label=f"${name}$ = {tau:.2g} s")
    ax_s.set_xlabel("time [s]")
    ax_s.set_ylabel("surface speed [m/s]")
    ax_s.set_title("sharp stage: a start-up settles in seconds")
    ax_s.legend(loc="lower right", fontsize=8)
    ax_h.plot(life.t / HOUR, life.dbar, color="C3")
    ax_h.axhline(life.threshold, color="k", lw=0.8, ls="--")
    ax_h.set_xlabel("time [h]")
    ax_h.set_ylabel("$\\bar D$ [–]")
    title = "smooth stage: $\\bar D$ creeps for hours"
    if scales is not None:
        title += f"\n($D_{{max}}/\\dot D^*$ = {scales.deterioration / HOUR:.0f} h at the start)"
    ax_h.set_title(title)
    fig.suptitle("two time scales: the mechanics in seconds, the wear in hundreds of hours")
    return fig


def sharp_stage_figure(
    alpha: float = 10.0,
    current: float = 20.0,
    *,
    params: DriveParams = PAPER,
    t_end: float = 5.0,
) -> Figure:
    """Simulate and draw a start-up at a frozen α and current step (Figs. 6–7 at any α, I).

    Simulates the start-up (:func:`fdlab.paper.sharp_stage`) and the paper's reference case
    (α = 10 N·s/m, 20 A) and draws the contact loss Pc(t) and the deterioration D(t).

    Parameters
    ----------
    alpha : float
        The frozen contact coefficient [N·s/m], > 0.
    current : float
        The current step [A], ≥ 0.
    params : DriveParams
        Table 3 (its wear law is replaced by the frozen α).
    t_end : float
        Length of the start-up [s].

    Returns
    -------
    matplotlib.figure.Figure
        Two axes (Pc [W], D [–] against t [s]); the title quotes the peak loss, its time
        and D(t_end).
    """
    from ..paper.claims import sharp_stage

    run = sharp_stage(alpha, current=current, t_end=t_end, n_points=2001, params=params)
    ref = sharp_stage(10.0, current=20.0, t_end=t_end, n_points=2001, params=params)
    fig, (ax_p, ax_d) = new_figure(1, 2, figsize=(9.0, 3.3))
    grey = {"color": "0.6", "ls": "--"}
    for res, style, label in (
        (ref, grey, "α = 10, I = 20 A"),
        (run, {}, f"α = {alpha:g}, I = {current:g} A"),
    ):
        ax_p.plot(res.t, res.signals()["power_contact"], label=label, **style)
        ax_d.plot(res.t, res.deterioration, **style)
    pc = run.signals()["power_contact"]
    k = int(np.argmax(pc))
    ax_p.plot([run.t[k]], [pc[k]], "o", color="C3")
    ax_p.set_xlim(0.0, min(2.0, t_end))
    ax_p.set_xlabel("time [s]")
    ax_p.set_ylabel("contact loss $P_c$ [W]")
    ax_p.legend(fontsize=8)
    ax_d.set_xlabel("time [s]")
    ax_d.set_ylabel("deterioration $D$ [–]")
    fig.suptitle(
        f"α = {alpha:g} N·s/m, I = {current:g} A: peak $P_c$ = {pc[k]:.2f} W at "
        f"{run.t[k]:.3f} s, D({t_end:g} s) = {run.deterioration[-1]:.2f}"
    )
    return fig


def duty_cycle_figure(
    t_low: float = 10.0,
    t_high: float = 10_000.0,
    *,
    current: float = 20.0,
    params: DriveParams = PAPER,
) -> Figure:
    """Simulate and draw a whole life under a square duty cycle, and how its wear splits.

    Simulates the life (:func:`fdlab.paper.square_life`, the full model) and splits its
    deterioration into sharp stages and smooth stages (:func:`fdlab.analysis.wear_budget`).

    Parameters
    ----------
    t_low : float
        Rest (current off) per cycle [s], > 0.
    t_high : float
        On time per cycle [s], > 0.
    current : float
        The current while on [A], > 0.
    params : DriveParams
        Table 3 and the wear law.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: D̄ against t [h], and the wear split as two bars (units of D); the title
        quotes the failure time and the sharp stages' share.
    """
    from ..analysis import wear_budget
    from ..paper.claims import square_life

    res = square_life(
        params, current=current, t_high=t_high, t_low=t_low, max_points_per_segment=50
    )
    budget = wear_budget(res)
    fig, (ax_d, ax_b) = new_figure(1, 2, figsize=(9.0, 3.3), gridspec_kw={"width_ratios": [3, 1]})
    ax_d.plot(res.t / HOUR, res.dbar, color="C3")
    ax_d.axhline(res.threshold, color="k", lw=0.8, ls="--")
    ax_d.set_xlabel("time [h]")
    ax_d.set_ylabel("$\\bar D$ [–]")
    ax_b.bar(["sharp", "smooth"], [budget.sharp, budget.smooth], color=["C3", "C0"])
    ax_b.set_ylabel("deterioration [–]")
    ax_b.set_title(
        f"sharp: {100 * budget.sharp_fraction:.0f} % of the wear\n"
        f"in {100 * budget.sharp_time_fraction:.2g} % of the time",
        fontsize=9,
    )
    life = (
        f"failure at {res.failure_time_h:.1f} h"
        if res.failure_time_h is not None
        else f"no failure within {res.t[-1] / HOUR:.0f} h"
    )
    fig.suptitle(f"I = {current:g} A, $t_h$ = {t_high:g} s, $t_l$ = {t_low:g} s: {life}")
    return fig

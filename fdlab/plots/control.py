"""Figures of the reliability-adaptive speed loop (fdlab.loop)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .core import new_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from ..loop.life import LifeResult
    from ..loop.pi import PIController
    from ..loop.stages import StageRecord
    from ..params import DriveParams
    from ..simulation import SimulationResult

__all__ = [
    "design_figure",
    "windup_figure",
    "pareto_figure",
    "life_comparison_figure",
    "estimator_figure",
]


def design_figure(
    ctrl: PIController, params: DriveParams | None = None, dbars: Sequence[float] = (0.0, 0.5, 0.9)
) -> Figure:
    """Loop Bode plot ``C·P`` and the linear reference step along the wear path."""
    import control as ct

    from ..loop.pi import _loop, loop_margins, plant
    from ..params import PAPER

    p = params or PAPER
    fig, axes = new_figure(3, 1, figsize=(7.0, 8.0))
    w = np.logspace(-2, np.log10(np.pi / ctrl.dt) - 1e-3, 800)
    for k, x in enumerate(dbars):
        resp = ct.frequency_response(_loop(ctrl, float(x), p, True), w)
        mag = np.asarray(resp.magnitude).ravel()
        ph = np.unwrap(np.asarray(resp.phase).ravel()) * 180 / np.pi
        pm = loop_margins(ctrl, [x], p)[0]["phase_margin_deg"]
        axes[0].loglog(w, mag, color=f"C{k}", label=f"D̄ = {x:g} (PM {pm:.0f}°)")
        axes[1].semilogx(w, ph, color=f"C{k}")
        closed = ct.feedback(ct.series(plant(float(x), p), ctrl.transfer_function()), 1)
        pre = ct.tf([ctrl.setpoint_weight * ctrl.kp, ctrl.ki], [ctrl.kp, ctrl.ki])
        t = np.linspace(0, 8, 800)
        step = ct.step_response(ct.series(pre, closed), T=t)
        axes[2].plot(step.time, np.asarray(step.outputs).ravel(), color=f"C{k}")
    axes[0].axhline(1.0, color="k", lw=0.6)
    axes[0].set_ylabel("|C·P| [A→m/s · A/(m/s)]")
    axes[0].legend(loc="lower left")
    axes[1].axhline(-180.0, color="k", lw=0.6)
    axes[1].set_ylabel("phase [°]")
    axes[1].set_xlabel("ω [rad/s]")
    axes[2].set_xlabel("time [s]")
    axes[2].set_ylabel("v2 / reference step [–]")
    fig.suptitle(
        f"PI design: kp = {ctrl.kp:.2f} A/(m/s), ti = {ctrl.ti:.3f} s, {1 / ctrl.dt:.0f} Hz"
    )
    return fig


def windup_figure(demo: Mapping[str, StageRecord], params: DriveParams | None = None) -> Figure:
    """v2, current and integral through a derating event, one line per anti-windup mode."""
    from ..params import PAPER

    p = params or PAPER
    fig, axes = new_figure(3, 1, sharex=True, figsize=(7.0, 7.0))
    for k, (mode, r) in enumerate(demo.items()):
        axes[0].plot(r.t, p.r2 * r.omega_wheel, color=f"C{k}", label=mode)
        axes[1].plot(r.t, r.current, color=f"C{k}")
        axes[2].plot(r.t, r.integral, color=f"C{k}")
    first = next(iter(demo.values()))
    axes[0].plot(first.t, first.reference, "k--", lw=0.8, label="reference")
    axes[0].set_ylabel("v2 [m/s]")
    axes[0].legend(loc="upper left")
    axes[1].set_ylabel("current [A]")
    axes[2].set_ylabel("PI integral [A]")
    axes[2].set_xlabel("time [s]")
    fig.suptitle("Windup: current limit 25 → 15 → 25 A")
    return fig


def pareto_figure(
    fronts: Mapping[str, Mapping[str, Any]], open_loop: LifeResult, knob_labels: bool = True
) -> Figure:
    """Life against distance per cycle for each derating family (Pareto plot)."""
    fig, ax = new_figure(1, 1, figsize=(7.0, 4.5))
    for k, (label, f) in enumerate(fronts.items()):
        x = np.asarray(f["distance_per_cycle_km"]) / open_loop.distance_per_cycle_km
        y = np.asarray(f["life_h"]) / open_loop.life_h
        ax.plot(x, y, "o-", color=f"C{k}", label=label)
        if knob_labels:
            for xi, yi, v in zip(x, y, f["value"], strict=True):
                ax.annotate(
                    f"{v:g}", (xi, yi), textcoords="offset points", xytext=(4, 4), fontsize=7
                )
    ax.plot([1.0], [1.0], "ks", label="open loop (Fig. 10)")
    ax.axhline(3.0, color="k", lw=0.6, ls=":")
    ax.axvline(0.97, color="k", lw=0.6, ls=":")
    ax.set_xlabel("distance per cycle / open loop [–]")
    ax.set_ylabel("life / open-loop life [–]")
    ax.legend(loc="upper right")
    ax.set_title("Life against distance as the derating aggressiveness varies")
    return fig


def life_comparison_figure(open_loop: SimulationResult, *closed: LifeResult) -> Figure:
    """D̄ over life: the open loop (full trajectory) and closed loops (start of each cycle)."""
    fig, ax = new_figure(1, 1, figsize=(7.0, 3.5))
    ax.plot(open_loop.t / 3600, open_loop.dbar, color="k", lw=1.0, label="open loop")
    for k, r in enumerate(closed):
        h = r.history
        t = np.append(h["t_h"], r.end_time_h)
        d = np.append(h["dbar"], 0.99 if r.life_h is not None else np.nan)
        ax.plot(t, d, color=f"C{k}", label=r.label)
    ax.axhline(0.99, color="k", lw=0.6, ls="--")
    ax.set_xlabel("time [h]")
    ax.set_ylabel("D̄ [–]")
    ax.legend(loc="lower right")
    return fig


def estimator_figure(result: LifeResult) -> Figure:
    """The UKF's D̄̂ that the loop used against the true D̄, cycle by cycle."""
    fig, (ax, ax2) = new_figure(2, 1, sharex=True, figsize=(7.0, 5.0))
    h = result.history
    ax.plot(h["t_h"], h["dbar"], "k-", label="true D̄")
    ax.plot(h["t_h"], h["dbar_feedback"], "C1.", ms=3, label="D̄̂ used by the loop")
    ax.set_ylabel("D̄ [–]")
    ax.legend(loc="upper left")
    ax2.plot(h["t_h"], h["v_ref"], "C0-", label="v_ref")
    ax2.set_ylabel("speed reference [m/s]")
    ax2.set_xlabel("time [h]")
    return fig

"""Figures of the reliability-adaptive speed loop (:mod:`fdlab.loop`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from .core import new_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from ..loop.life import LifeResult
    from ..loop.pi import PIController
    from ..loop.studies import ParetoFront, WindupDemo
    from ..params import DriveParams

__all__ = [
    "design_figure",
    "windup_figure",
    "pareto_figure",
    "life_comparison_figure",
    "estimator_figure",
]


def design_figure(
    ctrl: PIController,
    dbars: Sequence[float] = (0.0, 0.5, 0.9),
    *,
    params: DriveParams | None = None,
) -> Figure:
    """Draw the loop Bode plot ``C·P`` and the linear reference step along the wear path.

    Parameters
    ----------
    ctrl : PIController
        The controller.
    dbars : sequence of float
        Normalised deteriorations D̄ [–] to draw.
    params : DriveParams, optional
        The drive (default Table 3).

    Returns
    -------
    matplotlib.figure.Figure
        Magnitude, phase and step response.
    """
    import control as ct

    from ..loop.pi import loop_margins, loop_transfer_function, reference_transfer_function
    from ..params import PAPER

    p = params or PAPER
    fig, axes = new_figure(3, 1, figsize=(7.0, 8.0))
    w = np.logspace(-2, np.log10(np.pi / ctrl.dt) - 1e-3, 800)
    for k, x in enumerate(dbars):
        resp = ct.frequency_response(loop_transfer_function(ctrl, float(x), params=p), w)
        mag = np.asarray(resp.magnitude).ravel()
        ph = np.unwrap(np.asarray(resp.phase).ravel()) * 180 / np.pi
        pm = loop_margins(ctrl, [x], params=p)[0]["phase_margin_deg"]
        axes[0].loglog(w, mag, color=f"C{k}", label=f"D̄ = {x:g} (PM {pm:.0f}°)")
        axes[1].semilogx(w, ph, color=f"C{k}")
        t = np.linspace(0, 8, 800)
        step = ct.step_response(reference_transfer_function(ctrl, float(x), params=p), T=t)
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


def windup_figure(demo: WindupDemo) -> Figure:
    """Draw v2, current and integral through a derating event, one line per anti-windup mode.

    Parameters
    ----------
    demo : WindupDemo
        The result of :func:`fdlab.loop.windup_demo`.

    Returns
    -------
    matplotlib.figure.Figure
        Three stacked axes.
    """
    r2 = demo.params.r2
    fig, axes = new_figure(3, 1, sharex=True, figsize=(7.0, 7.0))
    for k, (mode, r) in enumerate(demo.records.items()):
        axes[0].plot(r.t, r2 * r.omega_wheel, color=f"C{k}", label=mode)
        axes[1].plot(r.t, r.current, color=f"C{k}")
        axes[2].plot(r.t, r.integral, color=f"C{k}")
    first = next(iter(demo.records.values()))
    axes[0].plot(first.t, first.reference, "k--", lw=0.8, label="reference")
    axes[0].set_ylabel("v2 [m/s]")
    axes[0].legend(loc="upper left")
    axes[1].set_ylabel("current [A]")
    axes[2].set_ylabel("PI integral [A]")
    axes[2].set_xlabel("time [s]")
    fig.suptitle(f"Windup: current limit {demo.i_high:g} → {demo.i_low:g} → {demo.i_high:g} A")
    return fig


def pareto_figure(
    fronts: Mapping[str, ParetoFront], open_loop: LifeResult, knob_labels: bool = True
) -> Figure:
    """Draw life against distance per cycle for each derating family (Pareto plot).

    Parameters
    ----------
    fronts : mapping of str to ParetoFront
        Label → :func:`fdlab.loop.pareto` result.
    open_loop : LifeResult
        The baseline both axes are divided by.
    knob_labels : bool
        Annotate each point with its knob value.

    Returns
    -------
    matplotlib.figure.Figure
        One axis.
    """
    fig, ax = new_figure(1, 1, figsize=(7.0, 4.5))
    ol_life = np.nan if open_loop.life is None else open_loop.life
    for k, (label, f) in enumerate(fronts.items()):
        x = f.distance_per_cycle / open_loop.distance_per_cycle
        y = f.life / ol_life
        ax.plot(x, y, "o-", color=f"C{k}", label=label)
        if knob_labels:
            for xi, yi, v in zip(x, y, f.values, strict=True):
                ax.annotate(
                    f"{v:g}", (xi, yi), textcoords="offset points", xytext=(4, 4), fontsize=7
                )
    ax.plot([1.0], [1.0], "ks", label="open loop")
    ax.axhline(3.0, color="k", lw=0.6, ls=":")
    ax.axvline(0.97, color="k", lw=0.6, ls=":")
    ax.set_xlabel("distance per cycle / open loop [–]")
    ax.set_ylabel("life / open-loop life [–]")
    ax.legend(loc="upper right")
    ax.set_title("Life against distance as the derating aggressiveness varies")
    return fig


def life_comparison_figure(
    open_loop: LifeResult, *closed: LifeResult, threshold: float = 0.99
) -> Figure:
    """Draw D̄ over life: the open loop (full trajectory) and closed loops (cycle starts).

    Parameters
    ----------
    open_loop : LifeResult
        :func:`fdlab.loop.open_loop_life` (drawn in black).
    *closed : LifeResult
        :func:`fdlab.loop.closed_loop_life` results.
    threshold : float
        The failure level D̄ [–] drawn as a dashed line.

    Returns
    -------
    matplotlib.figure.Figure
        One axis, time in hours; each life is drawn from its ``history`` (``t``, ``dbar``).
    """
    fig, ax = new_figure(1, 1, figsize=(7.0, 3.5))
    for k, r in enumerate((open_loop, *closed)):
        h = r.history
        t = np.append(h["t"], r.end_time) / 3600.0
        d = np.append(h["dbar"], threshold if r.life is not None else np.nan)
        color = "k" if k == 0 else f"C{k - 1}"
        ax.plot(t, d, color=color, lw=1.0 if k == 0 else 1.5, label=r.label)
    ax.axhline(threshold, color="k", lw=0.6, ls="--")
    ax.set_xlabel("time [h]")
    ax.set_ylabel("D̄ [–]")
    ax.legend(loc="lower right")
    return fig


def estimator_figure(result: LifeResult) -> Figure:
    """Draw the D̄̂ the loop used against the true D̄, cycle by cycle, and the reference.

    Parameters
    ----------
    result : LifeResult
        A closed-loop life (its per-cycle history).

    Returns
    -------
    matplotlib.figure.Figure
        Two stacked axes, time in hours.
    """
    fig, (ax, ax2) = new_figure(2, 1, sharex=True, figsize=(7.0, 5.0))
    h = result.history
    t_h = np.asarray(h["t"]) / 3600.0
    ax.plot(t_h, h["dbar"], "k-", label="true D̄")
    ax.plot(t_h, h["dbar_feedback"], "C1.", ms=3, label="D̄̂ used by the loop")
    ax.set_ylabel("D̄ [–]")
    ax.legend(loc="upper left")
    ax2.plot(t_h, h["v_ref"], "C0-", label="v_ref")
    ax2.set_ylabel("speed reference [m/s]")
    ax2.set_xlabel("time [h]")
    return fig

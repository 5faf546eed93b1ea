"""Figures of the notebook series beyond the paper's own (those are in :mod:`fdlab.plots.paper`).

Each function takes results or numbers from :mod:`fdlab.paper` / :mod:`fdlab.analysis` and
returns a matplotlib ``Figure`` (no pyplot state, no ``show``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .core import new_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from ..analysis import EnergyBalance
    from ..simulation import SimulationResult

__all__ = [
    "energy_figure",
    "peak_loss_figure",
    "restart_figure",
    "quasi_steady_figure",
]

HOUR = 3600.0


def energy_figure(balance: EnergyBalance, title: str | None = None) -> Figure:
    """Where the electric energy of a start-up goes (Table 2 integrated) [J], as bars.

    Parameters
    ----------
    balance : EnergyBalance
        The energy flows of the start-up (:func:`fdlab.analysis.energy_balance`).
    title : str, optional
        Axes title; default: the balance's relative residual.

    Returns
    -------
    matplotlib.figure.Figure
        One panel: electric input, kinetic gain, the two viscous losses and the contact
        energy, on a logarithmic energy axis [J].
    """
    fig, ax = new_figure(figsize=(7.0, 3.0))
    names = ["∫Pmotor dt (in)", "ΔEkin", "∫PB1 dt", "∫PB2 dt", "Ec = ∫Pc dt"]
    values = [
        balance.electric_in,
        balance.kinetic_gain,
        balance.damping_motor,
        balance.damping_wheel,
        balance.contact,
    ]
    colors = ["C0", "C1", "C2", "C3", "C4"]
    bars = ax.barh(names[::-1], values[::-1], color=colors[::-1])
    for bar, value in zip(bars, values[::-1], strict=True):
        ax.annotate(
            f" {value:.4g} J",
            (bar.get_width(), bar.get_y() + bar.get_height() / 2),
            va="center",
            fontsize=8,
        )
    ax.set_xscale("log")
    ax.set_xlim(right=3.0 * max(values))
    ax.set_xlabel("energy [J] (log scale)")
    ax.set_title(title or f"energy balance: relative residual {balance.relative_residual:.1e}")
    return fig


def peak_loss_figure(
    alphas: ArrayLike,
    peaks: ArrayLike,
    alpha_star: float | None = None,
    alpha_matched: float | None = None,
) -> Figure:
    """Peak contact loss of a start-up against the frozen α (Fig. 6 as a curve).

    Parameters
    ----------
    alphas : array_like, shape (n,)
        Frozen contact coefficients α [N·s/m].
    peaks : array_like, shape (n,)
        Peak contact loss ``max Pc`` of the start-up at each α [W]
        (:func:`fdlab.analysis.peak_loss_curve`).
    alpha_star : float, optional
        The optimum α [N·s/m], marked by a dashed line.
    alpha_matched : float, optional
        The matched-load estimate ``B1/r1²`` [N·s/m]
        (:func:`fdlab.analysis.matched_load_alpha`), marked by a dotted line.

    Returns
    -------
    matplotlib.figure.Figure
        One panel, logarithmic α axis.
    """
    fig, ax = new_figure(figsize=(7.0, 3.2))
    a = np.asarray(alphas, dtype=float)
    ax.semilogx(a, np.asarray(peaks, dtype=float), "o-", ms=3)
    if alpha_star is not None:
        ax.axvline(alpha_star, color="C3", ls="--", lw=1, label=f"optimum α = {alpha_star:.3g}")
    if alpha_matched is not None:
        ax.axvline(alpha_matched, color="k", ls=":", lw=1, label=f"B1/r1² = {alpha_matched:.3g}")
    ax.set_xlabel("frozen α [N·s/m]")
    ax.set_ylabel("max Pc over 5 s [W]")
    ax.set_title("peak contact loss of a 20 A start-up")
    if alpha_star is not None or alpha_matched is not None:
        ax.legend()
    return fig


def restart_figure(
    result: SimulationResult, cycle: int = 1, before: float = 15.0, after: float = 15.0
) -> Figure:
    """Zoom on one switch-off and restart of a duty cycle: speeds and D̄ [s around the stop].

    Parameters
    ----------
    result : SimulationResult
        A simulation of a duty cycle (its ``schedule`` switches off and on).
    cycle : int
        Which switch-off, counting the switch-off instants of ``result.schedule`` from 1.
    before : float
        Start of the window before the switch-off [s].
    after : float
        End of the window after the restart [s].

    Returns
    -------
    matplotlib.figure.Figure
        Top: roller and wheel speeds [m/s]; bottom: D̄ [–]; time since the switch-off [s],
        the off phase shaded.

    Raises
    ------
    ValueError
        ``cycle`` is not one of the result's switch-offs.
    """
    bps = result.schedule.breakpoints(float(result.t[0]), float(result.t[-1]))
    if bps.size < 2 * cycle:
        raise ValueError(f"cycle must be in [1, {bps.size // 2}] for this result, got {cycle!r}")
    t_off, t_on = float(bps[2 * cycle - 2]), float(bps[2 * cycle - 1])
    lo, hi = t_off - before, t_on + after
    w = (result.t >= lo) & (result.t <= hi)
    s = result.signals()
    fig, (ax_v, ax_d) = new_figure(2, 1, sharex=True, figsize=(7.0, 4.4))
    x = result.t[w] - t_off
    ax_v.plot(x, s["v1"][w], label="v1 (roller)")
    ax_v.plot(x, s["v2"][w], label="v2 (wheel)")
    ax_v.set_ylabel("speed [m/s]")
    ax_v.legend(loc="lower right")
    ax_d.plot(x, result.dbar[w], color="C3")
    ax_d.set_ylabel("D̄ [–]")
    ax_d.set_xlabel(f"time since switch-off at {t_off / HOUR:.3f} h [s]")
    for ax in (ax_v, ax_d):
        ax.axvspan(0.0, t_on - t_off, color="0.9", zorder=0)
    fig.suptitle(f"one stop and restart of the duty cycle (cycle {cycle}; grey: I = 0)")
    return fig


def quasi_steady_figure(
    result: SimulationResult,
    quasi_steady: dict[str, tuple[ArrayLike, ArrayLike]],
) -> Figure:
    """D̄(t) of a full simulation beside slow-manifold quadratures ``{label: (t [s], D)}``.

    Parameters
    ----------
    result : SimulationResult
        The full simulation (its D̄, threshold and drive).
    quasi_steady : dict of str to (array_like, array_like)
        Per label, the quadrature's instants [s] and deterioration D [–]
        (e.g. :func:`fdlab.analysis.quasi_steady_trajectory`).

    Returns
    -------
    matplotlib.figure.Figure
        One panel: D̄ [–] against time [h], the failure threshold dashed.
    """
    fig, ax = new_figure(figsize=(7.0, 3.4))
    ax.plot(result.t / HOUR, result.dbar, color="k", lw=2.5, alpha=0.35, label="full simulation")
    for k, (label, (t, d)) in enumerate(quasi_steady.items()):
        ax.plot(
            np.asarray(t) / HOUR,
            np.asarray(d) / result.params.d_max,
            ls=("--", ":", "-.")[k % 3],
            label=label,
        )
    ax.axhline(result.threshold, color="k", lw=0.6, ls="--")
    ax.set_xlabel("time [h]")
    ax.set_ylabel("D̄ [–]")
    ax.set_title("full model against the quasi-steady (slow-manifold) quadrature")
    ax.legend(loc="lower right")
    return fig

"""Figures of the deterministic model (Figs. 5–11 of the paper)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from ..simulation import SimulationResult

__all__ = ["new_figure", "life_figure"]


def new_figure(nrows: int = 1, ncols: int = 1, **kwargs: Any) -> tuple[Figure, Any]:
    """Make a Figure with axes without pyplot's global state (works under any backend).

    Parameters
    ----------
    nrows, ncols : int
        Grid of axes.
    **kwargs
        ``figsize`` [in], and the arguments of ``Figure.subplots`` (e.g. ``sharex``).

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : matplotlib.axes.Axes or ndarray of them
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=kwargs.pop("figsize", (7.0, 2.6 * nrows)), layout="constrained")
    axes = fig.subplots(nrows, ncols, **kwargs)
    return fig, axes


def life_figure(result: SimulationResult, title: str | None = None) -> Figure:
    """Draw D̄(t), v1(t) and v2(t) over a simulated life (the layout of Figs. 8 and 10).

    Parameters
    ----------
    result : SimulationResult
        The life.
    title : str, optional
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax_d, ax_v) = new_figure(2, 1, sharex=True)
    t_h = result.t / 3600.0
    sig = result.signals()
    ax_d.plot(t_h, result.dbar, color="C3")
    ax_d.axhline(
        result.threshold, color="k", lw=0.8, ls="--", label=f"failure D̄ = {result.threshold}"
    )
    if result.failure_time_h is not None:
        ax_d.axvline(result.failure_time_h, color="k", lw=0.8, ls=":")
    ax_d.set_ylabel("D̄ [–]")
    ax_d.legend(loc="lower right")
    ax_v.plot(t_h, sig["v1"], label="v1 (roller)", lw=0.8)
    ax_v.plot(t_h, sig["v2"], label="v2 (wheel)", lw=0.8)
    ax_v.set_ylabel("speed [m/s]")
    ax_v.set_xlabel("time [h]")
    ax_v.legend(loc="lower left")
    if title:
        fig.suptitle(title)
    return fig

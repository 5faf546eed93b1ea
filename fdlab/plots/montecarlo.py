"""Figures of the Monte Carlo studies: fan plots (Figs. 12–13), R(t), failure histograms."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .core import new_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from ..reliability.montecarlo import MonteCarloResult
    from ..reliability.stats import Reliability

__all__ = ["fan_figure", "reliability_figure", "histogram_figure"]


def fan_figure(result: MonteCarloResult, title: str | None = None, max_lines: int = 100) -> Figure:
    """Draw D̄(t) of every run (thin grey), the 5–95 % band and the fixed-parameter run.

    As in Figs. 12 and 13.

    Parameters
    ----------
    result : MonteCarloResult
        The lives (with ``reference``, the fixed-parameter run drawn on top, if any).
    title : str, optional
        Title of the axes.
    max_lines : int
        Most runs drawn as lines (the band uses them all).

    Returns
    -------
    matplotlib.figure.Figure
        The fan plot.
    """
    fig, ax = new_figure(1, 1, figsize=(7.0, 3.4))
    t_h = result.grid / 3600.0
    ok = result.status != "error"
    db = result.dbar[ok]
    for row in db[:max_lines]:
        ax.plot(t_h, row, color="0.6", lw=0.5, alpha=0.6)
    # for the band a failed run stays at the threshold, a censored one at its last value
    thr = result.meta.get("threshold", 0.99)
    after = result.grid[None, :] >= result.failure_time[ok][:, None]
    filled = np.where(after, thr, np.maximum.accumulate(np.nan_to_num(db, nan=0.0), axis=1))
    lo, mid, hi = np.percentile(filled, [5, 50, 95], axis=0)
    ax.fill_between(t_h, lo, hi, color="C0", alpha=0.25, label="5–95 % of runs")
    ax.plot(t_h, mid, color="C0", lw=1.2, label="pointwise median")
    ref = result.reference
    if ref is not None:
        ax.plot(ref["t"] / 3600.0, ref["dbar"], color="C3", lw=1.8, label="fixed parameters")
    ax.axhline(result.meta.get("threshold", 0.99), color="k", lw=0.8, ls="--")
    ax.set_xlabel("time [h]")
    ax.set_ylabel("D̄ [–]")
    ax.set_ylim(0, 1.02)
    ax.set_xlim(0, t_h[-1])
    ax.legend(loc="lower right")
    n = int(np.sum(ok))
    ax.set_title(title or f"{result.meta.get('mode', '')} randomness, {n} runs")
    return fig


def reliability_figure(rel: Reliability, normal: tuple[float, float] | None = None) -> Figure:
    """Empirical R(t) with its confidence band; optionally the fitted normal's 1 − Φ.

    Parameters
    ----------
    rel : Reliability
        R(t) and its band (:func:`fdlab.reliability.reliability`).
    normal : (float, float), optional
        Mean and standard deviation of a fitted normal law [h].

    Returns
    -------
    matplotlib.figure.Figure
        The curve.
    """
    fig, ax = new_figure(1, 1, figsize=(6.0, 3.2))
    ax.step(rel.t_h, rel.r, where="post", color="C0", label="empirical R(t)")
    ax.fill_between(
        rel.t_h,
        rel.low,
        rel.high,
        step="post",
        color="C0",
        alpha=0.2,
        label=f"{rel.confidence:.0%} band (DKW)",
    )
    if normal is not None:
        from scipy import stats

        ax.plot(
            rel.t_h,
            stats.norm.sf(rel.t_h, *normal),
            color="C3",
            ls="--",
            label=f"normal fit μ={normal[0]:.1f} h, σ={normal[1]:.1f} h",
        )
    ax.set_xlabel("time [h]")
    ax.set_ylabel("R(t) [–]")
    ax.legend(loc="lower left")
    return fig


def histogram_figure(times_h: np.ndarray, bins: int = 25) -> Figure:
    """Histogram of failure times [h] with the fitted normal density.

    Parameters
    ----------
    times_h : ndarray
        Failure times [h].
    bins : int
        Number of bins.

    Returns
    -------
    matplotlib.figure.Figure
        The histogram.
    """
    from scipy import stats

    fig, ax = new_figure(1, 1, figsize=(6.0, 3.0))
    x = np.asarray(times_h, dtype=float)
    ax.hist(x, bins=bins, density=True, color="C0", alpha=0.6)
    mu, sd = stats.norm.fit(x)
    g = np.linspace(x.min(), x.max(), 200)
    ax.plot(g, stats.norm.pdf(g, mu, sd), color="C3", label=f"N({mu:.1f}, {sd:.1f}²)")
    ax.set_xlabel("failure time [h]")
    ax.set_ylabel("density [1/h]")
    ax.legend()
    return fig

"""Figures of a logged unit: the identified wear law, the smoothed history, its RUL."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .core import new_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from ..data.identify import WearLawFit
    from ..data.prognosis import LogRUL
    from ..data.smoothing import SmoothedHistory

__all__ = ["fit_figure", "history_figure", "rul_histogram"]


def fit_figure(fit: WearLawFit) -> Figure:
    """α̂ per start-up (±1.645σ) against the fitted law, and the whitened residuals.

    Parameters
    ----------
    fit : WearLawFit
        The identified wear law (:func:`fdlab.data.fit_log`).

    Returns
    -------
    matplotlib.figure.Figure
        Two panels: α̂ and the fit, the residuals.
    """
    tr = fit.track
    fig, (ax, ax_r) = new_figure(
        2, 1, sharex=True, figsize=(7.0, 5.6), gridspec_kw={"height_ratios": [3, 1]}
    )
    t_h = tr.t / 3600.0
    ax.errorbar(
        t_h,
        tr.alpha,
        yerr=1.645 * tr.sigma,
        fmt="o",
        ms=3,
        color="C0",
        label="filter α̂ after each start-up (90 %)",
    )
    ax.plot(
        t_h,
        fit.alpha_fit,
        color="C3",
        label=f"fitted law: b = {fit.b:.3f} ± {fit.b_sigma:.3f}, "
        f"m·c = {fit.mc:.4g} ± {fit.mc_sigma:.2g}",
    )
    ax.set_ylabel("α [N·s/m]")
    ax.set_title(
        f"D̄ now = {fit.dbar_now:.3f} ± {fit.dbar_now_sigma:.3f} "
        "(m and c separately are not identifiable: only m·c)"
    )
    ax.legend(loc="upper right", fontsize=8)
    ax_r.axhspan(-1.645, 1.645, color="C2", alpha=0.15)
    ax_r.plot(t_h, (tr.alpha - fit.alpha_fit) / tr.sigma, "o", ms=3, color="C0")
    ax_r.set_ylabel("residual / σ")
    ax_r.set_xlabel("time [h]")
    return fig


def history_figure(hist: SmoothedHistory) -> Figure:
    """Draw the filtered and smoothed α̂ with 90 % bands, and D̄ with its band.

    Parameters
    ----------
    hist : SmoothedHistory
        The smoothed log (:func:`fdlab.data.smooth_log`).

    Returns
    -------
    matplotlib.figure.Figure
        Two panels: α̂, D̄.
    """
    fig, (ax_a, ax_d) = new_figure(2, 1, sharex=True, figsize=(7.0, 5.6))
    t_h = hist.t / 3600.0
    w = 1.645 * hist.alpha_sigma
    ax_a.plot(t_h, hist.alpha_filtered, color="0.6", lw=0.6, label="filtered")
    ax_a.fill_between(
        t_h, hist.alpha - w, hist.alpha + w, color="C0", alpha=0.3, label="smoothed, 90 % band"
    )
    ax_a.plot(t_h, hist.alpha, color="C0", lw=1.0)
    ax_a.set_ylabel("α [N·s/m]")
    ax_a.legend(loc="upper right", fontsize=8)
    ax_d.fill_between(
        t_h,
        hist.dbar - w / hist.b,
        hist.dbar + w / hist.b,
        color="C3",
        alpha=0.3,
        label="90 % band",
    )
    ax_d.plot(t_h, hist.dbar, color="C3", label=f"D̄ = (b − α̂)/b, b = {hist.b:.3f}")
    ax_d.set_ylabel("D̄ [–]")
    ax_d.set_xlabel("time [h]")
    ax_d.legend(loc="upper left", fontsize=8)
    return fig


def rul_histogram(rul: LogRUL) -> Figure:
    """Histogram of the RUL samples with the median and the 90 % interval.

    Parameters
    ----------
    rul : LogRUL
        The RUL of a logged unit (:func:`fdlab.data.log_rul`).

    Returns
    -------
    matplotlib.figure.Figure
        The histogram.
    """
    from ..data.prognosis import usage_fields

    fig, ax = new_figure(1, 1, figsize=(7.0, 3.2))
    s = rul.samples[np.isfinite(rul.samples)] / 3600.0
    ax.hist(s, bins=40, color="C0", alpha=0.7)
    for q, style in ((rul.median, "-"), (rul.lo, "--"), (rul.hi, "--")):
        ax.axvline(q / 3600.0, color="C3", ls=style)
    ax.set_xlabel("RUL [h]")
    ax.set_ylabel("samples")
    ax.set_title(
        f"RUL {rul.median / 3600:.2f} h, 90 % [{rul.lo / 3600:.2f}, {rul.hi / 3600:.2f}] h "
        f"({usage_fields(rul.usage)[0]} usage)"
    )
    return fig

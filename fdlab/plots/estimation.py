"""Figures of the state estimators: estimates with ±2σ bands, ANEES/ANIS against χ² bands."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .._docs import doc as _doc
from .core import new_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..estimation.comparison import StartupReport
    from ..estimation.consistency import Consistency
    from ..estimation.life import LifeStudy
    from ..estimation.startup import StartupStudy
    from ..estimation.track import TrackResult

__all__ = [
    "startup_figure",
    "consistency_figure",
    "nees_figure",
    "life_tracking_figure",
    "estimation_figure",
]


def _band_axis(
    ax: Axes, t: np.ndarray, values: np.ndarray, test: Consistency, label: str, burn_in: float
) -> None:
    """Per-instant average against its band; instants outside the band marked."""
    lo, hi = test.interval
    mean = np.nanmean(values, axis=0)
    ax.axhspan(lo, hi, color="C2", alpha=0.15, label=f"95 % χ² band ({test.runs} runs)")
    ax.plot(t, mean, color="C1", lw=0.7, label=label)
    after = t >= burn_in
    out = after & ((mean < lo) | (mean > hi))
    ax.plot(t[out], mean[out], ".", color="C3", ms=2.5, label="outside the band")
    ax.axhline(test.dof, color="k", lw=0.6, ls=":")
    ax.axvline(burn_in, color="grey", ls="--", lw=0.8, label="burn-in")
    ax.set_title(
        f"{label}: {100 * test.fraction_inside:.1f} % of the instants in the band "
        f"(mean {test.mean:.2f}, consistent value {test.dof})",
        fontsize=9,
    )
    ax.set_ylim(0.0, 2.0 * hi)
    ax.legend(loc="upper right", fontsize=7)


@_doc
def consistency_figure(study: StartupStudy) -> Figure:
    """Per-instant ANEES and ANIS of a start-up study against their 95 % χ² bands.

    Bar-Shalom, Li & Kirubarajan's test: a consistent filter's per-instant averages lie
    in the band at about 95 % of the instants (:func:`fdlab.estimation.check_consistency`).

    Parameters
    ----------
    {study}

    Returns
    -------
    matplotlib.figure.Figure
        Two panels: ANEES (3 degrees of freedom), ANIS (2).
    """
    fig, (ax_e, ax_i) = new_figure(2, 1, sharex=True, figsize=(7.0, 5.5))
    _band_axis(ax_e, study.t, study.nees, study.nees_test(), "ANEES", study.burn_in)
    _band_axis(ax_i, study.t, study.nis, study.nis_test(), "ANIS", study.burn_in)
    ax_e.set_ylabel("NEES [–]")
    ax_i.set_ylabel("NIS [–]")
    ax_i.set_xlabel("time [s]")
    return fig


@_doc
def startup_figure(study: StartupStudy, run: int = 0, t_max: float | None = None) -> Figure:
    """α̂(t) ± 2σ of one run, the relative error of every run, and the ANEES band.

    Parameters
    ----------
    {study}
    run : int
        The run whose estimate is drawn.
    t_max : float, optional
        Right end of the time axis [s].

    Returns
    -------
    matplotlib.figure.Figure
        Three panels sharing the time axis [ms].
    """
    fig, (ax_a, ax_e, ax_n) = new_figure(3, 1, sharex=True, figsize=(7.0, 7.5))
    t_ms = study.t * 1e3
    a, s = study.alpha_hat[run], study.alpha_sigma[run]
    ax_a.fill_between(t_ms, a - 2 * s, a + 2 * s, color="C0", alpha=0.25, label="±2σ")
    ax_a.plot(t_ms, a, color="C0", label=f"α̂ ({study.kind.upper()}, run {run})")
    ax_a.plot(t_ms, study.alpha_true[run], "k--", lw=1, label="true α")
    ax_a.set_ylabel("α [N·s/m]")
    ax_a.set_ylim(0.8 * study.alpha_true.min(), 1.2 * study.alpha_true.max())
    ax_a.legend(loc="upper right")
    rel = 100 * (study.alpha_hat - study.alpha_true) / study.alpha_true
    ax_e.plot(t_ms, rel.T, color="C0", lw=0.4, alpha=0.4)
    ax_e.axhspan(-1, 1, color="C2", alpha=0.15, label="±1 %")
    ax_e.set_ylim(-5, 5)
    ax_e.set_ylabel("α̂ error [%]")
    ax_e.legend(loc="upper right")
    _band_axis(ax_n, t_ms, study.nees, study.nees_test(), "ANEES", study.burn_in * 1e3)
    ax_n.set_ylabel("NEES [–]")
    ax_n.set_xlabel("time [ms]")
    if t_max is not None:
        ax_n.set_xlim(0, t_max * 1e3)
    return fig


@_doc
def nees_figure(nees_runs: ArrayLike, t: ArrayLike, dof: int, title: str = "") -> Figure:
    """Per-instant average NEES (or NIS) over runs with its two-sided 95 % χ² band.

    Parameters
    ----------
    nees_runs : array_like, shape (runs, n) or (n,)
        NEES (NIS) of each run at each instant [–].
    {instants}
    dof : int
        Degrees of freedom.
    title : str
        Axes title.

    Returns
    -------
    matplotlib.figure.Figure
        One panel, logarithmic NEES axis.
    """
    from ..estimation.consistency import chi2_interval

    fig, ax = new_figure(1, 1)
    v = np.atleast_2d(np.asarray(nees_runs, dtype=float))
    lo, hi = chi2_interval(dof, v.shape[0])
    ax.plot(np.asarray(t), np.nanmean(v, axis=0), lw=0.8, label=f"ANEES ({v.shape[0]} runs)")
    ax.axhline(lo, color="k", ls="--", lw=0.8, label="95% χ² bounds")
    ax.axhline(hi, color="k", ls="--", lw=0.8)
    ax.set_yscale("log")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("NEES [–]")
    ax.legend()
    if title:
        ax.set_title(title)
    return fig


def life_tracking_figure(track: TrackResult) -> Figure:
    """D̄̂ against the true D̄ over a life, and the error with its ±2σ band.

    Parameters
    ----------
    track : TrackResult
        A whole-life run (:func:`fdlab.estimation.run_life`).

    Returns
    -------
    matplotlib.figure.Figure
        Two panels sharing the time axis [h].
    """
    fig, (ax_d, ax_e) = new_figure(2, 1, sharex=True, figsize=(7.0, 5.5))
    t_h = track.t / 3600.0
    d, s = track.dbar_hat, track.dbar_sigma
    ax_d.plot(t_h, track.dbar_true, "k", lw=1, label="true D̄")
    ax_d.plot(
        t_h,
        d,
        color="C0",
        lw=0.8,
        label=f"D̂̄ ({track.filter_kind.upper()}, {track.formulation} law)",
    )
    ax_d.set_ylabel("D̄ [–]")
    ax_d.legend(loc="upper left")
    err = d - track.dbar_true
    ax_e.fill_between(t_h, -2 * s, 2 * s, color="C0", alpha=0.25, step="post", label="±2σ")
    ax_e.plot(t_h, err, color="C0", lw=0.6, label="D̂̄ − D̄")
    ax_e.set_ylim(-0.02, 0.02)
    ax_e.set_ylabel("error [–]")
    ax_e.set_xlabel("time [h]")
    ax_e.set_title(f"time-weighted RMSE {track.dbar_rmse():.2e}", fontsize=9)
    ax_e.legend(loc="upper right")
    return fig


def estimation_figure(result: StartupReport | LifeStudy) -> Figure:
    """Draw the figure of ``fdlab estimate --plot``: start-up (first 0.3 s) or the first life.

    Parameters
    ----------
    result : StartupReport or LifeStudy
        What :func:`fdlab.estimation.estimate_startup` or
        :func:`fdlab.estimation.life_study` returned.

    Returns
    -------
    matplotlib.figure.Figure
        :func:`startup_figure` or :func:`life_tracking_figure`.
    """
    from ..estimation.life import LifeStudy

    if isinstance(result, LifeStudy):
        return life_tracking_figure(result.tracks[0])
    return startup_figure(result.study, t_max=0.3)

"""Figures of the state estimators: estimates with ±2σ bands and NEES against χ² bounds."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .core import new_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from ..estimation.startup import StartupStudy
    from ..estimation.track import TrackResult

__all__ = ["startup_figure", "nees_figure", "life_tracking_figure"]


def startup_figure(study: StartupStudy, run: int = 0, t_max: float | None = None) -> Figure:
    """α̂(t) ± 2σ of one run against the truth, and the relative error of every run."""
    from ..estimation.consistency import check_consistency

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
    after = study.t >= study.burn_in
    c = check_consistency(study.nees[:, after], 3)
    ax_n.plot(t_ms, study.nees.mean(axis=0), color="C1", lw=0.8, label=f"ANEES ({study.runs} runs)")
    for y in c.interval:
        ax_n.axhline(y, color="k", ls="--", lw=0.8)
    ax_n.axvline(study.burn_in * 1e3, color="grey", ls=":", lw=0.8, label="burn-in")
    ax_n.set_yscale("log")
    ax_n.set_ylabel("NEES [–]")
    ax_n.set_xlabel("time [ms]")
    ax_n.set_title(
        f"ANEES after burn-in {c.mean:.2f}, 95% χ² interval [{c.interval[0]:.2f}, "
        f"{c.interval[1]:.2f}]",
        fontsize=9,
    )
    ax_n.legend(loc="upper right")
    if t_max is not None:
        ax_n.set_xlim(0, t_max * 1e3)
    return fig


def nees_figure(nees_runs: np.ndarray, t: np.ndarray, dof: int, title: str = "") -> Figure:
    """ANEES over time with the two-sided 95% χ² bounds for the number of runs."""
    from ..estimation.consistency import chi2_interval

    fig, ax = new_figure(1, 1)
    v = np.atleast_2d(nees_runs)
    lo, hi = chi2_interval(dof, v.shape[0])
    ax.plot(t, np.nanmean(v, axis=0), lw=0.8, label=f"ANEES ({v.shape[0]} runs)")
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
    """D̄̂ ± 2σ against the true D̄ over a life, and the error with its ±2σ band."""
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

"""Figures of the prognosis: RUL versus time with the true RUL and the α cone."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .core import new_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from ..reliability.study import RULStudy

__all__ = ["rul_figure", "wear_law_figure"]


def rul_figure(
    study: RULStudy, alpha: float = 0.2, lambdas: tuple[float, ...] = (0.25, 0.5, 0.75)
) -> Figure:
    """Predicted RUL (median, 90 % interval) vs time, true RUL, ±α cone, λ instants.

    Parameters
    ----------
    study : RULStudy
        The predictions along a life (:func:`fdlab.reliability.run_rul`).
    alpha : float
        Half-width of the α-λ cone relative to the true RUL [–].
    lambdas : tuple of float
        Fractions of the prediction window marked [–].

    Returns
    -------
    matplotlib.figure.Figure
        The RUL plot.
    """
    fig, ax = new_figure(1, 1, figsize=(7.0, 4.0))
    t_h = study.t / 3600.0
    eol_h = study.eol / 3600.0
    lo = np.array([p.lo for p in study.predictions]) / 3600.0
    hi = np.array([p.hi for p in study.predictions]) / 3600.0
    tt = np.linspace(0.0, eol_h, 200)
    ax.fill_between(
        tt,
        (1 - alpha) * (eol_h - tt),
        (1 + alpha) * (eol_h - tt),
        color="C2",
        alpha=0.15,
        label=f"±{alpha:.0%} cone (α-λ)",
    )
    ax.plot(tt, eol_h - tt, "k--", lw=1, label="true RUL")
    ax.fill_between(t_h, lo, hi, color="C0", alpha=0.3, step="mid", label="90 % interval")
    ax.plot(t_h, study.rul / 3600.0, "o-", color="C0", ms=3, lw=1, label="predicted RUL (median)")
    t_p = t_h[0]
    for lam in lambdas:
        ax.axvline(t_p + lam * (eol_h - t_p), color="grey", ls=":", lw=0.8)
    ax.set_xlabel("time [h]")
    ax.set_ylabel("RUL [h]")
    ax.set_xlim(0, eol_h * 1.02)
    ax.set_ylim(0, max(1.3 * eol_h, float(np.nanmax(np.where(np.isfinite(hi), hi, 0)))))
    ax.set_title(f"{study.scenario}: end of life {eol_h:.1f} h", fontsize=9)
    ax.legend(loc="upper right", fontsize=8)
    return fig


def wear_law_figure(study: RULStudy) -> Figure:
    """Draw the learned wear law (b̂, m̂ ± 2σ) after each start-up against the unit's true values.

    Parameters
    ----------
    study : RULStudy
        The predictions along a life; its ``wear_law`` is the estimator's history
        (empty when the law was known: the figure says so).

    Returns
    -------
    matplotlib.figure.Figure
        Two panels: b, m.
    """
    fig, (ax_b, ax_m) = new_figure(2, 1, sharex=True, figsize=(7.0, 4.5))
    if not study.wear_law:
        ax_b.text(
            0.5, 0.5, "wear law known: nothing learned", ha="center", transform=ax_b.transAxes
        )
        return fig
    w = np.array(study.wear_law)
    t_h = study.t / 3600.0
    law = study.unit.wear  # b = α(0), m = −dα/dD at D = 0: those of a linear law
    for ax, col, name, true in (
        (ax_b, 0, "b [N·s/m]", law.alpha0),
        (ax_m, 1, "m [–]", -float(law.dalpha_dD(0.0))),
    ):
        ax.fill_between(
            t_h,
            w[:, col] - 2 * w[:, col + 2],
            w[:, col] + 2 * w[:, col + 2],
            color="C0",
            alpha=0.25,
            label="±2σ",
        )
        ax.plot(t_h, w[:, col], color="C0", label="estimate")
        ax.axhline(true, color="k", ls="--", lw=1, label="unit's true value")
        ax.set_ylabel(name)
        ax.legend(loc="upper right", fontsize=8)
    ax_m.set_xlabel("time [h]")
    return fig

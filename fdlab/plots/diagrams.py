"""Concept figures of the course's estimation, prognosis and control notebooks (04-07).

* :func:`loop_diagram`: the reliability-adaptive speed loop as a block diagram (reference,
  PI, saturation ``[0, I_max(D̄)]``, drive, encoders, estimator, derating policy).
* :func:`kalman_cycle_diagram`: the Kalman filter's predict/update cycle with its equations.
* :func:`sigma_points_figure`: a prior pushed through one prediction by a Monte Carlo cloud,
  the unscented transform's sigma points and the EKF's linearisation.
* :func:`consistency_band_figure`: per-instant ANEES and ANIS against their two-sided bands.
* :func:`filter_tuning_figure`: the explorer of notebook 05 (Q and R against α̂ and NEES).
* :func:`prognostic_metrics_figure`: the α-λ cone (half-width ε), the prognostic horizon
  and the relative accuracy of a sequence of RUL predictions.
* :func:`derating_figure`: the explorer of notebook 07 (a derating policy's life and
  distance against the open loop).

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a friction
drive system", ESREL 2016.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from .._docs import doc as _doc
from .core import new_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..experiments import SigmaPointCloud, StartupRuns
    from ..loop.life import LifeResult
    from ..loop.pi import PIController

__all__ = [
    "loop_diagram",
    "kalman_cycle_diagram",
    "sigma_points_figure",
    "consistency_band_figure",
    "filter_tuning_figure",
    "prognostic_metrics_figure",
    "derating_figure",
]


def _box(
    ax: Axes, xy: tuple[float, float], text: str, *, w: float = 1.6, h: float = 0.8, **kw: Any
) -> None:
    from matplotlib.patches import FancyBboxPatch

    x, y = xy
    ax.add_patch(
        FancyBboxPatch(
            (x - w / 2, y - h / 2),
            w,
            h,
            boxstyle="round,pad=0.05",
            fc=kw.pop("fc", "#eef3fb"),
            ec=kw.pop("ec", "#34558b"),
            lw=1.2,
        )
    )
    ax.text(x, y, text, ha="center", va="center", fontsize=kw.pop("fontsize", 9), **kw)


def _arrow(
    ax: Axes, start: tuple[float, float], end: tuple[float, float], label: str = "", **kw: Any
) -> None:
    ax.annotate(
        "",
        xy=end,
        xytext=start,
        arrowprops={"arrowstyle": "-|>", "lw": 1.1, "color": "k", **kw.pop("arrowprops", {})},
    )
    if label:
        mx, my = (start[0] + end[0]) / 2, (start[1] + end[1]) / 2
        ax.text(mx, my + 0.12, label, ha="center", va="bottom", fontsize=8, **kw)


def loop_diagram() -> Figure:
    """Draw the reliability-adaptive speed loop of notebook 07 as a block diagram.

    Returns
    -------
    Figure
        Reference → Σ → PI → saturation ``[0, I_max(D̄̂)]`` → drive → encoders; the encoders
        feed the speed back to Σ and the estimator, whose D̄̂ drives the derating policy,
        which sets the reference and the current limit.
    """
    fig, ax = new_figure(figsize=(10.0, 3.8))
    ax.set_xlim(-0.2, 14.2)
    ax.set_ylim(-2.6, 1.5)
    ax.set_axis_off()
    top, bottom = 0.6, -1.8
    ref, summ, pi, sat, drive, enc = 0.8, 2.4, 4.0, 6.3, 9.2, 12.3
    _box(ax, (ref, top), "reference\n$v_{ref}(\\hat{\\bar D})$", w=1.5)
    ax.add_patch(_circle((summ, top)))
    ax.text(summ, top, "Σ", ha="center", va="center", fontsize=10)
    _box(ax, (pi, top), "PI\n$k_p, k_i$\n(anti-windup)", w=1.6, h=0.95)
    _box(ax, (sat, top), "saturation\n$[0,\\ I_{max}(\\hat{\\bar D})]$", w=2.0)
    _box(ax, (drive, top), "drive\nmotor · contact α · wheel\n(eqs. 4, 5, 14)", w=2.6, h=0.95)
    _box(ax, (enc, top), "encoders\n$\\omega_1, \\omega_2$ + noise", w=1.9)
    _box(ax, (drive, bottom), "estimator (UKF)\n$\\hat\\alpha \\to \\hat{\\bar D}$", w=2.2, h=0.95)
    _box(
        ax, (pi, bottom), "derating policy\nsoft stages, $k_{speed}$, $k_{current}$", w=2.8, h=0.95
    )
    _arrow(ax, (ref + 0.75, top), (summ - 0.2, top))
    _arrow(ax, (summ + 0.2, top), (pi - 0.85, top), "e")
    _arrow(ax, (pi + 0.85, top), (sat - 1.05, top), "u")
    _arrow(ax, (sat + 1.05, top), (drive - 1.35, top), "I")
    _arrow(ax, (drive + 1.35, top), (enc - 1.0, top), "ω")
    # feedback of the measured wheel speed to the summing point
    ax.plot([enc + 0.95, 13.9, 13.9, summ], [top, top, 1.3, 1.3], color="k", lw=1.1)
    _arrow(ax, (summ, 1.3), (summ, top + 0.2), "")
    ax.text(
        8.0,
        1.33,
        "measured $v_2 = r_2\\omega_2$ (fed back with a minus sign)",
        ha="center",
        va="bottom",
        fontsize=8,
    )
    # encoders and current to the estimator
    ax.plot([enc, enc], [top - 0.42, bottom], color="k", lw=1.1)
    _arrow(ax, (enc, bottom), (drive + 1.15, bottom), "z")
    ax.plot([sat + 1.2, sat + 1.2, drive - 0.6], [top, -0.7, -0.7], color="0.4", lw=1.0, ls="--")
    _arrow(
        ax,
        (drive - 0.6, -0.7),
        (drive - 0.6, bottom + 0.5),
        "",
        arrowprops={"color": "0.4", "ls": "--"},
    )
    ax.text(drive - 0.5, -0.75, "current I", ha="left", va="top", fontsize=8, color="0.3")
    _arrow(ax, (drive - 1.15, bottom), (pi + 1.45, bottom), "$\\hat{\\bar D}$")
    # the policy sets the reference and the limit
    ax.plot([pi - 1.45, ref], [bottom, bottom], color="k", lw=1.1)
    _arrow(ax, (ref, bottom), (ref, top - 0.42), "")
    ax.text(ref + 0.1, -0.6, "$v_{ref}$", ha="left", va="center", fontsize=8)
    ax.plot([pi + 0.6, pi + 0.6, sat], [bottom + 0.5, -0.95, -0.95], color="k", lw=1.1)
    _arrow(ax, (sat, -0.95), (sat, top - 0.42), "")
    ax.text(sat + 0.1, -0.6, "$I_{max}$", ha="left", va="center", fontsize=8)
    ax.set_title("The reliability-adaptive speed loop", fontsize=10)
    return fig


def _circle(center: tuple[float, float]) -> Any:
    from matplotlib.patches import Circle

    return Circle(center, 0.2, fc="white", ec="k", lw=1.1)


def kalman_cycle_diagram() -> Figure:
    """Draw the predict/update cycle of a Kalman filter, with its equations.

    Returns
    -------
    Figure
        Two boxes joined in a loop: *predict* (the model moves the belief, the covariance
        grows by Q) and *update* (an encoder reading shrinks it through the gain K).
    """
    fig, ax = new_figure(figsize=(8.0, 3.2))
    ax.set_xlim(0, 10)
    ax.set_ylim(-0.2, 4.2)
    ax.set_axis_off()
    _box(
        ax,
        (2.6, 2.0),
        "PREDICT (the model)\n$x^- = F(x, I)$\n$P^- = F_x P F_x^{T} + Q$\nuncertainty grows",
        w=3.6,
        h=2.0,
        fontsize=9,
    )
    _box(
        ax,
        (7.4, 2.0),
        "UPDATE (the encoders)\n"
        "$y = z - H x^-$,  $S = H P^- H^{T} + R$\n"
        "$K = P^- H^{T} S^{-1}$\n"
        "$x = x^- + K y$,  $P = (I - K H) P^-$\n"
        "uncertainty shrinks",
        w=4.2,
        h=2.0,
        fontsize=9,
        fc="#f3fbee",
        ec="#3d7a34",
    )
    _arrow(
        ax, (4.45, 2.6), (5.25, 2.6), "$x^-, P^-$", arrowprops={"connectionstyle": "arc3,rad=-0.3"}
    )
    _arrow(ax, (5.25, 1.4), (4.45, 1.4), "$x, P$", arrowprops={"connectionstyle": "arc3,rad=-0.3"})
    _arrow(ax, (2.6, 3.95), (2.6, 3.05), "")
    ax.text(2.7, 3.9, "current $I_k$, step $dt$", ha="left", va="top", fontsize=8)
    _arrow(ax, (7.4, 3.95), (7.4, 3.05), "")
    ax.text(
        7.5, 3.9, "reading $z_k = (\\omega_1, \\omega_2)$ + noise", ha="left", va="top", fontsize=8
    )
    ax.text(5.0, 0.1, "then k → k + 1", ha="center", va="bottom", fontsize=8, color="0.3")
    ax.set_title("The Kalman filter's cycle, once per encoder sample", fontsize=10)
    return fig


def _ellipse(ax: Axes, mean: ArrayLike, cov: ArrayLike, idx: tuple[int, int], **kw: Any) -> None:
    """Draw the 2σ ellipse of the (idx) marginal of a Gaussian."""
    m = np.asarray(mean, dtype=float)[list(idx)]
    c = np.asarray(cov, dtype=float)[np.ix_(idx, idx)]
    vals, vecs = np.linalg.eigh(c)
    t = np.linspace(0.0, 2 * np.pi, 100)
    pts = m[:, None] + 2.0 * vecs @ (
        np.sqrt(np.maximum(vals, 0.0))[:, None] * np.vstack([np.cos(t), np.sin(t)])
    )
    ax.plot(pts[0], pts[1], **kw)


def sigma_points_figure(cloud: SigmaPointCloud) -> Figure:
    """Draw the sigma points and a Monte Carlo cloud before and after one prediction (ω2, α).

    Parameters
    ----------
    cloud : fdlab.experiments.SigmaPointCloud
        From :func:`fdlab.experiments.sigma_point_cloud`.

    Returns
    -------
    Figure
        Left: the prior, its 7 sigma points and its 2σ ellipse. Right: their images under the
        transition, with the 2σ ellipses of the Monte Carlo cloud, the unscented transform
        and the EKF's linearisation.
    """
    fig, (ax0, ax1) = new_figure(1, 2, figsize=(9.0, 3.8))
    idx = (1, 2)
    for ax, pts, sig, title in (
        (ax0, cloud.samples_before, cloud.sigma_before, "prior"),
        (ax1, cloud.samples_after, cloud.sigma_after, f"after one prediction of {cloud.dt:g} s"),
    ):
        ax.scatter(pts[:, 1], pts[:, 2], s=3, color="0.6", alpha=0.4, label="Monte Carlo cloud")
        ax.scatter(
            sig[:, 1], sig[:, 2], s=45, color="C3", marker="x", zorder=3, label="sigma points"
        )
        ax.set_xlabel("ω2 [rad/s]")
        ax.set_title(title, fontsize=10)
    ax0.set_ylabel("α [N·s/m]")
    _ellipse(ax0, cloud.prior_mean, cloud.prior_cov, idx, color="k", lw=1.2, label="prior 2σ")
    _ellipse(ax1, cloud.mc_mean, cloud.mc_cov, idx, color="k", lw=1.2, label="Monte Carlo 2σ")
    _ellipse(
        ax1, cloud.ut_mean, cloud.ut_cov, idx, color="C3", lw=1.2, ls="--", label="unscented 2σ"
    )
    _ellipse(ax1, cloud.ekf_mean, cloud.ekf_cov, idx, color="C0", lw=1.2, ls=":", label="EKF 2σ")
    ax0.legend(loc="upper right", fontsize=8)
    ax1.legend(loc="upper right", fontsize=8)
    return fig


@_doc
def consistency_band_figure(
    t: ArrayLike,
    nees: ArrayLike,
    nis: ArrayLike,
    *,
    burn_in: float,
    probability: float = 0.95,
    title: str | None = None,
) -> Figure:
    """Per-instant ANEES and ANIS over Monte Carlo runs against their two-sided bands.

    Parameters
    ----------
    {instants}
    nees, nis : array_like, shape (runs, n)
        NEES of the 3-state estimate and NIS of the 2 encoder innovations, per run [–].
    burn_in : float
        Instants before it are shaded and not judged [s].
    {probability}
    title : str, optional

    Returns
    -------
    Figure
        Two panels; each legend gives the fraction of the judged instants inside the band.
    """
    from ..estimation.consistency import check_consistency

    tt = np.asarray(t, dtype=float)
    after = tt >= burn_in
    fig, axes = new_figure(2, 1, sharex=True, figsize=(7.0, 4.6))
    for ax, values, dof, name in ((axes[0], nees, 3, "ANEES"), (axes[1], nis, 2, "ANIS")):
        v = np.atleast_2d(np.asarray(values, dtype=float))
        c = check_consistency(v[:, after], dof, probability)
        lo, hi = c.interval
        ax.plot(tt, np.nanmean(v, axis=0), lw=0.7, color="C0", label=f"{name} over {c.runs} runs")
        ax.axhspan(
            lo,
            hi,
            color="C2",
            alpha=0.2,
            label=f"{100 * probability:g} % band: {100 * c.fraction_inside:.0f} % inside",
        )
        ax.axhline(dof, color="k", lw=0.8, ls="--", label=f"dimension {dof}")
        ax.axvspan(tt[0], burn_in, color="0.85", alpha=0.6)
        ax.set_yscale("log")
        ax.set_ylabel(name)
        ax.legend(loc="upper right", fontsize=8)
    axes[1].set_xlabel("time [s]")
    if title:
        axes[0].set_title(title, fontsize=10)
    return fig


def filter_tuning_figure(
    data: StartupRuns, *, log10_q: float = 0.0, r_scale: float = 1.0
) -> Figure:
    """Explorer of notebook 05: one EKF tuning on given start-ups, its α̂ and its ANEES.

    Parameters
    ----------
    data : fdlab.experiments.StartupRuns
        Truth and encoder readings (drawn once, :func:`fdlab.experiments.startup_runs`).
    log10_q : float
        The process noise Q of the speeds is the default times ``10**log10_q`` [–].
    r_scale : float
        The filter assumes ``R = r_scale² ·`` the encoders' true covariance (> 0) [–].

    Returns
    -------
    Figure
        α̂ ± 2σ of the first run against the truth, then the per-instant ANEES against its
        band, with the fraction of instants inside in the legend.
    """
    from ..estimation.filters import FilterConfig
    from ..experiments import filter_runs

    if not r_scale > 0.0:
        raise ValueError(f"r_scale must be > 0, got {r_scale!r}")
    base = FilterConfig("ekf", "unknown")
    scale = 10.0**log10_q
    config = FilterConfig(
        "ekf", "unknown", q_motor=base.q_motor * scale, q_wheel=base.q_wheel * scale
    )
    sensors = data.scenario.sensors
    R = np.diag([(r_scale * sensors.sigma_motor) ** 2, (r_scale * sensors.sigma_wheel) ** 2])
    runs = filter_runs(data, config, R=R)
    fig, (ax_a, ax_n) = new_figure(2, 1, sharex=True, figsize=(7.0, 4.8))
    a, s = runs.alpha_hat[0], runs.alpha_sigma[0]
    ax_a.fill_between(runs.t, a - 2 * s, a + 2 * s, color="C0", alpha=0.25, label="±2σ")
    ax_a.plot(runs.t, a, color="C0", label="α̂ (run 0)")
    ax_a.plot(runs.t, runs.alpha_true[0], "k--", lw=1, label="true α")
    ax_a.set_ylim(0.8 * runs.alpha_true.min(), 1.2 * runs.alpha_true.max())
    ax_a.set_ylabel("α [N·s/m]")
    ax_a.legend(loc="upper right", fontsize=8)
    ax_a.set_title(f"EKF: Q × 10^{log10_q:g}, R × {r_scale:g}²", fontsize=10)
    lo, hi = runs.band("nees")
    ax_n.plot(runs.t, runs.average("nees"), lw=0.7, color="C0", label="ANEES")
    inside = runs.fraction_inside("nees")
    ax_n.axhspan(lo, hi, color="C2", alpha=0.2, label=f"95 % band: {100 * inside:.0f} % inside")
    ax_n.axhline(3, color="k", lw=0.8, ls="--")
    ax_n.axvspan(runs.t[0], runs.burn_in, color="0.85", alpha=0.6)
    ax_n.set_yscale("log")
    ax_n.set_ylabel("ANEES")
    ax_n.set_xlabel("time [s]")
    ax_n.legend(loc="upper right", fontsize=8)
    return fig


@_doc
def prognostic_metrics_figure(
    t: ArrayLike,
    rul: ArrayLike,
    eol: float,
    *,
    epsilon: float = 0.2,
    thetas: tuple[float, ...] = (0.25, 0.5, 0.75),
    horizon_epsilon: float = 0.05,
) -> Figure:
    """RUL predictions against the truth: the α-λ cone, the horizon band, relative accuracy.

    Parameters
    ----------
    t, rul : array_like, shape (n,)
        Prediction times and predicted RULs [s].
    {eol}
    epsilon : float
        Half-width ε of the α-λ accuracy cone, as a fraction of the true RUL [–].
    thetas : tuple of float
        Fractions θ of the window ``[t_P, EOL]`` at which the α-λ metric is judged.
    horizon_epsilon : float
        Half-width of the prognostic horizon's band, as a fraction of EOL [–].

    Returns
    -------
    Figure
        Top: predictions, the true RUL, the cone ``(1 ± ε)·RUL*``, the band
        ``RUL* ± ε_PH·EOL`` and the horizon. Bottom: the relative accuracy.
    """
    from ..reliability.metrics import prognostic_horizon, relative_accuracy

    tt = np.asarray(t, dtype=float)
    r = np.asarray(rul, dtype=float)
    hour = 3600.0
    grid = np.linspace(tt[0], eol, 200)
    true = eol - grid
    fig, (ax, ax_ra) = new_figure(2, 1, sharex=True, figsize=(7.0, 5.2))
    ax.fill_between(
        grid / hour,
        (1 - epsilon) * true / hour,
        (1 + epsilon) * true / hour,
        color="C2",
        alpha=0.2,
        label=f"α-λ cone: (1 ± ε)·RUL*, ε = {epsilon:g}",
    )
    ax.plot(
        grid / hour,
        (true + horizon_epsilon * eol) / hour,
        color="C1",
        lw=0.8,
        ls="--",
        label=f"horizon band: RUL* ± {horizon_epsilon:g}·EOL",
    )
    ax.plot(grid / hour, (true - horizon_epsilon * eol) / hour, color="C1", lw=0.8, ls="--")
    ax.plot(grid / hour, true / hour, "k", lw=1.0, label="true RUL*")
    ax.plot(tt / hour, r / hour, "o", color="C0", ms=4, label="predictions")
    t_p = tt[0]
    for theta in thetas:
        t_theta = t_p + theta * (eol - t_p)
        ax.axvline(t_theta / hour, color="0.5", lw=0.7, ls=":")
        ax.text(
            t_theta / hour,
            0.02,
            f"θ = {theta:g}",
            fontsize=8,
            ha="center",
            transform=ax.get_xaxis_transform(),
        )
    ph = prognostic_horizon(tt, r, eol, alpha=horizon_epsilon)
    if ph > 0:
        ax.axvline(
            (eol - ph) / hour, color="C1", lw=1.2, label=f"horizon starts: PH = {ph / hour:.0f} h"
        )
    ax.set_ylabel("RUL [h]")
    ax.legend(loc="upper right", fontsize=8)
    ax_ra.plot(tt / hour, relative_accuracy(tt, r, eol), "o-", color="C0", ms=3)
    ax_ra.axhline(1 - epsilon, color="C2", lw=0.8, ls="--", label=f"1 − ε = {1 - epsilon:g}")
    ax_ra.set_ylabel("relative accuracy RA")
    ax_ra.set_xlabel("time [h]")
    ax_ra.legend(loc="lower right", fontsize=8)
    return fig


def derating_figure(
    *,
    k_speed: float,
    k_current: float,
    ctrl: PIController,
    open_loop: LifeResult,
) -> Figure:
    """Explorer of notebook 07: one derating policy's life and distance against the open loop.

    Parameters
    ----------
    k_speed, k_current : float
        The soft-stage loop's speed and current derating, each in [0, 1) [–].
    ctrl : fdlab.loop.PIController
    open_loop : fdlab.loop.LifeResult
        The open loop under the paper's duty cycle.

    Returns
    -------
    Figure
        Bars of the life ratio and the distance-per-cycle ratio (closed over open loop).
    """
    from ..experiments import derating_point

    point = derating_point(k_speed, k_current, ctrl=ctrl, open_loop=open_loop)
    fig, (ax_l, ax_d) = new_figure(1, 2, figsize=(7.0, 3.0))
    ax_l.bar(["open loop", "this policy"], [1.0, point.life_ratio], color=["0.6", "C0"])
    ax_l.set_ylabel("life / open loop's")
    ax_l.set_title(f"life {point.life_h:.0f} h ({point.life_ratio:.2f}×)", fontsize=10)
    ax_d.bar(["open loop", "this policy"], [100.0, 100 * point.distance_ratio], color=["0.6", "C1"])
    ax_d.set_ylim(80, 102)
    ax_d.set_ylabel("distance per cycle [% of open loop]")
    ax_d.set_title(f"k_speed = {k_speed:g}, k_current = {k_current:g}", fontsize=10)
    return fig

"""Figures of the linear analysis (notebook 04): poles, Bode, linear vs nonlinear, observability.

Each function takes results of :mod:`fdlab.linear` / :mod:`fdlab.linear.observability` and returns
a matplotlib ``Figure`` (object API, no pyplot state). Bode plots are drawn by
python-control's own :func:`control.bode_plot` into our axes.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..params import alpha_from_dbar, dbar_from_alpha
from .core import new_figure

if TYPE_CHECKING:  # pragma: no cover
    import control as ct
    from matplotlib.figure import Figure

    from ..linear.observability import ObservabilityMatrix
    from ..linear.response import StepComparison
    from ..linear.system import PoleMigration

__all__ = [
    "pole_migration_figure",
    "bode_figure",
    "step_comparison_figure",
    "observability_figure",
]

_UNITS = {
    "omega_wheel": "rad/s per A",
    "v2": "m/s per A",
    "slip_speed": "m/s per A",
    "omega_motor": "rad/s per A",
}
_TITLES = {"omega_wheel": "I → ω2", "v2": "I → v2", "slip_speed": "I → Δv", "omega_motor": "I → ω1"}


def _alpha_axis(ax, alpha0: float) -> None:
    sec = ax.secondary_xaxis(
        "top",
        functions=(lambda d: alpha_from_dbar(d, alpha0), lambda a: dbar_from_alpha(a, alpha0)),
    )
    sec.set_xlabel("α [N·s/m]")


def pole_migration_figure(pm: PoleMigration, alpha0: float = 10.0) -> Figure:
    """Draw the three real poles along the wear path: two mechanical, one wear (unstable).

    Left: |λ| of the mechanical modes (log scale, both negative). Right: the wear pole
    λ > 0 and its doubling time ``ln 2/λ`` [h].

    Parameters
    ----------
    pm : PoleMigration
        From :func:`fdlab.linear.pole_migration`.
    alpha0 : float
        α(0) for the secondary α axis [N·s/m].

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax_m, ax_w) = new_figure(1, 2, figsize=(9.0, 3.4))
    ax_m.semilogy(pm.dbar, -pm.mechanical[:, 0], label="roller mode (fast)")
    ax_m.semilogy(pm.dbar, -pm.mechanical[:, 1], label="wheel mode (slow)")
    ax_m.set_xlabel("D̄ [–]")
    ax_m.set_ylabel("−λ [1/s] (poles are negative)")
    ax_m.legend(loc="center left")
    _alpha_axis(ax_m, alpha0)
    ax_w.semilogy(pm.dbar, pm.wear, color="C3", label="wear pole λ > 0")
    ax_w.set_xlabel("D̄ [–]")
    ax_w.set_ylabel("λ_wear [1/s]")
    twin = ax_w.twinx()
    twin.semilogy(pm.dbar, pm.wear_doubling_time_h, color="C3", ls=":", label="doubling time")
    twin.set_ylabel("ln 2 / λ [h] (dotted)")
    ax_w.legend(loc="upper left")
    _alpha_axis(ax_w, alpha0)
    fig.suptitle(f"Poles of the linearized drive at I = {pm.current:g} A as α falls")
    return fig


def bode_figure(
    responses: Mapping[str, Sequence[ct.FrequencyResponseData]], labels: Sequence[str]
) -> Figure:
    """Draw Bode plots (python-control's ``bode_plot``) of channels along the wear path.

    Parameters
    ----------
    responses : mapping output name → list of FrequencyResponseData
        From :func:`fdlab.linear.frequency_responses`, one list per channel, one item per D̄.
    labels : sequence of str
        Legend entries, one per D̄.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import control as ct

    n = len(responses)
    fig, axes = new_figure(2, n, figsize=(3.6 * n, 5.0), sharex="col", squeeze=False)
    for j, (name, frs) in enumerate(responses.items()):
        ct.bode_plot(
            list(frs),
            ax=axes[:, [j]],
            label=list(labels),
            wrap_phase=True,
            title=_TITLES.get(name, name),
        )
        axes[0, j].set_title(_TITLES.get(name, name))
        axes[0, j].set_ylabel(f"|G| [{_UNITS.get(name, '')}]")
        leg = axes[0, j].get_legend()
        if leg is not None:
            leg.remove()
    axes[0, 0].legend(loc="lower left", fontsize="small")
    fig.suptitle("Bode along the wear path (mechanical plant, D frozen)")
    return fig


def step_comparison_figure(c: StepComparison) -> Figure:
    """Draw linear vs nonlinear responses to small current steps, and the error's growth.

    Parameters
    ----------
    c : StepComparison
        From :func:`fdlab.linear.compare_small_steps`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax_v, ax_d, ax_e) = new_figure(1, 3, figsize=(11.0, 3.4))
    iv, idb = c.outputs.index("v2"), c.outputs.index("dbar")
    k = len(c.steps) - 1
    ax_v.plot(c.t, c.nonlinear[k, iv] * 1e3, label="nonlinear")
    ax_v.plot(c.t, c.linear[k, iv] * 1e3, "--", label="linear")
    ax_v.set_xlabel("t [s]")
    ax_v.set_ylabel("δv2 [mm/s]")
    ax_v.set_title(f"δI = {c.steps[k]:g} A: speed")
    ax_v.legend()
    ax_d.plot(c.t, c.nonlinear[k, idb], label="nonlinear")
    ax_d.plot(c.t, c.linear[k, idb], "--", label="linear")
    ax_d.set_xlabel("t [s]")
    ax_d.set_ylabel("δD̄ [–]")
    ax_d.set_title("wear")
    ax_d.legend()
    err = c.max_error
    for name, style in (("dbar", "o-"), ("v2", "s-"), ("slip_speed", "^-")):
        j = c.outputs.index(name)
        ax_e.loglog(c.steps, err[:, j], style, label=f"{name} (slope {c.error_exponent(name):.2f})")
    ref = err[0, idb] * (c.steps / c.steps[0]) ** 2
    ax_e.loglog(c.steps, ref, "k:", label="∝ δI²")
    ax_e.set_xlabel("δI [A]")
    ax_e.set_ylabel("max |nonlinear − linear|")
    ax_e.legend(fontsize="small")
    fig.suptitle(f"Linear vs nonlinear at I = {c.current:g} A, D̄ = {c.dbar:g}")
    return fig


def observability_figure(
    dbars: Sequence[float],
    steady: Sequence[ObservabilityMatrix],
    startup: Sequence[ObservabilityMatrix],
    crb_steady: Sequence[float],
    crb_startup: Sequence[float],
    window: float = 2.0,
) -> Figure:
    """Draw the scaled observability matrix's condition number and the Cramér–Rao σ(D̄).

    Parameters
    ----------
    dbars : sequence of float
        D̄ of the points [–].
    steady, startup : sequence of ObservabilityMatrix
        :func:`fdlab.linear.observability_vs_dbar` at steady state and in a start-up.
    crb_steady, crb_startup : sequence of float
        :func:`fdlab.linear.crb_vs_dbar` for the two modes [–].
    window : float
        The bounds' window, for the legend [s].

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax_c, ax_b) = new_figure(1, 2, figsize=(9.0, 3.4))
    db = np.asarray(dbars, dtype=float)
    ax_c.semilogy(db, [r.condition for r in steady], "o-", label="steady state")
    ax_c.semilogy(db, [r.condition for r in startup], "s-", label="start-up (t = 50 ms)")
    ax_c.set_xlabel("D̄ [–]")
    ax_c.set_ylabel("cond(O), scaled")
    ax_c.set_title("observability matrix (rank 3 throughout)", fontsize="medium")
    ax_c.legend()
    ax_b.semilogy(db, crb_steady, "o-", label=f"{window:g} s at steady state")
    ax_b.semilogy(db, crb_startup, "s-", label=f"{window:g} s start-up from rest")
    ax_b.set_xlabel("D̄ [–]")
    ax_b.set_ylabel("Cramér–Rao σ(D̄) [–]")
    ax_b.set_title("Cramér–Rao bound (1 kHz, σ = 0.5 / 0.05 rad/s)", fontsize="medium")
    ax_b.legend()
    return fig

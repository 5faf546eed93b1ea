"""Figures 5–11 of the paper, rebuilt from fdlab results (see :mod:`fdlab.paper`)."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import TYPE_CHECKING, Any

from .core import life_figure, new_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from ..simulation import SimulationResult

__all__ = [
    "fig05_powers",
    "fig06_contact_loss",
    "fig07_deterioration",
    "fig09_efficiency",
    "fig11_alpha",
    "deterministic_figures",
]

HOUR = 3600.0


def fig05_powers(result: SimulationResult) -> Figure:
    """Fig. 5: Pmotor, PL, PL*, PB1, PB2 over a start-up at fixed α.

    Parameters
    ----------
    result : SimulationResult
        A start-up at fixed α (:func:`fdlab.paper.sharp_stage`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    s = result.signals()
    fig, ax = new_figure(figsize=(7.0, 3.6))
    for key, label in [
        ("power_motor", "Pmotor = Km·I·ω1"),
        ("power_load", "PL = TL·ω1"),
        ("power_load_wheel", "PL* = TL*·ω2"),
        ("power_damping_motor", "PB1 = B1·ω1²"),
        ("power_damping_wheel", "PB2 = B2·ω2²"),
    ]:
        ax.plot(s["t"], s[key], label=label)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("power [W]")
    ax.set_title(f"Fig. 5 — powers of a 20 A start-up, α = {result.params.alpha0:g} N·s/m")
    ax.legend()
    return fig


def fig06_contact_loss(sharp: Mapping[float, SimulationResult], alpha_star: float) -> Figure:
    """Fig. 6: contact loss Pc(t) for several fixed α.

    Parameters
    ----------
    sharp : mapping of float to SimulationResult
        Start-ups at fixed α, by α [N·s/m] (:func:`fdlab.paper.sharp_stage`).
    alpha_star : float
        α at the largest peak [N·s/m], for the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(7.0, 3.6))
    for alpha, res in sharp.items():
        ax.plot(res.t, res.signals()["power_contact"], label=f"α = {alpha:g}")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("Pc = α·Δv² [W]")
    ax.set_title(f"Fig. 6 — contact loss; largest peak at α ≈ {alpha_star:.3f} N·s/m")
    ax.legend()
    return fig


def fig07_deterioration(sharp: Mapping[float, SimulationResult]) -> Figure:
    """Fig. 7: D(t) over a start-up for several fixed α (c = 1).

    Parameters
    ----------
    sharp : mapping of float to SimulationResult
        Start-ups at fixed α, by α [N·s/m] (:func:`fdlab.paper.sharp_stage`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(7.0, 3.6))
    for alpha, res in sharp.items():
        ax.plot(res.t, res.deterioration, label=f"α = {alpha:g}")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("D = c·Ec [–]")
    ax.set_title("Fig. 7 — deterioration of a start-up: larger slip, larger D")
    ax.legend()
    return fig


def fig09_efficiency(sharp: SimulationResult, near_failure: SimulationResult) -> Figure:
    """Fig. 9: η = v2/v1 at the sharp stage and around failure (290–310 h).

    Parameters
    ----------
    sharp : SimulationResult
        A start-up.
    near_failure : SimulationResult
        A step life run past failure, to 310 h.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax0, ax1) = new_figure(1, 2, figsize=(9.0, 3.4))
    s = sharp.signals()
    ax0.plot(s["t"], s["efficiency"])
    ax0.set_xlabel("time [s]")
    ax0.set_ylabel("η = v2/v1 [–]")
    ax0.set_title("sharp stage (start-up)")
    ax0.set_ylim(0.0, 1.05)
    n = near_failure.signals()
    w = (near_failure.t >= 290 * HOUR) & (near_failure.t <= 310 * HOUR)
    ax1.plot(near_failure.t[w] / HOUR, n["efficiency"][w])
    if near_failure.failure_time_h is not None:
        ax1.axvline(near_failure.failure_time_h, color="k", ls=":", lw=0.8, label="D̄ = 0.99")
        ax1.legend()
    ax1.set_xlabel("time [h]")
    ax1.set_title("near failure")
    fig.suptitle("Fig. 9 — transmission efficiency")
    return fig


def fig11_alpha(result: SimulationResult) -> Figure:
    """Fig. 11: α(t) under the square duty cycle, 0–140 h (α ≥ 0 by construction).

    Parameters
    ----------
    result : SimulationResult
        The duty cycle's life.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_figure(figsize=(7.0, 3.2))
    ax.plot(result.t / HOUR, result.signals()["alpha"])
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel("time [h]")
    ax.set_ylabel("α [N·s/m]")
    ax.set_title("Fig. 11 — contact coefficient under the square duty cycle")
    return fig


def deterministic_figures(
    numbers: Mapping[str, Any], data: Mapping[str, Any]
) -> Iterator[tuple[str, Figure]]:
    """Yield ``(name, Figure)`` for Figs. 5–11 from :func:`fdlab.paper.figure_numbers`.

    Parameters
    ----------
    numbers : mapping
        The numbers of :func:`fdlab.paper.figure_numbers`.
    data : mapping
        Its simulation results.

    Yields
    ------
    name : str
        ``"fig05"`` … ``"fig11"``.
    figure : matplotlib.figure.Figure
    """
    sharp = data["sharp"]
    yield "fig05", fig05_powers(sharp[10.0])
    yield "fig06", fig06_contact_loss(sharp, numbers["fig06"]["alpha_at_peak_loss"])
    yield "fig07", fig07_deterioration(sharp)
    yield "fig08", life_figure(data["step"], "Fig. 8 — life under a 20 A step")
    yield "fig09", fig09_efficiency(sharp[10.0], data["step_to_310h"])
    yield "fig10", life_figure(data["square"], "Fig. 10 — life under the square duty cycle")
    yield "fig11", fig11_alpha(data["square_to_140h"])

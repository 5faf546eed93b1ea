"""Reproduce the paper: figures, ``numbers.json`` and ``report.md`` (the only file writer).

:func:`reproduce` runs the deterministic figures of :mod:`fdlab.paper.claims` and the
Monte Carlo figures of :mod:`fdlab.paper.montecarlo`, saves ``fig05.png`` …
``fig13.png``, ``numbers.json`` and a ``report.md`` that puts every published claim
(:data:`fdlab.paper.CLAIMS`) beside fdlab's number.
"""

from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path
from typing import Any

from ..params import InputError
from .claims import CLAIMS, HOUR, figure_numbers

__all__ = ["MC_RUNS", "write_report", "monte_carlo_figure", "check_out_dir", "reproduce"]


def _lookup(numbers: dict[str, Any], key: str) -> Any:
    node: Any = numbers
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def _fmt(value: Any) -> str:
    if isinstance(value, bool) or value is None:
        return str(value)
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def _fig10_note(numbers: dict[str, Any]) -> str:
    claim = next(c for c in CLAIMS if c.key == "fig10.failure_time_h")
    value = _lookup(numbers, claim.key)
    if claim.target is None or claim.rel_tol is None or not isinstance(value, float):
        return "- Fig. 10: no failure time."
    return (
        f"- Fig. 10: fdlab gives {_fmt(value)} h against the paper's {claim.target:g} h, "
        f"{100 * (value / claim.target - 1):+.2f} % from it; the check's tolerance is "
        f"{100 * claim.rel_tol:g} %, about the reading accuracy of the published figure."
    )


def write_report(numbers: dict[str, Any], path: Path, quick: bool) -> None:
    """Write ``report.md``: each published claim beside fdlab's number.

    Parameters
    ----------
    numbers : dict
        What :func:`reproduce` computed.
    path : pathlib.Path
        The file to write.
    quick : bool
        Whether the numbers come from a quick run (the report says so).
    """
    lines = [
        "# fdlab reproduction of Rodriguez, Martinez & Bérenguer (ESREL 2016)",
        "",
        f"Mode: {'quick (coarser tolerances, fewer Monte Carlo runs)' if quick else 'full'}. "
        "Failure = first time D̄ ≥ 0.99 (the paper's 'D reaches Dmax'; D → Dmax only "
        "asymptotically since Ḋ ∝ α).",
        "",
        "| figure | the paper says | fdlab | verdict |",
        "|---|---|---|---|",
    ]
    for c in CLAIMS:
        value = _lookup(numbers, c.key)
        if value is None and c.figure in ("fig12", "fig13"):
            continue
        num = value if isinstance(value, (int, float)) and not isinstance(value, bool) else None
        lines.append(f"| {c.figure} | {c.paper} | `{c.key}` = {_fmt(value)} | {c.verdict(num)} |")
    f11 = numbers.get("fig11", {})
    lines += [
        "",
        "## Notes",
        "",
        f"- Fig. 6: the peak contact loss of a 20 A start-up is largest at α = "
        f"{_fmt(_lookup(numbers, 'fig06.alpha_at_peak_loss'))} N·s/m "
        f"({_fmt(_lookup(numbers, 'fig06.peak_loss_W'))} W): small α transmits little force, "
        "large α locks the surfaces.",
        f"- Fig. 9: in the smooth stage of a new drive η = "
        f"{_fmt(_lookup(numbers, 'fig09.eta_steady_new'))}; near failure it falls to "
        f"{_fmt(_lookup(numbers, 'fig09.eta_at_290h'))} at 290 h and "
        f"{_fmt(_lookup(numbers, 'fig09.eta_at_failure'))} at the failure instant "
        f"({_fmt(_lookup(numbers, 'fig08.failure_time_h'))} h, D̄ = 0.99). After failure α "
        "decays to 0 within seconds (α̇ = −m·c·α·Δv²) and the wheel coasts to rest, so η → 0; "
        "the run to 310 h resolves it only to the solver's tolerance on ω2.",
        f"- Fig. 11: fdlab's α stays ≥ 0 (minimum {_fmt(f11.get('alpha_min'))} N·s/m over "
        "0–140 h). "
        "The paper's axis dips below zero: in the exact model α → 0⁺ (Ḋ = c·α·Δv² vanishes "
        "with α), so a negative α is a numerical artifact of the paper's solver overshooting "
        "Dmax; fdlab clips D to [0, Dmax] before evaluating α, which keeps α ≥ 0 and Ḋ ≥ 0 by "
        "construction.",
        _fig10_note(numbers),
    ]
    for fig in ("fig12", "fig13"):
        stats = numbers.get(fig, {}).get("failure_time_h")
        if stats:
            ref = numbers[fig]["reference_failure_time_h"]
            inside = "inside" if numbers[fig]["reference_inside_5_95"] else "OUTSIDE"
            lines.append(
                f"- {fig.capitalize()}: {stats['runs']} runs, failure time mean "
                f"{stats['mean']:.2f} h, "
                f"std {stats['std']:.2f} h, 5–95% [{stats['p5']:.2f}, {stats['p95']:.2f}] h; the "
                f"fixed-parameter run ({ref:.2f} h) is {inside} the 5–95% band."
            )
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


MC_RUNS = 100
"""Runs per Monte Carlo figure, as in the paper (Figs. 12–13); ``quick`` uses 20."""


def monte_carlo_figure(
    mode: str, *, quick: bool = False, seed: int = 2016, progress: bool = False
) -> tuple[dict[str, Any], Any]:
    """Fig. 12 (``mode="internal"``) or Fig. 13 (``"external"``): numbers and fan Figure.

    The numbers are ``{"failure_time_h": {mean, std, p5, p50, p95, runs}, "failed_runs",
    "reference_failure_time_h", "reference_inside_5_95", "seed"}``; the full model is used
    (the reduced model is validated against it in :mod:`fdlab.fleet.reduced`).

    Parameters
    ----------
    mode : {"internal", "external"}
        Fig. 12 or Fig. 13.
    quick : bool
        20 runs instead of :data:`MC_RUNS`.
    seed : int
        The user's seed; the figure's seed is ``2·seed`` (internal) or ``2·seed + 1``.
    progress : bool
        Show a progress bar on stderr.

    Returns
    -------
    numbers : dict
    figure : matplotlib.figure.Figure
        The fan plot.
    """
    from ..plots.montecarlo import fan_figure
    from . import montecarlo as mcpaper

    runs = 20 if quick else MC_RUNS
    # distinct, reproducible streams for the two figures from one user seed
    fig_seed = seed * 2 + (0 if mode == "internal" else 1)
    result = mcpaper.paper_fan_study(mode, runs, fig_seed, progress=progress)
    stats = mcpaper.summary(result)
    assert result.reference is not None  # paper_fan_study always runs the reference
    ref_h = result.reference["failure_time"] / HOUR
    numbers = {
        "failure_time_h": stats,
        "failed_runs": int(runs - stats["runs"]),
        "reference_failure_time_h": ref_h,
        "reference_inside_5_95": bool(stats["p5"] <= ref_h <= stats["p95"]),
        "seed": fig_seed,
    }
    label = (
        "Fig. 12 — internal randomness (m, b)"
        if mode == "internal"
        else ("Fig. 13 — external randomness (th, tl)")
    )
    return numbers, fan_figure(result, title=f"{label}, {runs} runs")


def check_out_dir(out_dir: str | Path, name: str = "out_dir") -> Path:
    """Create ``out_dir`` if needed and check that a file can be written in it.

    Parameters
    ----------
    out_dir : str or path-like
        The output folder.
    name : str
        How the message names it (``"--out"`` on the command line).

    Returns
    -------
    pathlib.Path
        The folder.

    Raises
    ------
    InputError
        The folder cannot be created or written (e.g. its parent is a file, or no write
        permission): one line naming ``name``, the folder and the system's reason.
    """
    path = Path(out_dir)
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path, prefix=".fdlab-write-test-"):
            pass
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise InputError(
            f"{name} must be a folder fdlab can write to, got {str(out_dir)!r} ({reason})"
        ) from None
    return path


def reproduce(
    out_dir: str | Path = "fdlab-results",
    *,
    quick: bool = False,
    seed: int = 2016,
    progress: bool = False,
    monte_carlo: bool = True,
) -> dict[str, Any]:
    """Regenerate the paper's results into ``out_dir``.

    Writes ``fig05.png`` … ``fig11.png`` (and ``fig12.png``, ``fig13.png`` with the Monte
    Carlo layer), ``numbers.json`` and ``report.md``.

    Parameters
    ----------
    out_dir : str or path-like
        The folder (created if needed; checked writable before anything is computed).
    quick : bool
        Coarser tolerances and 20 Monte Carlo runs per figure.
    seed : int
        Seed of the Monte Carlo figures.
    progress : bool
        Show a progress bar on stderr.
    monte_carlo : bool
        Also Figs. 12 and 13.

    Returns
    -------
    dict
        The numbers written to ``numbers.json``.

    Raises
    ------
    InputError
        ``out_dir`` cannot be written.
    """
    from ..plots import paper as paper_plots

    out = check_out_dir(out_dir)
    wall0 = time.perf_counter()
    numbers, data = figure_numbers(quick=quick)
    files = []
    for name, fig in paper_plots.deterministic_figures(numbers, data):
        path = out / f"{name}.png"
        fig.savefig(path, dpi=110)
        files.append(path.name)
    if monte_carlo:
        for name, mode in (("fig12", "internal"), ("fig13", "external")):
            nums, fig = monte_carlo_figure(mode, quick=quick, seed=seed, progress=progress)
            numbers[name] = nums
            path = out / f"{name}.png"
            fig.savefig(path, dpi=110)
            files.append(path.name)
    numbers["meta"] = {
        "quick": quick,
        "seed": seed,
        "wall_s": time.perf_counter() - wall0,
        "files": files + ["numbers.json", "report.md"],
    }
    (out / "numbers.json").write_text(json.dumps(numbers, indent=2, allow_nan=False), "utf-8")
    write_report(numbers, out / "report.md", quick)
    return numbers

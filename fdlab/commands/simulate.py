"""``fdlab simulate``: one life (or a window) of the drive under a step or square current."""

from __future__ import annotations

import argparse

from .._choices import METHODS
from ._common import emit_json, finite_float, parse_set

HELP = "simulate the drive under a step or square current, until failure or a time"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--current", default="20", metavar="A", help="current amplitude [A] (default 20)"
    )
    p.add_argument(
        "--square", nargs=2, metavar=("TH", "TL"), help="square current: on TH s, off TL s"
    )
    p.add_argument(
        "--set", action="append", metavar="NAME=VALUE", help="override a Table 3 field or c, m, b"
    )
    p.add_argument("--threshold", default="0.99", metavar="X", help="failure at D̄ ≥ X (0 < X < 1)")
    p.add_argument("--t-end-h", metavar="H", help="stop after H hours (default: at failure)")
    p.add_argument(
        "--method", default="LSODA", choices=METHODS, help="solve_ivp method (default LSODA)"
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="save a D̄, v1, v2 plot (PNG)")


def run(args: argparse.Namespace) -> int:
    from .. import inputs
    from ..params import PAPER
    from ..simulation import check_threshold, simulate

    amplitude = inputs.check_current("--current", finite_float(args.current, "--current"))
    params = PAPER.with_values(**parse_set(args.set))
    threshold = check_threshold(finite_float(args.threshold, "--threshold"))
    if args.square:
        th = finite_float(args.square[0], "--square TH")
        tl = finite_float(args.square[1], "--square TL")
        if th <= 0 or tl <= 0:
            raise ValueError(f"--square TH TL must both be > 0 s, got {th!r} {tl!r}")
        schedule = inputs.square(amplitude, th, tl)
        scenario = {"kind": "square", "amplitude_A": amplitude, "t_high_s": th, "t_low_s": tl}
    else:
        schedule = inputs.step(amplitude)
        scenario = {"kind": "step", "amplitude_A": amplitude}
    t_end = None
    if args.t_end_h is not None:
        t_end_h = finite_float(args.t_end_h, "--t-end-h")
        if t_end_h <= 0:
            raise ValueError(f"--t-end-h must be > 0, got {t_end_h!r}")
        t_end = t_end_h * 3600.0
    result = simulate(schedule, params, t_end=t_end, threshold=threshold, method=args.method)
    if args.plot:
        from ..plots import life_figure

        life_figure(result).savefig(args.plot, dpi=120)
    out = {
        "failure_time_h": result.failure_time_h,
        "final_dbar": result.final_dbar,
        "final_alpha": float(params.alpha(result.deterioration[-1])),
        "end_time_h": float(result.t[-1] / 3600.0),
        "threshold": threshold,
        "scenario": scenario,
        "params": params.as_dict(),
        "solver": result.stats.as_dict(),
        "points": int(result.t.size),
    }
    if args.plot:
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        ft = (
            "none before the end"
            if result.failure_time_h is None
            else f"{result.failure_time_h:.3f} h"
        )
        print(f"failure (D̄ ≥ {threshold}): {ft}")
        print(f"final D̄ = {result.final_dbar:.4f}, α = {out['final_alpha']:.4f} N·s/m")
        s = result.stats
        print(f"solver {s.method}: {s.n_segments} segments, {s.nfev} rhs calls, {s.wall_s:.3f} s")
    return 0

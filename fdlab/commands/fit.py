"""``fdlab fit``: identify the wear law of a logged unit (b, m·c, D̄ and α now)."""

from __future__ import annotations

import argparse
import sys

from ._common import bounded_int, emit_json, parse_set

HELP = "identify b, m*c, Dbar and alpha now (with uncertainties) from a drive log"

FILTER_CHOICES = ("ekf", "ukf")


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Declare the arguments of ``fdlab fit`` on ``p``."""
    p.add_argument("--data", required=True, metavar="FILE", help="drive log (CSV or Parquet)")
    p.add_argument(
        "--filter",
        default="ekf",
        choices=FILTER_CHOICES,
        help="filter run over each start-up (default ekf)",
    )
    p.add_argument(
        "--set",
        action="append",
        metavar="NAME=VALUE",
        help="override a Table 3 field of the drive (B1, B2, J1, J2, r1, r2, Km)",
    )
    p.add_argument(
        "--max-windows",
        default="40",
        metavar="N",
        help="most start-ups filtered (evenly spread; default 40)",
    )
    p.add_argument(
        "--mechanics",
        action="store_true",
        help="also fit the wheel inertia J2 to the coast-downs (slower)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="save α̂ per start-up and the fitted law (PNG)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    """Fit the wear law of the log ``--data``, print it (or one JSON object); exit code 0."""
    from ..data.identify import fit_log
    from ..data.io import read_log
    from ..params import PAPER

    params = PAPER.with_values(**parse_set(args.set))
    n_win = bounded_int(args.max_windows, "--max-windows", 3, 100000)
    log = read_log(args.data)
    fit = fit_log(
        log,
        params=params,
        kind=args.filter,
        max_windows=n_win,
        progress=not args.quiet and sys.stderr.isatty(),
    )
    out = {"data": str(args.data), "rows": log.n, **fit.to_dict()}
    if args.mechanics:
        from ..data.mechanics import coast_down

        cd = coast_down(log, fit)
        out["mechanics"] = None if cd is None else cd.to_dict()
    if args.plot:
        from ..plots.data import fit_figure

        fit_figure(fit).savefig(args.plot, dpi=120)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
        return 0
    print(f"b     = {fit.b:.5g} ± {fit.b_sigma:.2g} N·s/m (α at D = 0)")
    print(f"m·c   = {fit.mc:.5g} ± {fit.mc_sigma:.2g} (N·s/m per J of contact energy)")
    print(f"D̄ now = {fit.dbar_now:.4f} ± {fit.dbar_now_sigma:.2g}")
    print(
        f"α now = {fit.alpha_now:.4f} ± {fit.alpha_now_sigma:.2g} N·s/m "
        f"at t = {fit.t_end / 3600:.3f} h"
    )
    print(
        f"({fit.track.t.size} start-ups, chi2 = {fit.chi2:.1f} for {fit.dof} dof, "
        f"Laplace uncertainties, {fit.wall_s:.1f} s)"
    )
    print(out["identifiability"])
    mech = out.get("mechanics")
    if isinstance(mech, dict):
        print(
            f"J2    = {mech['J2']:.5g} ± {mech['J2_sigma']:.2g} kg·m² from "
            f"{mech['coast_downs']} coast-downs (model: {mech['J2_model']:.5g}; B2 not excited)"
        )
    return 0

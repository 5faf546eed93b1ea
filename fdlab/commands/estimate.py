"""``fdlab estimate``: EKF/UKF estimation of α and D̄ from noisy encoder speeds."""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING

from .._choices import ESTIMATION_SCENARIOS, FILTERS, FORMULATIONS
from ._common import bounded_int, emit_json

if TYPE_CHECKING:  # pragma: no cover
    from .._choices import Formulation
    from ..estimation.comparison import StartupReport
    from ..estimation.life import LifeStudy

HELP = "estimate α and D̄ with a filterpy EKF or UKF (start-up, whole life, or a drive log)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--filter", default="ukf", choices=FILTERS, help="default ukf")
    p.add_argument(
        "--scenario", default="startup", choices=ESTIMATION_SCENARIOS, help="default startup"
    )
    p.add_argument(
        "--formulation",
        default=None,
        choices=FORMULATIONS,
        help="known (state D) or unknown (state α, random walk) wear law; "
        "default: unknown for startup, known for life",
    )
    p.add_argument(
        "--runs", default=None, metavar="N", help="Monte Carlo runs (startup 50, life 1)"
    )
    p.add_argument("--seed", default="0", metavar="S", help="root seed (int >= 0, default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="save a figure (PNG)")
    p.add_argument(
        "--data",
        metavar="FILE",
        help="filter and smooth a drive log (CSV/Parquet) instead of a scenario",
    )
    p.add_argument(
        "--out",
        default=".",
        metavar="DIR",
        help="with --data: directory for <log>_history.csv and .png (default .)",
    )
    p.add_argument(
        "--set",
        action="append",
        metavar="NAME=VALUE",
        help="with --data: override a Table 3 field of the drive",
    )
    p.add_argument(
        "--b",
        metavar="B",
        help="with --data: α(0) for D̄, e.g. from `fdlab fit` "
        "(default: the smoothed α at the first row)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    kind, scenario = args.filter, args.scenario
    if args.data is not None:
        return _data(args, kind)
    form: Formulation = args.formulation or ("unknown" if scenario == "startup" else "known")
    seed = bounded_int(args.seed, "--seed", 0, 2**63 - 1)
    progress = not args.quiet and sys.stderr.isatty()
    if scenario == "startup":
        from ..estimation.comparison import estimate_startup

        runs = bounded_int(args.runs or "50", "--runs", 1, 10000)
        result: StartupReport | LifeStudy = estimate_startup(kind, form, runs, rng=seed)
    else:
        from ..estimation.life import life_study

        runs = bounded_int(args.runs or "1", "--runs", 1, 100)
        result = life_study(kind, form, runs, rng=seed, progress=progress)
    out = result.to_dict()
    if args.plot:
        from ..plots.estimation import estimation_figure

        estimation_figure(result).savefig(args.plot, dpi=120)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        for key in (
            "scenario",
            "filter",
            "formulation",
            "runs",
            "alpha_true",
            "alpha_hat",
            "alpha_rel_error",
            "dbar_rmse",
            "nees_mean",
            "nees_in_band_fraction",
            "nis_in_band_fraction",
            "us_per_step",
        ):
            if key in out:
                print(f"{key}: {out[key]}")
    return 0


def _data(args: argparse.Namespace, kind: str) -> int:
    import sys
    from pathlib import Path

    from ..data.io import read_log
    from ..data.smoothing import smooth_log
    from ..params import PAPER
    from ..plots.data import history_figure
    from ._common import finite_float, parse_set

    params = PAPER.with_values(**parse_set(args.set))
    log = read_log(args.data)
    out_dir = Path(args.out)
    if out_dir.exists() and not out_dir.is_dir():
        raise ValueError(f"--out must be a directory, got the file {str(out_dir)!r}")
    out_dir.mkdir(parents=True, exist_ok=True)
    b = None if args.b is None else finite_float(args.b, "--b")
    hist = smooth_log(
        log, params=params, kind=kind, b=b, progress=not args.quiet and sys.stderr.isatty()
    )
    stem = Path(args.data).stem
    csv_path = hist.write_csv(out_dir / f"{stem}_history.csv")
    png_path = Path(args.plot) if args.plot else out_dir / f"{stem}_history.png"
    history_figure(hist).savefig(png_path, dpi=120)
    out = {
        "data": str(args.data),
        "rows": log.n,
        **hist.to_dict(),
        "csv": str(csv_path),
        "plot": str(png_path),
    }
    if args.json:
        emit_json(out)
    else:
        print(
            f"α now = {out['alpha_now']:.4f} ± {out['alpha_now_sigma']:.2g} N·s/m, "
            f"D̄ now = {out['dbar_now']:.4f} ± {out['dbar_now_sigma']:.2g} (b = {hist.b:.4f})"
        )
        print(
            f"{hist.updates} updates from {hist.rows} rows ({kind}, smoothed) in "
            f"{hist.wall_s:.1f} s; history: {csv_path}, plot: {png_path}"
        )
    return 0

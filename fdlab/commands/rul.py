"""``fdlab rul``: remaining-useful-life prediction along a tracked life, with prognostic metrics."""

from __future__ import annotations

import argparse

from .._choices import FILTERS, RUL_SCENARIOS, USAGES
from ._common import bounded_int, emit_json

HELP = "predict the remaining useful life along a tracked life, or of a logged unit (--data)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Declare the options of ``fdlab rul``."""
    p.add_argument("--scenario", default="internal", choices=RUL_SCENARIOS, help="default internal")
    p.add_argument(
        "--unit-seed",
        default="0",
        metavar="S",
        help="seed of the unit (internal: its m, b) and of the sensor noise",
    )
    p.add_argument("--filter", default="ekf", choices=FILTERS, help="default ekf")
    p.add_argument(
        "--usage",
        default="square",
        choices=USAGES,
        help="assumed future usage (default square, Fig. 10)",
    )
    p.add_argument("--samples", default="400", metavar="N", help="RUL samples per prediction")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="save the RUL-vs-time figure (PNG)")
    g = p.add_argument_group("logged unit", "RUL of the unit a drive log records")
    g.add_argument("--data", metavar="FILE", help="drive log (CSV/Parquet) of the unit, from new")
    g.add_argument("--current", metavar="A", help="future current while on [A]")
    g.add_argument(
        "--square",
        nargs=2,
        metavar=("TH", "TL"),
        help="future on and off times [s] (means for --usage stochastic)",
    )
    g.add_argument("--seed", default="0", metavar="S", help="seed of the RUL samples")
    g.add_argument(
        "--model",
        default="full",
        choices=("full", "reduced"),
        help="model of the remaining life: full (default, exact) or reduced (faster; "
        "its sharp stage is tabulated at m = 0.01)",
    )
    g.add_argument(
        "--set", action="append", metavar="NAME=VALUE", help="override a Table 3 field of the drive"
    )
    g.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    """Run the prognosis, print it (or ``--json``); exit code 0."""
    if args.data is not None:
        return _data(args)
    unit_seed = bounded_int(args.unit_seed, "--unit-seed", 0, 2**63 - 1)
    n = bounded_int(args.samples, "--samples", 10, 100000)

    from ..inputs import usage
    from ..reliability.study import run_rul

    study = run_rul(args.scenario, unit_seed, args.filter, usage(args.usage), n)
    if args.plot:
        from ..plots.prognosis import rul_figure

        rul_figure(study).savefig(args.plot, dpi=120)
    met = study.metrics()
    out = {
        "scenario": args.scenario,
        "unit_seed": unit_seed,
        "usage": args.usage,
        **study.to_dict(),
    }
    if args.plot:
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        al = met["alpha_lambda"]
        print(
            f"life (true): {met['life_h']:.2f} h; prognostic horizon: "
            f"{met['prognostic_horizon_h']:.2f} h"
        )
        for lam, ok, rp, rt, cov in zip(
            al["lambdas"],
            al["pass"],
            al["rul_pred_h"],
            al["rul_true_h"],
            met["interval_coverage_90"],
            strict=True,
        ):
            print(
                f"  λ = {lam}: RUL {rp:.2f} h vs true {rt:.2f} h -> {'pass' if ok else 'fail'}"
                f"; true RUL {'inside' if cov else 'outside'} the 90 % interval"
            )
    return 0


def _data(args: argparse.Namespace) -> int:
    import sys

    from ..data.identify import fit_log
    from ..data.io import read_log
    from ..data.prognosis import log_rul
    from ..inputs import usage as make_usage
    from ..params import PAPER
    from ._common import finite_float, parse_set

    if args.usage not in USAGES:
        raise ValueError(f"--usage must be one of {', '.join(USAGES)}, got {args.usage!r}")
    if args.current is None:
        raise ValueError("--data needs --current A (the future current while on)")
    amplitude = finite_float(args.current, "--current")
    if amplitude <= 0:
        raise ValueError(f"--current must be > 0 A, got {amplitude!r}")
    if args.usage == "step":
        usage = make_usage("step", amplitude)
    else:
        if not args.square:
            raise ValueError(f"--usage {args.usage} needs --square TH TL [s]")
        th = finite_float(args.square[0], "--square TH")
        tl = finite_float(args.square[1], "--square TL")
        if th <= 0 or tl <= 0:
            raise ValueError(f"--square TH TL must both be > 0 s, got {th!r} {tl!r}")
        usage = make_usage(args.usage, amplitude, th, tl)
    n = bounded_int(args.samples, "--samples", 10, 1000000)
    seed = bounded_int(args.seed, "--seed", 0, 2**63 - 1)
    params = PAPER.with_values(**parse_set(args.set))
    log = read_log(args.data)
    fit = fit_log(
        log, params=params, kind=args.filter, progress=not args.quiet and sys.stderr.isatty()
    )
    pred = log_rul(
        fit,
        usage,
        ends_on=bool(log.current[-1] > 0.5 * fit.amplitude),
        model=args.model,
        samples=n,
        rng=seed,
    )
    out = {
        "data": str(args.data),
        "rows": log.n,
        **pred.to_dict(),
        "wall_s": fit.wall_s + pred.wall_s,
    }
    if args.plot:
        from ..plots.data import rul_histogram

        rul_histogram(pred).savefig(args.plot, dpi=120)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        print(
            f"RUL {out['rul_h']:.3f} h (90 %: {out['rul_lo_h']:.3f} - {out['rul_hi_h']:.3f} h) "
            f"under {args.usage} usage; failure at {out['failure_time_h']:.3f} h of the log's clock"
        )
        print(
            f"from b = {fit.b:.4g} ± {fit.b_sigma:.2g}, m*c = {fit.mc:.4g} ± {fit.mc_sigma:.2g}, "
            f"Dbar now = {fit.dbar_now:.4f} ± {fit.dbar_now_sigma:.2g}"
        )
    return 0

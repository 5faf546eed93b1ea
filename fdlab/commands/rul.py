"""``fdlab rul``: remaining-useful-life prediction along a tracked life, with prognostic metrics."""

from __future__ import annotations

import argparse

from .._choices import FILTERS, RUL_SCENARIOS, USAGES
from ._common import bounded_int, emit_json

HELP = "predict the remaining useful life along a tracked life (α-λ, prognostic horizon)"


def add_arguments(p: argparse.ArgumentParser) -> None:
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


def run(args: argparse.Namespace) -> int:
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
        "filter": args.filter,
        "formulation": "known" if args.scenario == "paper-square" else "unknown",
        "usage": args.usage,
        "unit": {"b": study.unit.wear.b, "m": study.unit.wear.m},
        **met,
        "predictions": [p.as_hours for p in study.predictions],
        "wear_law_final": (
            None
            if not study.wear_law
            else dict(zip(("b", "m", "sigma_b", "sigma_m"), study.wear_law[-1], strict=True))
        ),
        "samples": n,
        "wall_s": study.wall_s,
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
        for lam, ok, rp, rt in zip(
            al["lambdas"], al["pass"], al["rul_pred_h"], al["rul_true_h"], strict=True
        ):
            print(f"  λ = {lam}: RUL {rp:.2f} h vs true {rt:.2f} h -> {'pass' if ok else 'fail'}")
    return 0

"""``fdlab reproduce``: regenerate the paper's figures, numbers.json and report.md."""

from __future__ import annotations

import argparse

from .._errors import InputError
from ._common import emit_json

HELP = "reproduce the paper's results (Figs. 5-13) into a folder: PNGs, numbers.json, report.md"
DEFAULT_OUT = "fdlab-results"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Declare the options of ``fdlab reproduce``: folder, quick run, seed, Monte Carlo."""
    p.add_argument(
        "--out", default=DEFAULT_OUT, metavar="DIR", help=f"output folder (default {DEFAULT_OUT})"
    )
    p.add_argument("--quick", action="store_true", help="faster, coarser run of the same figures")
    p.add_argument(
        "--seed", type=int, default=2016, help="seed of the Monte Carlo figures (default 2016)"
    )
    p.add_argument("--no-mc", action="store_true", help="skip the Monte Carlo figures 12-13")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print numbers.json on stdout")


def run(args: argparse.Namespace) -> int:
    """Check ``--out``, run :func:`fdlab.paper.reproduce`, print a summary or numbers.json."""
    import os

    os.environ.setdefault("MPLBACKEND", "Agg")
    from ..paper.report import check_out_dir, reproduce

    if args.seed < 0:
        raise InputError(f"--seed must be ≥ 0, got {args.seed}")
    check_out_dir(args.out, "--out")  # before the minutes of computing, not after
    numbers = reproduce(
        args.out,
        quick=args.quick,
        seed=args.seed,
        progress=not (args.quiet or args.json),
        monte_carlo=not args.no_mc,
    )
    if args.json:
        emit_json(numbers)
    else:
        print(
            f"wrote {len(numbers['meta']['files'])} files to {args.out}/ "
            f"in {numbers['meta']['wall_s']:.1f} s:"
        )
        print("  " + ", ".join(numbers["meta"]["files"]))
        print(f"  Fig. 8 failure: {numbers['fig08']['failure_time_h']:.2f} h (paper: about 300 h)")
        print(f"  Fig. 10 failure: {numbers['fig10']['failure_time_h']:.2f} h (paper: 96.7 h)")
        a_star = numbers["fig06"]["alpha_at_peak_loss"]
        print(f"  Fig. 6 peak loss at alpha = {a_star:.3f} (paper: 5.25)")
        print(f"  see {args.out}/report.md")
    return 0

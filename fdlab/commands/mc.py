"""``fdlab mc``: Monte Carlo lives under internal, external or combined randomness."""

from __future__ import annotations

import argparse

from .._choices import MODELS, PAPER_MODES

HELP = "Monte Carlo lives with random m, b (internal) and/or random usage (external)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Declare the options of ``fdlab mc``."""
    p.add_argument(
        "--mode",
        default="internal",
        choices=PAPER_MODES,
        help="internal (Fig. 12, default), external (Fig. 13) or both",
    )
    p.add_argument("--runs", default="100", metavar="N", help="number of lives (default 100)")
    p.add_argument("--seed", default="0", metavar="S", help="root seed, an int >= 0 (default 0)")
    p.add_argument("--jobs", metavar="J", help="worker processes (default: all cores)")
    p.add_argument("--model", default="full", choices=MODELS, help="default full")
    p.add_argument("--threshold", default="0.99", metavar="X", help="failure at D̄ ≥ X")
    p.add_argument("--horizon-h", default="10000", metavar="H", help="censor lives at H hours")
    p.add_argument("--json", action="store_true", help="print one JSON object (no progress bar)")
    p.add_argument("--out", metavar="DIR", help="save results (npz) and the fan plot (png) here")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    """Run the study, print it (or ``--json``); exit code 0."""
    import time
    from pathlib import Path

    from ..reliability.sampling import paper_study
    from ..reliability.stats import normality, summary
    from ..simulation import check_threshold
    from ._common import bounded_int, emit_json, finite_float

    runs = bounded_int(args.runs, "--runs", 1)
    seed = bounded_int(args.seed, "--seed", 0)
    jobs = None if args.jobs is None else bounded_int(args.jobs, "--jobs", 1)
    threshold = check_threshold(finite_float(args.threshold, "--threshold"))
    horizon_h = finite_float(args.horizon_h, "--horizon-h")
    if horizon_h <= 0:
        raise ValueError(f"--horizon-h must be > 0, got {args.horizon_h!r}")

    from ..reliability.montecarlo import run_study

    wall0 = time.perf_counter()
    res = run_study(
        paper_study(args.mode),
        runs,
        seed,
        model=args.model,
        jobs=jobs,
        progress=not (args.json or args.quiet),
        threshold=threshold,
        horizon=horizon_h * 3600.0,
    )
    wall = time.perf_counter() - wall0
    ok = int(sum(res.status == "failed"))
    out = {
        "mode": args.mode,
        "model": args.model,
        "seed": seed,
        "runs": runs,
        "failed_runs": res.failed_runs,
        "censored_runs": int(sum(res.status == "censored")),
        "failure_time_h": summary(res) if ok else None,
        "normality": normality(res).as_dict() if ok >= 20 else None,
        "errors": list(res.errors),
        "wall_s": wall,
    }
    if args.out:
        from ..paper.montecarlo import reference_run
        from ..plots.montecarlo import fan_figure

        d = Path(args.out)
        d.mkdir(parents=True, exist_ok=True)
        res = res.with_reference(reference_run())
        out["saved"] = str(res.save(d / f"mc_{args.mode}_{args.model}_s{seed}.npz"))
        png = d / f"fan_{args.mode}_{args.model}_s{seed}.png"
        fan_figure(res).savefig(png, dpi=120)
        out["plot"] = str(png)
    if args.json:
        emit_json(out)
        return 0
    print(
        f"{runs} lives, mode {args.mode}, model {args.model}, seed {seed}: "
        f"{res.failed_runs} in error, {out['censored_runs']} censored, {wall:.2f} s"
    )
    s = out["failure_time_h"]
    if s:
        print(
            f"failure time [h]: mean {s['mean']:.2f}, std {s['std']:.2f}, p5 {s['p5']:.2f}, "
            f"p50 {s['p50']:.2f}, p95 {s['p95']:.2f}"
        )
    if out["normality"]:
        nr = out["normality"]
        print(
            f"normality: skewness {nr['skewness']:.2f}, Shapiro-Wilk p = "
            f"{nr['shapiro_p']:.3g}, D'Agostino p = {nr['dagostino_p']:.3g}, "
            f"Anderson-Darling p = "
            f"{nr['anderson_p']:.3g} -> "
            f"{'not rejected' if nr['normal_at_5pct'] else 'rejected'} at 5 %"
        )
    for e in res.errors[:5]:
        print(f"run {e['run']} (seed {e['seed']}, spawn_key {e['spawn_key']}): {e['reason']}")
    if "saved" in out:
        print(f"saved {out['saved']} and {out['plot']}")
    return 0

"""``fdlab estimate``: EKF/UKF estimation of α and D̄ from noisy encoder speeds."""

from __future__ import annotations

import argparse

from .._choices import ESTIMATION_SCENARIOS, FILTERS, FORMULATIONS
from ._common import bounded_int, emit_json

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
    form = args.formulation or ("unknown" if scenario == "startup" else "known")
    seed = bounded_int(args.seed, "--seed", 0, 2**63 - 1)
    if scenario == "startup":
        runs = bounded_int(args.runs or "50", "--runs", 1, 10000)
        out = _startup(kind, form, runs, seed, args.plot)
    else:
        runs = bounded_int(args.runs or "1", "--runs", 1, 100)
        out = _life(kind, form, runs, seed, args.plot)
    if args.plot:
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


def _startup(kind: str, form: str, runs: int, seed: int, plot: str | None) -> dict:
    from ..estimation.startup import BURN_IN, STARTUP, baseline_study, startup_study
    from ..params import PAPER, alpha_from_dbar

    study = startup_study(kind, form, runs, seed, STARTUP)
    s = study.summary(at_time=STARTUP.duration)
    base = baseline_study(runs, seed, STARTUP)
    if plot:
        from ..plots.estimation import startup_figure

        startup_figure(study, t_max=0.3).savefig(plot, dpi=120)
    return {
        "scenario": "startup",
        "state_dim": 3,
        "state_names": _names(form),
        "dbar_true_initial": STARTUP.dbar_true,
        "prior_alpha": float(alpha_from_dbar(STARTUP.prior_dbar, PAPER.alpha0)),
        "prior_sigma_alpha": PAPER.alpha0 * STARTUP.prior_sigma_dbar,
        "nees_burn_in_s": BURN_IN,
        **s,
        "baseline_eq24": {
            k: base[k] for k in ("alpha_hat", "alpha_rel_error", "alpha_rmse", "dbar_rmse")
        },
    }


def _names(form: str) -> list[str]:
    from ..estimation.process import STATE_NAMES

    return list(STATE_NAMES[form])


def _life(kind: str, form: str, runs: int, seed: int, plot: str | None) -> dict:
    import time

    import numpy as np

    from ..estimation.filters import FilterConfig
    from ..estimation.life import LIFE, run_life

    sc = LIFE
    if form == "unknown":
        from dataclasses import replace

        sc = replace(LIFE, q_third_coast=1e-6)
    cfg = FilterConfig(kind, form)
    tracks = []
    wall0 = time.perf_counter()
    for child in np.random.SeedSequence(seed).spawn(runs):
        tracks.append(run_life(cfg, sc, np.random.default_rng(child)))
    wall = time.perf_counter() - wall0
    if plot:
        from ..plots.estimation import life_tracking_figure

        life_tracking_figure(tracks[0]).savefig(plot, dpi=120)
    rmse = [t.dbar_rmse() for t in tracks]
    nees = []
    for t in tracks:
        first = int(t.startup_ends[0]) if t.startup_ends.size else 0
        mask = (t.kind == 1) & (np.arange(t.t.size) > first)
        nees.append(t.nees()[mask])
    last = tracks[0].startup_ends[-1]
    tr0 = tracks[0]
    return {
        "scenario": "life",
        "filter": kind,
        "formulation": form,
        "state_dim": 3,
        "state_names": _names(form),
        "runs": runs,
        "life_h": tr0.failure_time / 3600.0 if tr0.failure_time else None,
        "dbar_rmse": float(np.mean(rmse)),
        "dbar_rmse_max": float(np.max(rmse)),
        "dbar_abs_error_max_after_first_start": float(
            max(np.abs(t.dbar_hat - t.dbar_true)[t.startup_ends[0] :].max() for t in tracks)
        ),
        "alpha_true": float(tr0.alpha_true[last]),
        "alpha_hat": float(tr0.alpha_hat[last]),
        "alpha_rel_error": float(
            (tr0.alpha_hat[last] - tr0.alpha_true[last]) / tr0.alpha_true[last]
        ),
        "alpha_at_h": float(tr0.t[last] / 3600.0),
        "nees_mean": float(np.mean(np.concatenate(nees))),
        "nees_burn_in": "first start-up window",
        "us_per_step": float(np.mean([t.us_per_step for t in tracks])),
        "filter_compute_s": float(np.mean([t.wall_s for t in tracks])),
        "wall_s": wall / runs,
        "updates": int(tr0.n_updates),
        "gated": int(tr0.n_gated),
        "design": {
            "window_on_s": [sc.window_on_min, sc.window_on_max],
            "window_on_rule": "3 tau2(alpha_hat), clipped",
            "window_off_s": sc.window_off,
            "coarse_interval_s": sc.coarse_interval,
            "block_samples": sc.block_samples,
        },
    }

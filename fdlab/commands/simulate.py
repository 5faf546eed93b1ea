"""``fdlab simulate``: one life (or a window) of the drive under a step or square current."""

from __future__ import annotations

import argparse

from .._choices import METHODS
from ._common import bounded_int, emit_json, finite_float, parse_set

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
    g = p.add_argument_group(
        "drive log", "write the run as a logger would record it (see fdlab.data.synth)"
    )
    g.add_argument("--log", metavar="FILE", help="write a drive log (CSV, or .parquet)")
    g.add_argument(
        "--stochastic",
        action="store_true",
        help="with --square: on/off times drawn per cycle, Exp(TH) and Exp(TL)",
    )
    g.add_argument("--log-seed", default="0", metavar="S", help="seed of noise, spikes, losses")
    g.add_argument("--burst-s", default="2", metavar="S", help="1-kHz burst after each switch [s]")
    g.add_argument("--burst-rate", default="1000", metavar="HZ", help="burst rate [Hz]")
    g.add_argument("--base-rate", default="1", metavar="HZ", help="rate between bursts [Hz]")
    g.add_argument("--dropout", default="0", metavar="P", help="probability a row is lost")
    g.add_argument("--gaps-per-hour", default="0", metavar="N", help="mean outages per hour")
    g.add_argument("--gap-s", default="30", metavar="S", help="length of an outage [s]")
    g.add_argument("--outliers", default="0", metavar="P", help="probability of a spike per row")
    g.add_argument("--sigma-motor", default="0.5", metavar="RAD_S", help="ω1 noise σ [rad/s]")
    g.add_argument("--sigma-wheel", default="0.05", metavar="RAD_S", help="ω2 noise σ [rad/s]")
    g.add_argument("--quantum-motor", default="0", metavar="RAD_S", help="ω1 quantisation step")
    g.add_argument("--quantum-wheel", default="0", metavar="RAD_S", help="ω2 quantisation step")
    g.add_argument("--sigma-current", default="0", metavar="A", help="current-reading noise σ [A]")
    only = g.add_mutually_exclusive_group()
    only.add_argument("--no-motor", action="store_true", help="log the wheel encoder only")
    only.add_argument("--no-wheel", action="store_true", help="log the motor encoder only")


def run(args: argparse.Namespace) -> int:
    from .. import inputs
    from ..params import PAPER
    from ..simulation import check_threshold, simulate

    amplitude = inputs.check_current("--current", finite_float(args.current, "--current"))
    params = PAPER.with_values(**parse_set(args.set))
    threshold = check_threshold(finite_float(args.threshold, "--threshold"))
    schedule: inputs.Schedule
    if args.square:
        th = finite_float(args.square[0], "--square TH")
        tl = finite_float(args.square[1], "--square TL")
        if th <= 0 or tl <= 0:
            raise ValueError(f"--square TH TL must both be > 0 s, got {th!r} {tl!r}")
        if args.stochastic:
            from ..reliability.sampling import random_square

            seed = bounded_int(args.log_seed, "--log-seed", 0, 2**63 - 1)
            schedule = random_square(seed, amplitude, th, tl)
            scenario = {
                "kind": "stochastic-square",
                "amplitude_A": amplitude,
                "mean_high_s": th,
                "mean_low_s": tl,
                "seed": seed,
            }
        else:
            schedule = inputs.square(amplitude, th, tl)
            scenario = {"kind": "square", "amplitude_A": amplitude, "t_high_s": th, "t_low_s": tl}
    else:
        if args.stochastic:
            raise ValueError("--stochastic needs --square TH TL (the mean on and off times)")
        schedule = inputs.step(amplitude)
        scenario = {"kind": "step", "amplitude_A": amplitude}
    t_end = None
    if args.t_end_h is not None:
        t_end_h = finite_float(args.t_end_h, "--t-end-h")
        if t_end_h <= 0:
            raise ValueError(f"--t-end-h must be > 0, got {t_end_h!r}")
        t_end = t_end_h * 3600.0
    result = simulate(schedule, params, t_end=t_end, threshold=threshold, method=args.method)
    written = _write_log(args, schedule, params, t_end, threshold) if args.log else None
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
    if written is not None:
        out["log"] = written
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
        if written is not None:
            print(f"log: {written['path']} ({written['rows']} rows, {written['duration_h']:.3f} h)")
    return 0


def _write_log(args: argparse.Namespace, schedule, params, t_end, threshold) -> dict:
    from ..data.io import write_log
    from ..data.synth import LogSampling, synthesize_log
    from ..estimation.sensors import EncoderSpec

    num = {
        name: finite_float(getattr(args, name.replace("-", "_")), f"--{name}")
        for name in (
            "burst-s",
            "burst-rate",
            "base-rate",
            "dropout",
            "gaps-per-hour",
            "gap-s",
            "outliers",
            "sigma-motor",
            "sigma-wheel",
            "quantum-motor",
            "quantum-wheel",
            "sigma-current",
        )
    }
    sampling = LogSampling(
        burst_rate=num["burst-rate"],
        burst_s=num["burst-s"],
        base_rate=num["base-rate"],
        dropout=num["dropout"],
        gaps_per_hour=num["gaps-per-hour"],
        gap_s=num["gap-s"],
        outliers=num["outliers"],
        motor=not args.no_motor,
        wheel=not args.no_wheel,
    )
    sensors = EncoderSpec(
        sigma_motor=num["sigma-motor"],
        sigma_wheel=num["sigma-wheel"],
        quantum_motor=num["quantum-motor"],
        quantum_wheel=num["quantum-wheel"],
        sigma_current=num["sigma-current"],
    )
    seed = bounded_int(args.log_seed, "--log-seed", 0, 2**63 - 1)
    synth = synthesize_log(
        schedule,
        t_end=t_end,
        sampling=sampling,
        sensors=sensors,
        params=params,
        rng=seed,
        threshold=threshold,
    )
    write_log(synth.log, args.log, comment="fdlab drive log (simulated: fdlab simulate --log)")
    return {"path": str(args.log), "seed": seed, **synth.to_dict()}

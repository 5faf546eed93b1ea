"""``fdlab simulate``: one life (or a window) of the drive under a step or square current."""

from __future__ import annotations

import argparse

from .._choices import METHODS
from .._errors import InputError
from ._common import bounded_int, emit_json, finite_float, parse_set

HELP = "simulate the drive under a step or square current, until failure or a time"

# The drive log's numeric options, declared and parsed from this one table: option, default,
# metavar and help. The option names the field of LogSampling (the first seven) or of
# EncoderSpec (the last five) it sets.
_LOG_TABLE = """
burst-s        2     S      1-kHz burst after each switch [s]
burst-rate     1000  HZ     burst rate [Hz]
base-rate      1     HZ     rate between bursts [Hz]
dropout        0     P      probability a row is lost
gaps-per-hour  0     N      mean outages per hour
gap-s          30    S      length of an outage [s]
outliers       0     P      probability of a spike per row
sigma-motor    0.5   RAD_S  ω1 noise σ [rad/s]
sigma-wheel    0.05  RAD_S  ω2 noise σ [rad/s]
quantum-motor  0     RAD_S  ω1 quantisation step
quantum-wheel  0     RAD_S  ω2 quantisation step
sigma-current  0     A      current-reading noise σ [A]
"""
_LOG_NUMBERS = tuple(tuple(row.split(maxsplit=3)) for row in _LOG_TABLE.strip().splitlines())
_SAMPLING_FIELDS = tuple(name.replace("-", "_") for name, *_ in _LOG_NUMBERS[:7])
_SENSOR_FIELDS = tuple(name.replace("-", "_") for name, *_ in _LOG_NUMBERS[7:])


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Declare the options of ``fdlab simulate``: current, parameters, stop, drive log."""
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
    for name, default, metavar, text in _LOG_NUMBERS:
        g.add_argument(f"--{name}", default=default, metavar=metavar, help=text)
    only = g.add_mutually_exclusive_group()
    only.add_argument("--no-motor", action="store_true", help="log the wheel encoder only")
    only.add_argument("--no-wheel", action="store_true", help="log the motor encoder only")


def run(args: argparse.Namespace) -> int:
    """Simulate one life or window; print it, or write ``--json``, ``--plot``, ``--log``."""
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
            raise InputError(f"--square TH TL must both be > 0 s, got {th!r} {tl!r}")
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
            raise InputError("--stochastic needs --square TH TL (the mean on and off times)")
        schedule = inputs.step(amplitude)
        scenario = {"kind": "step", "amplitude_A": amplitude}
    t_end = None
    if args.t_end_h is not None:
        t_end_h = finite_float(args.t_end_h, "--t-end-h")
        if t_end_h <= 0:
            raise InputError(f"--t-end-h must be > 0, got {t_end_h!r}")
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
        name.replace("-", "_"): finite_float(getattr(args, name.replace("-", "_")), f"--{name}")
        for name, *_ in _LOG_NUMBERS
    }
    sampling = LogSampling(
        **{k: num[k] for k in _SAMPLING_FIELDS}, motor=not args.no_motor, wheel=not args.no_wheel
    )
    sensors = EncoderSpec(**{k: num[k] for k in _SENSOR_FIELDS})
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

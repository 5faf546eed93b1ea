"""``fdlab linearize``: the linearized drive at a quasi-steady point (I, D̄)."""

from __future__ import annotations

import argparse

from ._common import emit_json, finite_float, parse_set

HELP = "linearize the drive at (current, D̄): A, B, C, D, poles, DC gains, Bode"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Declare the options of ``fdlab linearize``: operating point, plant, output."""
    p.add_argument(
        "--current", default="20", metavar="A", help="operating current [A] (default 20)"
    )
    p.add_argument(
        "--dbar", default="0", metavar="X", help="normalised deterioration D̄ in [0, 0.999]"
    )
    p.add_argument(
        "--mechanical", action="store_true", help="2-state mechanical plant (D frozen) instead of 3"
    )
    p.add_argument(
        "--set", action="append", metavar="NAME=VALUE", help="override a Table 3 field or c, m, b"
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--bode", metavar="FILE", help="save Bode plots of I→ω2, I→v2, I→Δv (PNG)")


def _pairs(values) -> list[list[float]]:
    return [[float(v.real), float(v.imag)] for v in values]


def run(args: argparse.Namespace) -> int:
    """Linearize at (``--current``, ``--dbar``); print poles, gains and channels, or ``--json``."""
    import numpy as np

    from .. import linear
    from ..inputs import check_current
    from ..params import PAPER

    current = check_current("--current", finite_float(args.current, "--current"))
    dbar = linear.check_dbar("--dbar", finite_float(args.dbar, "--dbar"))
    params = PAPER.with_values(**parse_set(args.set))
    op = linear.operating_point(current, dbar, params)
    sys = linear.linearize_at(current, dbar, params, mechanical_only=args.mechanical)
    poles = np.sort_complex(np.asarray(sys.poles(), dtype=complex))
    mech = linear.linearize_at(current, dbar, params, mechanical_only=True)
    channels = {o: linear.channel_summary(current, dbar, o, params) for o in linear.BODE_OUTPUTS}
    out: dict[str, object] = {
        "model": "mechanical (2-state, D frozen)" if args.mechanical else "full (3-state)",
        "states": list(sys.state_labels),
        "inputs": list(sys.input_labels),
        "outputs": list(sys.output_labels),
        "A": sys.A,
        "B": sys.B,
        "C": sys.C,
        "D": sys.D,
        "operating_point": op.as_dict(),
        "poles": _pairs(poles),
        "time_constants_s": [float(1.0 / abs(p.real)) if p.real else None for p in poles],
        "dc_gains": linear.dc_gains(current, dbar, params),
        "mechanical_poles": _pairs(np.sort_complex(np.asarray(mech.poles(), dtype=complex))),
        "channels": {
            o: {
                "dc_gain": s.dc_gain,
                "peak_gain": s.peak_gain,
                "peak_frequency_rad_s": s.peak_frequency,
                "bandwidth_rad_s": s.bandwidth,  # inf → null (band-pass I→Δv)
                "half_power_band_rad_s": list(s.half_power_band),
                "band_pass": s.band_pass,
                "rise_time_s": s.step["RiseTime"],
                "settling_time_s": s.step["SettlingTime"],
            }
            for o, s in channels.items()
        },
        "params": params.as_dict(),
    }
    if not args.mechanical:
        wear = float(poles[np.argmin(np.abs(poles))].real)
        out["wear_pole"] = wear
        out["wear_doubling_time_h"] = float(np.log(2.0) / wear / 3600.0) if wear > 0 else None
    if args.bode:
        from ..plots.linear import bode_figure

        resp = {o: linear.frequency_responses(current, [dbar], o, params) for o in channels}
        bode_figure(resp, [f"I = {current:g} A, D̄ = {dbar:g}"]).savefig(args.bode, dpi=120)
        out["bode"] = args.bode
    if args.json:
        emit_json(out)
        return 0
    print(
        f"operating point I = {current:g} A, D̄ = {dbar:g} (α = {op.alpha:.4g} N·s/m): "
        f"ω1* = {op.omega_motor:.4f} rad/s, ω2* = {op.omega_wheel:.4f} rad/s, "
        f"Δv* = {op.slip_speed * 1e3:.3f} mm/s, dD/dt = {op.deterioration_rate:.4g} 1/s"
    )
    print(f"{out['model']}: poles " + ", ".join(f"{p.real:.6g}" for p in poles) + " 1/s")
    if "wear_pole" in out:
        if out["wear_doubling_time_h"] is None:
            print("wear pole 0: no slip, no wear (I = 0)")
        else:
            print(
                f"wear pole {out['wear_pole']:.4g} 1/s > 0 (self-accelerating wear; doubling "
                f"time {out['wear_doubling_time_h']:.4g} h)"
            )
    for o, s in channels.items():
        kind = "band-pass" if s.band_pass else "low-pass"
        print(
            f"I → {o}: DC gain {s.dc_gain:.4g}, {kind}, bandwidth {s.bandwidth:.4g} rad/s, "
            f"half-power band {s.half_power_band[0]:.4g}–{s.half_power_band[1]:.4g} rad/s"
        )
    if args.bode:
        print(f"Bode plots written to {args.bode}")
    return 0

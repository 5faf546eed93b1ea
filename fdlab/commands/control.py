"""``fdlab control``: the reliability-adaptive PI speed loop against the open loop."""

from __future__ import annotations

import argparse
from typing import Any

from .._choices import CONTROL_SCENARIOS, FEEDBACKS
from ._common import emit_json, finite_float

HELP = "reliability-adaptive PI speed loop: life and distance against the open loop"

POLICY_KNOBS = ("k_speed", "k_current", "knee", "i_max0", "i_floor", "accel", "decel")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--scenario",
        default="paper-square",
        choices=CONTROL_SCENARIOS,
        help="paper-square (Fig. 10: 20 A on 10000 s, off 10 s; default) or external "
        "(th ~ Exp(10000 s), tl ~ Exp(10 s), seeded by --seed)",
    )
    p.add_argument(
        "--feedback",
        default="true",
        choices=FEEDBACKS,
        help="D̄ the adaptation uses: true (state feedback, exact speeds) or estimated "
        "(filterpy UKF on noisy 1-kHz encoders)",
    )
    p.add_argument(
        "--derate",
        default="default",
        metavar="SPEC",
        help="adaptation: 'default' (soft starts/stops, 6%% speed and 30%% current derating), "
        "'soft' (soft starts/stops only), 'none' (hard steps, no derating), or "
        "NAME=VALUE[,NAME=VALUE...] over " + ", ".join(POLICY_KNOBS) + " on top of 'default'",
    )
    p.add_argument("--rate", default="100", metavar="HZ", help="controller rate [Hz] (default 100)")
    p.add_argument(
        "--crossover", default="2", metavar="RAD_S", help="design crossover [rad/s] (default 2)"
    )
    p.add_argument("--seed", default="0", metavar="N", help="noise / usage seed (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="save D̄ over life, open vs closed loop (PNG)")


def _policy(spec: str):
    import math

    from ..loop.policy import DEFAULT_POLICY, OPEN_LOOP_LIKE, SOFT_ONLY

    spec = spec.strip()
    named = {"default": DEFAULT_POLICY, "soft": SOFT_ONLY, "none": OPEN_LOOP_LIKE}
    if spec in named:
        return named[spec]
    values: dict[str, float | None] = {}
    for item in spec.split(","):
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or name not in POLICY_KNOBS:
            raise ValueError(
                f"--derate expects default, soft, none or NAME=VALUE with NAME in "
                f"{', '.join(POLICY_KNOBS)}; got {item!r}"
            )
        if name == "decel" and text.strip() == "coast":
            values[name] = None
            continue
        v = float("inf") if text.strip() == "inf" else finite_float(text, f"--derate {name}")
        if math.isnan(v):  # pragma: no cover - finite_float rejects it
            raise ValueError(f"--derate {name} must be a number")
        values[name] = v
    return DEFAULT_POLICY.with_values(**values)


def run(args: argparse.Namespace) -> int:
    from .. import inputs
    from ..loop.life import closed_loop_life, open_loop_life
    from ..loop.pi import design_pi, loop_margins
    from ..loop.policy import nominal_speed
    from ..loop.studies import comparison

    rate = finite_float(args.rate, "--rate")
    if not 10.0 <= rate <= 10000.0:
        raise ValueError(f"--rate must be in [10, 10000] Hz, got {args.rate!r}")
    crossover = finite_float(args.crossover, "--crossover")
    if not 0.1 <= crossover <= 20.0:
        raise ValueError(f"--crossover must be in [0.1, 20] rad/s, got {args.crossover!r}")
    seed_f = finite_float(args.seed, "--seed")
    if seed_f < 0 or seed_f != int(seed_f):
        raise ValueError(f"--seed must be an integer >= 0, got {args.seed!r}")
    seed = int(seed_f)
    policy = _policy(args.derate)
    ctrl = design_pi(crossover=crossover, dt=1.0 / rate)
    usage: inputs.Schedule
    if args.scenario == "paper-square":
        usage = inputs.FIG10
    else:
        from ..reliability.sampling import random_square

        usage = random_square(seed)
    ol = open_loop_life(usage)
    ad = closed_loop_life(usage, ctrl, policy, feedback=args.feedback, seed=seed)
    out: dict[str, Any] = comparison(ol, ad, nominal_speed(20.0))
    if args.feedback == "estimated":
        true_run = closed_loop_life(usage, ctrl, policy, feedback="true", seed=seed)
        true_ratio = true_run.life_h / ol.life_h if true_run.life_h and ol.life_h else None
        out["true_feedback"] = true_run.as_dict()
        out["true_feedback_life_ratio"] = true_ratio
        lr = out["life_ratio"]
        out["gain_fraction_of_true"] = (
            (lr - 1.0) / (true_ratio - 1.0) if lr is not None and true_ratio else None
        )
    out["scenario"] = args.scenario
    out["feedback"] = args.feedback
    out["policy"] = {k: getattr(policy, k) for k in policy.__dataclass_fields__}
    out["controller"] = {
        "kp_A_per_mps": ctrl.kp,
        "ti_s": ctrl.ti,
        "rate_hz": rate,
        "anti_windup": ctrl.anti_windup,
        "margins": loop_margins(ctrl, (0.0, 0.3, 0.6, 0.9)),
    }
    if args.plot:
        from ..plots.control import life_comparison_figure
        from ..simulation import simulate

        life_comparison_figure(simulate(usage), ad).savefig(args.plot, dpi=120)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        a, o = out["adaptive"], out["open_loop"]
        print(
            f"scenario {args.scenario}, D̄ feedback: {args.feedback}, "
            f"v_ref = {out['reference_mps']:.4f} m/s"
        )
        for name, r in (("open loop", o), ("adaptive ", a)):
            print(
                f"{name}: life {r['life_h']:.2f} h, distance {r['distance_km']:.1f} km "
                f"({r['distance_per_cycle_km']:.3f} km/cycle), energy {r['energy_kJ']:.0f} kJ, "
                f"RMS speed error {r['rms_error_mps']:.4f} m/s"
            )
        print(
            f"life ratio {out['life_ratio']:.3f}, "
            f"distance-per-cycle ratio {out['distance_ratio']:.4f}"
        )
        if "gain_fraction_of_true" in out:
            print(
                f"true-D̄ life ratio {out['true_feedback_life_ratio']:.3f}; the estimate keeps "
                f"{100 * out['gain_fraction_of_true']:.1f}% of that gain"
            )
    return 0

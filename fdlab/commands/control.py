"""``fdlab control``: the reliability-adaptive PI speed loop against the open loop."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from .._choices import CONTROL_SCENARIOS, FEEDBACKS, POLICY_KNOBS
from ._common import bounded_int, emit_json, finite_float

HELP = "reliability-adaptive PI speed loop: life and distance against the open loop"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Declare the options of ``fdlab control``."""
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
        help="adaptation: 'default' (soft starts, coast-rate stops with the motor on, 6%% "
        "speed and 30%% current derating), 'soft' (soft starts/stops only), 'none' (hard "
        "steps, no derating), 'switch-off' (default with I = 0 in the off phases), or "
        "NAME=VALUE[,NAME=VALUE...] over " + ", ".join(POLICY_KNOBS) + " on top of 'default'",
    )
    p.add_argument("--rate", default="100", metavar="HZ", help="controller rate [Hz] (default 100)")
    p.add_argument(
        "--crossover", default="2", metavar="RAD_S", help="design crossover [rad/s] (default 2)"
    )
    p.add_argument("--seed", default="0", metavar="N", help="noise / usage seed (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="save D̄ over life, open vs closed loop (PNG)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    """Run the study, print it (or its JSON) and save the plot."""
    from ..loop.comparison import control_study
    from ..loop.policy import policy_from_spec

    study = control_study(
        args.scenario,
        feedback=args.feedback,
        policy=policy_from_spec(args.derate),
        rate=finite_float(args.rate, "--rate"),
        crossover=finite_float(args.crossover, "--crossover"),
        rng=bounded_int(args.seed, "--seed", 0, 2**63 - 1),
        progress=not args.quiet and sys.stderr.isatty(),
    )
    out: dict[str, Any] = study.to_dict()
    if args.plot:
        from ..plots.control import life_comparison_figure

        cmp = study.comparison
        life_comparison_figure(cmp.open_loop, cmp.adaptive).savefig(args.plot, dpi=120)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
        return 0
    a, o = out["adaptive"], out["open_loop"]
    print(
        f"scenario {args.scenario}, D̄ feedback: {args.feedback}, "
        f"v_ref = {out['reference_mps']:.4f} m/s"
    )
    for name, r in (("open loop", o), ("adaptive ", a)):
        print(
            f"{name}: life {_num(r['life_h'], '.2f')} h, distance {r['distance_km']:.1f} km "
            f"({r['distance_per_cycle_km']:.3f} km/cycle), energy {r['energy_kJ']:.0f} kJ, "
            f"RMS speed error {r['rms_error_mps']:.4f} m/s, "
            f"off-phase current {r['off_phase_current_mean_A']:.1f} A"
        )
    print(
        f"life ratio {_num(out['life_ratio'], '.3f')}, "
        f"distance-per-cycle ratio {out['distance_ratio']:.4f}, "
        f"energy-per-km ratio {out['energy_ratio']:.4f}"
    )
    if "gain_fraction_of_true" in out:
        print(
            f"true-D̄ life ratio {_num(out['true_feedback_life_ratio'], '.3f')}; the estimate "
            f"keeps {_num(out['gain_fraction_of_true'], '.1%')} of that gain"
        )
    return 0


def _num(value: float | None, spec: str) -> str:
    return "n/a" if value is None else format(value, spec)

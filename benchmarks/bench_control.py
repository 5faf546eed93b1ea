"""The reliability-adaptive loop's figures: design, windup, whole lives, random usage, speed.

Run (from the repository root)::

    .venv/bin/python benchmarks/bench_control.py [--units N]

and it writes ``benchmarks/results/control.json`` (see ``benchmarks/_results.py``); the
README's control section quotes it through figure markers. Every life is one
:func:`fdlab.loop.compare_lives` on the paper's Fig. 10 duty cycle against the same
open-loop life; the presets are :data:`fdlab.loop.PRESETS`. The random-usage figures are
:func:`fdlab.loop.random_usage_study` over ``--units`` seeded units (``rng=2016``). The
benchmark asserts the design floors (life ≥ 3× the open loop at ≥ 97 % of its distance per
cycle and ≤ 1.05 of its energy per km, for the true-D̄ adaptive loop) before it writes.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import write_result

from fdlab import inputs, loop
from fdlab.simulation import simulate


def _row(cmp: loop.LoopComparison) -> dict[str, Any]:
    d = cmp.adaptive.to_dict()
    return {
        "life_h": d["life_h"],
        "distance_per_cycle_km": d["distance_per_cycle_km"],
        "life_ratio": cmp.life_ratio,
        "distance_ratio": cmp.distance_ratio,
        "energy_ratio": cmp.energy_ratio,
        "energy_per_km_kJ": d["energy_per_km_kJ"],
        "off_phase_current_mean_A": cmp.off_phase_current_mean,
        "off_phase_energy_fraction": cmp.adaptive.off_phase_energy / cmp.adaptive.energy,
        "sharp_wear_fraction": d["sharp_wear_fraction"],
        "cycles": d["cycles"],
        "wall_s": d["wall_s"],
    }


def _cycle_budget() -> dict[str, float]:
    """Wear of one open-loop Fig. 10 cycle: start (first 10 s), cruise, stop (solve_ivp)."""
    res = simulate(inputs.FIG10, t_end=10_010.0, t_eval=[0.0, 10.0, 10_000.0, 10_010.0])
    d = res.deterioration
    return {"start": d[1] - d[0], "cruise": d[2] - d[1], "stop": d[3] - d[2]}


def _off_phase(ctrl: loop.PIController) -> dict[str, float]:
    """One coast-rate off phase of the default policy from a settled cruise (new drive)."""
    from fdlab import model
    from fdlab.params import PAPER

    v0 = loop.nominal_speed()
    i0 = float(loop.steady_current(v0, PAPER.alpha0))
    w1, w2 = model.steady_state(i0, PAPER.alpha0, PAPER)
    st = loop.LoopState(float(w1), float(w2), 0.0, ctrl.bumpless_integral(i0, v0, v0), v0, i0)
    res = loop.sharp_stage(
        st,
        ctrl,
        target=0.0,
        duration=10.0,
        i_max=25.0,
        rate_up=0.1,
        rate_down=loop.coast_deceleration(v0),
    )
    return {
        "v_start_mps": v0,
        "v_end_mps": PAPER.r2 * res.state.omega_wheel,
        "current_mean_A": res.totals.mean_current,
        "wear": res.totals.wear,
    }


def _speed(ctrl: loop.PIController, n: int = 20_000) -> dict[str, float]:
    v0 = loop.nominal_speed()
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        loop.sharp_stage(
            loop.LoopState(),
            ctrl,
            target=v0,
            duration=n * ctrl.dt,
            i_max=25.0,
            rate_up=0.1,
            rate_down=1.0,
        )
        best = min(best, time.perf_counter() - t0)
    return {"sharp_stage_samples_per_s": n / best}


def main(argv: list[str] | None = None) -> int:
    """Measure every figure, assert the floors and write the result file."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--units", type=int, default=10, help="random-usage units (default 10)")
    args = ap.parse_args(argv)
    figures: dict[str, Any] = {"load_avg_at_start": list(os.getloadavg())}
    ctrl = loop.design_pi()
    margins = loop.loop_margins(ctrl, (0.0, 0.9))
    figures["design"] = {
        "kp_A_per_mps": ctrl.kp,
        "ti_s": ctrl.ti,
        "phase_margin_new_deg": margins[0]["phase_margin_deg"],
        "phase_margin_worn_deg": margins[1]["phase_margin_deg"],
        "worn_dbar": margins[1]["dbar"],
    }
    demo = loop.windup_demo(ctrl)
    figures["windup"] = {
        m: {"integral_peak_A": demo.integral_peak(m), "overshoot_pct": 100 * demo.overshoot(m)}
        for m in demo.records
    }
    figures["cycle_wear"] = _cycle_budget()
    figures["off_phase"] = _off_phase(ctrl)
    usage = inputs.FIG10
    ol = loop.open_loop_life(usage)
    od = ol.to_dict()
    figures["open_loop"] = {
        "life_h": od["life_h"],
        "distance_per_cycle_km": od["distance_per_cycle_km"],
        "energy_per_km_kJ": od["energy_per_km_kJ"],
        "wall_s": od["wall_s"],
    }
    lives: dict[str, Any] = {}
    for name, policy in loop.PRESETS.items():
        cmp = loop.compare_lives(usage, ctrl, policy, open_loop=ol)
        lives[name] = _row(cmp)
        print(f"{name:12s} {lives[name]['life_h']:7.2f} h  ×{lives[name]['life_ratio']:.3f}")
        if name == "default":
            default = cmp
    stop = loop.SOFT_ONLY.with_values(decel=0.6)
    lives["stop_in_pause"] = _row(loop.compare_lives(usage, ctrl, stop, open_loop=ol))
    est = loop.compare_lives(usage, ctrl, feedback="estimated", rng=0, open_loop=ol)
    lives["estimated"] = _row(est)
    study = loop.ControlStudy(
        "paper-square", "estimated", loop.DEFAULT_POLICY, ctrl, (), est, default.adaptive
    )
    lives["estimated"]["gain_fraction_of_true"] = study.gain_fraction_of_true
    figures["lives"] = lives
    d = lives["default"]
    assert d["life_ratio"] >= 3.0 and d["distance_ratio"] >= 0.97 and d["energy_ratio"] <= 1.05
    ru = loop.random_usage_study(ctrl, n_units=args.units, rng=2016)
    figures["random_usage"] = {"rng": 2016, **ru.to_dict()}
    figures["speed"] = _speed(ctrl)
    path = write_result("control", figures)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Speed of the closed-loop studies (fdlab.loop).

Run: ``python benchmarks/bench_control.py``. Prints wall-clock figures; no assertions.
"""

from __future__ import annotations

import time

from fdlab import inputs, loop
from fdlab.params import PAPER


def timed(label: str, fn, repeat: int = 1):
    best = float("inf")
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    print(f"{label:58s} {best:8.3f} s")
    return out, best


def main() -> None:
    usage = inputs.square(20.0, 10000.0, 10.0)
    pi, _ = timed("design_pi (brentq on python-control frequency response)", loop.design_pi, 3)
    timed("loop_margins at 4 points (sampled loop, frd)", lambda: loop.loop_margins(pi), 3)
    v0 = loop.nominal_speed()
    n = 20000
    _, t = timed(
        f"sharp_stage: {n} controller samples (200 s at 100 Hz)",
        lambda: loop.sharp_stage(
            loop.LoopState(),
            pi,
            PAPER,
            target=v0,
            duration=n * pi.dt,
            i_max=25.0,
            rate_up=0.1,
            rate_down=1.0,
        ),
        3,
    )
    rate = n / t
    print(
        f"  → {rate:,.0f} samples/s; a fully sampled 300-h life at 100 Hz would take "
        f"{300 * 3600 * 100 / rate / 60:.0f} min"
    )
    ol, _ = timed(
        "open-loop life (fdlab.simulate), paper-square", lambda: loop.open_loop_life(usage), 3
    )
    ad, _ = timed(
        "closed-loop life, true D̄ (default policy)",
        lambda: loop.closed_loop_life(usage, pi, loop.DEFAULT_POLICY),
        3,
    )
    est, _ = timed(
        "closed-loop life, UKF-estimated D̄ (default policy)",
        lambda: loop.closed_loop_life(usage, pi, loop.DEFAULT_POLICY, feedback="estimated", seed=1),
    )
    print(
        f"  lives: open {ol.life_h:.2f} h, adaptive {ad.life_h:.2f} h "
        f"({ad.life_h / ol.life_h:.3f}×, "
        f"distance {ad.distance_per_cycle_km / ol.distance_per_cycle_km:.4f}), estimated "
        f"{est.life_h:.2f} h ({est.life_h / ol.life_h:.3f}×); {ad.cycles} cycles"
    )


if __name__ == "__main__":
    main()

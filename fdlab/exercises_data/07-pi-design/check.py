"""Checks of exercise 07a: the student's PI gains are judged on the closed loop with
python-control (control.margin, control.step_info) at three wear levels, against a
plant built here from fdlab's parameters, not on the gains themselves."""

import math

import control as ct
import numpy as np

from fdlab.checker import api
from fdlab.checker.cases import random_params

WEAR = (0.0, 0.5, 0.8)
PM_MIN_DEG = 60.0
OVERSHOOT_MAX = 5.0
SETTLING_MAX_S = 0.5


def plant(dbar, p):
    a = float(p.alpha(dbar * p.d_max))
    A = [
        [-(p.B1 + a * p.r1**2) / p.J1, a * p.r1 * p.r2 / p.J1],
        [a * p.r1 * p.r2 / p.J2, -(p.B2 + a * p.r2**2) / p.J2],
    ]
    return ct.ss2tf(ct.ss(A, [[p.Km / p.J1], [0.0]], [[0.0, 1.0]], [[0.0]]))


def probe(rng, ref):
    other = random_params(rng, spread=0.15)
    calls = [
        api.Call(f"paper{k}", "design_pi", (d, api.params_token(ref.PAPER)), meta=(d, ref.PAPER))
        for k, d in enumerate(WEAR)
    ]
    dbar = float(rng.uniform(0, 0.8))
    calls.append(
        api.Call("other", "design_pi", (dbar, api.params_token(other)), meta=(dbar, other))
    )
    return calls


def performance(kp, ki, dbar, p):
    """(phase margin [deg], overshoot [%], 2 % settling time [s]) of the unity loop."""
    L = ct.tf([kp, ki], [1.0, 0.0]) * plant(dbar, p)
    _gm, pm, _wg, _wp = ct.margin(L)
    T = ct.feedback(L, 1)
    if np.any(np.real(ct.poles(T)) >= 0):
        return pm, math.inf, math.inf
    info = ct.step_info(T, SettlingTimeThreshold=0.02)
    return pm, info["Overshoot"], info["SettlingTime"]


def evaluate(calls, results, ref):
    meta = {c.key: c.meta for c in calls}
    cache = {}

    def perf(key):
        if key not in cache:
            gains = api.as_array(results.value(key), (2,), "design_pi()")
            kp, ki = (float(v.real) for v in gains)
            if not (math.isfinite(kp) and math.isfinite(ki) and kp > 0 and ki > 0):
                raise api.Mismatch("kp and ki must be finite and > 0")
            cache[key] = performance(kp, ki, *meta[key])
        return cache[key]

    keys = [c.key for c in calls]

    def spec(index, limit, better):
        def test():
            bad = [f"D̄ = {meta[k][0]:.2g}" for k in keys if not better(perf(k)[index], limit)]
            return True if not bad else f"not met at {', '.join(bad)}"

        return test

    return [
        api.check(
            f"phase margin ≥ {PM_MIN_DEG:g}° (control.margin)",
            3,
            results,
            spec(0, PM_MIN_DEG, lambda v, lim: math.isfinite(v) and v >= lim),
            "the loop is not robust enough: lower the crossover (smaller kp) or move the PI zero",
        ),
        api.check(
            f"step overshoot ≤ {OVERSHOOT_MAX:g} % (control.step_info)",
            3,
            results,
            spec(1, OVERSHOOT_MAX, lambda v, lim: v <= lim),
            "too much overshoot: is the PI zero on the slow pole, and is the "
            "closed loop damped (ζ ≈ 0.7-0.9)?",
        ),
        api.check(
            f"2 % settling time ≤ {SETTLING_MAX_S:g} s (control.step_info)",
            3,
            results,
            spec(2, SETTLING_MAX_S, lambda v, lim: v <= lim),
            "too slow: a PI zero far from the slow pole leaves a slow tail; a small "
            "kp gives a slow loop",
        ),
    ]

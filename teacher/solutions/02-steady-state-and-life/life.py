"""Reference solution of exercise 02 (the self-test checks that it passes)."""

import numpy as np
from scipy.integrate import quad


def steady_speeds(current, alpha, params):
    p = params
    a = np.array(
        [
            [p.B1 + alpha * p.r1**2, -alpha * p.r1 * p.r2],
            [-alpha * p.r1 * p.r2, p.B2 + alpha * p.r2**2],
        ]
    )
    w1, w2 = np.linalg.solve(a, [p.Km * current, 0.0])
    return w1, w2


def steady_slip(current, alpha, params):
    w1, w2 = steady_speeds(current, alpha, params)
    return params.r1 * w1 - params.r2 * w2


def quasi_steady_life_h(current, params, threshold=0.99):
    def rate(d):
        alpha = params.alpha(d)
        return params.c * alpha * steady_slip(current, alpha, params) ** 2

    seconds, _ = quad(lambda d: 1.0 / rate(d), 0.0, threshold * params.d_max, limit=200)
    return seconds / 3600.0


ANSWER_SHARP_STAGES = """
Step: the quadrature assumes the mechanics sit on the slow manifold from t = 0. The real
start-up is a sharp stage: for about a second the roller spins up against a wheel at
rest, the slip is large and the contact wears much more than in cruising; the integral
misses that start-up wear, so it lives a little longer than the full simulation (a few
hours out of 300).
Duty cycle: every stop and every restart is such a sharp stage (the wheel coasts down,
then has to be re-accelerated through the contact). Their wear is roughly independent of
the on-time, so with a start and a stop every 10 010 s they add up to most of the wear
and the life falls about threefold. The quasi-steady integral only integrates the smooth
rate c·α·Δv*² on the slow manifold: it has no term for the transients between
manifolds, so it cannot see this wear (notebook 02 adds it by hand as a sharp-stage
increment per cycle).
"""

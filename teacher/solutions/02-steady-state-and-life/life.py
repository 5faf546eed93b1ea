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

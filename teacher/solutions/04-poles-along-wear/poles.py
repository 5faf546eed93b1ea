"""Reference solution of exercise 04 (the self-test checks that it passes)."""

import numpy as np


def operating_point(current, dbar, params):
    p = params
    d = dbar * p.d_max
    a = p.alpha(d)
    m = np.array([[p.B1 + a * p.r1**2, -a * p.r1 * p.r2], [-a * p.r1 * p.r2, p.B2 + a * p.r2**2]])
    w1, w2 = np.linalg.solve(m, [p.Km * current, 0.0])
    return np.array([w1, w2, d])


def jacobian(state, params):
    p = params
    w1, w2, d = state
    a = p.alpha(d)
    da = -p.wear.m
    dv = p.r1 * w1 - p.r2 * w2
    return np.array(
        [
            [-(p.B1 + a * p.r1**2) / p.J1, a * p.r1 * p.r2 / p.J1, -p.r1 * da * dv / p.J1],
            [a * p.r1 * p.r2 / p.J2, -(p.B2 + a * p.r2**2) / p.J2, p.r2 * da * dv / p.J2],
            [2 * p.c * a * dv * p.r1, -2 * p.c * a * dv * p.r2, p.c * da * dv**2],
        ]
    )


def poles(current, dbar, params):
    return np.linalg.eigvals(jacobian(operating_point(current, dbar, params), params))

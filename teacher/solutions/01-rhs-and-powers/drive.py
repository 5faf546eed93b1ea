"""Reference solution of exercise 01 (the self-test checks that it passes)."""

import numpy as np


def rhs(state, current, params):
    w1, w2, d = state
    p = params
    alpha = p.alpha(d)
    slip = p.r1 * w1 - p.r2 * w2
    dw1 = (p.Km * current - p.r1 * alpha * slip - p.B1 * w1) / p.J1
    dw2 = (p.r2 * alpha * slip - p.B2 * w2) / p.J2
    dd = p.c * alpha * slip**2
    return np.array([dw1, dw2, dd])


def powers(state, current, params):
    w1, w2, d = state
    p = params
    alpha = p.alpha(d)
    slip = p.r1 * w1 - p.r2 * w2
    force = alpha * slip
    return {
        "motor": p.Km * current * w1,
        "load": force * p.r1 * w1,
        "load_wheel": force * p.r2 * w2,
        "damping_motor": p.B1 * w1**2,
        "damping_wheel": p.B2 * w2**2,
        "contact": alpha * slip**2,
    }

"""Reference solution of exercise 03 (the self-test checks that it passes)."""

import numpy as np


def sample_parameters(n, rng):
    m = rng.normal(0.01, 0.001, size=n)
    b = rng.normal(10.0, 1.0, size=n)
    return m, b


def failure_times_h(m, b, current, params, threshold=0.99):
    p = params
    m = np.asarray(m, dtype=float)
    b = np.asarray(b, dtype=float)
    P = p.B1 * p.B2
    S = p.B1 * p.r2**2 + p.B2 * p.r1**2
    K = p.Km * current * p.r1 * p.B2
    a_th = b * (1.0 - threshold)
    integral = P**2 * np.log(b / a_th) + 2 * P * S * (b - a_th) + S**2 / 2 * (b**2 - a_th**2)
    return integral / (m * p.c * K**2) / 3600.0


def empirical_reliability(failure_times_h, t_h):
    times = np.sort(np.asarray(failure_times_h, dtype=float))
    t = np.asarray(t_h, dtype=float)
    failed = np.searchsorted(times, t, side="right")
    return (times.size - failed) / times.size

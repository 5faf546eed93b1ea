"""Reference solution of exercise 05 (scalar Kalman step) (the self-test checks that it passes)."""

import math

import numpy as np


def kalman_predict(x, P, q):
    return x, P + q


def kalman_update(x, P, z, r):
    gain = P / (P + r)
    return x + gain * (z - x), (1.0 - gain) * P


def kalman_filter(z, x0, P0, q, r):
    z = np.asarray(z, dtype=float)
    xs, Ps = np.empty_like(z), np.empty_like(z)
    x, P = x0, P0
    for k, reading in enumerate(z):
        x, P = kalman_update(*kalman_predict(x, P, q), reading, r)
        xs[k], Ps[k] = x, P
    return xs, Ps


def steady_state_gain(q, r):
    prior = 0.5 * (q + math.sqrt(q * q + 4.0 * q * r))
    return prior / (prior + r)

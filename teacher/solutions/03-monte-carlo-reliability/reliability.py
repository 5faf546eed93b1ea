"""Reference solution of exercise 03 (the self-test checks that it passes)."""

import math

import numpy as np


def sample_parameters(n, rng):
    m = rng.normal(0.01, 0.001, size=n)
    b = rng.normal(10.0, 1.0, size=n)
    return m, b


def unit_parameters(seed, n):
    m, b = np.empty(n), np.empty(n)
    for k, child in enumerate(np.random.SeedSequence(seed).spawn(n)):
        rng = np.random.default_rng(child)
        m[k] = rng.normal(0.01, 0.001)
        b[k] = rng.normal(10.0, 1.0)
    return m, b


def empirical_reliability(failure_times_h, t_h):
    times = np.sort(np.asarray(failure_times_h, dtype=float))
    t = np.asarray(t_h, dtype=float)
    failed = np.searchsorted(times, t, side="right")
    return 1.0 - failed / times.size


def reliability_band(failure_times_h, t_h, confidence=0.95):
    r = empirical_reliability(failure_times_h, t_h)
    n = np.asarray(failure_times_h).size
    eps = math.sqrt(math.log(2.0 / (1.0 - confidence)) / (2.0 * n))
    return np.clip(r - eps, 0.0, 1.0), np.clip(r + eps, 0.0, 1.0)


ANSWER_SEEDING = """
One generator in a loop: unit k's numbers are whatever the generator produces after all
the draws made before it, so they depend on the order in which the units are processed.
Split the loop over workers (or change the chunk size, or add a unit in the middle) and
every unit after the split gets different parameters: a parallel run no longer reproduces
the serial one, and sharing one generator between processes is not even possible.
seed + k: the streams are reproducible, but neighbouring integer seeds are not designed to
give independent streams, and two studies seeded 1 and 2 share all but one of their units.
SeedSequence(seed).spawn(n) gives unit k a stream identified by (seed, k) alone, mixed so
that the children are statistically independent: the same seed gives the same fleet in any
order, on any number of workers, and unit k does not change when more units are added.
"""

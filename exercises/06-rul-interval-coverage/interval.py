"""Exercise 06: a Monte Carlo interval for the remaining useful life, and its coverage.

Fill in every TODO, then run ``fdlab check 06-rul-interval``.

A filter has tracked a unit for a while: it estimates the present contact coefficient α
and the wear slope m·c (the product is what the speeds can tell), each with a standard
deviation. ``estimate`` is a dict with the keys ``alpha`` [N·s/m], ``alpha_sd``, ``mc``
[N·s/m per unit of D] and ``mc_sd``; the unit runs on at a constant ``current`` [A].
The remaining life of a unit whose α and m·c are known is ``rul_h`` below.
"""

# Scaffolding: some names below are for you to use.
# ruff: noqa: F401, F841

import numpy as np


def rul_h(alpha, mc, current, params, threshold=0.99):
    """Quasi-steady remaining life [h] from contact coefficient ``alpha`` to failure.

    Written for you (exercise 02's integral in closed form, from the present α down to
    α = b·(1 − threshold)); vectorised over ``alpha`` and ``mc``.
    """
    p = params
    P = p.B1 * p.B2
    S = p.B1 * p.r2**2 + p.B2 * p.r1**2
    K = p.Km * current * p.r1 * p.B2
    hi = np.asarray(alpha, dtype=float)
    lo = p.wear.b * (1.0 - threshold)
    integral = P**2 * np.log(hi / lo) + 2 * P * S * (hi - lo) + S**2 / 2 * (hi**2 - lo**2)
    return integral / (np.asarray(mc, dtype=float) * K**2) / 3600.0


def rul_samples(estimate, current, params, n, rng):
    """``n`` samples of the RUL [h]: α ~ N(alpha, alpha_sd²) and m·c ~ N(mc, mc_sd²),
    independent, drawn from ``rng``, each pushed through ``rul_h``."""
    # TODO
    return np.zeros(n)


def rul_interval(samples, level=0.9):
    """The equal-tailed interval (lo, hi) holding a share ``level`` of the samples:
    their (1 − level)/2 and (1 + level)/2 quantiles (numpy's default method)."""
    # TODO
    return 0.0, 0.0


def coverage(lower, upper, truths):
    """The share of the cases whose true value lies in its interval [lower, upper]
    (three arrays of the same shape, one case per element)."""
    # TODO
    return 0.0


def coverage_study(truth, current, params, n_units, n_samples, level, rng):
    """How often does the interval hold the truth? ``truth`` has the keys of an estimate:
    the true ``alpha`` and ``mc`` of the unit, and the standard deviations with which a
    filter estimates them.

    For each of ``n_units`` repetitions: the filter's estimate is the truth plus normal
    errors of those standard deviations; build the interval of ``n_samples`` RUL samples
    from that estimate; count whether the true RUL lies in it. Return the share.
    """
    # TODO
    return 1.0


# Written question (graded by your teacher, not by fdlab check): see README.md.
ANSWER_COVERAGE = """
"""

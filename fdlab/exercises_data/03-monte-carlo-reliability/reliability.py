"""Exercise 03: a Monte Carlo study of the life with internal randomness (Section 2.4).

Fill in every TODO, then run ``fdlab check 03-monte-carlo-reliability``.
"""

# Scaffolding: some names below are for you to use.
# ruff: noqa: F401, F841

import math

import numpy as np


def sample_parameters(n, rng):
    """Draw ``n`` drives: m ~ N(0.01, 0.001²) and b ~ N(10, 1²), independent (Fig. 12).

    Parameters
    ----------
    n : int
    rng : numpy.random.Generator
        Use it for every random draw (no global seeding), so a seed reproduces the study.

    Returns
    -------
    (m, b) : two numpy arrays of shape (n,)
    """
    # TODO
    m = np.zeros(n)
    b = np.zeros(n)
    return m, b


def unit_parameters(seed, n):
    """The same law, drawn so that a parallel study gives the same fleet as a serial one.

    Unit k gets its own generator, ``numpy.random.default_rng(child_k)`` with
    ``child_k = numpy.random.SeedSequence(seed).spawn(n)[k]``, and draws first its m,
    then its b from it. Returns ``(m, b)``, two arrays of shape (n,).
    """
    # TODO
    return np.zeros(n), np.zeros(n)


def empirical_reliability(failure_times_h, t_h):
    """Empirical reliability R(t) = (number of failure times > t) / (number of samples).

    ``t_h`` is an array of times [h]; return an array of the same shape.
    """
    # TODO
    return np.ones_like(np.asarray(t_h, dtype=float))


def reliability_band(failure_times_h, t_h, confidence=0.95):
    """A band (lower, upper) that holds the true R(t) at every t at once with probability
    at least ``confidence``: the Dvoretzky-Kiefer-Wolfowitz band R(t) ± ε, with
    ε = sqrt(ln(2 / (1 − confidence)) / (2·n)) for n failure times, clipped to [0, 1].

    Returns two arrays of the shape of ``t_h``.
    """
    # TODO
    t = np.asarray(t_h, dtype=float)
    return np.zeros_like(t), np.ones_like(t)


# Written question (graded by your teacher, not by fdlab check): see README.md.
ANSWER_SEEDING = """
"""

"""Exercise 03: a Monte Carlo study of the life with internal randomness (Section 2.4).

Fill in every TODO, then run ``fdlab check 03-monte-carlo-reliability``.
"""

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


def failure_times_h(m, b, current, params, threshold=0.99):
    """Quasi-steady life [h] of each drive (m[k], b[k]) under a constant ``current``.

    Vectorise: m and b are arrays. With Δv* = Km·I·r1·B2 / (B1·B2 + α·S),
    S = B1·r2² + B2·r1², the rate dα/dt = −m·c·α·Δv*² integrates in closed form
    (or use your exercise 02 per drive).
    """
    m = np.asarray(m, dtype=float)
    b = np.asarray(b, dtype=float)
    # TODO
    return np.zeros_like(m)


def empirical_reliability(failure_times_h, t_h):
    """Empirical reliability R(t) = (number of failure times > t) / (number of samples).

    ``t_h`` is an array of times [h]; return an array of the same shape.
    """
    # TODO
    return np.ones_like(np.asarray(t_h, dtype=float))

"""Exercise 05 (first step): a scalar Kalman filter for the contact coefficient, by hand.

Fill in every TODO, then run ``fdlab check 05-scalar``.

The state is α [N·s/m], modelled as a random walk: between two start-ups it changes by a
random step of variance ``q``. At every start-up the paper's direct estimator (eq. 24)
gives a reading z = α + noise of variance ``r``. ``x`` is the estimate of α, ``P`` its
variance. Write it without filterpy: the checker compares with filterpy.
"""

# Scaffolding: some names below are for you to use.
# ruff: noqa: F401, F841

import math

import numpy as np


def kalman_predict(x, P, q):
    """One prediction of the random walk: returns (x⁻, P⁻)."""
    # TODO
    return x, P


def kalman_update(x, P, z, r):
    """One update with the reading z of variance r: returns (x⁺, P⁺)."""
    # TODO: the gain K = P / (P + r) weighs the reading against the prediction
    return x, P


def kalman_filter(z, x0, P0, q, r):
    """Run predict-then-update over the readings ``z`` (an array), starting from (x0, P0).

    Returns two arrays of the shape of ``z``: the estimate and its variance after each
    update.
    """
    # TODO
    z = np.asarray(z, dtype=float)
    return np.full_like(z, x0), np.full_like(z, P0)


def steady_state_gain(q, r):
    """The gain K∞ the filter settles to, from the fixed point of P⁻ (scalar Riccati)."""
    # TODO: at the fixed point, P⁻ = P⁺ + q with P⁺ = (1 − K)·P⁻ and K = P⁻ / (P⁻ + r)
    return 0.0

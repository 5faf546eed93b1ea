"""Exercise 01: the right-hand side of the drive and the Table 2 powers.

Fill in every TODO, then run ``fdlab check 01-rhs-and-powers``.
``params`` is an ``fdlab.params.DriveParams``: use ``params.B1``, ``params.r1``, ...
and ``params.alpha(D)`` for the contact coefficient α(D) (eq. 15).
"""

# Scaffolding: some names below are for you to use.
# ruff: noqa: F401, F841

import numpy as np


def rhs(state, current, params):
    """Time derivative of the state (eqs. 4, 5 and 14).

    Parameters
    ----------
    state : array_like, shape (3,)
        ω1 [rad/s], ω2 [rad/s], D [–].
    current : float
        Motor current I [A].
    params : fdlab.params.DriveParams

    Returns
    -------
    numpy.ndarray, shape (3,)
        (dω1/dt [rad/s²], dω2/dt [rad/s²], dD/dt [1/s]).
    """
    w1, w2, d = state
    alpha = params.alpha(d)
    slip = 0.0  # TODO: slip speed Δv = v1 − v2 [m/s] (eq. 1)
    dw1 = 0.0  # TODO: eq. 4 solved for dω1/dt
    dw2 = 0.0  # TODO: eq. 5 solved for dω2/dt
    dd = 0.0  # TODO: eq. 14, dD/dt = c·α·Δv²
    return np.array([dw1, dw2, dd])


def powers(state, current, params):
    """The powers of Table 2 [W] at one state.

    Returns
    -------
    dict
        ``motor`` (Km·I·ω1), ``load`` (TL·ω1), ``load_wheel`` (TL*·ω2),
        ``damping_motor`` (B1·ω1²), ``damping_wheel`` (B2·ω2²), ``contact`` (α·Δv²).
    """
    w1, w2, d = state
    # TODO: compute each power from the state, the current and the parameters
    return {
        "motor": 0.0,
        "load": 0.0,
        "load_wheel": 0.0,
        "damping_motor": 0.0,
        "damping_wheel": 0.0,
        "contact": 0.0,
    }

"""Exercise 04: the operating point, the Jacobian and the poles along the wear path.

Fill in every TODO, then run ``fdlab check 04-poles-along-wear``.
State x = (ω1, ω2, D), input I (eqs. 31-33). ``params`` is an fdlab DriveParams.
"""

import numpy as np


def operating_point(current, dbar, params):
    """The quasi-steady point (ω1*, ω2*, D) at current I and normalised wear D̄.

    D = D̄·Dmax is frozen; ω1*, ω2* make dω1/dt = dω2/dt = 0 (eqs. 4-5) at α(D).
    Returns a numpy array of shape (3,).
    """
    # TODO
    return np.zeros(3)


def jacobian(state, params):
    """∂f/∂x of the right-hand side (eqs. 4, 5, 14) at ``state``, shape (3, 3).

    Differentiate by hand. α = b − m·D, so ∂α/∂D = −m; Δv = r1·ω1 − r2·ω2.
    """
    # TODO
    return np.zeros((3, 3))


def poles(current, dbar, params):
    """Eigenvalues of the Jacobian at the operating point (three, possibly complex)."""
    # TODO
    return np.zeros(3)

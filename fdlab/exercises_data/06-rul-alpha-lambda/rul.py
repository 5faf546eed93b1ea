"""Exercise 06: a remaining-useful-life (RUL) point estimate and the α-λ metric.

Fill in every TODO, then run ``fdlab check 06-rul-alpha-lambda``.
"""

import numpy as np


def rul_h(dbar, current, params, threshold=0.99):
    """Quasi-steady RUL [h]: time for D̄ to grow from ``dbar`` to ``threshold``.

    Same reduced model as exercise 02 (dD/dt = c·α·Δv*² with the steady slip), but
    starting from the present wear D = dbar·Dmax. Returns 0 if dbar ≥ threshold.
    """
    # TODO
    return 0.0


def alpha_bounds(times_h, eol_h, alpha):
    """The α-cone around the true RUL: ((1 − α)·(EOL − t), (1 + α)·(EOL − t)).

    ``times_h`` is an array; return two arrays of its shape.
    """
    times_h = np.asarray(times_h, dtype=float)
    # TODO
    return np.zeros_like(times_h), np.zeros_like(times_h)


def alpha_lambda(times_h, rul_pred_h, eol_h, alpha=0.2, lam=0.5):
    """True iff the prediction at t_λ = t0 + λ·(EOL − t0) lies inside the α-cone.

    t0 = times_h[0]; the predicted RUL at t_λ is the linear interpolation of
    ``rul_pred_h`` (given at ``times_h``, increasing); the true RUL at t_λ is EOL − t_λ.
    """
    # TODO
    return False

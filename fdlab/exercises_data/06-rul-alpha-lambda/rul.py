"""Exercise 06: grade a history of remaining-useful-life (RUL) predictions.

Fill in every TODO, then run ``fdlab check 06-rul-alpha-lambda``.

Every function receives the times of the predictions ``times_h`` (increasing) [h], the
predicted RUL at each of them ``rul_pred_h`` [h] and the true end of life ``eol_h`` [h],
so the true RUL at time t is ``eol_h − t``. ε is the half-width of the accuracy cone, a
fraction of the true RUL (α in Saxena et al., called ε here so as not to be confused
with the contact coefficient α).
"""

# Scaffolding: some names below are for you to use.
# ruff: noqa: F401, F841

import numpy as np


def accuracy_cone(times_h, eol_h, epsilon):
    """The ε-cone around the true RUL: ((1 − ε)·(EOL − t), (1 + ε)·(EOL − t)).

    ``times_h`` is an array; return two arrays of its shape.
    """
    times_h = np.asarray(times_h, dtype=float)
    # TODO
    return np.zeros_like(times_h), np.zeros_like(times_h)


def alpha_lambda(times_h, rul_pred_h, eol_h, epsilon=0.2, lam=0.5):
    """True iff the prediction in force at t_λ lies inside the ε-cone.

    t_λ = t_P + λ·(EOL − t_P), with t_P = times_h[0] the first prediction. The prediction
    in force at t_λ is the last one made at or before t_λ, made at t_k; it is inside when
    |RUL_k − (EOL − t_k)| ≤ ε·(EOL − t_k).
    """
    # TODO
    return False


def prognostic_horizon(times_h, rul_pred_h, eol_h, epsilon=0.05):
    """EOL − t_i [h] for the first prediction t_i from which every prediction stays within
    ±ε·EOL of the true RUL (the bound is a fraction of the whole life here, not of the
    RUL); 0 if even the last prediction is outside."""
    # TODO
    return 0.0


def relative_accuracy(times_h, rul_pred_h, eol_h):
    """RA = 1 − |RUL* − RUL| / RUL* at every prediction, RUL* = EOL − t (an array)."""
    # TODO
    return np.zeros_like(np.asarray(times_h, dtype=float))

"""Prognostic metrics of a sequence of RUL predictions (Saxena et al. 2010).

* :func:`alpha_lambda`: α-λ accuracy, is the RUL at ``t_λ = t_P + λ·(EOL − t_P)`` within
  ``±α·RUL*``?
* :func:`prognostic_horizon`: ``EOL − t`` from the first prediction after which every
  prediction stays within ``±α·EOL`` of the true RUL (α = 5 % by default);
* :func:`relative_accuracy`: ``RA = 1 − |RUL* − RUL|/RUL*``;
* :func:`interval_coverage`: does the prediction interval at ``t_λ`` contain ``RUL*``?

Times in seconds, except the ``*_h`` keys of :func:`alpha_lambda` (hours).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["alpha_lambda", "interval_coverage", "prognostic_horizon", "relative_accuracy"]

Array = NDArray[np.float64]


def _lambda_index(t: Array, eol: float, lam: float) -> int:
    """Index of the last prediction made at or before ``t_λ = t_P + λ(EOL − t_P)``."""
    t_l = float(t[0]) + lam * (eol - float(t[0]))
    return max(int(np.searchsorted(t, t_l, side="right") - 1), 0)


def interval_coverage(
    t: ArrayLike,
    lo: ArrayLike,
    hi: ArrayLike,
    eol: float,
    lambdas: tuple[float, ...] = (0.25, 0.5, 0.75),
) -> list[bool]:
    """Whether ``lo ≤ RUL* ≤ hi`` for the prediction used at each ``t_λ`` (as :func:`alpha_lambda`).

    Parameters
    ----------
    t : array_like (K,)
        Prediction times [s], increasing.
    lo, hi : array_like (K,)
        Interval bounds of each prediction [s].
    eol : float
        True end of life [s].
    lambdas : tuple of float
        Fractions of the prediction window ``[t_P, EOL]``.
    """
    t = np.asarray(t, dtype=float)
    lo_a, hi_a = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    out = []
    for lam in lambdas:
        k = _lambda_index(t, eol, lam)
        truth = eol - t[k]
        out.append(bool(lo_a[k] <= truth <= hi_a[k]))
    return out


def alpha_lambda(
    t: ArrayLike,
    rul: ArrayLike,
    eol: float,
    alpha: float = 0.2,
    lambdas: tuple[float, ...] = (0.25, 0.5, 0.75),
) -> dict[str, object]:
    """Judge α-λ accuracy: at ``t_λ = t_P + λ(EOL − t_P)``, is the RUL within ``±α·RUL*``.

    The prediction used at ``t_λ`` is the last one made at or before ``t_λ``; it is
    compared with the true RUL at its own time. ``t_P`` is the first prediction time.
    Returns ``alpha``, ``lambdas``, ``t_lambda_h``, ``rul_true_h``, ``rul_pred_h``,
    ``pass`` (list of bools) and ``relative_accuracy``.
    """
    t = np.asarray(t, dtype=float)
    r = np.asarray(rul, dtype=float)
    t_p = float(t[0])
    out: dict[str, list] = {
        "t_lambda_h": [],
        "rul_true_h": [],
        "rul_pred_h": [],
        "pass": [],
        "relative_accuracy": [],
    }
    for lam in lambdas:
        t_l = t_p + lam * (eol - t_p)
        k = _lambda_index(t, eol, lam)
        truth = eol - t[k]
        ok = abs(r[k] - truth) <= alpha * truth
        out["t_lambda_h"].append(t_l / 3600.0)
        out["rul_true_h"].append(truth / 3600.0)
        out["rul_pred_h"].append(r[k] / 3600.0)
        out["pass"].append(bool(ok))
        out["relative_accuracy"].append(float(1.0 - abs(truth - r[k]) / truth))
    res: dict[str, object] = {"alpha": alpha, "lambdas": list(lambdas), **out}
    return res


def prognostic_horizon(t: ArrayLike, rul: ArrayLike, eol: float, alpha: float = 0.05) -> float:
    """``EOL − t_i`` [s] for the first prediction t_i after which all stay within ±α·EOL.

    0 if even the last prediction is outside the bound.
    """
    t = np.asarray(t, dtype=float)
    r = np.asarray(rul, dtype=float)
    inside = np.abs(r - (eol - t)) <= alpha * eol
    if not inside[-1]:
        return 0.0
    # last index that is outside; the horizon starts right after it
    bad = np.nonzero(~inside)[0]
    i = 0 if bad.size == 0 else int(bad[-1]) + 1
    return float(eol - t[i])


def relative_accuracy(t: ArrayLike, rul: ArrayLike, eol: float) -> Array:
    """``RA = 1 − |RUL* − RUL|/RUL*`` at every prediction (RUL* = EOL − t)."""
    t = np.asarray(t, dtype=float)
    truth = eol - t
    return 1.0 - np.abs(truth - np.asarray(rul, dtype=float)) / truth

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

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._docs import fill_doc

__all__ = [
    "AlphaLambda",
    "alpha_lambda",
    "interval_coverage",
    "prognostic_horizon",
    "relative_accuracy",
    "lambda_index",
]

Array = NDArray[np.float64]


def lambda_index(t: Array, eol: float, lam: float) -> int:
    """Index of the last prediction made at or before ``t_λ = t_P + λ(EOL − t_P)``.

    The prediction that α-λ and the interval coverage judge at λ.

    Parameters
    ----------
    t : ndarray (n,)
        Prediction times, increasing [s]; ``t_P = t[0]``.
    eol : float
        True end of life [s].
    lam : float
        Fraction of the prediction window [–].

    Returns
    -------
    int
        Index into ``t``.
    """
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
        k = lambda_index(t, eol, lam)
        truth = eol - t[k]
        out.append(bool(lo_a[k] <= truth <= hi_a[k]))
    return out


@dataclass(frozen=True)
class AlphaLambda:
    """α-λ accuracy of a sequence of RUL predictions (:func:`alpha_lambda`).

    Seconds inside; :meth:`to_dict` gives hours in its ``_h`` keys.

    Attributes
    ----------
    alpha : float
        Half-width of the cone relative to the true RUL [–].
    lambdas : tuple of float
        Fractions of the prediction window ``[t_P, EOL]`` [–].
    t_lambda : ndarray (L,)
        The instants ``t_λ = t_P + λ(EOL − t_P)`` [s].
    rul_true, rul_pred : ndarray (L,)
        True and predicted RUL of the prediction used at each ``t_λ`` [s].
    passed : tuple of bool
        Whether each of them is within ``±α·RUL*``.
    relative_accuracy : ndarray (L,)
        ``RA = 1 − |RUL* − RUL|/RUL*`` of each [–].
    """

    alpha: float
    lambdas: tuple[float, ...]
    t_lambda: Array
    rul_true: Array
    rul_pred: Array
    passed: tuple[bool, ...]
    relative_accuracy: Array

    def to_dict(self) -> dict[str, object]:
        """Return the verdicts JSON-ready, hours in the ``_h`` keys.

        Keys ``alpha``, ``lambdas``, ``t_lambda_h``, ``rul_true_h``, ``rul_pred_h``,
        ``pass`` (list of bools) and ``relative_accuracy``.
        """
        return {
            "alpha": self.alpha,
            "lambdas": list(self.lambdas),
            "t_lambda_h": (self.t_lambda / 3600.0).tolist(),
            "rul_true_h": (self.rul_true / 3600.0).tolist(),
            "rul_pred_h": (self.rul_pred / 3600.0).tolist(),
            "pass": list(self.passed),
            "relative_accuracy": self.relative_accuracy.tolist(),
        }


_doc = fill_doc(
    predictions="""
        t : array_like (K,)
            Prediction times [s], increasing.
        rul : array_like (K,)
            Predicted RUL at each of them [s].
        eol : float
            True end of life [s].
    """
)


@_doc
def alpha_lambda(
    t: ArrayLike,
    rul: ArrayLike,
    eol: float,
    alpha: float = 0.2,
    lambdas: tuple[float, ...] = (0.25, 0.5, 0.75),
) -> AlphaLambda:
    """Judge α-λ accuracy: at ``t_λ = t_P + λ(EOL − t_P)``, is the RUL within ``±α·RUL*``.

    The prediction used at ``t_λ`` is the last one made at or before ``t_λ``; it is
    compared with the true RUL at its own time. ``t_P`` is the first prediction time.

    Parameters
    ----------
    {predictions}
    alpha : float
        Half-width of the cone relative to the true RUL [–].
    lambdas : tuple of float
        Fractions of the prediction window ``[t_P, EOL]`` [–].

    Returns
    -------
    AlphaLambda
        The verdict at every λ (``.to_dict()`` for JSON, in hours).

    Examples
    --------
    >>> t = np.linspace(0.0, 90.0, 10)
    >>> alpha_lambda(t, 1.1 * (100.0 - t), 100.0).passed
    (True, True, True)
    """
    t = np.asarray(t, dtype=float)
    r = np.asarray(rul, dtype=float)
    t_p = float(t[0])
    k = np.array([lambda_index(t, eol, lam) for lam in lambdas], dtype=int)
    truth = eol - t[k]
    pred = r[k]
    return AlphaLambda(
        alpha=alpha,
        lambdas=tuple(lambdas),
        t_lambda=np.array([t_p + lam * (eol - t_p) for lam in lambdas], dtype=float),
        rul_true=truth,
        rul_pred=pred,
        passed=tuple(bool(ok) for ok in np.abs(pred - truth) <= alpha * truth),
        relative_accuracy=1.0 - np.abs(truth - pred) / truth,
    )


@_doc
def prognostic_horizon(t: ArrayLike, rul: ArrayLike, eol: float, alpha: float = 0.05) -> float:
    """``EOL − t_i`` [s] for the first prediction t_i after which all stay within ±α·EOL.

    Parameters
    ----------
    {predictions}
    alpha : float
        Half-width of the band relative to EOL [–] (5 % by default).

    Returns
    -------
    float
        The prognostic horizon [s]; 0 if even the last prediction is outside the band.

    Examples
    --------
    >>> t = np.linspace(0.0, 90.0, 10)
    >>> float(prognostic_horizon(t, 100.0 - t, 100.0))
    100.0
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
    """``RA = 1 − |RUL* − RUL|/RUL*`` at every prediction (RUL* = EOL − t).

    Parameters
    ----------
    t : array_like (K,)
        Prediction times [s], before ``eol``.
    rul : array_like (K,)
        Predicted RUL at each of them [s].
    eol : float
        True end of life [s].

    Returns
    -------
    ndarray (K,)
        The relative accuracy of each prediction [–] (1 when exact).
    """
    t = np.asarray(t, dtype=float)
    truth = eol - t
    return 1.0 - np.abs(truth - np.asarray(rul, dtype=float)) / truth

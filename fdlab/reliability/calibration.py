"""Calibrated RUL intervals: split-conformal scaling of the predicted spread.

The RUL distributions of :func:`fdlab.reliability.run_rul` carry the filter's state
uncertainty, the learned wear law's and the reduced model's own error. Judged over many
lives they cover the truth more often than they claim (``python benchmarks/bench_rul.py``
reports the coverage as predicted beside the calibrated one): the filter's σ(α̂) is
conservative and the wear law's posterior, fed one α̂ per start-up, is wider than its
errors. Rather than tune the filters, the spread is *calibrated* the way split conformal
prediction calibrates a regressor (Vovk, Gammerman & Shafer 2005; Kuleshov, Fenner &
Ermon 2018): on calibration lives, disjoint from those the intervals are judged on, a
prediction's conformity score is the distance of the true RUL to the median in units of
the interval's half-width on that side (:func:`conformity_scores`); the scores of the
predictions the prognostic metrics judge — those used at ``t_λ``, λ = 0.25, 0.5, 0.75
(:func:`lambda_scores`) — give the factor, their ⌈(n + 1)·0.9⌉-th smallest absolute value
(:func:`conformal_scale`); every later prediction's spread about its median is multiplied
by it (:meth:`fdlab.reliability.RULPrediction.scaled`). Judged at those instants the
intervals are wider than over a whole life (the early predictions, from the population's
prior, are the least conservative), so a factor fitted on all the predictions would leave
them too wide.

The factors in :data:`SPREAD_SCALE` hold for the design they were fitted on: the EKF, the
whole-life sampling design :data:`fdlab.estimation.LIFE`, Fig. 10's usage assumed, and the
units of the scenario. Elsewhere the spread is left as predicted (factor 1).
``python benchmarks/bench_rul.py`` refits them on units 100–199 and fails if they moved.

References
----------
Vovk, Gammerman & Shafer, *Algorithmic Learning in a Random World*, Springer, 2005.
Kuleshov, Fenner & Ermon, "Accurate uncertainties for deep learning using calibrated
regression", ICML 2018.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .metrics import lambda_index
from .rul import RULPrediction

__all__ = [
    "SPREAD_SCALE",
    "CALIBRATION_UNITS",
    "CALIBRATION_LAMBDAS",
    "conformity_scores",
    "lambda_scores",
    "conformal_scale",
]

Array = NDArray[np.float64]

SPREAD_SCALE: dict[str, float] = {"known": 0.721, "unknown": 0.707}
"""Calibrated spread factor per wear-law formulation [–] (EKF, Fig. 10 usage assumed)."""

CALIBRATION_UNITS = range(100, 200)
"""Unit seeds the factors are fitted on (the benchmark judges the intervals on 200–299)."""

CALIBRATION_LAMBDAS = (0.25, 0.5, 0.75)
"""Fractions of the life whose predictions the factors are fitted on [–]."""


def conformity_scores(predictions: Sequence[RULPrediction], eol: float) -> Array:
    """Conformity score of each prediction of one life: where the truth fell [–].

    ``(RUL_true − median) / (hi − median)`` when the true RUL lies above the median, else
    ``(RUL_true − median) / (median − lo)``: inside the 90 % interval exactly when its
    absolute value is ≤ 1.

    Parameters
    ----------
    predictions : sequence of RULPrediction
        The predictions along one life (times ``p.t`` [s]).
    eol : float
        The life's true end [s].

    Returns
    -------
    ndarray (len(predictions),)
        The scores (inf where an interval has no width on the truth's side).
    """
    out = np.empty(len(predictions))
    for i, p in enumerate(predictions):
        err = (eol - p.t) - p.median
        half = (p.hi - p.median) if err > 0 else (p.median - p.lo)
        out[i] = err / half if half > 0 else (0.0 if err == 0 else math.copysign(math.inf, err))
    return out


def lambda_scores(
    predictions: Sequence[RULPrediction], eol: float, lambdas: Sequence[float] = CALIBRATION_LAMBDAS
) -> Array:
    """Conformity scores of the predictions used at each ``t_λ`` of one life [–].

    Parameters
    ----------
    predictions : sequence of RULPrediction
        The predictions along one life, in time order.
    eol : float
        The life's true end [s].
    lambdas : sequence of float
        Fractions of the prediction window [–] (:func:`fdlab.reliability.lambda_index`).

    Returns
    -------
    ndarray (len(lambdas),)
        The scores (:func:`conformity_scores`) of those predictions.
    """
    t = np.array([p.t for p in predictions])
    scores = conformity_scores(predictions, eol)
    return np.array([scores[lambda_index(t, eol, lam)] for lam in lambdas])


def conformal_scale(scores: ArrayLike, level: float = 0.9) -> float:
    """Split-conformal factor: the ⌈(n + 1)·level⌉-th smallest absolute score [–].

    Scaling every interval's half-widths by it makes a new prediction, exchangeable with
    the calibration ones, fall inside with probability ≥ ``level``.

    Parameters
    ----------
    scores : array_like (n,)
        Conformity scores of the calibration predictions (:func:`conformity_scores`) [–].
    level : float
        Coverage aimed at, in (0, 1) [–].

    Examples
    --------
    >>> conformal_scale([0.1, -0.5, 0.2, 2.0, -0.3, 0.4, 0.6, -0.7, 0.8, 0.9], level=0.8)
    0.9
    """
    s = np.sort(np.abs(np.asarray(scores, dtype=float)))
    if s.size == 0 or not np.all(np.isfinite(s)):
        raise ValueError("scores must be a non-empty array of finite values")
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must be in (0, 1), got {level!r}")
    rank = math.ceil((s.size + 1) * level)
    if rank > s.size:
        raise ValueError(f"{s.size} scores are too few for level {level}: need {rank}")
    return float(s[rank - 1])

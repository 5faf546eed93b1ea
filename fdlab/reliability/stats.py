"""Statistics of Monte Carlo failure times: moments, percentiles, R(t), normality.

Times are in hours here (this module feeds reports, plots and JSON; names end in ``_h``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "failure_times_h",
    "summary",
    "Reliability",
    "reliability",
    "NormalityReport",
    "normality",
]

Array = NDArray[np.float64]


def failure_times_h(result_or_times: object) -> Array:
    """Failure times [h] of a :class:`~fdlab.reliability.MonteCarloResult` or an array [h].

    Parameters
    ----------
    result_or_times : MonteCarloResult or array_like
        A Monte Carlo result (its failed runs) or failure times [h]; non-finite times
        (censored runs) are dropped.

    Returns
    -------
    ndarray
        The finite failure times [h].

    Raises
    ------
    ValueError
        If none is finite.
    """
    if hasattr(result_or_times, "failure_time_h"):
        x = np.asarray(result_or_times.failure_time_h, dtype=float)
    else:
        x = np.asarray(result_or_times, dtype=float).ravel()
    x = x[np.isfinite(x)]
    if x.size == 0:
        raise ValueError("no finite failure time to summarise")
    return x


def summary(result_or_times: object) -> dict[str, float | int]:
    """``{mean, std, p5, p50, p95, runs}`` of the failure times [h].

    ``std`` is the sample standard deviation (ddof = 1); ``runs`` counts the lives that
    reached failure (runs in error or censored at the horizon are not in the statistics;
    see ``MonteCarloResult.status``).

    Parameters
    ----------
    result_or_times : MonteCarloResult or array_like
        A Monte Carlo result or failure times [h] (see :func:`failure_times_h`).

    Returns
    -------
    dict
        The statistics [h], and ``runs``.

    Examples
    --------
    >>> summary([90.0, 100.0, 110.0])["mean"]
    100.0
    """
    x = failure_times_h(result_or_times)
    p5, p50, p95 = np.percentile(x, [5, 50, 95])
    return {
        "mean": float(np.mean(x)),
        "std": float(np.std(x, ddof=1)) if x.size > 1 else 0.0,
        "p5": float(p5),
        "p50": float(p50),
        "p95": float(p95),
        "runs": int(x.size),
    }


@dataclass(frozen=True)
class Reliability:
    """Empirical reliability ``R(t) = P(T > t)`` with a simultaneous confidence band.

    Attributes
    ----------
    t_h : ndarray
        Evaluation times [h].
    r, low, high : ndarray
        R(t) and its band (Dvoretzky–Kiefer–Wolfowitz, level ``confidence``) [–].
    confidence : float
        Level of the band [–], in (0, 1).
    n : int
        Number of failure times.
    """

    t_h: Array
    r: Array
    low: Array
    high: Array
    confidence: float
    n: int


def reliability(
    result_or_times: object, t_h: ArrayLike | None = None, confidence: float = 0.95
) -> Reliability:
    """Empirical R(t) from ``scipy.stats.ecdf`` with a DKW band ``±sqrt(ln(2/(1−γ))/(2n))``.

    Parameters
    ----------
    result_or_times : MonteCarloResult or array_like
        A Monte Carlo result or failure times [h] (see :func:`failure_times_h`).
    t_h : array_like, optional
        Evaluation times [h] (default 400 points from 0 to 1.1 × the longest life).
    confidence : float
        Level γ of the simultaneous band [–], in (0, 1).

    Returns
    -------
    Reliability
        R(t) and its band.
    """
    from scipy import stats

    if not (0.0 < confidence < 1.0):
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")
    x = failure_times_h(result_or_times)
    if t_h is None:
        t_h = np.linspace(0.0, 1.1 * float(np.max(x)), 400)
    t = np.asarray(t_h, dtype=float)
    r = stats.ecdf(x).sf.evaluate(t)
    eps = math.sqrt(math.log(2.0 / (1.0 - confidence)) / (2.0 * x.size))
    return Reliability(t, r, np.clip(r - eps, 0, 1), np.clip(r + eps, 0, 1), confidence, x.size)


@dataclass(frozen=True)
class NormalityReport:
    """A normal fit of the failure times and two goodness-of-fit tests.

    Shapiro–Wilk (only for n ≤ 5000, where scipy's p-value is accurate; NaN above),
    Anderson–Darling (parameters estimated from the data, p-value interpolated from
    scipy's tables, so it saturates at 0.15 and 0.01) and D'Agostino–Pearson (skewness and
    kurtosis). ``normal_at_5pct`` is True when none of them rejects at the 5 % level.
    With thousands of lives the tests detect even a small skewness: read ``skewness``.

    Attributes
    ----------
    mean_h, std_h : float
        Maximum-likelihood mean and standard deviation of the normal fit [h].
    n : int
        Number of failure times.
    skewness, excess_kurtosis : float
        Sample skewness and excess kurtosis [–] (0 for a normal law).
    shapiro_w, shapiro_p : float
        Shapiro–Wilk statistic and p-value [–] (NaN above 5000 times).
    anderson_stat, anderson_p : float
        Anderson–Darling statistic and p-value [–].
    dagostino_p : float
        D'Agostino–Pearson p-value [–].
    normal_at_5pct : bool
        No test rejects normality at the 5 % level.
    """

    mean_h: float
    std_h: float
    n: int
    skewness: float
    excess_kurtosis: float
    shapiro_w: float
    shapiro_p: float
    anderson_stat: float
    anderson_p: float
    dagostino_p: float
    normal_at_5pct: bool

    def as_dict(self) -> dict[str, float | int | bool]:
        """Every field, JSON-ready."""
        return dict(self.__dict__)


def normality(result_or_times: object) -> NormalityReport:
    """Fit N(μ, σ²) (``scipy.stats.norm.fit``) and test it.

    Parameters
    ----------
    result_or_times : MonteCarloResult or array_like
        A Monte Carlo result or failure times [h], at least 20.

    Returns
    -------
    NormalityReport
        The fit and the tests.
    """
    from scipy import stats

    x = failure_times_h(result_or_times)
    if x.size < 20:
        raise ValueError(f"normality tests need at least 20 failure times, got {x.size}")
    mu, sigma = stats.norm.fit(x)
    sw_w, sw_p = (float("nan"),) * 2
    if x.size <= 5000:
        sw = stats.shapiro(x)
        sw_w, sw_p = float(sw.statistic), float(sw.pvalue)
    ad_stat, ad_p = _anderson(x)
    dp = float(stats.normaltest(x).pvalue)
    return NormalityReport(
        mean_h=float(mu),
        std_h=float(sigma),
        n=int(x.size),
        skewness=float(stats.skew(x)),
        excess_kurtosis=float(stats.kurtosis(x)),
        shapiro_w=sw_w,
        shapiro_p=sw_p,
        anderson_stat=ad_stat,
        anderson_p=ad_p,
        dagostino_p=dp,
        normal_at_5pct=bool(not sw_p <= 0.05 and ad_p > 0.05 and dp > 0.05),
    )


def _anderson(x: Array) -> tuple[float, float]:
    """Anderson–Darling statistic and p-value (tabulated, saturating at 0.15 and 0.01)."""
    from scipy import stats

    try:  # scipy >= 1.17
        ad = stats.anderson(x, dist="norm", method="interpolate")
        return float(ad.statistic), float(ad.pvalue)
    except TypeError:  # older scipy: interpolate its table of critical values
        ad = stats.anderson(x, dist="norm")
        crit, sig = np.asarray(ad.critical_values), np.asarray(ad.significance_level) / 100.0
        p = float(np.interp(ad.statistic, crit, sig, left=sig[0], right=sig[-1]))
        return float(ad.statistic), p

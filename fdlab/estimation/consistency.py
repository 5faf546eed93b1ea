"""Filter consistency: NEES and NIS with their χ² bounds (tools only).

NEES ``εₖ = (xₖ − x̂ₖ)ᵀ Pₖ⁻¹ (xₖ − x̂ₖ)`` and NIS ``νₖ = yₖᵀ Sₖ⁻¹ yₖ`` of a consistent filter are
χ² with n = dim x and dim z degrees of freedom. Over N Monte Carlo runs the average
``ε̄ₖ = (1/N) Σ εₖ`` (ANEES) satisfies ``N·ε̄ₖ ~ χ²(N·n)``: its two-sided 95% interval is
``[χ²₀.₀₂₅(N·n)/N, χ²₀.₉₇₅(N·n)/N]`` (Bar-Shalom, Li & Kirubarajan, §5.4), computed with
:func:`scipy.stats.chi2`. The filter passes if the ANEES averaged over time after a
burn-in lies inside it; the fraction of instants whose ε̄ₖ is inside is also reported.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.stats import chi2

__all__ = [
    "nees",
    "nis",
    "chi2_interval",
    "Consistency",
    "check_consistency",
]

Array = NDArray[np.float64]


def nees(x_true: ArrayLike, x_hat: ArrayLike, P: ArrayLike) -> Array:
    """NEES of estimates (…, n) with covariances (…, n, n) against the truth (…, n)."""
    e = np.asarray(x_true, dtype=float) - np.asarray(x_hat, dtype=float)
    sol = np.linalg.solve(np.asarray(P, dtype=float), e[..., None])[..., 0]
    return np.einsum("...i,...i->...", e, sol)


def nis(y: ArrayLike, S: ArrayLike) -> Array:
    """NIS of innovations (…, m) with innovation covariances (…, m, m)."""
    return nees(y, np.zeros_like(np.asarray(y, dtype=float)), S)


def chi2_interval(dof: int, runs: int = 1, probability: float = 0.95) -> tuple[float, float]:
    """Two-sided ``probability`` interval of the mean of ``runs`` χ²(dof) variables."""
    if dof < 1 or runs < 1:
        raise ValueError(f"dof and runs must be >= 1, got dof={dof!r}, runs={runs!r}")
    if not 0.0 < probability < 1.0:
        raise ValueError(f"probability must be in (0, 1), got {probability!r}")
    lo = (1.0 - probability) / 2.0
    k = dof * runs
    return float(chi2.ppf(lo, k) / runs), float(chi2.ppf(1.0 - lo, k) / runs)


@dataclass(frozen=True)
class Consistency:
    """Result of a χ² consistency check of an averaged NEES or NIS."""

    mean: float
    interval: tuple[float, float]
    fraction_inside: float
    dof: int
    runs: int

    @property
    def passes(self) -> bool:
        return self.interval[0] <= self.mean <= self.interval[1]

    def as_dict(self) -> dict[str, object]:
        return {
            "mean": self.mean,
            "interval": list(self.interval),
            "fraction_inside": self.fraction_inside,
            "dof": self.dof,
            "runs": self.runs,
            "passes": self.passes,
        }


def check_consistency(values: ArrayLike, dof: int, probability: float = 0.95) -> Consistency:
    """χ² check of NEES/NIS values of shape (runs, n_times) (NaNs ignored per instant)."""
    v = np.atleast_2d(np.asarray(values, dtype=float))
    runs = v.shape[0]
    per_time = np.nanmean(v, axis=0)
    lo, hi = chi2_interval(dof, runs, probability)
    inside = float(np.mean((per_time >= lo) & (per_time <= hi)))
    return Consistency(float(np.nanmean(per_time)), (lo, hi), inside, dof, runs)

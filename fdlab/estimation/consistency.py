"""Filter consistency: NEES and NIS with their χ² bands (tools only).

NEES ``εₖ = (xₖ − x̂ₖ)ᵀ Pₖ⁻¹ (xₖ − x̂ₖ)`` and NIS ``νₖ = yₖᵀ Sₖ⁻¹ yₖ`` of a consistent filter are
χ² with n = dim x and dim z degrees of freedom. Over N independent Monte Carlo runs the
per-instant average ``ε̄ₖ = (1/N) Σ εₖ`` (ANEES; ANIS for ν) satisfies ``N·ε̄ₖ ~ χ²(N·n)``:
its two-sided 95 % band is ``[χ²₀.₀₂₅(N·n)/N, χ²₀.₉₇₅(N·n)/N]`` (:func:`chi2_interval`,
computed with :func:`scipy.stats.chi2`).

The test (Bar-Shalom, Li & Kirubarajan, *Estimation with Applications to Tracking and
Navigation*, 2001, §5.4): the filter is consistent when ε̄ₖ lies inside the band at (about)
95 % of the instants; :func:`check_consistency` reports that fraction after a burn-in and
passes at ``≥ required_fraction`` (0.9). The time average of ε̄ₖ is reported too: below n
the filter is conservative (its P is larger than its errors), above n overconfident. It
is *not* compared with the one-instant band, which averaging over correlated instants
would almost never leave.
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
    "REQUIRED_FRACTION",
]

Array = NDArray[np.float64]

REQUIRED_FRACTION = 0.9
"""Fraction of instants whose ANEES (ANIS) must lie in the 95 % band for a pass."""


def nees(x_true: ArrayLike, x_hat: ArrayLike, P: ArrayLike) -> Array:
    """NEES ``(x − x̂)ᵀ P⁻¹ (x − x̂)`` of estimates against the truth.

    Parameters
    ----------
    x_true : array_like, shape (..., n)
        True states [the units of the state, e.g. rad/s, rad/s and – or N·s/m for the
        drive's ``(ω1, ω2, D or α)``].
    x_hat : array_like, shape (..., n)
        Estimates [the units of the state].
    P : array_like, shape (..., n, n)
        Their covariances [the products of the state's units].

    Returns
    -------
    ndarray, shape (...)
        NEES [–].
    """
    e = np.asarray(x_true, dtype=float) - np.asarray(x_hat, dtype=float)
    sol = np.linalg.solve(np.asarray(P, dtype=float), e[..., None])[..., 0]
    return np.einsum("...i,...i->...", e, sol)


def nis(y: ArrayLike, S: ArrayLike) -> Array:
    """NIS ``yᵀ S⁻¹ y`` of innovations.

    Parameters
    ----------
    y : array_like, shape (..., m)
        Innovations [the measurement's units, rad/s for the encoders].
    S : array_like, shape (..., m, m)
        Innovation covariances [the squares of those units, (rad/s)²].

    Returns
    -------
    ndarray, shape (...)
        NIS [–].
    """
    return nees(y, np.zeros_like(np.asarray(y, dtype=float)), S)


def chi2_interval(dof: int, runs: int = 1, probability: float = 0.95) -> tuple[float, float]:
    """Two-sided ``probability`` band of the mean of ``runs`` independent χ²(dof) variables.

    Parameters
    ----------
    dof : int
        Degrees of freedom of each variable (state or measurement dimension); >= 1.
    runs : int
        Number of Monte Carlo runs averaged; >= 1.
    probability : float
        Coverage of the band, in (0, 1) [–].

    Returns
    -------
    (float, float)
        ``(χ²_{(1−p)/2}(dof·runs)/runs, χ²_{(1+p)/2}(dof·runs)/runs)``.
    """
    if dof < 1 or runs < 1:
        raise ValueError(f"dof and runs must be >= 1, got dof={dof!r}, runs={runs!r}")
    if not 0.0 < probability < 1.0:
        raise ValueError(f"probability must be in (0, 1), got {probability!r}")
    lo = (1.0 - probability) / 2.0
    k = dof * runs
    return float(chi2.ppf(lo, k) / runs), float(chi2.ppf(1.0 - lo, k) / runs)


@dataclass(frozen=True)
class Consistency:
    """The χ² test of a per-instant average NEES or NIS (see the module).

    Attributes
    ----------
    mean : float
        Time average of the per-instant average (ANEES or ANIS) [–]; the consistent
        value is ``dof``.
    interval : (float, float)
        Two-sided band of one instant's average over ``runs`` runs [–].
    fraction_inside : float
        Fraction of the instants whose average lies in the band [–].
    dof : int
        Degrees of freedom (state or measurement dimension).
    runs : int
        Monte Carlo runs averaged at each instant.
    instants : int
        Instants tested (after the burn-in; instants without a value are left out).
    required_fraction : float
        Pass threshold on ``fraction_inside`` [–].
    """

    mean: float
    interval: tuple[float, float]
    fraction_inside: float
    dof: int
    runs: int
    instants: int
    required_fraction: float = REQUIRED_FRACTION

    @property
    def passes(self) -> bool:
        """True if ``fraction_inside >= required_fraction``."""
        return self.fraction_inside >= self.required_fraction

    @property
    def conservative(self) -> bool:
        """True if the time-averaged ANEES (ANIS) is below ``dof``: P larger than the errors."""
        return self.mean < self.dof

    def to_dict(self) -> dict[str, object]:
        """Return the test as plain values (``passes`` and ``conservative`` included)."""
        return {
            "mean": self.mean,
            "interval": list(self.interval),
            "fraction_inside": self.fraction_inside,
            "required_fraction": self.required_fraction,
            "dof": self.dof,
            "runs": self.runs,
            "instants": self.instants,
            "passes": self.passes,
            "conservative": self.conservative,
        }


def check_consistency(
    values: ArrayLike,
    dof: int,
    probability: float = 0.95,
    required_fraction: float = REQUIRED_FRACTION,
) -> Consistency:
    """χ² band test of NEES/NIS values of shape (runs, n_times).

    Parameters
    ----------
    values : array_like, shape (runs, n_times) or (n_times,)
        NEES or NIS of each run at each instant (after the burn-in) [–]; NaN where a run
        has no value (an instant without any value is left out).
    dof : int
        Degrees of freedom of each value.
    probability : float
        Coverage of the band (default 95 %) [–].
    required_fraction : float
        Fraction of the instants that must lie in the band [–].

    Returns
    -------
    Consistency
        Band, fraction inside, time-averaged ANEES (ANIS).
    """
    v = np.atleast_2d(np.asarray(values, dtype=float))
    runs = v.shape[0]
    keep = ~np.all(np.isnan(v), axis=0)
    if not keep.any():
        raise ValueError("values must hold at least one instant with a finite value")
    per_time = np.nanmean(v[:, keep], axis=0)
    lo, hi = chi2_interval(dof, runs, probability)
    inside = float(np.mean((per_time >= lo) & (per_time <= hi)))
    return Consistency(
        float(per_time.mean()), (lo, hi), inside, dof, runs, int(keep.sum()), required_fraction
    )

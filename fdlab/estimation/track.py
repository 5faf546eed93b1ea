"""What a tracked run records: estimates against the truth, sample by sample.

:class:`TrackResult` is the common output of :func:`fdlab.estimation.run_startup` and
:func:`fdlab.estimation.run_life`; :data:`RAW`, :data:`BLOCK` and :data:`NONE` are the
codes of its per-sample ``kind`` (raw sample, decimated block mean, prediction only).

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._choices import Formulation
from ..params import DriveParams
from .consistency import nees
from .filters import DriveEstimator, read_contact

__all__ = ["RAW", "BLOCK", "NONE", "TrackResult", "truth_in_formulation", "assemble_track"]

Array = NDArray[np.float64]

RAW, BLOCK, NONE = 1, 2, 0
"""Codes of :attr:`TrackResult.kind`: raw sample, decimated (block-mean) sample, none."""


@dataclass(frozen=True)
class TrackResult:
    """Estimates against the truth along one run.

    Attributes
    ----------
    t : ndarray (n,)
        Instants [s].
    x, x_true : ndarray (n, 3)
        Estimated and true state in the filter's formulation [rad/s, rad/s, – (D) or
        N·s/m (α)].
    P : ndarray (n, 3, 3)
        Covariance of ``x`` [products of the state's units].
    kind : ndarray (n,) of int
        A code [–]: :data:`NONE` prediction only, :data:`RAW` raw sample, :data:`BLOCK`
        decimated (block-mean) measurement.
    nis : ndarray (n,)
        NIS of each measurement [–] (NaN where none).
    alpha_hat, alpha_sigma, alpha_true : ndarray (n,)
        α̂, its standard deviation and the true α [N·s/m].
    dbar_hat, dbar_sigma, dbar_true : ndarray (n,)
        D̄̂, its standard deviation and the true D̄ [–].
    formulation : {"known", "unknown"}
        The filter's state formulation.
    filter_kind : {"ekf", "ukf"}
        The filter.
    wall_s : float
        Filter compute time: the process's CPU time in the filter loop (truth simulation
        excluded) [s].
    n_updates : int
        Measurement updates.
    n_gated : int
        Updates rejected by the NIS gate.
    failure_time : float or None
        True failure time [s] (life scenario).
    startup_ends : ndarray (k,) of int
        Indices [–] of the last full-rate sample of each switch-on window (life
        scenario).
    switch_on_times : ndarray (k,)
        Instants of the switch-ons [s] (life scenario).
    current : ndarray (n,)
        Current on the interval ending at ``t[k]`` [A] (life scenario).
    """

    t: Array
    x: Array
    P: Array
    x_true: Array
    kind: Array
    nis: Array
    alpha_hat: Array
    alpha_sigma: Array
    alpha_true: Array
    dbar_hat: Array
    dbar_sigma: Array
    dbar_true: Array
    formulation: Formulation
    filter_kind: str
    wall_s: float
    n_updates: int
    n_gated: int
    failure_time: float | None = None
    startup_ends: NDArray[np.int_] = field(default_factory=lambda: np.zeros(0, dtype=int))
    switch_on_times: Array = field(default_factory=lambda: np.zeros(0))
    current: Array = field(default_factory=lambda: np.zeros(0))

    @property
    def us_per_step(self) -> float:
        """Filter compute per measurement update [µs]."""
        return 1e6 * self.wall_s / max(self.n_updates, 1)

    def nees(self) -> Array:
        """NEES at every instant (:func:`fdlab.estimation.nees`) [–]."""
        return nees(self.x_true, self.x, self.P)

    def dbar_rmse(self) -> float:
        """Time-weighted RMSE of D̄̂ (each estimate held until the next one) [–]."""
        err2 = (self.dbar_hat - self.dbar_true) ** 2
        w = np.diff(self.t, append=self.t[-1])
        if w.sum() <= 0:
            return float(np.sqrt(err2.mean()))
        return float(np.sqrt((err2 * w).sum() / w.sum()))

    def to_dict(self) -> dict[str, object]:
        """Scalar summary (the arrays stay on the object; ``failure_time_h`` in hours)."""
        return {
            "filter": self.filter_kind,
            "formulation": self.formulation,
            "samples": int(self.t.size),
            "updates": self.n_updates,
            "gated": self.n_gated,
            "dbar_rmse": self.dbar_rmse(),
            "filter_compute_s": self.wall_s,
            "us_per_step": self.us_per_step,
            "failure_time_h": None if self.failure_time is None else self.failure_time / 3600.0,
        }


def truth_in_formulation(states: Array, formulation: Formulation, *, params: DriveParams) -> Array:
    """Map true states ``(ω1, ω2, D)`` to the filter's state (third entry α for "unknown").

    Parameters
    ----------
    states : ndarray (n, 3)
        True ``(ω1, ω2, D)`` [rad/s, rad/s, –].
    formulation : {"known", "unknown"}
        The filter's formulation.
    params : DriveParams
        The true drive (its wear law gives α(D), eq. 15).

    Returns
    -------
    ndarray (n, 3)
        The truth in the filter's coordinates.
    """
    x = np.array(states, dtype=float, copy=True)
    if formulation == "unknown":
        x[:, 2] = np.asarray(params.alpha(x[:, 2]), dtype=float)
    return x


def assemble_track(
    est: DriveEstimator,
    record: tuple[ArrayLike, ArrayLike, ArrayLike, ArrayLike, ArrayLike],
    truth: Array,
    *,
    true_params: DriveParams,
    wall: float,
    n_updates: int,
    **extra: object,
) -> TrackResult:
    """Stack what a filter run recorded, sample by sample, into a :class:`TrackResult`.

    Parameters
    ----------
    est : DriveEstimator
        The filter after the run (its configuration, model and gate count are read).
    record : (t, x, P, kind, nis)
        Sequences of the recorded instants [s], states, covariances, kinds and NIS.
    truth : ndarray (n, 3)
        True ``(ω1, ω2, D)`` at the recorded instants [rad/s, rad/s, –].
    true_params : DriveParams
        The true drive.
    wall : float
        Filter compute time [s].
    n_updates : int
        Measurement updates made.
    **extra
        Further :class:`TrackResult` fields (life scenario).

    Returns
    -------
    TrackResult
        The run.
    """
    ts, xs, Ps, kinds, nis_values = record
    form = est.config.formulation
    x = np.array(xs)
    P = np.array(Ps)
    a, sa, d, sd = read_contact(
        x[:, 2], np.sqrt(np.maximum(P[:, 2, 2], 0.0)), form, params=est.params
    )
    return TrackResult(
        t=np.array(ts),
        x=x,
        P=P,
        x_true=truth_in_formulation(truth, form, params=true_params),
        kind=np.array(kinds, dtype=int),
        nis=np.array(nis_values, dtype=float),
        alpha_hat=a,
        alpha_sigma=sa,
        alpha_true=np.asarray(true_params.alpha(truth[:, 2]), dtype=float),
        dbar_hat=d,
        dbar_sigma=sd,
        dbar_true=np.asarray(true_params.dbar(truth[:, 2]), dtype=float),
        formulation=form,
        filter_kind=est.config.kind,
        wall_s=wall,
        n_updates=n_updates,
        n_gated=est.n_gated,
        **extra,  # type: ignore[arg-type]
    )

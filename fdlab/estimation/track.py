"""What a tracked run records: estimates against the truth, sample by sample.

:class:`TrackResult` is the common output of :func:`fdlab.estimation.run_startup` and
:func:`fdlab.estimation.run_life`; :data:`RAW`, :data:`BLOCK` and :data:`NONE` are the
codes of its per-sample ``kind`` (raw sample, decimated block mean, prediction only).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..params import DriveParams, dbar_from_alpha
from .filters import DriveEstimator

__all__ = ["RAW", "BLOCK", "NONE", "TrackResult", "truth_in_formulation", "assemble_track"]

Array = NDArray[np.float64]

RAW, BLOCK, NONE = 1, 2, 0
"""Codes of :attr:`TrackResult.kind`: raw sample, decimated (block-mean) sample, none."""


@dataclass(frozen=True)
class TrackResult:
    """Estimates against the truth along one run.

    Attributes
    ----------
    t : (n,) [s]; x, x_true : (n, 3) in the filter's formulation; P : (n, 3, 3)
    kind : (n,) int
        0 prediction only, 1 raw sample, 2 decimated (block-mean) measurement.
    nis : (n,)
        NIS of each measurement (NaN where none).
    alpha_hat, alpha_sigma, alpha_true, dbar_hat, dbar_sigma, dbar_true : (n,)
    formulation, filter_kind : str
    wall_s : float
        Filter compute time (truth simulation excluded) [s].
    n_updates : int
    n_gated : int
    failure_time : float or None
        True failure time [s] (life scenario).
    startup_ends : (k,) int
        Indices of the last full-rate sample of each switch-on window (life scenario).
    switch_on_times : (k,)
        Instants of the switch-ons [s] (life scenario).
    current : (n,)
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
    formulation: str
    filter_kind: str
    wall_s: float
    n_updates: int
    n_gated: int
    failure_time: float | None = None
    startup_ends: Array = field(default_factory=lambda: np.zeros(0, dtype=int))
    switch_on_times: Array = field(default_factory=lambda: np.zeros(0))
    current: Array = field(default_factory=lambda: np.zeros(0))

    @property
    def us_per_step(self) -> float:
        """Filter compute per measurement update [µs]."""
        return 1e6 * self.wall_s / max(self.n_updates, 1)

    def nees(self) -> Array:
        """NEES ``(x − x̂)ᵀ P⁻¹ (x − x̂)`` at every instant (:mod:`.consistency`)."""
        e = self.x_true - self.x
        return np.einsum("ni,ni->n", e, np.linalg.solve(self.P, e[..., None])[..., 0])

    def dbar_rmse(self) -> float:
        """Time-weighted RMSE of D̄̂ (each estimate held until the next one)."""
        err2 = (self.dbar_hat - self.dbar_true) ** 2
        w = np.diff(self.t, append=self.t[-1])
        if w.sum() <= 0:
            return float(np.sqrt(err2.mean()))
        return float(np.sqrt((err2 * w).sum() / w.sum()))


def truth_in_formulation(states: Array, params: DriveParams, formulation: str) -> Array:
    """Map true states ``(ω1, ω2, D)`` to the filter's state (third entry α for "unknown")."""
    x = np.array(states, dtype=float, copy=True)
    if formulation == "unknown":
        x[:, 2] = np.asarray(params.alpha(x[:, 2]), dtype=float)
    return x


def _derived(x: Array, P: Array, params: DriveParams, formulation: str) -> tuple[Array, ...]:
    s3 = np.sqrt(np.maximum(P[:, 2, 2], 0.0))
    if formulation == "known":
        alpha = np.asarray(params.wear.alpha(x[:, 2]), dtype=float)
        alpha_sigma = np.abs(np.asarray(params.wear.dalpha_dD(x[:, 2]), dtype=float)) * s3
        return alpha, alpha_sigma, x[:, 2] / params.d_max, s3 / params.d_max
    a0 = params.alpha0
    return x[:, 2], s3, np.asarray(dbar_from_alpha(x[:, 2], a0)), s3 / a0


def assemble_track(
    est: DriveEstimator,
    ts: list,
    xs: list,
    Ps: list,
    kinds: list,
    nis: list,
    truth: Array,
    true_params: DriveParams,
    wall: float,
    n_updates: int,
    **extra: object,
) -> TrackResult:
    """Stack what a filter run recorded, sample by sample, into a :class:`TrackResult`."""
    form = est.config.formulation
    x = np.array(xs)
    P = np.array(Ps)
    a, sa, d, sd = _derived(x, P, est.params, form)
    xt = truth_in_formulation(truth, true_params, form)
    return TrackResult(
        t=np.array(ts),
        x=x,
        P=P,
        x_true=xt,
        kind=np.array(kinds, dtype=int),
        nis=np.array(nis, dtype=float),
        alpha_hat=a,
        alpha_sigma=sa,
        alpha_true=np.asarray(true_params.alpha(truth[:, 2]), dtype=float),
        dbar_hat=d,
        dbar_sigma=sd,
        dbar_true=truth[:, 2] / true_params.d_max,
        formulation=form,
        filter_kind=est.config.kind,
        wall_s=wall,
        n_updates=n_updates,
        n_gated=est.n_gated,
        **extra,  # type: ignore[arg-type]
    )

"""Filter consistency (NEES, NIS with χ² bounds) and the Monte Carlo comparison of estimators.

NEES ``εₖ = (xₖ − x̂ₖ)ᵀ Pₖ⁻¹ (xₖ − x̂ₖ)`` and NIS ``νₖ = yₖᵀ Sₖ⁻¹ yₖ`` of a consistent filter are
χ² with n = dim x and dim z degrees of freedom. Over N Monte Carlo runs the average
``ε̄ₖ = (1/N) Σ εₖ`` (ANEES) satisfies ``N·ε̄ₖ ~ χ²(N·n)``: its two-sided 95% interval is
``[χ²₀.₀₂₅(N·n)/N, χ²₀.₉₇₅(N·n)/N]`` (Bar-Shalom, Li & Kirubarajan, §5.4), computed with
:func:`scipy.stats.chi2`. The filter passes if the ANEES averaged over time after a
burn-in lies inside it; the fraction of instants whose ε̄ₖ is inside is also reported.

:func:`startup_study` runs the start-up scenario N times for one filter and returns the
metrics the CLI and the comparison table need; :func:`comparison_table` adds the eq. 24
baseline (:func:`fdlab.estimation.direct_alpha`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.stats import chi2

from ..params import PAPER, DriveParams
from .filters import FilterConfig, direct_alpha
from .sensors import corrupt
from .startup import STARTUP, StartupScenario, run_startup, startup_truth

__all__ = [
    "nees",
    "nis",
    "chi2_interval",
    "Consistency",
    "check_consistency",
    "StartupStudy",
    "startup_study",
    "baseline_study",
    "comparison_table",
    "BURN_IN",
]

Array = NDArray[np.float64]
BURN_IN = 0.1
"""Burn-in of the start-up scenario before NEES is averaged [s] (the prior α = 10 is
wrong by 1σ and the first ~50 ms are the EKF/UKF convergence transient)."""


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


@dataclass(frozen=True)
class StartupStudy:
    """Monte Carlo of one filter on the start-up scenario (see :func:`startup_study`)."""

    kind: str
    formulation: str
    runs: int
    t: Array
    alpha_true: Array  # (runs, n)
    alpha_hat: Array  # (runs, n)
    alpha_sigma: Array
    dbar_true: Array
    dbar_hat: Array
    dbar_sigma: Array
    nees: Array  # (runs, n)
    nis: Array  # (runs, n)
    us_per_step: float
    burn_in: float

    def at(self, time_s: float) -> int:
        return int(np.argmin(np.abs(self.t - time_s)))

    def summary(self, at_time: float | None = None) -> dict[str, object]:
        k = self.t.size - 1 if at_time is None else self.at(at_time)
        after = self.t >= self.burn_in
        a_true, a_hat = self.alpha_true[:, k], self.alpha_hat[:, k]
        rel = (a_hat - a_true) / a_true
        ne = check_consistency(self.nees[:, after], 3)
        ni = check_consistency(self.nis[:, after], 2)
        within = np.abs((self.alpha_hat - self.alpha_true) / self.alpha_true) < 0.01
        # first instant after which every run stays within 1 % of the truth
        stay = np.flip(np.logical_and.accumulate(np.flip(within.all(axis=0))))
        t_1pct = float(self.t[np.argmax(stay)]) if stay.any() else math.nan
        return {
            "filter": self.kind,
            "formulation": self.formulation,
            "runs": self.runs,
            "t_s": float(self.t[k]),
            "alpha_true": float(a_true.mean()),
            "alpha_hat": float(a_hat.mean()),
            "alpha_sigma": float(self.alpha_sigma[:, k].mean()),
            "alpha_rel_error": float(np.mean(rel)),
            "alpha_rel_error_max": float(np.max(np.abs(rel))),
            "alpha_rmse": float(np.sqrt(np.mean((a_hat - a_true) ** 2))),
            "dbar_rmse": float(np.sqrt(np.mean((self.dbar_hat[:, k] - self.dbar_true[:, k]) ** 2))),
            "time_within_1pct_s": t_1pct,
            "burn_in_s": self.burn_in,
            "nees_mean": ne.mean,
            "nees": ne.as_dict(),
            "nis": ni.as_dict(),
            "us_per_step": self.us_per_step,
        }


def _seeds(seed: int, runs: int) -> tuple[list[np.random.Generator], list[np.random.Generator]]:
    """Run i: truth and sensor-noise generators from the i-th child of SeedSequence(seed)."""
    pairs = [child.spawn(2) for child in np.random.SeedSequence(seed).spawn(runs)]
    return [np.random.default_rng(a) for a, _ in pairs], [
        np.random.default_rng(b) for _, b in pairs
    ]


def startup_study(
    kind: str = "ukf",
    formulation: str = "unknown",
    runs: int = 50,
    seed: int = 0,
    scenario: StartupScenario = STARTUP,
    params: DriveParams = PAPER,
    config: FilterConfig | None = None,
    burn_in: float = BURN_IN,
) -> StartupStudy:
    """Run one filter on ``runs`` start-ups (truth disturbances and sensor noise from ``seed``).

    Run i uses the i-th spawned child of ``SeedSequence(seed)``, so a run's answer does
    not depend on how many runs are made or in which order.
    """
    if runs < 1:
        raise ValueError(f"runs must be >= 1, got {runs!r}")
    cfg = FilterConfig(kind, formulation) if config is None else config
    truth_rngs, noise_rngs = _seeds(seed, runs)
    ts, states, cur = startup_truth(scenario, params, truth_rngs, runs)
    res = []
    wall = 0.0
    steps = 0
    for i in range(runs):
        r = run_startup(cfg, scenario, noise_rngs[i], params, params, truth=(ts, states[i], cur))
        wall += r.wall_s
        steps += r.n_updates
        res.append(r)

    def stack(name: str) -> Array:
        return np.array([getattr(r, name) for r in res])

    return StartupStudy(
        kind=cfg.kind,
        formulation=cfg.formulation,
        runs=runs,
        t=ts,
        alpha_true=stack("alpha_true"),
        alpha_hat=stack("alpha_hat"),
        alpha_sigma=stack("alpha_sigma"),
        dbar_true=stack("dbar_true"),
        dbar_hat=stack("dbar_hat"),
        dbar_sigma=stack("dbar_sigma"),
        nees=np.array([r.nees() for r in res]),
        nis=stack("nis"),
        us_per_step=1e6 * wall / max(steps, 1),
        burn_in=burn_in,
    )


def baseline_study(
    runs: int = 50,
    seed: int = 0,
    scenario: StartupScenario = STARTUP,
    params: DriveParams = PAPER,
    window: float | None = None,
) -> dict[str, object]:
    """The eq. 24 least-squares estimator on the same runs (same seeds) as :func:`startup_study`.

    ``window=None``: one estimate from the whole record, compared with α at its end.
    """
    truth_rngs, noise_rngs = _seeds(seed, runs)
    ts, states, cur = startup_truth(scenario, params, truth_rngs, runs)
    a_hat, a_true = [], []
    wall = 0.0
    for i in range(runs):
        z = corrupt(states[i][:, :2], scenario.sensors, noise_rngs[i])
        w0 = time.perf_counter()
        t_end, a = direct_alpha(ts, z, cur, params, window=window, t0=0.0, omega0=(0.0, 0.0))
        wall += time.perf_counter() - w0
        idx = np.searchsorted(ts, t_end)
        a_hat.append(a)
        a_true.append(np.asarray(params.alpha(states[i][idx, 2])))
    a_hat_arr, a_true_arr = np.array(a_hat), np.array(a_true)
    a0 = params.alpha0
    d_hat, d_true = (a0 - a_hat_arr) / a0, (a0 - a_true_arr) / a0
    rel = (a_hat_arr[:, -1] - a_true_arr[:, -1]) / a_true_arr[:, -1]
    return {
        "filter": "eq24-ls",
        "runs": runs,
        "alpha_true": float(a_true_arr[:, -1].mean()),
        "alpha_hat": float(a_hat_arr[:, -1].mean()),
        "alpha_rel_error": float(rel.mean()),
        "alpha_rel_error_max": float(np.abs(rel).max()),
        "alpha_rmse": float(np.sqrt(np.mean((a_hat_arr - a_true_arr)[:, -1] ** 2))),
        "dbar_rmse": float(np.sqrt(np.mean((d_hat - d_true)[:, -1] ** 2))),
        "nees_mean": None,
        "us_per_step": 1e6 * wall / (runs * ts.size),
    }


def comparison_table(
    runs: int = 50,
    seed: int = 0,
    scenario: StartupScenario = STARTUP,
    formulation: str = "unknown",
    params: DriveParams = PAPER,
) -> list[dict[str, object]]:
    """EKF vs UKF vs eq. 24 baseline on the start-up: RMSE of α and D̄, ANEES, time per step."""
    rows = []
    for kind in ("ekf", "ukf"):
        s = startup_study(kind, formulation, runs, seed, scenario, params).summary()
        rows.append(
            {
                k: s[k]
                for k in (
                    "filter",
                    "formulation",
                    "runs",
                    "alpha_rmse",
                    "dbar_rmse",
                    "alpha_rel_error",
                    "nees_mean",
                    "us_per_step",
                )
            }
            | {"nees_passes": s["nees"]["passes"]}
        )  # type: ignore[index]
    b = baseline_study(runs, seed, scenario, params)
    rows.append(
        {
            k: b[k]
            for k in (
                "filter",
                "runs",
                "alpha_rmse",
                "dbar_rmse",
                "alpha_rel_error",
                "nees_mean",
                "us_per_step",
            )
        }
        | {"formulation": "-", "nees_passes": None}
    )
    return rows


def format_table(rows: list[dict[str, object]]) -> str:
    """A plain-text table of :func:`comparison_table` rows."""
    head = f"{'estimator':<10}{'law':<9}{'RMSE α':>10}{'RMSE D̄':>10}{'ANEES':>8}{'µs/step':>9}"
    lines = [head]
    for r in rows:
        ne = r["nees_mean"]
        lines.append(
            f"{r['filter']!s:<10}{r['formulation']!s:<9}{r['alpha_rmse']:>10.4f}"
            f"{r['dbar_rmse']:>10.5f}{'—' if ne is None else f'{ne:.2f}':>8}"
            f"{r['us_per_step']:>9.1f}"
        )
    return "\n".join(lines)

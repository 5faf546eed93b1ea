"""The start-up filters beside the paper's eq. 24 least squares, and what the CLI prints.

:func:`baseline_study` runs :func:`fdlab.estimation.direct_alpha` on the runs of
:func:`fdlab.estimation.startup_study` (same ``rng``, same truth and sensor noise);
:func:`comparison_table` puts the EKF, the UKF and the baseline side by side and
:func:`estimate_startup` is what ``fdlab estimate --scenario startup`` prints.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .._choices import FILTERS, Filter, Formulation
from .._random import RNGLike
from ..params import PAPER, DriveParams, alpha_from_dbar, dbar_from_alpha
from ._docs import shared_parameters
from .baseline import direct_alpha
from .process import STATE_NAMES
from .sensors import corrupt
from .startup import (
    STARTUP,
    StartupScenario,
    StartupStudy,
    _fresh,
    _replay,
    _run_generators,
    _truth,
    startup_study,
)

__all__ = [
    "BaselineStudy",
    "baseline_study",
    "comparison_table",
    "format_table",
    "StartupReport",
    "estimate_startup",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class BaselineStudy:
    """The eq. 24 least squares on the start-up runs (see :func:`baseline_study`).

    Attributes
    ----------
    runs : int
        Monte Carlo runs.
    alpha_true, alpha_hat : ndarray (runs,)
        True α at the end of the record and the estimate [N·s/m].
    dbar_rmse : float
        RMSE of D̄̂ = (α(0) − α̂)/α(0) (eq. 26) [–].
    us_per_step : float
        Compute per sample [µs].
    """

    runs: int
    alpha_true: Array
    alpha_hat: Array
    dbar_rmse: float
    us_per_step: float

    def to_dict(self) -> dict[str, object]:
        """Mean α, relative errors and RMSEs over the runs."""
        rel = (self.alpha_hat - self.alpha_true) / self.alpha_true
        return {
            "filter": "eq24-ls",
            "runs": self.runs,
            "alpha_true": float(self.alpha_true.mean()),
            "alpha_hat": float(self.alpha_hat.mean()),
            "alpha_rel_error": float(rel.mean()),
            "alpha_rel_error_max": float(np.abs(rel).max()),
            "alpha_rmse": float(np.sqrt(np.mean((self.alpha_hat - self.alpha_true) ** 2))),
            "dbar_rmse": self.dbar_rmse,
            "nees_mean": None,
            "us_per_step": self.us_per_step,
        }


def baseline_study(
    runs: int = 50,
    *,
    rng: RNGLike = None,
    scenario: StartupScenario = STARTUP,
    window: float | None = None,
    params: DriveParams = PAPER,
) -> BaselineStudy:
    """Run the eq. 24 least squares on the runs (same ``rng``) of :func:`startup_study`.

    Parameters
    ----------
    runs : int
        Monte Carlo runs.
    rng : int, Generator, SeedSequence or None
        Randomness (the same value as the study's gives the same runs).
    scenario : StartupScenario
        The start-up.
    window : float, optional
        Window of :func:`fdlab.estimation.direct_alpha` [s]; None: one estimate from the
        whole record, compared with α at its end.
    params : DriveParams
        The drive.

    Returns
    -------
    BaselineStudy
        The last window's estimate of every run.
    """
    truth_gens, noise_gens = _run_generators(rng, runs)
    ts, states, cur = _truth(scenario, truth_gens, params)
    a_hat, a_true = [], []
    wall = 0.0
    for i in range(runs):
        z = corrupt(states[i][:, :2], scenario.sensors, noise_gens[i])
        w0 = time.perf_counter()
        t_end, a = direct_alpha(ts, z, cur, window=window, t0=0.0, omega0=(0.0, 0.0), params=params)
        wall += time.perf_counter() - w0
        idx = np.searchsorted(ts, t_end)
        a_hat.append(a[-1])
        a_true.append(float(params.alpha(states[i][idx[-1], 2])))
    a_hat_arr, a_true_arr = np.array(a_hat), np.array(a_true)
    a0 = params.alpha0
    d_err = np.asarray(dbar_from_alpha(a_hat_arr, a0)) - np.asarray(dbar_from_alpha(a_true_arr, a0))
    return BaselineStudy(
        runs=runs,
        alpha_true=a_true_arr,
        alpha_hat=a_hat_arr,
        dbar_rmse=float(np.sqrt(np.mean(d_err**2))),
        us_per_step=1e6 * wall / (runs * ts.size),
    )


_TABLE_KEYS = ("filter", "formulation", "runs", "alpha_rmse", "dbar_rmse", "alpha_rel_error")


def comparison_table(
    runs: int = 50,
    *,
    rng: RNGLike = None,
    scenario: StartupScenario = STARTUP,
    formulation: Formulation = "unknown",
    params: DriveParams = PAPER,
) -> list[dict[str, object]]:
    """EKF vs UKF vs eq. 24 baseline on the start-up: RMSE of α and D̄, ANEES, time per step.

    Parameters
    ----------
    runs : int
        Monte Carlo runs (the same for the three estimators).
    rng : int or SeedSequence or None
        Randomness; a Generator would give each estimator different runs, so pass a seed.
    scenario : StartupScenario
        The start-up.
    formulation : {"known", "unknown"}
        The filters' formulation.
    params : DriveParams
        The drive.

    Returns
    -------
    list of dict
        One row per estimator (``filter``, ``formulation``, ``alpha_rmse``, ``dbar_rmse``,
        ``alpha_rel_error``, ``nees_mean``, ``nees_in_band_fraction``, ``nees_passes``,
        ``us_per_step``), the baseline last.
    """
    ss = _replay(rng)
    rows = []
    for kind in FILTERS:
        s = startup_study(
            kind, formulation, runs, rng=_fresh(ss), scenario=scenario, params=params
        ).summary()
        row = {k: s[k] for k in _TABLE_KEYS}
        ne = s["nees"]
        assert isinstance(ne, dict)
        rows.append(
            row
            | {
                "nees_mean": s["nees_mean"],
                "nees_in_band_fraction": s["nees_in_band_fraction"],
                "us_per_step": s["us_per_step"],
                "nees_passes": ne["passes"],
            }
        )
    b = baseline_study(runs, rng=_fresh(ss), scenario=scenario, params=params).to_dict()
    b["formulation"] = "-"
    rows.append(
        {k: b[k] for k in _TABLE_KEYS}
        | {
            "nees_mean": None,
            "nees_in_band_fraction": None,
            "us_per_step": b["us_per_step"],
            "nees_passes": None,
        }
    )
    return rows


def format_table(rows: list[dict[str, object]]) -> str:
    """Format :func:`comparison_table` rows as a plain-text table.

    Parameters
    ----------
    rows : list of dict
        The rows.

    Returns
    -------
    str
        One line per estimator under a header.
    """
    head = (
        f"{'estimator':<10}{'law':<9}{'RMSE α':>10}{'RMSE D̄':>10}{'ANEES':>8}"
        f"{'in band':>9}{'µs/step':>9}"
    )
    lines = [head]
    for r in rows:
        ne, frac = r["nees_mean"], r["nees_in_band_fraction"]
        lines.append(
            f"{r['filter']!s:<10}{r['formulation']!s:<9}{r['alpha_rmse']:>10.4f}"
            f"{r['dbar_rmse']:>10.5f}{'—' if ne is None else f'{ne:.2f}':>8}"
            f"{'—' if frac is None else f'{frac:.2f}':>9}{r['us_per_step']:>9.1f}"
        )
    return "\n".join(lines)


@dataclass(frozen=True)
class StartupReport:
    """What ``fdlab estimate --scenario startup`` prints (:func:`estimate_startup`).

    Attributes
    ----------
    study : StartupStudy
        The filter's Monte Carlo study.
    baseline : BaselineStudy
        The eq. 24 least squares on the same runs.
    params : DriveParams
        The drive.
    """

    study: StartupStudy
    baseline: BaselineStudy
    params: DriveParams = PAPER

    def to_dict(self) -> dict[str, object]:
        """Return the scenario, :meth:`StartupStudy.summary` at the record's end, the baseline."""
        sc, st = self.study.scenario, self.study
        b = self.baseline.to_dict()
        return {
            "scenario": "startup",
            "state_dim": 3,
            "state_names": list(STATE_NAMES[st.formulation]),
            "dbar_true_initial": sc.dbar_true,
            "current_A": sc.current,
            "prior_alpha": float(alpha_from_dbar(sc.prior_dbar, self.params.alpha0)),
            "prior_sigma_alpha": self.params.alpha0 * sc.prior_sigma_dbar,
            "nees_burn_in_s": st.burn_in,
            **st.summary(at_time=sc.duration),
            "baseline_eq24": {
                k: b[k] for k in ("alpha_hat", "alpha_rel_error", "alpha_rmse", "dbar_rmse")
            },
        }


@shared_parameters
def estimate_startup(
    kind: Filter = "ukf",
    formulation: Formulation = "unknown",
    runs: int = 50,
    *,
    rng: RNGLike = None,
    scenario: StartupScenario = STARTUP,
    params: DriveParams = PAPER,
) -> StartupReport:
    """Run the start-up study of one filter beside the eq. 24 baseline on the same runs.

    Parameters
    ----------
    {filter_parameters}
    runs : int
        Monte Carlo runs.
    rng : int, SeedSequence or None
        Randomness (both studies get the same runs).
    scenario : StartupScenario
        The start-up.
    params : DriveParams
        The drive.

    Returns
    -------
    StartupReport
        Study and baseline; ``to_dict()`` is the command's JSON.
    """
    ss = _replay(rng)
    study = startup_study(kind, formulation, runs, rng=_fresh(ss), scenario=scenario, params=params)
    base = baseline_study(runs, rng=_fresh(ss), scenario=scenario, params=params)
    return StartupReport(study, base, params)

"""RUL prognosis along a tracked life: filter → (wear-law learning) → RUL distribution → metrics.

Scenarios (:data:`SCENARIOS`):

``paper-square``
    The paper's unit (b = 10, m = 0.01) under Fig. 10's square; the wear law is known, so
    the filter tracks ``(ω1, ω2, D)`` and the RUL samples are drawn from ``N(D̂, P_DD)``.
``internal``
    A unit drawn from the internal randomness (``m ~ N(0.01, 0.001²)``, ``b ~ N(10, 1²)``,
    :func:`fdlab.reliability.paper_study`) whose m and b the estimator does not know: the
    filter tracks ``(ω1, ω2, α)`` and :class:`fdlab.reliability.WearLawEstimator` learns
    (b, m) from α̂ against the estimated contact energy after every start-up.

One prediction is made at the end of every start-up window (once per duty cycle), with the
future usage assumed to be the same square (or another :class:`fdlab.inputs.CycleSource`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from .._choices import RUL_SCENARIOS as SCENARIOS
from .._choices import Filter, RULScenario
from .._docs import fill_doc
from .._random import RNGLike, seed_sequence
from ..estimation.filters import FilterConfig
from ..estimation.life import LIFE, run_life
from ..estimation.track import TrackResult
from ..inputs import FIG10, CycleSource, ExponentialSquare
from ..params import PAPER, DriveParams
from .calibration import SPREAD_SCALE
from .metrics import alpha_lambda, interval_coverage, prognostic_horizon, relative_accuracy
from .rul import (
    SHARP_STAGE_S,
    RULPrediction,
    WearLawEstimator,
    _linear_law,
    contact_energy,
    predict_rul,
    reduced_model_error,
)

__all__ = [
    "SCENARIOS",
    "RULStudy",
    "RULCoverage",
    "rul_coverage",
    "unit_for",
    "track_unit",
    "predict_along",
    "run_rul",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class RULStudy:
    """Everything a RUL study produced (see :func:`run_rul`).

    Attributes
    ----------
    scenario : {"paper-square", "internal"}
        The scenario of the unit.
    unit : DriveParams
        The true unit.
    track : TrackResult
        The filter's whole-life track.
    predictions : list of RULPrediction
        One RUL distribution after every start-up.
    eol : float
        True end of life [s].
    wear_law : list of (b̂, m̂, σb, σm)
        The learned law after each start-up (unknown law; empty when it is known).
    wall_s : float
        Wall time of the study [s].
    model_rel_sigma : float
        The reduced model's own relative error included in the intervals [–].
    spread_scale : float
        Factor applied to every prediction's spread about its median [–]
        (:data:`fdlab.reliability.SPREAD_SCALE`; 1: as predicted).
    """

    scenario: str
    unit: DriveParams
    track: TrackResult
    predictions: list[RULPrediction]
    eol: float
    wear_law: list[tuple[float, float, float, float]]
    wall_s: float
    model_rel_sigma: float = 0.0
    spread_scale: float = 1.0

    @property
    def t(self) -> Array:
        """Prediction times [s]."""
        return np.array([p.t for p in self.predictions])

    @property
    def rul(self) -> Array:
        """Predicted RUL medians [s]."""
        return np.array([p.median for p in self.predictions])

    @property
    def rul_true(self) -> Array:
        """True RUL at the prediction times [s]."""
        return self.eol - self.t

    @property
    def lo(self) -> Array:
        """Lower bounds (5 %) of the predictions [s]."""
        return np.array([p.lo for p in self.predictions])

    @property
    def hi(self) -> Array:
        """Upper bounds (95 %) of the predictions [s]."""
        return np.array([p.hi for p in self.predictions])

    def to_dict(self) -> dict[str, object]:
        """JSON-ready: the metrics, every prediction in hours, the learned law, the factors.

        The keys ``fdlab rul --json`` prints (besides its own arguments).
        """
        law = self.wear_law[-1] if self.wear_law else None
        return {
            "filter": self.track.filter_kind,
            "formulation": self.track.formulation,
            "unit": dict(zip(("b", "m"), _linear_law(self.unit), strict=True)),
            **self.metrics(),
            "predictions": [p.as_hours for p in self.predictions],
            "wear_law_final": (
                None
                if law is None
                else dict(zip(("b", "m", "sigma_b", "sigma_m"), law, strict=True))
            ),
            "model_rel_sigma": self.model_rel_sigma,
            "spread_scale": self.spread_scale,
            "samples": int(self.predictions[0].samples.size) if self.predictions else 0,
            "wall_s": self.wall_s,
        }

    def metrics(self, alpha: float = 0.2, lambdas: tuple[float, ...] = (0.25, 0.5, 0.75)) -> dict:
        """Prognostic metrics (hours in the ``_h`` keys).

        ``interval_coverage_90`` is, per λ of ``alpha_lambda["lambdas"]``, 1.0 if the 90 %
        interval of the prediction used at ``t_λ`` contains the true RUL, else 0.0 (the
        fraction over units is :func:`rul_coverage`); ``interval_coverage_90_all`` is the
        fraction over all the predictions of this life.

        Parameters
        ----------
        alpha : float
            Half-width of the α-λ cone, a fraction of the true RUL [–].
        lambdas : tuple of float
            Fractions of the prediction window at which α-λ and coverage are judged [–].

        Returns
        -------
        dict
            JSON-ready metrics.
        """
        al = alpha_lambda(self.t, self.rul, self.eol, alpha, lambdas)
        ra = relative_accuracy(self.t, self.rul, self.eol)
        lo, hi = self.lo, self.hi
        covered = (lo <= self.rul_true) & (self.rul_true <= hi)
        per_lambda = interval_coverage(self.t, lo, hi, self.eol, lambdas)
        return {
            "life_h": self.eol / 3600.0,
            "prognostic_horizon_h": prognostic_horizon(self.t, self.rul, self.eol) / 3600.0,
            "prognostic_horizon_alpha": 0.05,
            "alpha_lambda": al.to_dict(),
            "relative_accuracy_mean": float(np.mean(ra)),
            "interval_coverage_90": [float(c) for c in per_lambda],
            "interval_coverage_90_all": float(np.mean(covered)),
        }


@dataclass(frozen=True)
class RULCoverage:
    """How often the 90 % RUL intervals of several lives contain the true RUL.

    Attributes
    ----------
    units : int
        Lives pooled.
    lambdas : tuple of float
        Fractions of the prediction window at which the intervals are judged [–].
    coverage : ndarray (len(lambdas),)
        Fraction of the lives whose interval at ``t_λ`` contains the true RUL [–].
    coverage_all : float
        Fraction over all the predictions of all the lives [–].
    alpha_lambda_pass : ndarray (len(lambdas),)
        Fraction of the lives passing α-λ (α = 0.2) at each λ [–].
    """

    units: int
    lambdas: tuple[float, ...]
    coverage: Array
    coverage_all: float
    alpha_lambda_pass: Array

    def to_dict(self) -> dict[str, object]:
        """JSON-ready: ``interval_coverage_90`` per λ, as ``fdlab rul --json`` names it."""
        return {
            "units": self.units,
            "lambdas": list(self.lambdas),
            "interval_coverage_90": self.coverage.tolist(),
            "interval_coverage_90_all": self.coverage_all,
            "alpha_lambda_pass": self.alpha_lambda_pass.tolist(),
        }


def rul_coverage(
    studies: list[RULStudy], lambdas: tuple[float, ...] = (0.25, 0.5, 0.75)
) -> RULCoverage:
    """Pool the interval coverage and α-λ passes of several :class:`RULStudy` lives.

    Parameters
    ----------
    studies : list of RULStudy
        One study per unit (each a whole life with its predictions).
    lambdas : tuple of float
        The fractions of each life [–] at which coverage and α-λ are judged.

    Returns
    -------
    RULCoverage
        The coverage of the 90 % intervals per λ and over all predictions, and the α-λ
        pass rate per λ.
    """
    if not studies:
        raise ValueError("studies must hold at least one RULStudy")
    mets = [s.metrics(lambdas=lambdas) for s in studies]
    cov = np.mean([m["interval_coverage_90"] for m in mets], axis=0)
    passes = np.mean([m["alpha_lambda"]["pass"] for m in mets], axis=0)
    inside = np.concatenate([(s.lo <= s.rul_true) & (s.rul_true <= s.hi) for s in studies])
    return RULCoverage(len(studies), tuple(lambdas), cov, float(np.mean(inside)), passes)


def unit_for(scenario: str, unit_seed: int = 0) -> DriveParams:
    """Return the true unit of a scenario.

    Parameters
    ----------
    scenario : {"paper-square", "internal"}
        ``paper-square``: the paper's unit; ``internal``: one drawn from the internal
        randomness.
    unit_seed : int
        Seed of the draw (``internal``).

    Returns
    -------
    DriveParams
        The unit.
    """
    if scenario == "paper-square":
        return PAPER
    if scenario == "internal":
        from .sampling import paper_study

        return paper_study("internal").draw(unit_seed)[0]
    raise ValueError(f"scenario must be one of {SCENARIOS}, got {scenario!r}")


_doc = fill_doc(
    unit="""
        scenario : {"paper-square", "internal"}
            See the module doc.
        unit_seed : int
            Seed of the unit's m, b (``internal``).
        kind : {"ekf", "ukf"}
            The filter.
    """,
    prediction="""
        usage : CycleSource
            Assumed future usage.
        n_samples : int
            RUL samples per prediction, ≥ 10.
    """,
)


@_doc
def track_unit(
    scenario: RULScenario = "internal",
    unit_seed: int = 0,
    kind: Filter = "ekf",
    rng: RNGLike = None,
) -> tuple[DriveParams, TrackResult]:
    """Track the whole life of a scenario's unit: the true unit and the filter's track.

    Parameters
    ----------
    {unit}
    rng : int, Generator, SeedSequence or None
        Randomness of the sensor noise (default ``unit_seed``).
    """
    if scenario not in SCENARIOS:
        raise ValueError(f"scenario must be one of {SCENARIOS}, got {scenario!r}")
    unit = unit_for(scenario, unit_seed)
    known = scenario == "paper-square"
    sc = LIFE if known else replace(LIFE, q_third_coast=1e-6)
    track = run_life(
        FilterConfig(kind, "known" if known else "unknown"),
        sc,
        np.random.default_rng(unit_seed if rng is None else rng),
        params=PAPER,
        true_params=unit,
    )
    if track.failure_time is None:
        raise RuntimeError("the tracked unit did not fail within the simulated horizon")
    return unit, track


@_doc
def predict_along(
    track: TrackResult,
    unit: DriveParams,
    scenario: RULScenario,
    usage: CycleSource = FIG10,
    n_samples: int = 400,
    rng: RNGLike = None,
    *,
    spread_scale: float | None = None,
) -> RULStudy:
    """Predict the RUL after every start-up of a tracked life.

    Parameters
    ----------
    track : TrackResult
        A whole life from :func:`track_unit` (its formulation decides known/unknown law).
    unit : DriveParams
        The true unit (recorded in the study).
    scenario : {"paper-square", "internal"}
        The unit's scenario (recorded in the study).
    {prediction}
    rng : int, Generator, SeedSequence or None
        Randomness of the RUL sampling and of the model error.
    spread_scale : float, optional
        Factor on every prediction's spread about its median [–]; default the calibrated
        :data:`~fdlab.reliability.SPREAD_SCALE` of the formulation where the design is the
        calibrated one (EKF, Fig. 10 usage), else 1.

    Returns
    -------
    RULStudy
        The predictions, the learned law and the factors applied (``wall_s``: the
        prediction's own time).
    """
    if n_samples < 10:
        raise ValueError(f"n_samples must be >= 10, got {n_samples!r}")
    if track.failure_time is None:
        raise ValueError("track must be a whole life (failure_time set)")
    wall0 = time.perf_counter()
    known = track.formulation == "known"
    if spread_scale is None:
        calibrated = track.filter_kind == "ekf" and usage == FIG10
        spread_scale = SPREAD_SCALE[track.formulation] if calibrated else 1.0
    gen = np.random.default_rng(rng)
    model_rng = gen.spawn(1)[0]
    model_sigma = reduced_model_error(usage=usage, params=PAPER)
    # the wear law is learned from α̂ against the contact energy when it is unknown
    energy = None if known else contact_energy(track.t, track.x, track.alpha_hat, track.current)
    law = WearLawEstimator(c=PAPER.c)
    preds: list[RULPrediction] = []
    laws: list[tuple[float, float, float, float]] = []
    random_law = isinstance(usage, ExponentialSquare)  # on-times memoryless: no remainder
    for j, k in enumerate(track.startup_ends):
        t_k = float(track.t[k])
        t_on = float(track.switch_on_times[j]) if j < track.switch_on_times.size else t_k
        remaining = None
        if not random_law:  # what is left of the assumed usage's current on phase
            th = float(usage.cycles(j, j + 1)[0][0])
            remaining = max(t_on + th - t_k, 0.0)
        if energy is None:
            d = gen.normal(track.x[k, 2], np.sqrt(track.P[k, 2, 2]), n_samples)
            b, m = (np.full(n_samples, v) for v in _linear_law(PAPER))
            alpha = b - m * d
        else:
            law.update(float(energy[k]), float(track.alpha_hat[k]), float(track.alpha_sigma[k]))
            b, m = law.sample(n_samples, gen)
            alpha = gen.normal(track.alpha_hat[k], track.alpha_sigma[k], n_samples)
            mean, cov = law.mean, law.cov
            laws.append(
                (
                    float(mean[0]),
                    float(mean[1]),
                    float(np.sqrt(cov[0, 0])),
                    float(np.sqrt(cov[1, 1])),
                )
            )
        alpha = np.maximum(alpha, 1e-6)
        settle = max(t_on + SHARP_STAGE_S - t_k, 0.0)  # the rest of the sharp stage
        pred = predict_rul(
            t_k, alpha, b, m, usage, PAPER, remaining, gen, speeds=track.x[k, :2], settle=settle
        )
        preds.append(pred.with_model_error(model_sigma, model_rng).scaled(spread_scale))
    wall = time.perf_counter() - wall0
    eol = float(track.failure_time)
    return RULStudy(scenario, unit, track, preds, eol, laws, wall, model_sigma, spread_scale)


@_doc
def run_rul(
    scenario: RULScenario = "internal",
    unit_seed: int = 0,
    kind: Filter = "ekf",
    usage: CycleSource = FIG10,
    n_samples: int = 400,
    rng: RNGLike = None,
    *,
    spread_scale: float | None = None,
) -> RULStudy:
    """Track a unit's life, predict its RUL after every start-up, and return the study.

    :func:`track_unit`, then :func:`predict_along`. The intervals include the reduced
    model's own error (:func:`reduced_model_error` of the nominal drive under ``usage``,
    :meth:`RULPrediction.with_model_error`).

    Parameters
    ----------
    {unit}
    {prediction}
    rng : int, Generator, SeedSequence or None
        Root of the randomness (default ``unit_seed``): its first child drives the sensor
        noise, its second the RUL sampling.
    spread_scale : float, optional
        Factor on the predictions' spread [–] (see :func:`predict_along`).

    Returns
    -------
    RULStudy
        The track, the predictions and what was applied to them.
    """
    if n_samples < 10:
        raise ValueError(f"n_samples must be >= 10, got {n_samples!r}")
    wall0 = time.perf_counter()
    root = seed_sequence(unit_seed if rng is None else rng)
    noise_ss, predict_ss = root.spawn(2)
    unit, track = track_unit(scenario, unit_seed, kind, noise_ss)
    study = predict_along(
        track, unit, scenario, usage, n_samples, predict_ss, spread_scale=spread_scale
    )
    return replace(study, wall_s=time.perf_counter() - wall0)

"""Small studies behind the course's experiments and explorers (estimation, prognosis, control).

Each function is one experiment a notebook asks the reader to predict and then run, small
enough to rerun when a slider moves:

* :func:`startup_runs` draws the start-up scenario's truth and encoder readings once, and
  :func:`filter_runs` filters them with any tuning, including a measurement covariance R
  that differs from the encoders' true noise (a mis-tuned filter). NEES and NIS are
  judged per instant against the two-sided 95 % band of their Monte Carlo average
  (Bar-Shalom, Li & Kirubarajan, §5.4).
* :func:`sigma_point_cloud` pushes a prior through one prediction three ways: a Monte
  Carlo cloud, the unscented transform's sigma points, and the EKF's linearisation.
* :func:`example_predictions` is a fixed sequence of RUL predictions for defining the
  prognostic metrics.
* :func:`derating_point` is one closed-loop life of a derating policy, as ratios to the
  open loop.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a friction
drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._docs import doc as _doc
from .params import PAPER, DriveParams

if TYPE_CHECKING:  # pragma: no cover
    from .estimation.filters import FilterConfig
    from .estimation.startup import StartupScenario
    from .inputs import Schedule
    from .loop.life import LifeResult
    from .loop.pi import PIController

__all__ = [
    "StartupRuns",
    "startup_runs",
    "FilterRuns",
    "filter_runs",
    "SigmaPointCloud",
    "sigma_point_cloud",
    "example_predictions",
    "DeratingPoint",
    "derating_point",
]

Array = NDArray[np.float64]


@_doc
@dataclass(frozen=True)
class StartupRuns:
    """Truth and encoder readings of ``runs`` start-ups, drawn once, filtered many times.

    Attributes
    ----------
    {sample_instants}
    states : ndarray, shape (runs, n, 3)
        True (ω1 [rad/s], ω2 [rad/s], D [–]) at the samples.
    current : ndarray, shape (n,)
        Motor current [A].
    z : ndarray, shape (runs, n, 2)
        Encoder readings of (ω1, ω2) [rad/s].
    scenario : StartupScenario
        What was simulated (its ``sensors`` are the true encoder noise).
    """

    t: Array
    states: Array = field(repr=False)
    current: Array = field(repr=False)
    z: Array = field(repr=False)
    scenario: StartupScenario

    @property
    def runs(self) -> int:
        """Number of Monte Carlo runs."""
        return int(self.states.shape[0])


def startup_runs(
    runs: int = 20,
    *,
    duration: float = 0.5,
    rng: int | np.random.Generator | np.random.SeedSequence | None = 0,
    scenario: StartupScenario | None = None,
    params: DriveParams = PAPER,
) -> StartupRuns:
    """Draw the start-up truth (with torque disturbances) and its encoder readings.

    Parameters
    ----------
    runs : int
        Monte Carlo runs (>= 1).
    duration : float
        Data length [s] (> 0); replaces the scenario's.
    rng : int, Generator or SeedSequence
        Randomness, normalised with :func:`numpy.random.default_rng`. Run i draws its
        disturbances and its sensor noise from the i-th spawned child only, exactly as
        :func:`fdlab.estimation.startup_study` does for the same integer seed.
    scenario : StartupScenario, optional
        Default :data:`fdlab.estimation.STARTUP` (D̄ = 0.5, 20 A from rest).
    params : DriveParams
        The true drive.
    """
    from .estimation.sensors import corrupt
    from .estimation.startup import STARTUP, startup_truth

    if not (isinstance(runs, int | np.integer) and runs >= 1):
        raise ValueError(f"runs must be an integer >= 1, got {runs!r}")
    if not (math.isfinite(duration) and duration > 0.0):
        raise ValueError(f"duration must be finite and > 0 s, got {duration!r}")
    sc = replace(STARTUP if scenario is None else scenario, duration=float(duration))
    children = np.random.default_rng(rng).spawn(int(runs))
    pairs = [child.spawn(2) for child in children]
    t, states, current = startup_truth(sc, generators=[a for a, _ in pairs], params=params)
    z = np.stack([corrupt(states[i, :, :2], sc.sensors, b) for i, (_, b) in enumerate(pairs)])
    return StartupRuns(t, states, current, z, sc)


@_doc
@dataclass(frozen=True)
class FilterRuns:
    """One filter tuning run over every start-up of a :class:`StartupRuns`.

    Attributes
    ----------
    {sample_instants}
    alpha_hat, alpha_sigma, alpha_true : ndarray, shape (runs, n)
        α̂, its standard deviation and the true α [N·s/m].
    nees, nis : ndarray, shape (runs, n)
        NEES of the 3-state estimate and NIS of the 2 encoder innovations [–].
    burn_in : float
        Start of the judged instants [s].
    label : str
        The tuning, for figures.
    """

    t: Array
    alpha_hat: Array = field(repr=False)
    alpha_sigma: Array = field(repr=False)
    alpha_true: Array = field(repr=False)
    nees: Array = field(repr=False)
    nis: Array = field(repr=False)
    burn_in: float
    label: str

    @_doc
    def band(self, which: str = "nees", probability: float = 0.95) -> tuple[float, float]:
        """Two-sided band of the per-instant average over the runs (χ² of runs·dof).

        {band_section}
        """
        from .estimation.consistency import chi2_interval

        return chi2_interval(self._dof(which), self.nees.shape[0], probability)

    @_doc
    def average(self, which: str = "nees") -> Array:
        """Per-instant average over the runs (ANEES or ANIS), shape (n,).

        {which_section}
        """
        return np.asarray(np.nanmean(self._values(which), axis=0), dtype=float)

    @_doc
    def fraction_inside(self, which: str = "nees", probability: float = 0.95) -> float:
        """Fraction of the instants after the burn-in whose average lies inside the band.

        {band_section}
        """
        from .estimation.consistency import check_consistency

        after = self.t >= self.burn_in
        return check_consistency(
            self._values(which)[:, after], self._dof(which), probability
        ).fraction_inside

    @_doc
    def fraction_below(self, which: str = "nees", probability: float = 0.95) -> float:
        """Fraction of the instants after the burn-in below the band (a conservative filter).

        {band_section}
        """
        after = self.t >= self.burn_in
        return float(np.mean(self.average(which)[after] < self.band(which, probability)[0]))

    @_doc
    def mean_after_burn_in(self, which: str = "nees") -> float:
        """Time average of the per-instant average after the burn-in.

        {which_section}
        """
        return float(np.mean(self.average(which)[self.t >= self.burn_in]))

    def alpha_rmse(self) -> float:
        """RMSE of α̂ over the runs and the instants after the burn-in [N·s/m]."""
        after = self.t >= self.burn_in
        return float(np.sqrt(np.mean((self.alpha_hat - self.alpha_true)[:, after] ** 2)))

    def passes(self, required: float = 0.9) -> bool:
        """Consistent: NEES and NIS averages inside their bands at >= ``required`` of instants.

        Parameters
        ----------
        required : float
            Fraction of the instants after the burn-in that must lie inside [–].
        """
        return self.fraction_inside("nees") >= required and self.fraction_inside("nis") >= required

    def to_dict(self) -> dict[str, object]:
        """Plain-data summary (fractions and means after the burn-in)."""
        return {
            "label": self.label,
            "runs": int(self.nees.shape[0]),
            "burn_in_s": self.burn_in,
            "alpha_rmse": self.alpha_rmse(),
            "nees_mean": self.mean_after_burn_in("nees"),
            "nees_band": list(self.band("nees")),
            "nees_in_band_fraction": self.fraction_inside("nees"),
            "nees_below_band_fraction": self.fraction_below("nees"),
            "nis_mean": self.mean_after_burn_in("nis"),
            "nis_band": list(self.band("nis")),
            "nis_in_band_fraction": self.fraction_inside("nis"),
            "passes": self.passes(),
        }

    def _dof(self, which: str) -> int:
        if which not in ("nees", "nis"):
            raise ValueError(f"which must be 'nees' or 'nis', got {which!r}")
        return 3 if which == "nees" else 2

    def _values(self, which: str) -> Array:
        self._dof(which)
        return self.nees if which == "nees" else self.nis


def filter_runs(
    data: StartupRuns,
    config: FilterConfig,
    *,
    R: ArrayLike | None = None,
    burn_in: float = 0.1,
    params: DriveParams = PAPER,
    label: str | None = None,
) -> FilterRuns:
    """Filter every start-up of ``data`` with ``config`` (and, optionally, an assumed R).

    Parameters
    ----------
    data : StartupRuns
        Truth and readings (:func:`startup_runs`).
    config : fdlab.estimation.FilterConfig
        Filter kind, formulation and process noise Q.
    R : array_like, shape (2, 2), optional
        The measurement covariance the filter *assumes* [(rad/s)²]; default the encoders'
        true one. A smaller R than the truth makes the filter overconfident.
    burn_in : float
        Instants before it are not judged [s] (>= 0).
    params : DriveParams
        The filter's model.
    label : str, optional
        Name of the tuning.
    """
    from .estimation.consistency import nees as nees_of
    from .estimation.filters import DriveEstimator, make_prior
    from .estimation.track import truth_in_formulation

    if not (math.isfinite(burn_in) and burn_in >= 0.0):
        raise ValueError(f"burn_in must be finite and >= 0 s, got {burn_in!r}")
    sc = data.scenario
    x0, P0 = make_prior(
        sc.prior_dbar, sc.prior_sigma_dbar, formulation=config.formulation, params=params
    )
    n = data.t.size
    dt = np.diff(data.t, prepend=0.0)
    xs = np.empty((data.runs, n, 3))
    Ps = np.empty((data.runs, n, 3, 3))
    nis = np.empty((data.runs, n))
    for i in range(data.runs):
        est = DriveEstimator(config, x0, P0, params=params, sensors=sc.sensors, R=R)
        for k in range(n):
            est.predict(float(data.current[k]), float(dt[k]))
            nis[i, k] = est.update(data.z[i, k])
            xs[i, k], Ps[i, k] = est.x, est.P
    truth = np.stack(
        [truth_in_formulation(s, config.formulation, params=params) for s in data.states]
    )
    alpha_true = np.asarray(params.alpha(data.states[..., 2]), dtype=float)
    if config.formulation == "unknown":
        alpha_hat, alpha_sigma = xs[..., 2], np.sqrt(Ps[..., 2, 2])
    else:
        alpha_hat = np.asarray(params.wear.alpha(xs[..., 2]), dtype=float)
        alpha_sigma = np.abs(np.asarray(params.wear.dalpha_dD(xs[..., 2]))) * np.sqrt(Ps[..., 2, 2])
    name = label or f"{config.kind.upper()}, {config.formulation} law"
    return FilterRuns(
        t=data.t,
        alpha_hat=alpha_hat,
        alpha_sigma=alpha_sigma,
        alpha_true=alpha_true,
        nees=np.asarray(nees_of(truth, xs, Ps), dtype=float),
        nis=nis,
        burn_in=float(burn_in),
        label=name,
    )


@dataclass(frozen=True)
class SigmaPointCloud:
    """A prior pushed through one prediction: Monte Carlo, unscented transform, EKF.

    States are the unknown-law filter's ``(ω1 [rad/s], ω2 [rad/s], α [N·s/m])``.

    Attributes
    ----------
    dt, current : float
        Prediction interval [s] and the held current [A].
    prior_mean, prior_cov : ndarray, shapes (3,), (3, 3)
        The Gaussian prior [state units, their squares].
    samples_before, samples_after : ndarray, shape (n, 3)
        A Monte Carlo cloud of the prior and its image under the transition [state units].
    sigma_before, sigma_after : ndarray, shape (7, 3)
        The sigma points and their images [state units].
    weights_mean, weights_cov : ndarray, shape (7,)
        The unscented transform's weights [–].
    ut_mean, ut_cov, ekf_mean, ekf_cov, mc_mean, mc_cov : ndarray
        The predicted mean (3,) and covariance (3, 3) of each method [state units, squares].
    """

    dt: float
    current: float
    prior_mean: Array
    prior_cov: Array
    samples_before: Array = field(repr=False)
    samples_after: Array = field(repr=False)
    sigma_before: Array = field(repr=False)
    sigma_after: Array = field(repr=False)
    weights_mean: Array = field(repr=False)
    weights_cov: Array = field(repr=False)
    ut_mean: Array = field(repr=False)
    ut_cov: Array = field(repr=False)
    ekf_mean: Array = field(repr=False)
    ekf_cov: Array = field(repr=False)
    mc_mean: Array = field(repr=False)
    mc_cov: Array = field(repr=False)

    def to_dict(self) -> dict[str, object]:
        """Return the three predicted means and standard deviations of ω2 [rad/s]."""
        out: dict[str, object] = {"dt_s": self.dt, "current_A": self.current}
        for name in ("mc", "ut", "ekf"):
            mean, cov = getattr(self, f"{name}_mean"), getattr(self, f"{name}_cov")
            out[f"{name}_omega_wheel"] = float(mean[1])
            out[f"{name}_omega_wheel_sigma"] = float(math.sqrt(cov[1, 1]))
        return out


def sigma_point_cloud(
    *,
    mean: ArrayLike = (60.0, 2.0, 8.0),
    std: ArrayLike = (10.0, 0.5, 3.0),
    dt: float = 0.1,
    current: float = 20.0,
    samples: int = 2000,
    merwe: tuple[float, float, float] = (1.0, 2.0, 0.0),
    rng: int | np.random.Generator | np.random.SeedSequence | None = 0,
    params: DriveParams = PAPER,
) -> SigmaPointCloud:
    """Predict a Gaussian prior of ``(ω1, ω2, α)`` over ``dt`` three ways.

    Parameters
    ----------
    mean, std : array_like, shape (3,)
        Prior mean and standard deviations (independent) of ω1, ω2 [rad/s] and α [N·s/m];
        the default is a start-up 50 ms in, with α known only to ±3 N·s/m.
    dt : float
        Prediction interval [s] (> 0), one RK4 transition of eqs. 4, 5 with α held.
    current : float
        Held motor current [A].
    samples : int
        Size of the Monte Carlo cloud (>= 10).
    merwe : (alpha, beta, kappa)
        :class:`filterpy.kalman.MerweScaledSigmaPoints` parameters. The default spreads the
        points to ±√3 σ so that they can be seen; the filters of fdlab use alpha = 0.1.
    rng : int, Generator or SeedSequence
        Randomness of the cloud.
    params : DriveParams
    """
    from filterpy.kalman import MerweScaledSigmaPoints

    from .estimation.process import transition, transition_jacobian

    m = np.asarray(mean, dtype=float)
    s = np.asarray(std, dtype=float)
    if m.shape != (3,) or s.shape != (3,) or not (np.all(np.isfinite(m)) and np.all(s > 0)):
        raise ValueError("mean must be 3 finite numbers and std 3 positive numbers")
    if not (math.isfinite(dt) and dt > 0.0):
        raise ValueError(f"dt must be finite and > 0 s, got {dt!r}")
    if samples < 10:
        raise ValueError(f"samples must be >= 10, got {samples!r}")
    P = np.diag(s**2)
    cloud = np.random.default_rng(rng).multivariate_normal(m, P, size=int(samples))
    after = transition(cloud, current, dt, "unknown", params=params)
    points = MerweScaledSigmaPoints(3, alpha=merwe[0], beta=merwe[1], kappa=merwe[2])
    sig = points.sigma_points(m, P)
    sig_after = transition(sig, current, dt, "unknown", params=params)
    ut_mean = points.Wm @ sig_after
    dev = sig_after - ut_mean
    ut_cov = (points.Wc[:, None] * dev).T @ dev
    ekf_mean, F = transition_jacobian(m, current, dt, "unknown", params=params)
    return SigmaPointCloud(
        dt=float(dt),
        current=float(current),
        prior_mean=m,
        prior_cov=P,
        samples_before=cloud,
        samples_after=after,
        sigma_before=sig,
        sigma_after=sig_after,
        weights_mean=np.asarray(points.Wm, dtype=float),
        weights_cov=np.asarray(points.Wc, dtype=float),
        ut_mean=ut_mean,
        ut_cov=ut_cov,
        ekf_mean=np.asarray(ekf_mean, dtype=float),
        ekf_cov=F @ P @ F.T,
        mc_mean=after.mean(axis=0),
        mc_cov=np.cov(after, rowvar=False),
    )


@_doc
def example_predictions() -> tuple[Array, Array, float]:
    """Return a fixed sequence of RUL predictions for defining the prognostic metrics.

    A unit fails at EOL = 100 h; a prediction is made every 5 h from t = 5 h. The first
    predictions are 40 % too optimistic, the error decays with a 20-h time constant, and a
    small ripple of ±1.5 h remains.

    Returns
    -------
    t : ndarray, shape (19,)
        Prediction times [s].
    rul : ndarray, shape (19,)
        Predicted RUL [s].
    {eol}
    """
    hour = 3600.0
    eol = 100.0 * hour
    t = np.arange(5.0, 100.0, 5.0) * hour
    true = eol - t
    rul = true * (1.0 + 0.4 * np.exp(-(t - t[0]) / (20.0 * hour))) + 1.5 * hour * np.sin(
        t / (7.0 * hour)
    )
    return t, rul, eol


@dataclass(frozen=True)
class DeratingPoint:
    """One closed-loop life of a derating policy, against the open loop.

    Attributes
    ----------
    k_speed, k_current : float
        The policy's speed and current derating (see :class:`fdlab.loop.AdaptivePolicy`) [–].
    life_h : float
        Life of the closed loop [h].
    life_ratio, distance_ratio : float
        Life and distance per cycle over the open loop's [–].
    """

    k_speed: float
    k_current: float
    life_h: float
    life_ratio: float
    distance_ratio: float

    def to_dict(self) -> dict[str, float]:
        """Plain-data form."""
        return {
            "k_speed": self.k_speed,
            "k_current": self.k_current,
            "life_h": self.life_h,
            "life_ratio": self.life_ratio,
            "distance_ratio": self.distance_ratio,
        }


def derating_point(
    k_speed: float,
    k_current: float,
    *,
    ctrl: PIController,
    open_loop: LifeResult,
    usage: Schedule | None = None,
    knee: float = 0.5,
    params: DriveParams = PAPER,
) -> DeratingPoint:
    """Compute the life of the soft-stage loop with a speed and a current derating, as ratios.

    Parameters
    ----------
    k_speed, k_current : float
        Derating of the speed reference at D̄ = 1 and of the current limit from ``knee``
        to D̄ = 1, each in [0, 1) [–].
    ctrl : fdlab.loop.PIController
    open_loop : fdlab.loop.LifeResult
        The open loop under the same usage (:func:`fdlab.loop.open_loop_life`).
    usage : Schedule, optional
        Default :data:`fdlab.inputs.FIG10`.
    knee : float
        D̄ from which the current limit is derated, in [0, 1) [–].
    params : DriveParams
    """
    from .inputs import FIG10
    from .loop.life import closed_loop_life
    from .loop.policy import SOFT_ONLY

    if open_loop.life is None:
        raise ValueError("open_loop must end in failure within its horizon")
    policy = SOFT_ONLY.with_values(k_speed=k_speed, k_current=k_current, knee=knee)
    life = closed_loop_life(FIG10 if usage is None else usage, ctrl, policy, params=params)
    if life.life is None:
        raise ValueError("the closed loop must end in failure within its horizon")
    return DeratingPoint(
        k_speed=policy.k_speed,
        k_current=policy.k_current,
        life_h=float(life.life / 3600.0),
        life_ratio=float(life.life / open_loop.life),
        distance_ratio=float(life.distance_per_cycle / open_loop.distance_per_cycle),
    )

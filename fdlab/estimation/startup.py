"""The start-up scenario: a partly worn drive starts from rest; filter it, many times.

:class:`StartupScenario` (:data:`STARTUP`): a drive at D̄ = 0.5 (true α = 5) starts from
rest at 20 A; the filter believes it is new (α = 10) with a wide variance. One second of
1 kHz encoder data. :data:`STARTUP_WORN` is a second scenario (a drive at D̄ = 0.8
started at 12 A) the unknown law's drift gain is judged on. :func:`startup_truth`
simulates the truth (with torque disturbances, so that the filter's process noise is a
property of the truth), :func:`run_startup` filters one run, :func:`startup_study` runs
the Monte Carlo of one filter (:mod:`fdlab.estimation.comparison` sets it beside the
eq. 24 least squares). Consistency is judged per instant
(:mod:`fdlab.estimation.consistency`).

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import NDArray

from .. import inputs, model
from .._choices import Filter, Formulation
from .._random import RNGLike
from ..params import PAPER, DriveParams
from ..simulation import simulate
from .consistency import Consistency, check_consistency
from .filters import DriveEstimator, FilterConfig, make_prior
from .sensors import DEFAULT_SENSORS, EncoderSpec, corrupt, sample_times
from .track import RAW, TrackResult, assemble_track

__all__ = [
    "StartupScenario",
    "STARTUP",
    "STARTUP_WORN",
    "startup_truth",
    "run_startup",
    "BURN_IN",
    "StartupStudy",
    "startup_study",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class StartupScenario:
    """A start-up from rest of a partly worn drive.

    Parameters
    ----------
    dbar_true : float
        True D̄ at the start [–] (0.5: α = 5 for the paper's law).
    current : float
        Step current [A].
    duration : float
        Data length [s].
    prior_dbar, prior_sigma_dbar : float
        The filter's belief [–] (new, σ = 0.5: α = 10 ± 5).
    sensors : EncoderSpec
        The encoders.
    q_motor, q_wheel : float
        Torque disturbances acting on the true drive, as white-noise densities on ω̇1, ω̇2
        [(rad/s)²/s] (motor torque ripple, road load). They make the filter's process
        noise Q a real property of the truth, so NEES can be χ²(3): with a deterministic
        truth two of the three error directions carry no error at all. 0 and 0: the
        deterministic simulator is used instead.
    truth_substeps : int
        RK4 sub-steps per sample of the noisy truth (20: 50 µs, much finer than the
        filter's single 1 ms step).
    """

    dbar_true: float = 0.5
    current: float = 20.0
    duration: float = 1.0
    prior_dbar: float = 0.0
    prior_sigma_dbar: float = 0.5
    sensors: EncoderSpec = DEFAULT_SENSORS
    q_motor: float = 1e-2
    q_wheel: float = 1e-4
    truth_substeps: int = 20

    def to_dict(self) -> dict[str, object]:
        """Return the scenario as plain values (``duration_s`` in seconds)."""
        d = asdict(self)
        d["duration_s"] = d.pop("duration")
        d["current_A"] = d.pop("current")
        return d


STARTUP = StartupScenario()
"""D̄ = 0.5, 20 A from rest, prior α = 10 ± 5, 1 s of 1 kHz data."""

STARTUP_WORN = StartupScenario(dbar_true=0.8, current=12.0)
"""A second start-up: D̄ = 0.8 (α = 2) at 12 A."""


def _truth(
    scenario: StartupScenario, gens: list[np.random.Generator], params: DriveParams
) -> tuple[Array, Array, Array]:
    """Simulate the truth of one run per generator (run i's disturbances from ``gens[i]`` only)."""
    sc = scenario
    runs = len(gens)
    ts = sample_times(0.0, sc.duration, sc.sensors)
    d0 = params.deterioration_at(sc.dbar_true)
    cur = np.full(ts.size, sc.current)
    if sc.q_motor == 0.0 and sc.q_wheel == 0.0:
        res = simulate(
            inputs.step(sc.current),
            params,
            t_end=ts[-1],
            initial_state=(0, 0, d0),
            t_eval=ts,
            stop_at_failure=False,
        )
        states = res.states[np.searchsorted(res.t, ts)]
        return ts, np.broadcast_to(states, (runs, *states.shape)).copy(), cur
    n_sub = int(sc.truth_substeps)
    h = sc.sensors.dt / n_sub
    x = np.zeros((3, runs))
    x[2] = d0
    out = np.empty((runs, ts.size, 3))
    sd = np.sqrt(np.array([sc.q_motor, sc.q_wheel]) * h)[:, None]
    noise = np.stack([g.standard_normal((ts.size * n_sub, 2)) for g in gens], axis=-1)
    j = 0
    for k in range(ts.size):
        for _ in range(n_sub):
            k1 = model.rhs(x, sc.current, params)
            k2 = model.rhs(x + 0.5 * h * k1, sc.current, params)
            k3 = model.rhs(x + 0.5 * h * k2, sc.current, params)
            k4 = model.rhs(x + h * k3, sc.current, params)
            x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
            x[:2] += sd * noise[j]
            j += 1
        out[:, k, :] = x.T
    return ts, out, cur


def startup_truth(
    scenario: StartupScenario = STARTUP,
    runs: int | None = None,
    *,
    rng: RNGLike = None,
    generators: Sequence[np.random.Generator] | None = None,
    params: DriveParams = PAPER,
) -> tuple[Array, Array, Array]:
    """Simulate true start-ups: times (n,), states (runs, n, 3) ``(ω1, ω2, D)``, current (n,).

    With the scenario's torque disturbances, the truth is integrated by RK4 on
    :func:`fdlab.model.rhs` (eqs. 4, 5, 14) with ``truth_substeps`` sub-steps per sample
    and the disturbance added on every sub-step (all runs at once); without them, by
    :func:`fdlab.simulate`.

    Parameters
    ----------
    scenario : StartupScenario
        The start-up.
    runs : int, optional
        Independent runs (default 1, or one per generator of ``generators``); run i draws
        its disturbances from the i-th generator spawned from ``rng``, so a run does not
        depend on how many are made.
    rng : int, Generator, SeedSequence or None
        Randomness (:func:`numpy.random.default_rng`).
    generators : sequence of numpy.random.Generator, optional
        One generator per run instead of ``rng``: run i draws its disturbances from
        ``generators[i]`` only (e.g. one child of a run's own spawned seed, as
        :func:`startup_study` does).
    params : DriveParams
        The true drive.

    Returns
    -------
    t : ndarray (n,)
        Sample instants [s].
    states : ndarray (runs, n, 3)
        True ``(ω1, ω2, D)`` at ``t``.
    current : ndarray (n,)
        Current held on each sample interval [A].
    """
    if generators is not None:
        gens = list(generators)
        if rng is not None:
            raise ValueError("give rng or generators, not both")
        if not gens or not all(isinstance(g, np.random.Generator) for g in gens):
            raise ValueError("generators must be a non-empty sequence of numpy Generators")
        if runs is not None and runs != len(gens):
            raise ValueError(f"runs must equal len(generators) = {len(gens)}, got {runs!r}")
        return _truth(scenario, gens, params)
    runs = 1 if runs is None else runs
    if runs < 1:
        raise ValueError(f"runs must be >= 1, got {runs!r}")
    return _truth(scenario, np.random.default_rng(rng).spawn(runs), params)


def run_startup(
    config: FilterConfig,
    scenario: StartupScenario = STARTUP,
    rng: RNGLike = None,
    *,
    truth: tuple[Array, Array, Array] | None = None,
    params: DriveParams = PAPER,
    true_params: DriveParams | None = None,
) -> TrackResult:
    """Filter one start-up.

    Parameters
    ----------
    config : FilterConfig
        The filter.
    scenario : StartupScenario
        The start-up (prior, sensors, truth disturbances).
    rng : int, Generator, SeedSequence or None
        Randomness of the sensor noise (and of the truth when ``truth`` is None).
    truth : (t, states (n, 3), current), optional
        A truth from :func:`startup_truth` (one run).
    params : DriveParams
        The estimator's model.
    true_params : DriveParams, optional
        The true drive (default ``params``).

    Returns
    -------
    TrackResult
        Estimates against the truth at every sample.
    """
    g = np.random.default_rng(rng)
    true_params = params if true_params is None else true_params
    if truth is None:
        ts, many, cur = _truth(scenario, [g], true_params)
        states = many[0]
    else:
        ts, states, cur = truth
    z = corrupt(states[:, :2], scenario.sensors, g)
    x0, P0 = make_prior(
        scenario.prior_dbar,
        scenario.prior_sigma_dbar,
        formulation=config.formulation,
        params=params,
    )
    est = DriveEstimator(config, x0, P0, params=params, sensors=scenario.sensors)
    n = ts.size
    xs, Ps, nis = np.empty((n, 3)), np.empty((n, 3, 3)), np.empty(n)
    dts = np.diff(ts, prepend=0.0).tolist()
    currents = cur.tolist()
    wall0 = time.process_time()  # CPU time: other jobs on the machine do not count
    for k in range(n):
        est.predict(currents[k], dts[k])
        nis[k] = est.update(z[k])
        xs[k], Ps[k] = est._state_view()
    wall = time.process_time() - wall0
    return assemble_track(
        est,
        (ts, xs, Ps, [RAW] * n, nis),
        states,
        true_params=true_params,
        wall=wall,
        n_updates=n,
    )


BURN_IN = 0.1
"""Burn-in of the start-up scenario before consistency is judged [s] (the prior α = 10
is wrong by 1σ and the first ~50 ms are the EKF/UKF convergence transient)."""


@dataclass(frozen=True)
class StartupStudy:
    """Monte Carlo of one filter on a start-up scenario (see :func:`startup_study`).

    Attributes
    ----------
    kind, formulation : str
        The filter and its formulation.
    runs : int
        Monte Carlo runs.
    t : ndarray (n,)
        Sample instants [s].
    alpha_true, alpha_hat, alpha_sigma : ndarray (runs, n)
        True α, α̂ and its standard deviation [N·s/m].
    dbar_true, dbar_hat, dbar_sigma : ndarray (runs, n)
        True D̄, D̄̂ and its standard deviation [–].
    nees : ndarray (runs, n)
        NEES of each run at each instant [–] (3 degrees of freedom).
    nis : ndarray (runs, n)
        NIS of each run at each instant [–] (2 degrees of freedom).
    us_per_step : float
        Filter compute per sample [µs].
    burn_in : float
        Instants before this time [s] are left out of the consistency tests.
    scenario : StartupScenario
        The scenario.
    """

    kind: Filter
    formulation: Formulation
    runs: int
    t: Array
    alpha_true: Array
    alpha_hat: Array
    alpha_sigma: Array
    dbar_true: Array
    dbar_hat: Array
    dbar_sigma: Array
    nees: Array
    nis: Array
    us_per_step: float
    burn_in: float
    scenario: StartupScenario = STARTUP

    def at(self, time_s: float) -> int:
        """Index of the sample nearest ``time_s``.

        Parameters
        ----------
        time_s : float
            Instant [s].

        Returns
        -------
        int
            The index into :attr:`t`.
        """
        return int(np.argmin(np.abs(self.t - time_s)))

    def nees_test(self) -> Consistency:
        """Per-instant ANEES against its 95 % χ²(3·runs)/runs band after the burn-in."""
        return check_consistency(self.nees[:, self.t >= self.burn_in], 3)

    def nis_test(self) -> Consistency:
        """Per-instant ANIS against its 95 % χ²(2·runs)/runs band after the burn-in."""
        return check_consistency(self.nis[:, self.t >= self.burn_in], 2)

    def summary(self, at_time: float | None = None) -> dict[str, object]:
        """Errors at ``at_time`` [s] (default the last sample) and the consistency tests.

        Parameters
        ----------
        at_time : float, optional
            Instant of the error figures [s].

        Returns
        -------
        dict
            ``alpha_*`` and ``dbar_rmse`` at that instant over the runs, the first time
            after which every run stays within 1 % of the true α, the ANEES (``nees_mean``)
            and ANIS, their fractions of instants in the band, and the tests.
        """
        k = self.t.size - 1 if at_time is None else self.at(at_time)
        a_true, a_hat = self.alpha_true[:, k], self.alpha_hat[:, k]
        rel = (a_hat - a_true) / a_true
        ne, ni = self.nees_test(), self.nis_test()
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
            "nis_mean": ni.mean,
            "nees_in_band_fraction": ne.fraction_inside,
            "nis_in_band_fraction": ni.fraction_inside,
            "nees": ne.to_dict(),
            "nis": ni.to_dict(),
            "us_per_step": self.us_per_step,
        }

    def to_dict(self) -> dict[str, object]:
        """:meth:`summary` at the last sample."""
        return self.summary()


def _run_generators(
    rng: RNGLike, runs: int
) -> tuple[list[np.random.Generator], list[np.random.Generator]]:
    """Run i: truth and sensor-noise generators from the i-th child spawned from ``rng``."""
    pairs = [child.spawn(2) for child in np.random.default_rng(rng).spawn(runs)]
    return [a for a, _ in pairs], [b for _, b in pairs]


def _replay(rng: RNGLike) -> np.random.SeedSequence:
    """Return a seed that several studies can each replay (spawning mutates a SeedSequence)."""
    if isinstance(rng, np.random.Generator):
        raise ValueError(
            "rng must be a seed (int, SeedSequence or None) here: the studies replay the same runs"
        )
    return rng if isinstance(rng, np.random.SeedSequence) else np.random.SeedSequence(rng)


def _fresh(ss: np.random.SeedSequence) -> np.random.SeedSequence:
    """Return an unspawned copy of ``ss`` (same entropy, same spawn key)."""
    return np.random.SeedSequence(ss.entropy, spawn_key=ss.spawn_key, pool_size=ss.pool_size)


def startup_study(
    kind: Filter = "ukf",
    formulation: Formulation = "unknown",
    runs: int = 50,
    *,
    rng: RNGLike = None,
    scenario: StartupScenario = STARTUP,
    config: FilterConfig | None = None,
    burn_in: float = BURN_IN,
    params: DriveParams = PAPER,
) -> StartupStudy:
    """Run one filter on ``runs`` start-ups (truth disturbances and sensor noise from ``rng``).

    Run i uses the i-th generator spawned from ``rng`` (for an integer S: the i-th child
    of ``SeedSequence(S)``), so a run's answer does not depend on how many runs are made
    or in which order.

    Parameters
    ----------
    kind : {"ekf", "ukf"}
        The filter (ignored when ``config`` is given).
    formulation : {"known", "unknown"}
        Its formulation (ignored when ``config`` is given).
    runs : int
        Monte Carlo runs; >= 1.
    rng : int, Generator, SeedSequence or None
        Randomness.
    scenario : StartupScenario
        The start-up.
    config : FilterConfig, optional
        A full filter configuration.
    burn_in : float
        Left out of the consistency tests [s].
    params : DriveParams
        The drive (truth and estimator).

    Returns
    -------
    StartupStudy
        Every run's estimates, NEES and NIS.
    """
    if runs < 1:
        raise ValueError(f"runs must be >= 1, got {runs!r}")
    cfg = FilterConfig(kind, formulation) if config is None else config
    truth_gens, noise_gens = _run_generators(rng, runs)
    ts, states, cur = _truth(scenario, truth_gens, params)
    res = [
        run_startup(cfg, scenario, noise_gens[i], truth=(ts, states[i], cur), params=params)
        for i in range(runs)
    ]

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
        us_per_step=1e6 * sum(r.wall_s for r in res) / max(sum(r.n_updates for r in res), 1),
        burn_in=burn_in,
        scenario=scenario,
    )

"""The start-up scenario: a half-worn drive starts from rest; filter it, many times.

:class:`StartupScenario` (:data:`STARTUP`): a drive at D̄ = 0.5 (true α = 5) starts from
rest at 20 A; the filter believes it is new (α = 10) with a wide variance. One second of
1 kHz encoder data. :func:`startup_truth` simulates the truth (with torque disturbances,
so that the filter's process noise is a property of the truth), :func:`run_startup`
filters one run, :func:`startup_study` runs the Monte Carlo of one filter and
:func:`baseline_study` the eq. 24 least squares (:func:`fdlab.estimation.direct_alpha`)
on the same runs; :func:`comparison_table` puts them side by side, with the χ² checks of
:mod:`fdlab.estimation.consistency`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .. import inputs, model
from .._choices import FILTERS
from ..params import PAPER, DriveParams, dbar_from_alpha
from ..simulation import simulate
from .baseline import direct_alpha
from .consistency import check_consistency
from .filters import DriveEstimator, FilterConfig, make_prior
from .sensors import DEFAULT_SENSORS, EncoderSpec, corrupt, sample_times
from .track import RAW, TrackResult, assemble_track

__all__ = [
    "StartupScenario",
    "STARTUP",
    "startup_truth",
    "run_startup",
    "BURN_IN",
    "StartupStudy",
    "startup_study",
    "baseline_study",
    "comparison_table",
    "format_table",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class StartupScenario:
    """A start-up from rest of a partly worn drive.

    Parameters
    ----------
    dbar_true : float
        True D̄ at the start (0.5: α = 5 for the paper's law).
    current : float
        Step current [A].
    duration : float
        Data length [s].
    prior_dbar, prior_sigma_dbar : float
        The filter's belief (new, σ = 0.5: α = 10 ± 5).
    sensors : EncoderSpec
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


STARTUP = StartupScenario()
"""The issue's start-up: D̄ = 0.5, 20 A from rest, prior α = 10 ± 5, 1 s of 1 kHz data."""


def startup_truth(
    scenario: StartupScenario,
    true_params: DriveParams = PAPER,
    rng: np.random.Generator | list[np.random.Generator] | None = None,
    runs: int = 1,
) -> tuple[Array, Array, Array]:
    """True start-ups: sample times (n,), states (runs, n, 3) ``(ω1, ω2, D)``, current (n,).

    With the scenario's torque disturbances, the truth is integrated by RK4 on
    :func:`fdlab.model.rhs` with ``truth_substeps`` sub-steps per sample and the disturbance
    added on every sub-step (all runs at once); without them, by :func:`fdlab.simulate`.
    ``rng``: one generator per run (run i's disturbances come from ``rng[i]`` only, so a
    run does not depend on how many are made), or a single generator for all.
    """
    sc = scenario
    ts = sample_times(0.0, sc.duration, sc.sensors)
    d0 = true_params.deterioration_at(sc.dbar_true)
    cur = np.full(ts.size, sc.current)
    if sc.q_motor == 0.0 and sc.q_wheel == 0.0:
        res = simulate(
            inputs.step(sc.current),
            true_params,
            t_end=ts[-1],
            initial_state=(0, 0, d0),
            t_eval=ts,
            stop_at_failure=False,
        )
        states = res.states[np.searchsorted(res.t, ts)]
        return ts, np.broadcast_to(states, (runs,) + states.shape).copy(), cur
    if rng is None:
        raise ValueError("rng is required for a start-up truth with torque disturbances")
    n_sub = int(sc.truth_substeps)
    h = sc.sensors.dt / n_sub
    x = np.zeros((3, runs))
    x[2] = d0
    out = np.empty((runs, ts.size, 3))
    sd = np.sqrt(np.array([sc.q_motor, sc.q_wheel]) * h)[:, None]
    if isinstance(rng, np.random.Generator):
        noise = rng.standard_normal((ts.size * n_sub, 2, runs))
    else:
        if len(rng) != runs:
            raise ValueError(f"need one generator per run: got {len(rng)} for {runs} runs")
        noise = np.stack([g.standard_normal((ts.size * n_sub, 2)) for g in rng], axis=-1)
    j = 0
    for k in range(ts.size):
        for _ in range(n_sub):
            k1 = model.rhs(x, sc.current, true_params)
            k2 = model.rhs(x + 0.5 * h * k1, sc.current, true_params)
            k3 = model.rhs(x + 0.5 * h * k2, sc.current, true_params)
            k4 = model.rhs(x + h * k3, sc.current, true_params)
            x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
            x[:2] += sd * noise[j]
            j += 1
        out[:, k, :] = x.T
    return ts, out, cur


def run_startup(
    config: FilterConfig,
    scenario: StartupScenario = STARTUP,
    rng: np.random.Generator | None = None,
    params: DriveParams = PAPER,
    true_params: DriveParams = PAPER,
    truth: tuple[Array, Array, Array] | None = None,
) -> TrackResult:
    """Filter one start-up; ``truth = (t, states (n, 3), current)`` (else drawn from ``rng``)."""
    if rng is None:
        raise ValueError("rng is required (numpy.random.Generator)")
    if truth is None:
        ts, many, cur = startup_truth(scenario, true_params, rng, 1)
        states = many[0]
    else:
        ts, states, cur = truth
    z = corrupt(states[:, :2], scenario.sensors, rng)
    x0, P0 = make_prior(params, config.formulation, scenario.prior_dbar, scenario.prior_sigma_dbar)
    est = DriveEstimator(params, config, x0, P0, sensors=scenario.sensors)
    xs, Ps, nis = [], [], []
    t_prev = 0.0
    wall0 = time.perf_counter()
    for k in range(ts.size):
        est.predict(float(cur[k]), ts[k] - t_prev)
        nis.append(est.update(z[k]))
        xs.append(est.x)
        Ps.append(est.P)
        t_prev = ts[k]
    wall = time.perf_counter() - wall0
    return assemble_track(
        est, list(ts), xs, Ps, [RAW] * ts.size, nis, states, true_params, wall, ts.size
    )


BURN_IN = 0.1
"""Burn-in of the start-up scenario before NEES is averaged [s] (the prior α = 10 is
wrong by 1σ and the first ~50 ms are the EKF/UKF convergence transient)."""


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
    d_hat, d_true = dbar_from_alpha(a_hat_arr, a0), dbar_from_alpha(a_true_arr, a0)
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
    for kind in FILTERS:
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

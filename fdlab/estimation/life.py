"""Whole-life tracking: the Fig. 10 duty cycle from new to failure, filtered where it pays.

:class:`LifeScenario` (:data:`LIFE`): the Fig. 10 duty cycle (20 A, on 10000 s, off 10 s)
from new to failure (≈ 96.5 h). Filtering every 1 ms sample of 96 h (3.5·10⁸ samples) is
neither affordable nor useful: the information about α is in the *sharp stages*. After a
switch-on the slip is large and both speeds respond to α (a start-up pins D̄ to σ < 1e-3),
while in the smooth stage the quasi-steady speeds hardly depend on α (∂ω2*/∂α ≈ 4e-3
rad/s per N·s/m against σ = 0.05 rad/s: hours of data give σ(D̄) ≈ 0.07). So the design is

* full rate (every sample) for a window after each switch: ``3·τ2(α̂)`` after a switch-on,
  clipped to ``[window_on_min, window_on_max]`` (the wheel's time constant
  ``τ2 = J2/(r2²·α + B2)`` grows from 0.16 s when new to ~16 s near failure), and
  ``window_off`` after a switch-off;
* in the smooth stage, one *decimated* measurement every ``coarse_interval`` seconds: the
  mean of the ``block_samples`` raw readings that end at that instant (each true speed
  sampled at 1 kHz and read through the sensor model, :func:`fdlab.estimation.corrupt`),
  with noise covariance ``R/block_samples`` (exact for independent readings about
  quasi-steady speeds); between them the filter coasts with the implicit integrator
  (:func:`fdlab.estimation.propagate`);
* no filtering at all in the off stage after its window: coast to the next switch.

The truth is co-simulated segment by segment with :func:`fdlab.simulate` (deterministic:
no process noise, the filter's own model), so the sampling grid can follow the estimator's
own α̂. :func:`life_study` runs it for several seeds and gathers what ``fdlab estimate
--scenario life`` prints.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from .._choices import Filter, Formulation
from .._random import RNGLike
from ..inputs import FIG10, Schedule
from ..params import PAPER, DriveParams
from ..simulation import simulate
from ._docs import shared_parameters
from .consistency import check_consistency
from .filters import DriveEstimator, FilterConfig, make_prior
from .process import LONG_STEP, STATE_NAMES
from .sensors import DEFAULT_SENSORS, EncoderSpec, corrupt, sample_times
from .track import BLOCK, NONE, RAW, TrackResult, assemble_track

__all__ = ["LifeScenario", "LIFE", "run_life", "LifeStudy", "life_study"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class LifeScenario:
    """A whole life under a duty cycle, with the sharp-stage/smooth-stage sampling design.

    Parameters
    ----------
    schedule : Schedule
        Current; default :data:`fdlab.inputs.FIG10` (20 A, on 10000 s, off 10 s).
    t_end : float or None
        Stop time [s]; None: at failure (D̄ = 0.99).
    window_on_min, window_on_max : float
        Bounds of the full-rate window after a switch-on [s] (3·τ2(α̂) in between).
    window_off : float
        Full-rate window after a switch-off [s].
    coarse_interval : float
        Spacing of the decimated measurements in the smooth stage [s].
    block_samples : int
        Raw readings averaged into one decimated measurement.
    q_third_coast : float or None
        Random-walk density of the third state during coasts (dt > 20 ms) [1/s for D,
        (N·s/m)²/s for α]; None: the filter's own. For the unknown law the α drift in the
        smooth stage is ~100× slower than during a start-up.
    prior_dbar, prior_sigma_dbar : float
        The filter's belief at t = 0 [–].
    sensors : EncoderSpec
        The encoders.
    """

    schedule: Schedule = FIG10
    t_end: float | None = None
    window_on_min: float = 1.0
    window_on_max: float = 10.0
    window_off: float = 0.5
    coarse_interval: float = 1000.0
    block_samples: int = 1000
    q_third_coast: float | None = None
    prior_dbar: float = 0.0
    prior_sigma_dbar: float = 0.1
    sensors: EncoderSpec = DEFAULT_SENSORS

    def design(self) -> dict[str, object]:
        """Return the sampling design as plain values."""
        return {
            "window_on_s": [self.window_on_min, self.window_on_max],
            "window_on_rule": "3 tau2(alpha_hat), clipped",
            "window_off_s": self.window_off,
            "coarse_interval_s": self.coarse_interval,
            "block_samples": self.block_samples,
            "block_mean": "mean of block_samples raw readings ending at the instant",
        }


LIFE = LifeScenario()
"""Fig. 10's duty cycle from new to failure with the default sampling design."""


def _tau_wheel(alpha: float, p: DriveParams) -> float:
    return p.J2 / (p.r2**2 * max(alpha, 1e-3) + p.B2)


def _segment_grid(
    t: float, t_next: float, on: bool, win: float, sc: LifeScenario
) -> tuple[Array, NDArray[np.int_], Array]:
    """Measurement instants of one segment, their kinds, and every raw instant of the blocks."""
    spec = sc.sensors
    raw = sample_times(t, t + win, spec)
    raw = raw[raw <= t_next + 1e-12]
    coarse = np.arange(t + win + sc.coarse_interval, t_next - 1e-9, sc.coarse_interval)
    coarse = coarse if on else coarse[:0]
    grid = np.r_[raw, coarse, t_next]
    kind = np.r_[np.full(raw.size, RAW), np.full(coarse.size, BLOCK), NONE]
    grid, idx = np.unique(grid, return_index=True)
    offsets = np.arange(sc.block_samples - 1, -1, -1) / spec.rate
    blocks = (coarse[:, None] - offsets[None, :]).ravel()
    return grid, kind[idx], blocks


def run_life(
    config: FilterConfig,
    scenario: LifeScenario = LIFE,
    rng: RNGLike = None,
    *,
    params: DriveParams = PAPER,
    true_params: DriveParams | None = None,
    progress: bool = False,
) -> TrackResult:
    """Track D̄ over a whole life with the sharp-stage/smooth-stage design (module doc).

    Parameters
    ----------
    config : FilterConfig
        The filter.
    scenario : LifeScenario
        Usage, stop time and sampling design.
    rng : int, Generator, SeedSequence or None
        Randomness of the sensor noise.
    params : DriveParams
        The estimator's model.
    true_params : DriveParams, optional
        The true drive (default ``params``).
    progress : bool
        Show a tqdm bar of the simulated hours on stderr.

    Returns
    -------
    TrackResult
        Estimates against the truth at every measurement instant and segment end.
    """
    from tqdm.auto import tqdm

    g = np.random.default_rng(rng)
    true_params = params if true_params is None else true_params
    sc = scenario
    spec = sc.sensors
    sched = sc.schedule
    x0, P0 = make_prior(
        sc.prior_dbar, sc.prior_sigma_dbar, formulation=config.formulation, params=params
    )
    est = DriveEstimator(config, x0, P0, params=params, sensors=spec)
    t_stop = sc.t_end if sc.t_end is not None else 4 * 300 * 3600.0
    x_true = np.zeros(3)
    t = 0.0
    ts, xs, Ps, kinds, nis = [0.0], [est.x], [est.P], [NONE], [math.nan]
    truth, currents = [x_true.copy()], [0.0]
    startup_ends: list[int] = []
    switch_on: list[float] = []
    wall = 0.0
    n_updates = 0
    failure_time = None
    r_block = est.R / sc.block_samples
    bar = tqdm(disable=not progress, unit="h", desc="life", bar_format="{desc}: {n:.1f} h")
    while t < t_stop and failure_time is None:
        bps = sched.breakpoints(t, t_stop)
        t_next = float(bps[0]) if bps.size else t_stop
        cur = float(sched.current(t))
        on = cur > 0.0
        # sampling grid of this segment, decided from the estimator's own α̂
        if on:
            win = min(
                max(3.0 * _tau_wheel(est.estimate().alpha, params), sc.window_on_min),
                sc.window_on_max,
            )
        else:
            win = sc.window_off
        grid, kind, blocks = _segment_grid(t, t_next, on, min(win, t_next - t), sc)
        res = simulate(
            sched,
            true_params,
            t_start=t,
            t_end=t_next,
            initial_state=x_true,
            t_eval=np.union1d(grid, blocks),
            stop_at_failure=True,
        )
        keep = np.searchsorted(res.t, grid)
        ok = keep < res.t.size
        if res.failure_time is not None:
            failure_time = res.failure_time
            ok &= grid <= failure_time
        grid, kind = grid[ok], kind[ok]
        states = res.states[keep[ok]]
        z = corrupt(states[:, :2], spec, g)
        is_block = np.flatnonzero(kind == BLOCK)
        if is_block.size:  # block means of raw readings through the sensor model
            at = np.searchsorted(res.t, blocks[: is_block.size * sc.block_samples])
            readings = corrupt(res.states[at, :2], spec, g)
            z[is_block] = readings.reshape(is_block.size, sc.block_samples, 2).mean(axis=1)
        if on:
            switch_on.append(t)
        t_prev = t
        wall0 = time.process_time()  # CPU time of the filter loop
        grid_s, kind_s = grid.tolist(), kind.tolist()  # Python floats and ints: same values
        last = len(grid_s) - 1
        for k, (t_k, kind_k) in enumerate(zip(grid_s, kind_s, strict=True)):
            h = t_k - t_prev
            if h <= 0:
                continue
            est.predict(cur, h, sc.q_third_coast if h > LONG_STEP else None)
            if kind_k == NONE:
                nis.append(math.nan)
            else:
                nis.append(est.update(z[k], R=r_block if kind_k == BLOCK else None))
                n_updates += 1
            ts.append(t_k)
            xs.append(est.x)
            Ps.append(est.P)
            kinds.append(kind_k)
            currents.append(cur)
            truth.append(states[k])
            t_prev = t_k
            if on and kind_k == RAW and (k == last or kind_s[k + 1] != RAW):
                startup_ends.append(len(ts) - 1)
        wall += time.process_time() - wall0
        if res.failure_time is None:
            x_true = res.states[-1].copy()
            # the solver's round-off may leave a stopped roller at −1e-12 rad/s
            x_true[:2] = np.maximum(x_true[:2], 0.0)
        bar.update((min(t_next, failure_time or t_next) - t) / 3600.0)
        t = t_next
    bar.close()
    return assemble_track(
        est,
        (ts, xs, Ps, kinds, nis),
        np.array(truth),
        true_params=true_params,
        wall=wall,
        n_updates=n_updates,
        failure_time=failure_time,
        startup_ends=np.array(startup_ends, dtype=int),
        switch_on_times=np.array(switch_on),
        current=np.array(currents),
    )


@dataclass(frozen=True)
class LifeStudy:
    """Whole-life tracking of one or more units (see :func:`life_study`).

    Attributes
    ----------
    tracks : tuple of TrackResult
        One per run (independent sensor noise).
    scenario : LifeScenario
        The scenario the runs used.
    config : FilterConfig
        The filter.
    wall_s : float
        Wall time per run, truth simulation included [s].
    """

    tracks: tuple[TrackResult, ...]
    scenario: LifeScenario
    config: FilterConfig
    wall_s: float

    def _after_first_start(self, tr: TrackResult) -> NDArray[np.bool_]:
        first = int(tr.startup_ends[0]) if tr.startup_ends.size else 0
        return np.arange(tr.t.size) > first

    def nees_values(self) -> list[Array]:
        """NEES at the measurement updates after each run's first start-up window."""
        out = []
        for tr in self.tracks:
            mask = (tr.kind != NONE) & self._after_first_start(tr)
            out.append(tr.nees()[mask])
        return out

    def nis_values(self) -> list[Array]:
        """NIS at the measurement updates after each run's first start-up window."""
        return [tr.nis[(tr.kind != NONE) & self._after_first_start(tr)] for tr in self.tracks]

    def to_dict(self) -> dict[str, object]:
        """Return what ``fdlab estimate --scenario life --json`` prints.

        The errors of α are at the end of the last start-up window of the first run
        (``alpha_at_h``). The band fractions are per run (one run: the one-instant 95 %
        χ² band) and averaged over the runs; with the deterministic truth of this scenario
        they measure how conservative the filter is.
        """
        tracks = self.tracks
        tr0 = tracks[0]
        rmse = [t.dbar_rmse() for t in tracks]
        last = int(tr0.startup_ends[-1])
        nees_v, nis_v = self.nees_values(), self.nis_values()
        nees_frac = [check_consistency(v, 3).fraction_inside for v in nees_v]
        nis_frac = [check_consistency(v, 2).fraction_inside for v in nis_v]
        return {
            "scenario": "life",
            "filter": self.config.kind,
            "formulation": self.config.formulation,
            "state_dim": 3,
            "state_names": list(STATE_NAMES[self.config.formulation]),
            "runs": len(tracks),
            "life_h": tr0.failure_time / 3600.0 if tr0.failure_time else None,
            "dbar_rmse": float(np.mean(rmse)),
            "dbar_rmse_max": float(np.max(rmse)),
            "dbar_abs_error_max_after_first_start": float(
                max(np.abs(t.dbar_hat - t.dbar_true)[t.startup_ends[0] :].max() for t in tracks)
            ),
            "alpha_true": float(tr0.alpha_true[last]),
            "alpha_hat": float(tr0.alpha_hat[last]),
            "alpha_rel_error": float(
                (tr0.alpha_hat[last] - tr0.alpha_true[last]) / tr0.alpha_true[last]
            ),
            "alpha_at_h": float(tr0.t[last] / 3600.0),
            "nees_mean": float(np.mean(np.concatenate(nees_v))),
            "nis_mean": float(np.mean(np.concatenate(nis_v))),
            "nees_in_band_fraction": float(np.mean(nees_frac)),
            "nis_in_band_fraction": float(np.mean(nis_frac)),
            "nees_burn_in": "first start-up window",
            "us_per_step": float(np.mean([t.us_per_step for t in tracks])),
            "filter_compute_s": float(np.mean([t.wall_s for t in tracks])),
            "wall_s": self.wall_s,
            "updates": int(tr0.n_updates),
            "gated": int(tr0.n_gated),
            "design": self.scenario.design(),
        }


@shared_parameters
def life_study(
    kind: Filter = "ekf",
    formulation: Formulation = "known",
    runs: int = 1,
    *,
    rng: RNGLike = None,
    scenario: LifeScenario | None = None,
    params: DriveParams = PAPER,
    progress: bool = False,
) -> LifeStudy:
    """Track ``runs`` whole lives (run i's sensor noise from the i-th generator of ``rng``).

    Parameters
    ----------
    {filter_parameters}
    runs : int
        Independent runs; >= 1.
    rng : int, Generator, SeedSequence or None
        Randomness.
    scenario : LifeScenario, optional
        Default :data:`LIFE`, with ``q_third_coast = 1e-6`` for the unknown law (α hardly
        drifts in the smooth stage).
    params : DriveParams
        The drive (truth and estimator).
    progress : bool
        Show a tqdm bar on stderr.

    Returns
    -------
    LifeStudy
        The tracks and their summary.
    """
    if runs < 1:
        raise ValueError(f"runs must be >= 1, got {runs!r}")
    if scenario is None:
        scenario = LIFE if formulation == "known" else replace(LIFE, q_third_coast=1e-6)
    cfg = FilterConfig(kind, formulation)
    wall0 = time.perf_counter()
    tracks = tuple(
        run_life(cfg, scenario, child, params=params, progress=progress)
        for child in np.random.default_rng(rng).spawn(runs)
    )
    return LifeStudy(tracks, scenario, cfg, (time.perf_counter() - wall0) / runs)

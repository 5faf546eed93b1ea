"""Millions of reduced-model lives: drawn, integrated and reduced chunk by chunk.

:func:`reduced_fleet` gives the failure times of ``runs`` units of a Monte Carlo study
under the two-time-scale model of :mod:`fdlab.fleet.reduced` — the same units, drawn from
the same per-run seeds, as ``fdlab.reliability.run_study(study, runs, seed,
model="reduced")``, but without building a :class:`fdlab.params.DriveParams` and a
schedule object per unit and without the D̄(t) curves:

* **drawing** — run ``i`` uses ``SeedSequence(seed, spawn_key=(i,))`` and its children
  exactly as :meth:`fdlab.reliability.Study.draw`; normal distributions of m and b are
  drawn straight from the child's generator (``loc + scale·z``, the value
  ``scipy.stats.norm.rvs`` returns), random on/off usage block by block as
  :class:`fdlab.reliability.RandomSquare` does; any other study goes through
  :meth:`~fdlab.reliability.Study.draw` unit by unit (exact, slower);
* **integrating** — one loop over cycles, vectorised over the chunk's units: the
  sharp-stage increment from the table (interpolated), then the smooth stage in closed
  form, ``Φ(α_end) = Φ(α_on) − m·c·K²·th`` (eqs. 14–15 on the slow manifold), inverted
  by a fixed number of Newton steps (monotone from above: Φ is convex in ln α), and the
  failure time ``(Φ(α_on) − Φ(α_fail)) / (m·c·K²)`` in closed form;
* **chunking** — units are processed ``chunk_size`` at a time, in this process or over
  ``jobs`` worker processes; only the failure times (8 bytes per life) are kept. Every
  operation on a unit is elementwise and its random numbers come from its own seed, so
  the answer is the same for any chunk size and any number of jobs.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from ..inputs import CycleSource, Schedule, as_cycle_source
from ..params import DRIVE_FIELDS, DriveParams, LinearWear
from ..simulation import DEFAULT_MAX_TIME, check_threshold
from .reduced import (
    ALPHA_GRID,
    REST_GRID,
    SharpStageTable,
    _alpha_from_phi,
    _coeffs,
    _table,
    phi,
)

__all__ = ["UnitDraws", "FleetResult", "reduced_fleet", "cycle_lives"]

Array = NDArray[np.float64]
DEFAULT_CHUNK = 20_000
"""Units per chunk of :func:`reduced_fleet` (working memory ≈ 0.2 kB per unit, 1 kB more
with random usage: a block of 64 on and off durations)."""
_BLOCK = 64
"""Cycles per block of on/off durations (that of :class:`fdlab.reliability.RandomSquare`)."""

CycleBlocks = Callable[[int, NDArray[np.intp]], tuple[Array, Array]]
"""``blocks(j, units) -> (th, tl)``: on and off durations [s] of cycles ``64j .. 64j+63``
of the given units, each of shape ``(len(units), 64)``."""


class UnitDraws(Protocol):
    """What :func:`reduced_fleet` reads of a study: :class:`fdlab.reliability.Study` is one.

    The fleet sits below the studies (it does not import :mod:`fdlab.reliability`); it
    reads the study through these members and reproduces its seeding.
    """

    @property
    def mode(self) -> str:
        """Which randomness applies (``"internal"``, ``"external"``, ``"both"``, ``"fixed"``)."""
        ...

    @property
    def params(self) -> DriveParams:
        """Fixed parameters the draws start from."""
        ...

    @property
    def amplitude(self) -> float:
        """Current while on of the random usage [A]."""
        ...

    @property
    def mean_high(self) -> float:
        """Mean on time of the random usage [s]."""
        ...

    @property
    def mean_low(self) -> float:
        """Mean off time of the random usage [s]."""
        ...

    @property
    def random_usage(self) -> bool:
        """Whether every unit draws its own on/off usage."""
        ...

    def all_distributions(self) -> dict[str, Any]:
        """Random parameters (name → frozen ``scipy.stats`` distribution), in draw order."""
        ...

    def fixed_schedule(self) -> Schedule:
        """Usage of every unit when it is not random."""
        ...

    def draw(self, seed: np.random.SeedSequence) -> tuple[DriveParams, Schedule, dict]:
        """One unit from its seed: ``(params, schedule, drawn values)``.

        Parameters
        ----------
        seed : numpy.random.SeedSequence
            The run's seed.

        Returns
        -------
        tuple
            ``(DriveParams, Schedule, dict of drawn values)``.
        """
        ...


@dataclass(frozen=True, eq=False)
class FleetResult:
    """Failure times of a reduced-model fleet.

    Attributes
    ----------
    failure_time : ndarray (n,)
        First time D̄ ≥ threshold [s]; NaN if censored at the horizon or in error.
    errors : tuple of dict
        ``{"run", "reason"}`` of every run whose draw was rejected.
    meta : dict
        mode, seed, runs, threshold, horizon_s, chunk_size, jobs, wall_s, cpu_s (this
        process only).
    """

    failure_time: Array
    errors: tuple[dict[str, Any], ...] = ()
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def runs(self) -> int:
        """Number of lives."""
        return int(self.failure_time.size)

    def to_dict(self) -> dict[str, Any]:
        """Summary in JSON types: counts, mean and standard deviation of the failure time [h]."""
        ft = self.failure_time[np.isfinite(self.failure_time)] / 3600.0
        return {
            **self.meta,
            "failed": int(ft.size),
            "censored_or_error": int(self.runs - ft.size),
            "errors": len(self.errors),
            "mean_h": float(np.mean(ft)) if ft.size else None,
            "std_h": float(np.std(ft, ddof=1)) if ft.size > 1 else None,
        }


def cycle_lives(
    table: SharpStageTable,
    params: DriveParams,
    b: Array,
    m: Array,
    blocks: CycleBlocks,
    *,
    threshold: float = 0.99,
    horizon: float = DEFAULT_MAX_TIME,
) -> Array:
    """Failure times [s] of units of the reduced model, vectorised over the units.

    The arithmetic of :func:`fdlab.fleet.reduced_lives` without the D̄(t) grid: per cycle
    the sharp-stage increment (``table``), then eq. 14 on the slow manifold with the
    linear law (eq. 15) in closed form. Elementwise in the units: a unit's result does
    not depend on the other units passed with it.

    Parameters
    ----------
    table : SharpStageTable
        Sharp-stage increments for ``params`` and the current while on.
    params : DriveParams
        Drive parameters shared by the units (their m and b are ignored).
    b, m : ndarray (n,)
        Linear wear law α = b − m·D of each unit [N·s/m], [N·s/m].
    blocks : callable
        ``blocks(j, units)`` → on and off durations [s] of cycles ``64j .. 64j+63`` of
        ``units`` (indices into ``b``), shape ``(len(units), 64)`` each.
    threshold : float
        Failure when D̄ first reaches it [–].
    horizon : float
        Censoring time [s].

    Returns
    -------
    ndarray (n,)
        Failure times [s]; NaN if the unit did not fail before ``horizon``.
    """
    n = b.size
    beta, s, k = _coeffs(params, table.current)
    ft = np.full(n, np.nan)
    # state of the units still running, compacted as units fail
    idx = np.arange(n)
    b_a, m_a = np.asarray(b, float), np.asarray(m, float)
    rate = m_a * params.c * k * k  # dΦ/dt on the slow manifold
    a_fail = b_a * (1.0 - threshold)
    phi_fail = phi(a_fail, beta, s)
    alpha = b_a.copy()
    t = np.zeros(n)
    prev_tl = np.ones(n)
    kc = 0
    th_blk = tl_blk = np.zeros((n, 0))
    row = np.arange(n)  # of each running unit in the current block (a view may broadcast)
    while idx.size:
        j, col = divmod(kc, _BLOCK)
        if col == 0:
            th_blk, tl_blk = blocks(j, idx)
            row = np.arange(idx.size)
        th, tl = th_blk[row, col], tl_blk[row, col]
        if kc == 0:
            inc = table.start_increment(alpha)
        else:
            inc = table.cycle_increment(alpha, prev_tl)
        alpha_on = np.maximum(alpha - m_a * inc, a_fail * 0.5)
        failed_now = alpha_on <= a_fail
        phi_on = phi(alpha_on, beta, s)
        t_fail = (phi_on - phi_fail) / rate
        dur = np.minimum(th, np.maximum(horizon - t, 0.0))
        fails = failed_now | (t_fail <= dur)
        if fails.any():
            ft[idx[fails]] = t[fails] + np.where(failed_now[fails], 0.0, t_fail[fails])
        alpha = _alpha_from_phi(phi_on - rate * np.where(fails, 0.0, dur), alpha_on, beta, s)
        t = t + th + tl
        prev_tl = tl
        keep = ~fails & (t < horizon)
        if not keep.all():
            idx, alpha, t, prev_tl = idx[keep], alpha[keep], t[keep], prev_tl[keep]
            m_a, rate, a_fail, phi_fail = (x[keep] for x in (m_a, rate, a_fail, phi_fail))
            row = row[keep]
        kc += 1
    return ft


# --- drawing the units of a study --------------------------------------------------
def _normal(dist: Any) -> tuple[float, float] | None:
    """``(loc, scale)`` of a frozen ``scipy.stats.norm``, else None."""
    if getattr(getattr(dist, "dist", None), "name", None) != "norm":
        return None
    _, loc, scale = dist.dist._parse_args(*dist.args, **dist.kwds)
    return float(loc), float(scale)


@dataclass(frozen=True)
class _Plan:
    """What a chunk needs to draw and integrate its units (pickled to the workers)."""

    study: UnitDraws
    seed: int
    params: DriveParams
    table: SharpStageTable
    threshold: float
    horizon: float
    normals: tuple[tuple[str, float, float], ...] | None
    fixed: CycleSource | None


def _check_study(study: UnitDraws) -> tuple[DriveParams, float, CycleSource | None]:
    dists = study.all_distributions()
    varied = sorted(set(dists) & set(DRIVE_FIELDS))
    if varied:
        raise ValueError(
            f"study: the reduced model tabulates the sharp stage for one set of drive "
            f"parameters; this study varies {', '.join(varied)}: vary only m and b"
        )
    if not isinstance(study.params.wear, LinearWear):
        raise ValueError("study.params.wear: the reduced model needs the linear wear law")
    if study.random_usage:
        return study.params, float(study.amplitude), None
    src = as_cycle_source(study.fixed_schedule())
    if src is None:
        raise ValueError(
            "study.schedule: the reduced model needs an on/off square current (no ramps)"
        )
    return study.params, float(src.amplitude), src


def _draw_chunk(plan: _Plan, runs: range) -> tuple[Array, Array, CycleBlocks, list[dict]]:
    """b, m, the cycle blocks and the rejected draws of the runs ``runs``."""
    study, n = plan.study, len(runs)
    b = np.full(n, plan.params.wear.b)  # type: ignore[attr-defined]
    m = np.full(n, plan.params.wear.m)  # type: ignore[attr-defined]
    errors: list[dict] = []
    slow: list[int] = []
    if plan.normals is not None:
        # Study.draw: child 0 of the run's seed, one value per distribution in order
        z = np.empty((n, len(plan.normals)))
        for j, i in enumerate(runs):
            ss = np.random.SeedSequence(plan.seed, spawn_key=(i, 0))
            z[j] = np.random.Generator(np.random.PCG64(ss)).standard_normal(z.shape[1])
        cols = {"b": b, "m": m}
        good = np.ones(n, dtype=bool)
        for q, (name, loc, scale) in enumerate(plan.normals):
            v = z[:, q] * scale + loc  # what scipy.stats.norm.rvs returns
            cols[name][:] = v
            good &= np.isfinite(v) & (v > 0.0)
        slow = np.nonzero(~good)[0].tolist()  # a redraw: let Study.draw apply its policy
    else:
        slow = list(range(n))
    for j in slow:
        try:
            # fdlab.reliability.run_seed(seed, i)
            p, _, _ = study.draw(np.random.SeedSequence(plan.seed, spawn_key=(runs[j],)))
        except ValueError as exc:
            errors.append({"run": runs[j], "reason": f"sampling: {exc}"})
            b[j] = np.nan
            continue
        b[j], m[j] = p.wear.b, p.wear.m  # type: ignore[attr-defined]
    return b, m, _blocks(plan, runs), errors


def _blocks(plan: _Plan, runs: range) -> CycleBlocks:
    fixed = plan.fixed
    if fixed is not None:

        def same(j: int, units: NDArray[np.intp]) -> tuple[Array, Array]:
            th, tl = fixed.cycles(_BLOCK * j, _BLOCK * (j + 1))
            shape = (units.size, _BLOCK)
            return np.broadcast_to(th, shape), np.broadcast_to(tl, shape)

        return same
    study = plan.study

    def random(j: int, units: NDArray[np.intp]) -> tuple[Array, Array]:
        # RandomSquare's block j of run i: SeedSequence(seed, spawn_key=(i, 1, j))
        th, tl = np.empty((units.size, _BLOCK)), np.empty((units.size, _BLOCK))
        for r, u in enumerate(units):
            ss = np.random.SeedSequence(plan.seed, spawn_key=(runs[int(u)], 1, j))
            g = np.random.Generator(np.random.PCG64(ss))
            th[r] = g.exponential(study.mean_high, _BLOCK)
            tl[r] = g.exponential(study.mean_low, _BLOCK)
        return np.maximum(th, 1e-6), np.maximum(tl, 1e-6)

    return random


def _run_chunk(plan: _Plan, runs: range) -> tuple[range, Array, list[dict]]:
    b, m, blocks, errors = _draw_chunk(plan, runs)
    ok = np.isfinite(b)
    ft = np.full(len(runs), np.nan)
    ft[ok] = cycle_lives(
        plan.table,
        plan.params,
        b[ok],
        m[ok],
        _subset(blocks, np.nonzero(ok)[0]) if not ok.all() else blocks,
        threshold=plan.threshold,
        horizon=plan.horizon,
    )
    return runs, ft, errors


def _subset(blocks: CycleBlocks, where: NDArray[np.intp]) -> CycleBlocks:
    return lambda j, units: blocks(j, where[units])


def _positive_int(name: str, value: object, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
        raise ValueError(f"{name} must be an int >= {low}, got {value!r}")
    return int(value)


def reduced_fleet(
    study: UnitDraws,
    runs: int,
    seed: int,
    *,
    chunk_size: int = DEFAULT_CHUNK,
    jobs: int = 1,
    threshold: float = 0.99,
    horizon: float = DEFAULT_MAX_TIME,
    progress: Callable[[int, int], None] | None = None,
) -> FleetResult:
    """Failure times of ``runs`` lives of ``study`` under the reduced model, in chunks.

    The units are those of ``fdlab.reliability.run_study(study, runs, seed,
    model="reduced")`` and so are their failure times (to Newton's round-off); memory is
    that of one chunk per process plus 8 bytes per life.

    Parameters
    ----------
    study : fdlab.reliability.Study
        What varies from unit to unit; only m and b may be random (the sharp-stage table
        is for one drive), the usage a fixed or random on/off square current.
    runs : int
        Number of lives, ≥ 1.
    seed : int
        Root seed, ≥ 0; run i uses ``fdlab.reliability.run_seed(seed, i)``.
    chunk_size : int
        Units drawn and integrated together, ≥ 1; the result does not depend on it.
    jobs : int
        Worker processes, ≥ 1 (1: this process); the result does not depend on it.
    threshold : float
        Failure at D̄ ≥ threshold, in (0, 1) [–].
    horizon : float
        Censoring time [s], finite and > 0.
    progress : callable, optional
        Called as ``progress(done, runs)`` after every chunk.

    Returns
    -------
    FleetResult
    """
    runs = _positive_int("runs", runs, 1)
    seed = _positive_int("seed", seed, 0)
    chunk_size = _positive_int("chunk_size", chunk_size, 1)
    jobs = _positive_int("jobs", jobs, 1)
    threshold = check_threshold(threshold)
    if not (np.isfinite(horizon) and horizon > 0):
        raise ValueError(f"horizon must be finite and > 0 s, got {horizon!r}")
    wall0, cpu0 = time.perf_counter(), time.process_time()
    params, amplitude, fixed = _check_study(study)
    key = tuple(getattr(params, k) for k in DRIVE_FIELDS)
    table = _table(key, amplitude, tuple(ALPHA_GRID), tuple(REST_GRID))
    dists = study.all_distributions()
    normals = tuple((k, *nl) for k, d in dists.items() if (nl := _normal(d)) is not None)
    plan = _Plan(
        study,
        seed,
        params,
        table,
        threshold,
        float(horizon),
        normals if len(normals) == len(dists) else None,
        fixed,
    )
    chunks = [range(a, min(a + chunk_size, runs)) for a in range(0, runs, chunk_size)]
    ft = np.full(runs, np.nan)
    errors: list[dict] = []
    done = 0

    def collect(part: tuple[range, Array, list[dict]]) -> None:
        nonlocal done
        r, f, e = part
        ft[r.start : r.stop] = f
        errors.extend(e)
        done += len(r)
        if progress is not None:
            progress(done, runs)

    if jobs == 1 or len(chunks) == 1:
        for c in chunks:
            collect(_run_chunk(plan, c))
    else:
        with ProcessPoolExecutor(max_workers=min(jobs, len(chunks))) as pool:
            for part in pool.map(_run_chunk, [plan] * len(chunks), chunks):
                collect(part)
    errors.sort(key=lambda e: e["run"])
    meta = {
        "mode": study.mode,
        "seed": seed,
        "runs": runs,
        "threshold": threshold,
        "horizon_s": float(horizon),
        "chunk_size": chunk_size,
        "jobs": jobs,
        "cores": os.cpu_count(),
        "wall_s": time.perf_counter() - wall0,
        "cpu_s": time.process_time() - cpu0,
    }
    return FleetResult(ft, tuple(errors), meta)

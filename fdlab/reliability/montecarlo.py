"""Monte Carlo runner: N lives to failure (or a horizon) through any Executor.

Seeding. One ``rng`` argument (an int, a ``numpy.random.SeedSequence``, a ``Generator``
or None, as :func:`numpy.random.default_rng` takes) gives the root seed sequence; run
``i`` uses its ``i``-th child: for an int ``S``, ``SeedSequence(S).spawn(N)[i]`` (built
directly as ``SeedSequence(S, spawn_key=(i,))``), so a run is a pure function of
``(study, S, i)``: the results are identical for any number of workers, any executor
and any finishing order.

Execution. Runs are grouped in chunks of a fixed size (independent of the number of
workers); each chunk is one task for a ``concurrent.futures.Executor``: by default a
local ``ProcessPoolExecutor`` over the cores, or anything the caller passes, e.g.
``dask.distributed.Client(...).get_executor()`` for a cluster. A run that raises
(bad draw, solver error, non-finite state) is recorded with its seed and reason; the
others go on. A chunk whose task dies as a whole records all its runs as errors.

Models. ``"full"``: the full model integrated by :mod:`fdlab.fleet.lives` (exact
exponential steps, vectorised over the chunk; schedules it cannot handle go through
:func:`fdlab.simulate`); ``"ivp"``: :func:`fdlab.simulate` for every
run (the reference); ``"reduced"``: the two-time-scale model of :mod:`fdlab.fleet.reduced`.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Sequence
from concurrent.futures import Executor, ProcessPoolExecutor
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._choices import MODELS
from .._random import RNGLike, child, seed_sequence
from ..params import DRIVE_FIELDS, SETTABLE_FIELDS
from ..simulation import DEFAULT_MAX_TIME, check_threshold
from .sampling import Study

__all__ = [
    "MODELS",
    "DEFAULT_GRID",
    "MonteCarloResult",
    "run_seed",
    "run_study",
    "load",
]

DEFAULT_GRID = np.linspace(0.0, 200.0 * 3600.0, 401)
"""Common time grid for D̄(t) [s]: 0–200 h every 0.5 h."""

Array = NDArray[np.float64]
_DEFAULT_CHUNK = {"full": 100, "ivp": 4, "reduced": 2500}


def run_seed(rng: RNGLike, run: int) -> np.random.SeedSequence:
    """Seed of run ``run`` of a study seeded ``rng``: ``SeedSequence(rng).spawn(N)[run]``.

    Parameters
    ----------
    rng : int, numpy.random.SeedSequence or numpy.random.Generator
        The study's seed (``meta["seed"]`` of its result for an int); a generator gives
        a fresh child of its sequence, so pass the root sequence to replay a run.
    run : int
        Index of the run, ≥ 0.

    Returns
    -------
    numpy.random.SeedSequence
        What :meth:`fdlab.reliability.Study.draw` gets for that run.
    """
    return child(seed_sequence(rng), run)


@dataclass(frozen=True, eq=False)
class MonteCarloResult:
    """Outcome of a Monte Carlo study.

    Attributes
    ----------
    failure_time : ndarray (n,)
        First time D̄ ≥ threshold [s]; NaN if censored at the horizon or in error.
    status : array of str (n,)
        ``"failed"`` (reached the threshold), ``"censored"`` or ``"error"``.
    params : dict of name to array (n,)
        Drawn value of every random parameter, in its own unit (Table 3) [–]; NaN for
        runs in error.
    grid : ndarray (G,)
        Common time grid [s].
    dbar : ndarray (n, G)
        D̄ on the grid [–] (NaN after the run ended).
    errors : tuple of dict
        ``{"run", "seed", "spawn_key", "reason"}`` for every run in error.
    meta : dict
        mode, model, seed, runs, threshold, horizon_s, wall_s, workers, chunk_size.
    reference : dict, optional
        The fixed-parameter run drawn on top of the fan plots: ``t`` [s], ``dbar``,
        ``failure_time`` [s].
    """

    failure_time: Array
    status: NDArray[np.str_]
    params: dict[str, Array]
    grid: Array
    dbar: Array
    errors: tuple[dict[str, Any], ...]
    meta: dict[str, Any]
    reference: dict[str, Any] | None = field(default=None)

    @property
    def runs(self) -> int:
        """Number of runs, failed, censored or in error."""
        return int(self.failure_time.size)

    @property
    def failed_runs(self) -> int:
        """Runs in error (solver or sampling), not drives that wore out."""
        return int(np.sum(self.status == "error"))

    @property
    def failure_time_h(self) -> Array:
        """Failure times of the runs that failed [h] (censored and error runs dropped)."""
        ft = self.failure_time[self.status == "failed"]
        return ft / 3600.0

    def with_reference(self, reference: dict[str, Any]) -> MonteCarloResult:
        """Return the same result carrying the fixed-parameter run ``reference``.

        Parameters
        ----------
        reference : dict
            ``t`` [s], ``dbar`` [–] and ``failure_time`` [s] (None if it did not fail)
            of the run (see :func:`fdlab.paper.reference_run`).
        """
        return MonteCarloResult(
            self.failure_time,
            self.status,
            self.params,
            self.grid,
            self.dbar,
            self.errors,
            self.meta,
            reference,
        )

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write one ``.npz`` file (arrays + JSON metadata); returns its path.

        Parameters
        ----------
        path : str or path-like
            Where to write (the suffix becomes ``.npz``; parent folders are created).

        Returns
        -------
        pathlib.Path
            The file written.
        """
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_suffix(".npz")
        path.parent.mkdir(parents=True, exist_ok=True)
        arrays: dict[str, Any] = {
            "failure_time": self.failure_time,
            "status": self.status.astype("U8"),
            "grid": self.grid,
            "dbar": self.dbar,
            "meta": np.array(json.dumps(self.meta)),
            "errors": np.array(json.dumps(list(self.errors))),
            "seeds": _seed_rows(self.meta, self.runs),
        }
        for name, values in self.params.items():
            arrays[f"param_{name}"] = values
        if self.reference is not None:
            arrays["ref_t"] = self.reference["t"]
            arrays["ref_dbar"] = self.reference["dbar"]
            ft = self.reference.get("failure_time")
            arrays["ref_failure_time"] = np.array(np.nan if ft is None else ft)
        np.savez_compressed(path, **arrays)
        return path


def _seed_rows(meta: dict[str, Any], runs: int) -> NDArray[Any]:
    """Seed of every run, ``[seed, *spawn_key, run]`` rows (JSON text if not 64-bit ints)."""
    rows = [[meta.get("seed", 0), *meta.get("spawn_key", []), i] for i in range(runs)]
    if all(isinstance(v, int) and 0 <= v < 2**63 for row in rows for v in row):
        return np.array(rows, dtype=np.int64)
    return np.array(json.dumps(rows))


def load(path: str | os.PathLike[str]) -> MonteCarloResult:
    """Read a result written by :meth:`MonteCarloResult.save`.

    Parameters
    ----------
    path : str or path-like
        The ``.npz`` file.

    Returns
    -------
    MonteCarloResult
        The result, reference run included if it was saved.
    """
    with np.load(Path(path), allow_pickle=False) as z:
        params = {k[6:]: z[k] for k in z.files if k.startswith("param_")}
        reference = None
        if "ref_t" in z.files:
            ft = float(z["ref_failure_time"])
            reference = {
                "t": z["ref_t"],
                "dbar": z["ref_dbar"],
                "failure_time": None if np.isnan(ft) else ft,
            }
        return MonteCarloResult(
            failure_time=z["failure_time"],
            status=z["status"].astype(str),
            params=params,
            grid=z["grid"],
            dbar=z["dbar"],
            errors=tuple(json.loads(str(z["errors"]))),
            meta=json.loads(str(z["meta"])),
            reference=reference,
        )


# --- work done in the workers -------------------------------------------------------
def _one_ivp(params, schedule, threshold, horizon, grid):
    from ..simulation import simulate

    res = simulate(schedule, params, t_end=horizon, threshold=threshold)
    d = np.interp(grid, res.t, res.dbar, right=np.nan)
    return (np.nan if res.failure_time is None else res.failure_time), d


def _integrate(
    model: str, units: list, threshold: float, horizon: float, grid: Array, eps: float | None
):
    """Failure times and D̄ on the grid for a list of (params, schedule); may raise."""
    from ..fleet import lives as lockstep

    params = [u[0] for u in units]
    schedules = [u[1] for u in units]
    if model == "reduced":
        from ..fleet import reduced

        return reduced.reduced_lives(
            params, schedules, threshold=threshold, horizon=horizon, grid=grid
        )
    n = len(units)
    ft = np.full(n, np.nan)
    db = np.full((n, grid.size), np.nan)
    fast = [i for i in range(n) if model == "full" and lockstep.supported(params[i], schedules[i])]
    if fast:
        lives = partial(lockstep.full_lives, threshold=threshold, horizon=horizon, grid=grid)
        units_p, units_s = [params[i] for i in fast], [schedules[i] for i in fast]
        f, d = lives(units_p, units_s) if eps is None else lives(units_p, units_s, eps=eps)
        ft[fast], db[fast] = f, d
    for i in sorted(set(range(n)) - set(fast)):
        ft[i], db[i] = _one_ivp(params[i], schedules[i], threshold, horizon, grid)
    return ft, db


def _run_chunk(
    study: Study,
    model: str,
    root: np.random.SeedSequence,
    runs: Sequence[int],
    threshold: float,
    horizon: float,
    grid: Array,
    eps: float | None = None,
) -> dict[str, Any]:
    """Draw and integrate the runs ``runs``; every failure is caught and described."""
    n = len(runs)
    failure_time = np.full(n, np.nan)
    dbar = np.full((n, grid.size), np.nan)
    drawn = {k: np.full(n, np.nan) for k in study.all_distributions()}
    errors: dict[int, str] = {}
    units, where = [], []
    for j, i in enumerate(runs):
        try:
            p, s, values = study.draw(child(root, i))
        except Exception as exc:  # noqa: BLE001 - recorded, never dropped
            errors[j] = f"sampling: {type(exc).__name__}: {exc}"
            continue
        for k, v in values.items():
            drawn[k][j] = v
        units.append((p, s))
        where.append(j)

    def store(js: list[int], ft: Array, db: Array) -> None:
        for jj, f, d in zip(js, ft, db, strict=True):
            if not (np.isnan(f) or np.isfinite(f)) or not np.all(np.isfinite(d[~np.isnan(d)])):
                errors[jj] = "non-finite result"
                continue
            failure_time[jj], dbar[jj] = f, d

    try:
        ft, db = _integrate(model, units, threshold, horizon, grid, eps)
        store(where, ft, db)
    except Exception:  # noqa: BLE001 - isolate the culprit run by run
        for u, j in zip(units, where, strict=True):
            try:
                ft, db = _integrate(model, [u], threshold, horizon, grid, eps)
                store([j], ft, db)
            except Exception as exc:  # noqa: BLE001
                errors[j] = f"{model} model: {type(exc).__name__}: {exc}"
    return {
        "runs": list(runs),
        "failure_time": failure_time,
        "dbar": dbar,
        "params": drawn,
        "errors": errors,
    }


# --- the runner -----------------------------------------------------------------------
def _check_runs(runs: int) -> int:
    if isinstance(runs, bool) or not isinstance(runs, (int, np.integer)) or runs < 1:
        raise ValueError(f"runs must be an int >= 1, got {runs!r}")
    return int(runs)


def run_study(
    study: Study,
    runs: int,
    rng: RNGLike,
    *,
    model: str = "full",
    executor: Executor | None = None,
    jobs: int | None = None,
    chunk_size: int | None = None,
    progress: bool = False,
    threshold: float = 0.99,
    horizon: float = DEFAULT_MAX_TIME,
    grid: Array | None = None,
    eps: float | None = None,
) -> MonteCarloResult:
    """Run ``runs`` lives of ``study`` and collect them.

    Parameters
    ----------
    study : fdlab.reliability.Study
        What varies from unit to unit.
    runs : int
        Number of lives, ≥ 1.
    rng : int, numpy.random.SeedSequence, numpy.random.Generator or None
        Root seed (an int ≥ 0 for a study you can replay); run i uses its i-th child,
        :func:`run_seed` ``(rng, i)``. A generator gives a fresh child of its sequence,
        None fresh entropy; ``meta["seed"]`` (and ``meta["spawn_key"]`` when not empty)
        record the root either way.
    model : {"full", "reduced", "ivp"}
        See the module docstring.
    executor : concurrent.futures.Executor, optional
        Where to run the chunks (left open). Default: a local process pool.
    jobs : int, optional
        Workers of the local pool (``os.cpu_count()`` unless given); ``jobs=1`` runs in
        this process.
    chunk_size : int, optional
        Runs per task (default 100 full, 4 ivp, 2500 reduced). Results do not depend on it
        (a unit's arithmetic is elementwise, whichever units share its chunk). The full
        model's cost per chunk grows little with its size (the integrator's steps are
        vectorised over the chunk), so fewer, larger chunks are faster.
    progress : bool
        Show a tqdm progress bar (per completed chunk).
    threshold : float
        Failure at D̄ ≥ threshold [–], in (0, 1).
    horizon : float
        Censoring time [s] (default 10,000 h).
    grid : array, optional
        Common time grid for D̄ [s] (default :data:`DEFAULT_GRID`).
    eps : float, optional
        Step control of the full model's fleet integrator: bound on the relative change
        of α within a step [–] (default that of :func:`fdlab.fleet.full_lives`); smaller
        is more accurate and slower. Ignored by the other models.

    Returns
    -------
    MonteCarloResult
        Every run, failed, censored or in error, with the study's metadata.
    """
    from concurrent.futures import as_completed

    from tqdm.auto import tqdm

    runs = _check_runs(runs)
    root = seed_sequence(rng)
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    varied = sorted(set(study.all_distributions()) & set(DRIVE_FIELDS))
    if model == "reduced" and varied:
        raise ValueError(
            f"model='reduced' tabulates the sharp stage for one set of drive parameters; this "
            f"study varies {', '.join(varied)}: vary only m and b, or use model='full'"
        )
    threshold = check_threshold(threshold)
    if not (np.isfinite(horizon) and horizon > 0):
        raise ValueError(f"horizon must be finite and > 0 s, got {horizon!r}")
    grid = DEFAULT_GRID if grid is None else np.asarray(grid, dtype=float)
    if grid.ndim != 1 or np.any(np.diff(grid) < 0):
        raise ValueError("grid must be a sorted 1-D array of times [s]")
    if eps is not None and not (np.isfinite(eps) and 0 < eps < 1):
        raise ValueError(f"eps must be in (0, 1), got {eps!r}")
    size = chunk_size or _DEFAULT_CHUNK[model]
    if size < 1:
        raise ValueError(f"chunk_size must be >= 1, got {chunk_size!r}")
    if jobs is not None and jobs < 1:
        raise ValueError(f"jobs must be >= 1, got {jobs!r}")
    chunks = [list(range(a, min(a + size, runs))) for a in range(0, runs, size)]
    tail = (threshold, horizon, grid, eps)
    n_workers = 1 if executor is None and (jobs == 1 or len(chunks) == 1) else None
    wall0 = time.perf_counter()
    parts: list[dict[str, Any]] = []
    bar = tqdm(total=runs, disable=not progress, unit="life", desc=f"mc {study.mode}/{model}")
    try:
        if n_workers == 1:
            for c in chunks:
                parts.append(_run_chunk(study, model, root, c, *tail))
                bar.update(len(c))
        else:
            own = executor is None
            workers = jobs or os.cpu_count() or 1
            pool: Executor = (
                ProcessPoolExecutor(max_workers=min(workers, len(chunks)))
                if executor is None
                else executor
            )
            n_workers = workers if own else None
            try:
                futures = {pool.submit(_run_chunk, study, model, root, c, *tail): c for c in chunks}
                for fut in as_completed(futures):
                    c = futures[fut]
                    try:
                        parts.append(fut.result())
                    except Exception as exc:  # noqa: BLE001 - the task died as a whole
                        reason = f"task: {type(exc).__name__}: {exc}"
                        parts.append(_dead_chunk(study, c, grid, reason))
                    bar.update(len(c))
            finally:
                if own:
                    pool.shutdown(wait=True)
    finally:
        bar.close()
    return _assemble(
        parts,
        study,
        model,
        root,
        runs,
        threshold,
        horizon,
        grid,
        {
            "wall_s": time.perf_counter() - wall0,
            "workers": n_workers,
            "chunk_size": size,
        },
    )


def _json_seed(root: np.random.SeedSequence) -> int | list[int]:
    """Return the entropy of the root sequence, JSON-ready (an int seed stays that int)."""
    ent = root.entropy
    if isinstance(ent, (int, np.integer)):
        return int(ent)
    return [int(e) for e in ent or ()]


def _dead_chunk(study: Study, runs: list[int], grid: Array, reason: str) -> dict[str, Any]:
    n = len(runs)
    return {
        "runs": runs,
        "failure_time": np.full(n, np.nan),
        "dbar": np.full((n, grid.size), np.nan),
        "params": {k: np.full(n, np.nan) for k in study.all_distributions()},
        "errors": dict.fromkeys(range(n), reason),
    }


def _assemble(parts, study, model, root, runs, threshold, horizon, grid, extra):
    seed, key = _json_seed(root), [int(k) for k in root.spawn_key]
    ft = np.full(runs, np.nan)
    db = np.full((runs, grid.size), np.nan)
    names = [k for k in SETTABLE_FIELDS if k in study.all_distributions()]
    params = {k: np.full(runs, np.nan) for k in names}
    status = np.full(runs, "censored", dtype="U8")
    errors = []
    for part in parts:
        idx = np.asarray(part["runs"], dtype=int)
        ft[idx], db[idx] = part["failure_time"], part["dbar"]
        for k in names:
            params[k][idx] = part["params"][k]
        for j, reason in part["errors"].items():
            i = int(idx[int(j)])
            errors.append({"run": i, "seed": seed, "spawn_key": [*key, i], "reason": reason})
            ft[i] = np.nan
            db[i] = np.nan
    status[np.isfinite(ft)] = "failed"
    for e in errors:
        status[e["run"]] = "error"
    errors.sort(key=lambda e: e["run"])
    meta = {
        "mode": study.mode,
        "model": model,
        "seed": seed,
        **({"spawn_key": key} if key else {}),
        "runs": runs,
        "threshold": threshold,
        "horizon_s": float(horizon),
        **extra,
    }
    return MonteCarloResult(ft, status, params, grid.copy(), db, tuple(errors), meta)

"""Randomness of Section 2.4: random units (internal) and random usage (external).

* **Internal** randomness: every unit draws its wear law ``m ~ N(0.01, 0.001²)``,
  ``b ~ N(10, 1²)`` (Fig. 12). Any field of :data:`fdlab.params.SETTABLE_FIELDS` can be
  given any ``scipy.stats`` frozen distribution instead.
* **External** randomness: a square current of 20 A whose on time ``th ~ Exp(mean
  10000 s)`` and off time ``tl ~ Exp(mean 10 s)`` are drawn afresh for every cycle
  (Fig. 13): :class:`RandomSquare`, an unbounded, lazily generated, *pure* schedule.
* **Both** combined.

Non-positive draws. Every physical parameter must be > 0. With the paper's σ a
non-positive m or b is ~10σ away, but a user distribution may produce them. The policy
``nonpositive`` decides: ``"redraw"`` (default) rejects and redraws from the same stream,
i.e. the distribution is truncated to (0, ∞) (at most 1000 attempts, then ``ValueError``);
``"fail"`` raises ``ValueError`` for that unit, which the Monte Carlo runner records as a
failed run (seed and reason) without stopping the study.

Reproducibility. :meth:`Study.draw` takes one ``rng`` per unit (an int, a
``numpy.random.SeedSequence``, a ``Generator``; the Monte Carlo runner passes run ``i``
the ``i``-th child of its root sequence); it derives two children of that sequence, one
for the parameters and one for the usage schedule, so a unit is a pure function of its
seed.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016 (Section 2.4, Figs. 12 and 13).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import inputs
from .._choices import MODES, NONPOSITIVE_POLICIES
from .._cycles import GivenCycles
from .._random import RNGLike, child, seed_sequence
from ..inputs import Schedule
from ..params import PAPER, SETTABLE_FIELDS, DriveParams, check_positive

__all__ = [
    "MODES",
    "NONPOSITIVE_POLICIES",
    "RandomSquare",
    "random_square",
    "internal_distributions",
    "Study",
    "paper_study",
]

_MAX_REDRAWS = 1000

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class RandomSquare(GivenCycles):
    """Square current with th, tl drawn afresh for every cycle (external randomness).

    One seeded realisation of :class:`fdlab.inputs.ExponentialSquare`: a
    :class:`fdlab.inputs.Schedule` and a :class:`fdlab.inputs.CycleSource`. Cycle ``k`` is
    on for ``th_k`` then off for
    ``tl_k``; cycles come in blocks of ``block``, block ``j`` drawn from its own
    ``SeedSequence(entropy, spawn_key + (j,))``, so the schedule is unbounded, generated
    lazily and deterministic: the same seed gives the same cycles in any order of access.

    Parameters
    ----------
    amplitude : float
        Current while on [A] (paper: 20).
    mean_high, mean_low : float
        Means of the exponential on and off durations [s] (paper: 10000 and 10).
    entropy : int or tuple of int
        Entropy of the seed sequence (see :func:`random_square`, which takes any ``rng``).
    spawn_key : tuple of int
        Spawn key of the seed sequence.
    block : int
        Cycles per lazily drawn block.

    Examples
    --------
    >>> s = random_square(11)
    >>> th, tl = s.cycles(0, 3)
    >>> th.shape, bool(s.current(0.0) == 20.0), s.cycles(0, 3, units=2)[0].shape
    ((3,), True, (2, 3))
    """

    amplitude: float = 20.0
    mean_high: float = 10000.0
    mean_low: float = 10.0
    entropy: int | tuple[int, ...] = 0
    spawn_key: tuple[int, ...] = ()
    block: int = 64
    _blocks: list[tuple[Array, Array, Array]] = field(default_factory=list, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "amplitude", inputs.check_current("amplitude", self.amplitude))
        object.__setattr__(self, "mean_high", check_positive("mean_high", self.mean_high))
        object.__setattr__(self, "mean_low", check_positive("mean_low", self.mean_low))
        if int(self.block) < 1:
            raise ValueError(f"block must be an int >= 1, got {self.block!r}")

    def __getstate__(self) -> dict[str, Any]:  # drop the cache when pickled
        state = dict(self.__dict__)
        state["_blocks"] = []
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)

    def _draw_block(self, j: int) -> tuple[Array, Array]:
        ss = np.random.SeedSequence(self.entropy, spawn_key=tuple(self.spawn_key) + (j,))
        rng = np.random.default_rng(ss)
        # a zero duration has probability ~2^-53; keep durations strictly positive
        th = np.maximum(rng.exponential(self.mean_high, self.block), 1e-6)
        tl = np.maximum(rng.exponential(self.mean_low, self.block), 1e-6)
        return th, tl

    def _ensure(self, n_cycles: int) -> None:
        while len(self._blocks) * self.block < n_cycles:
            j = len(self._blocks)
            th, tl = self._draw_block(j)
            t0 = (
                0.0
                if j == 0
                else float(
                    self._blocks[-1][0][-1] + self._blocks[-1][1][-1] + self._blocks[-1][2][-1]
                )
            )
            starts = t0 + np.concatenate(([0.0], np.cumsum(th + tl)[:-1]))
            self._blocks.append((starts, th, tl))

    def _ensure_time(self, t: float) -> None:
        self._ensure(self.block)
        while True:
            starts, th, tl = self._blocks[-1]
            if starts[-1] + th[-1] + tl[-1] > t:
                return
            self._ensure((len(self._blocks) + 1) * self.block)

    @property
    def mean_period(self) -> float:
        """Mean on + off duration of a cycle [s]."""
        return self.mean_high + self.mean_low

    def durations(self, k0: int, k1: int) -> tuple[Array, Array]:
        """On and off durations ``(th, tl)`` [s] of cycles ``k0 .. k1-1``.

        What :meth:`cycles` (the :class:`fdlab.inputs.CycleSource` signature) returns:
        the cycles of this realisation's own seed, whatever its ``rng``.

        Parameters
        ----------
        k0, k1 : int
            First and one-past-last cycle index, ``0 <= k0 <= k1``.
        """
        self._ensure(k1)
        th = np.concatenate([b[1] for b in self._blocks])[k0:k1]
        tl = np.concatenate([b[2] for b in self._blocks])[k0:k1]
        return th, tl

    def _arrays(self) -> tuple[Array, Array]:
        starts = np.concatenate([b[0] for b in self._blocks])
        th = np.concatenate([b[1] for b in self._blocks])
        return starts, th

    def current(self, t: ArrayLike) -> Array | float:
        """Return the current at time(s) ``t`` [A].

        Parameters
        ----------
        t : array_like
            Time [s].
        """
        t_arr = np.asarray(t, dtype=float)
        self._ensure_time(float(np.max(t_arr, initial=0.0)))
        starts, th = self._arrays()
        k = np.clip(np.searchsorted(starts, t_arr, side="right") - 1, 0, starts.size - 1)
        on = (t_arr >= 0.0) & (t_arr < starts[k] + th[k])  # same sums as breakpoints()
        out = np.where(on, self.amplitude, 0.0)
        return float(out) if out.ndim == 0 else out

    def breakpoints(self, t_start: float, t_stop: float) -> Array:
        """Switch times in ``(t_start, t_stop)`` [s].

        Parameters
        ----------
        t_start, t_stop : float
            The window [s]; ``t_stop`` finite.
        """
        if not math.isfinite(t_stop):
            raise ValueError("RandomSquare.breakpoints needs a finite t_stop")
        self._ensure_time(t_stop)
        starts, th = self._arrays()
        bp = np.concatenate((starts, starts + th))
        return np.unique(bp[(bp > t_start) & (bp < t_stop)])

    def piece(self, t_start: float, t_stop: float) -> tuple[float, float]:
        """Return the current [A] and slope [A/s] on a piece between two breakpoints.

        Parameters
        ----------
        t_start, t_stop : float
            The piece [s].
        """
        # evaluate inside the piece: immune to round-off at the breakpoint itself
        t_mid = 0.5 * (t_start + t_stop) if math.isfinite(t_stop) else t_start
        return float(self.current(t_mid)), 0.0

    @property
    def max_current(self) -> float:
        """Largest current [A]."""
        return self.amplitude


def random_square(
    rng: RNGLike,
    amplitude: float = 20.0,
    mean_high: float = 10000.0,
    mean_low: float = 10.0,
    block: int = 64,
) -> RandomSquare:
    """Build a seeded :class:`RandomSquare`: ``th ~ Exp(mean_high)``, ``tl ~ Exp(mean_low)``.

    Parameters
    ----------
    rng : int, numpy.random.Generator, numpy.random.SeedSequence or None
        The seed: an int or a seed sequence gives the same cycles every time; a generator,
        a fresh child of its sequence (see :func:`numpy.random.default_rng`).
    amplitude : float
        Current while on [A] (paper: 20).
    mean_high, mean_low : float
        Means of the exponential on and off durations [s] (paper: 10000 and 10).
    block : int
        Cycles per lazily drawn block.

    Returns
    -------
    RandomSquare
        The realisation (a schedule and a cycle source).
    """
    ss = seed_sequence(rng)
    entropy = ss.entropy
    if entropy is None:  # pragma: no cover - a SeedSequence draws its entropy when built
        raise ValueError("rng: a seed sequence without entropy")
    ent = int(entropy) if isinstance(entropy, (int, np.integer)) else tuple(map(int, entropy))
    return RandomSquare(amplitude, mean_high, mean_low, ent, tuple(ss.spawn_key), block)


def internal_distributions(
    m_mean: float = 0.01, m_std: float = 0.001, b_mean: float = 10.0, b_std: float = 1.0
) -> dict[str, Any]:
    """Return the internal randomness of Sec. 2.4: ``m ~ N(0.01, 0.001²)``, ``b ~ N(10, 1²)``.

    Parameters
    ----------
    m_mean, m_std : float
        Mean and standard deviation of the wear slope m [N·s/m per unit of D].
    b_mean, b_std : float
        Mean and standard deviation of α(0) = b [N·s/m].

    Returns
    -------
    dict
        ``{"m": frozen normal, "b": frozen normal}`` (``scipy.stats.norm``).
    """
    from scipy import stats

    return {"m": stats.norm(m_mean, m_std), "b": stats.norm(b_mean, b_std)}


def _check_distribution(name: str, dist: Any) -> None:
    if name not in SETTABLE_FIELDS:
        raise ValueError(
            f"distributions: unknown parameter {name!r}; valid names: {', '.join(SETTABLE_FIELDS)}"
        )
    if not callable(getattr(dist, "rvs", None)):
        raise ValueError(
            f"distributions[{name!r}] must be a frozen scipy.stats distribution (with .rvs), "
            f"got {type(dist).__name__}"
        )


@dataclass(frozen=True)
class Study:
    """What varies from unit to unit in a Monte Carlo study.

    Parameters
    ----------
    mode : {"internal", "external", "both", "fixed"}
        Which randomness of Section 2.4 applies. ``internal``/``both`` add the paper's m, b
        distributions unless ``distributions`` sets them; ``external``/``both`` use a
        :class:`RandomSquare`; otherwise every unit runs ``schedule``.
    params : DriveParams
        The fixed parameters the draws start from (default the paper's).
    distributions : mapping name → frozen scipy.stats distribution
        Extra (or replacement) random parameters, any of ``SETTABLE_FIELDS``.
    schedule : Schedule, optional
        Deterministic usage for ``internal``/``fixed`` (default Fig. 10's square 20 A,
        10000 s / 10 s).
    amplitude, mean_high, mean_low : float
        The random square of ``external``/``both`` [A], [s], [s].
    nonpositive : {"redraw", "fail"}
        Policy for a draw ≤ 0 (see the module docstring).
    """

    mode: str = "internal"
    params: DriveParams = PAPER
    distributions: Mapping[str, Any] = field(default_factory=dict)
    schedule: Schedule | None = None
    amplitude: float = 20.0
    mean_high: float = 10000.0
    mean_low: float = 10.0
    nonpositive: str = "redraw"
    _dists: dict[str, Any] = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {self.mode!r}")
        if self.nonpositive not in NONPOSITIVE_POLICIES:
            raise ValueError(
                f"nonpositive must be one of {NONPOSITIVE_POLICIES}, got {self.nonpositive!r}"
            )
        for name, dist in self.distributions.items():
            _check_distribution(name, dist)
        inputs.check_current("amplitude", self.amplitude)
        check_positive("mean_high", self.mean_high)
        check_positive("mean_low", self.mean_low)
        dists: dict[str, Any] = {}
        if self.mode in ("internal", "both"):
            dists.update(internal_distributions())
        dists.update(self.distributions)
        self._dists.update({k: dists[k] for k in SETTABLE_FIELDS if k in dists})

    def all_distributions(self) -> dict[str, Any]:
        """Return the distributions actually used, in ``SETTABLE_FIELDS`` order."""
        return dict(self._dists)

    @property
    def random_usage(self) -> bool:
        """Whether the usage is random (external or both)."""
        return self.mode in ("external", "both")

    def fixed_schedule(self) -> Schedule:
        """Return the deterministic schedule (:data:`fdlab.inputs.FIG10` unless given)."""
        return self.schedule if self.schedule is not None else inputs.FIG10

    def draw_values(self, rng: RNGLike) -> dict[str, float]:
        """Draw every random parameter once, applying the non-positive policy.

        Parameters
        ----------
        rng : int, numpy.random.Generator, numpy.random.SeedSequence or None
            The stream the draws (and redraws) come from (a generator is used as is).

        Returns
        -------
        dict
            Name → drawn value, in ``SETTABLE_FIELDS`` order.
        """
        rng = np.random.default_rng(rng)
        values: dict[str, float] = {}
        for name, dist in self.all_distributions().items():
            for _ in range(_MAX_REDRAWS):
                v = float(np.asarray(dist.rvs(random_state=rng)).reshape(-1)[0])
                if math.isfinite(v) and v > 0.0:
                    break
                if self.nonpositive == "fail":
                    raise ValueError(
                        f"drawn {name} = {v!r} is not in (0, inf) (nonpositive='fail')"
                    )
            else:
                raise ValueError(
                    f"{name}: {_MAX_REDRAWS} draws in a row were not in (0, inf); "
                    "the distribution has (almost) no positive mass"
                )
            values[name] = v
        return values

    def draw(self, rng: RNGLike) -> tuple[DriveParams, Schedule, dict[str, float]]:
        """One unit: ``(params, schedule, drawn values)``, a pure function of its seed.

        Parameters
        ----------
        rng : int, numpy.random.Generator, numpy.random.SeedSequence or None
            The unit's seed (the runner passes :func:`fdlab.reliability.run_seed`); its
            sequence's children 0 and 1 seed the parameters and the usage.

        Returns
        -------
        params : DriveParams
            The unit's parameters.
        schedule : Schedule
            Its usage (a :class:`RandomSquare` when the usage is random).
        values : dict
            The drawn value of every random parameter.

        Raises
        ------
        ValueError
            If a draw is rejected by the ``"fail"`` policy or builds invalid parameters.
        """
        ss = seed_sequence(rng)
        ss_params, ss_usage = child(ss, 0), child(ss, 1)  # not ss.spawn(): that mutates ss
        values = self.draw_values(np.random.default_rng(ss_params))
        params = self.params.with_values(**values) if values else self.params
        if self.random_usage:
            schedule: Schedule = random_square(
                ss_usage, self.amplitude, self.mean_high, self.mean_low
            )
        else:
            schedule = self.fixed_schedule()
        return params, schedule, values


def paper_study(mode: str) -> Study:
    """Return the study of Fig. 12, Fig. 13 or both.

    Parameters
    ----------
    mode : {"internal", "external", "both"}
        ``"internal"``: Fig. 10's square, m, b random (Fig. 12); ``"external"``: random
        th, tl, b = 10, m = 0.01 (Fig. 13); ``"both"``.

    Returns
    -------
    Study
        The paper's study.

    Examples
    --------
    >>> sorted(paper_study("internal").all_distributions())
    ['b', 'm']
    """
    if mode not in ("internal", "external", "both"):
        raise ValueError(f"mode must be 'internal', 'external' or 'both', got {mode!r}")
    return Study(mode=mode)

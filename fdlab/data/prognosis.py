"""RUL of a logged unit: the fitted law's uncertainty propagated under the future usage.

The identified ``(b, m·c)`` and their Laplace covariance (:func:`fdlab.data.identify.fit_log`)
are sampled; each sample's α now follows by the fit's own linearisation
(``α_now + ∂α_now/∂θ·(θ − θ̂)``, so the correlation of α now with b and m·c is kept),
and each sample's time to failure under the stated future usage comes from one of two
models of the remaining life (only m·c enters either, so the unidentifiable split of m
and c does not matter):

``"full"`` (default)
    The full model (eqs. 4, 5, 14, 15), all samples at once with the exact frozen-α
    exponential integrator :func:`fdlab.fleet.full_lives`; a stochastic usage gives every
    sample its own random square (``SeedSequence`` children of ``rng``).
``"reduced"``
    The two-time-scale model, :func:`fdlab.reliability.rul_samples`: the quasi-steady flow
    in closed form between switches, the tabulated sharp-stage increments at them. It is
    faster but its sharp stage is tabulated at the paper's slope m = 0.01: for a unit
    with m·c = 0.03 at D̄ = 0.6 on a 5000-s/10-s square its RUL is 3.5 % long (up to 9 %
    elsewhere), against 0.03 % at m·c = 0.01 (the tests measure both).

The future starts at the log's last row. If the log ends with the current off, the
first future start-up's sharp stage (the tabulated increment of a start from rest) is
booked first; if it ends on, the on phase is taken as starting afresh with its sharp
stage already passed.

Point estimate: the median; interval: the 5–95 % quantiles of the samples (usage
randomness included for the stochastic usage).

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .. import inputs, model
from .._random import RNGLike
from ..fleet.lives import full_lives
from ..fleet.reduced import sharp_stage_table
from ..inputs import CycleSource, DutyCycle, ExponentialSquare
from ..params import DriveParams
from ..reliability.rul import rul_samples
from ..simulation import check_threshold
from .identify import WearLawFit

__all__ = ["MODELS", "usage_fields", "LogRUL", "log_rul"]

MODELS = ("full", "reduced")

Array = NDArray[np.float64]


def usage_fields(usage: CycleSource) -> tuple[str, float, float]:
    """``(kind, t_high, t_low)`` of a future usage: its name and on/off durations [s].

    A :class:`~fdlab.inputs.DutyCycle` is ``"square"`` (``"step"`` if its on time is
    infinite), an :class:`~fdlab.inputs.ExponentialSquare` is ``"stochastic"`` with the
    means of its durations; other cycle sources are rejected (ValueError).

    Parameters
    ----------
    usage : CycleSource
        The future usage (:func:`fdlab.inputs.usage`).

    Returns
    -------
    kind : {"square", "step", "stochastic"}
        Its name.
    t_high, t_low : float
        Its on and off durations, or their means [s].

    Examples
    --------
    >>> from fdlab.inputs import FIG10
    >>> usage_fields(FIG10)
    ('square', 10000.0, 10.0)
    """
    if isinstance(usage, ExponentialSquare):
        return "stochastic", usage.mean_high, usage.mean_low
    if isinstance(usage, DutyCycle):
        kind = "step" if math.isinf(usage.t_high) else "square"
        return kind, usage.t_high, usage.t_low
    raise ValueError(
        "usage must be a DutyCycle or an ExponentialSquare (fdlab.inputs.usage), "
        f"got {type(usage).__name__}"
    )


@dataclass(frozen=True, eq=False)
class LogRUL:
    """RUL distribution of a logged unit.

    Attributes
    ----------
    t_end : float
        The log's last row, where the prediction is made [s].
    samples : ndarray
        RUL samples [s] (inf: no failure within the horizon).
    median, lo, hi : float
        Median and 5 % / 95 % quantiles of the RUL [s].
    usage : CycleSource
        The future usage assumed (:func:`fdlab.inputs.usage`).
    model : {"full", "reduced"}
        Model of the remaining life.
    ends_on : bool
        The log ended with the current on.
    fit : WearLawFit
        The identified wear law the samples come from.
    wall_s : float
        Time the prediction took [s].
    """

    t_end: float
    samples: Array = field(repr=False)
    median: float
    lo: float
    hi: float
    usage: CycleSource
    model: str
    ends_on: bool
    fit: WearLawFit = field(repr=False)
    wall_s: float = 0.0

    def to_dict(self) -> dict[str, object]:
        """Return the prediction as JSON-ready values (hours in keys ending ``_h``)."""
        h = 3600.0
        kind, t_high, t_low = usage_fields(self.usage)
        return {
            "rul_h": self.median / h,
            "rul_lo_h": self.lo / h,
            "rul_hi_h": self.hi / h,
            "interval": "5-95 % quantiles (90 %)",
            "failure_time_h": (self.t_end + self.median) / h,
            "failure_time_lo_h": (self.t_end + self.lo) / h,
            "failure_time_hi_h": (self.t_end + self.hi) / h,
            "t_end_h": self.t_end / h,
            "usage": {
                "kind": kind,
                "amplitude_A": self.usage.amplitude,
                "t_high_s": t_high,
                "t_low_s": t_low,
            },
            "log_ends": "on" if self.ends_on else "off",
            "samples": int(self.samples.size),
            "model": self.model,
            "method": (
                "(b, mc) ~ N(fit, Laplace covariance), alpha now by the fit's linearisation, "
                f"each sample's life from the {self.model} model under the stated usage"
            ),
            "fit": {
                k: v
                for k, v in self.fit.to_dict().items()
                if k
                in (
                    "b",
                    "b_sigma",
                    "mc",
                    "mc_sigma",
                    "dbar_now",
                    "dbar_now_sigma",
                    "alpha_now",
                    "alpha_now_sigma",
                )
            },
            "wall_s": self.wall_s,
        }


def log_rul(
    fit: WearLawFit,
    usage: CycleSource,
    *,
    ends_on: bool,
    model: str = "full",
    samples: int = 1000,
    rng: RNGLike = None,
    threshold: float = 0.99,
) -> LogRUL:
    """RUL distribution of the unit ``fit`` describes, under ``usage`` from the log's end.

    Parameters
    ----------
    fit : WearLawFit
        The identified wear law (:func:`fdlab.data.fit_log`), with its covariance.
    usage : CycleSource
        Future current (:func:`fdlab.inputs.usage`): a :class:`~fdlab.inputs.DutyCycle`
        (a step if its on time is infinite) or an :class:`~fdlab.inputs.ExponentialSquare`.
    ends_on : bool
        Whether the log's last row has the current on (see the module docstring).
    model : {"full", "reduced"}
        Model of the remaining life (module docstring).
    samples : int
        Number of parameter (and usage) samples, >= 10.
    rng : int, Generator, SeedSequence or None
        Seed of the parameter samples and of a stochastic usage.
    threshold : float
        Failure at D̄ = threshold [–], in (0, 1).

    Returns
    -------
    LogRUL
        The RUL samples and their quantiles [s].
    """
    wall0 = time.perf_counter()
    if int(samples) < 10:
        raise ValueError(f"samples must be an integer >= 10, got {samples!r}")
    threshold = check_threshold(threshold)
    usage_fields(usage)  # a usage the full model can run
    rng = np.random.default_rng(rng)
    theta = np.array([fit.b, fit.mc])
    draws = rng.multivariate_normal(theta, fit.cov, size=int(samples), method="cholesky")
    b = np.maximum(draws[:, 0], 1e-6)
    mc = np.maximum(draws[:, 1], 1e-12)
    alpha = fit.alpha_now + (draws - theta) @ fit.grad_now
    alpha = np.clip(alpha, 1e-9, b)
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    drive = fit.params.with_values(c=1.0)
    if model == "reduced":
        if not ends_on:
            table = sharp_stage_table(drive, usage.amplitude)
            alpha = np.maximum(alpha - mc * table.start_increment(alpha), 1e-9)
        s = rul_samples(alpha, b, mc, usage, drive, rng=rng, threshold=threshold)
    else:
        s = _full_model_lives(alpha, b, mc, usage, drive, ends_on, rng, threshold)
    finite = np.where(np.isfinite(s), s, 1e30)
    q = np.quantile(finite, [0.5, 0.05, 0.95])
    q = np.where(q >= 1e30, math.inf, q)
    return LogRUL(
        fit.t_end,
        s,
        float(q[0]),
        float(q[1]),
        float(q[2]),
        usage,
        model,
        bool(ends_on),
        fit,
        time.perf_counter() - wall0,
    )


def _full_model_lives(
    alpha: Array,
    b: Array,
    mc: Array,
    usage: CycleSource,
    drive: DriveParams,
    ends_on: bool,
    rng: np.random.Generator,
    threshold: float,
) -> Array:
    """Integrate the samples' lives with the full model: times to failure [s] (inf: > 10,000 h)."""
    from ..reliability.sampling import random_square

    n = alpha.size
    units = [drive.with_values(b=float(bi), m=float(mi)) for bi, mi in zip(b, mc, strict=True)]
    d0 = (b - alpha) / mc
    if ends_on:
        w1, w2 = model.steady_state(usage.amplitude, alpha, drive)
        x0 = np.column_stack([w1, w2, d0])
    else:
        x0 = np.column_stack([np.zeros(n), np.zeros(n), d0])
    kind, t_high, t_low = usage_fields(usage)
    schedules: list[inputs.Schedule]
    if kind == "stochastic":
        seeds = np.random.SeedSequence(int(rng.integers(2**63))).spawn(n)
        schedules = [random_square(ss, usage.amplitude, t_high, t_low) for ss in seeds]
    elif kind == "step":
        schedules = [inputs.step(usage.amplitude)] * n
    else:
        schedules = [inputs.square(usage.amplitude, t_high, t_low)] * n
    ft, _ = full_lives(units, schedules, threshold=threshold, initial_state=x0, eps=2e-3)
    return np.where(np.isnan(ft), np.inf, ft)

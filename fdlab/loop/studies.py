"""Studies of the reliability-adaptive loop: windup, open against closed loop, trade-offs.

* :func:`windup_demo`: the windup that anti-windup prevents, on a derating event;
* :func:`compare` / :func:`comparison`: open loop against the adaptive closed loop on the
  same usage (the ``fdlab control`` JSON core);
* :func:`pareto`: life against distance per cycle as one derating knob varies;
* :func:`random_usage_study`: the comparison under the paper's external randomness.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .. import model
from ..inputs import Schedule
from ..params import PAPER, DriveParams
from .life import LifeResult, _cycle_source, closed_loop_life, open_loop_life
from .pi import PIController
from .policy import DEFAULT_POLICY, SOFT_ONLY, AdaptivePolicy, nominal_speed, steady_current
from .stages import LoopState, StageRecord, sharp_stage

__all__ = ["windup_demo", "compare", "comparison", "pareto", "random_usage_study"]

Array = NDArray[np.float64]


def windup_demo(
    ctrl: PIController,
    params: DriveParams = PAPER,
    *,
    dbar: float = 0.0,
    i_low: float = 15.0,
    i_high: float = 25.0,
    t_before: float = 5.0,
    t_low: float = 30.0,
    t_after: float = 40.0,
    modes: tuple[str, ...] = ("none", "conditional", "back-calculation"),
) -> dict[str, StageRecord]:
    """The windup that anti-windup prevents, on a derating event.

    The drive cruises at the nominal speed; the current limit drops from ``i_high`` to
    ``i_low`` [A] for ``t_low`` [s] (a derating step: the loop saturates, the speed sags),
    then returns. Without anti-windup the integral grows by ``ki·e·t_low`` during the
    saturation and the speed overshoots long after the limit is lifted. Returns one
    concatenated :class:`StageRecord` per anti-windup mode.
    """
    v0 = nominal_speed(20.0, params)
    d = params.deterioration_at(dbar)
    alpha = float(params.alpha(d))
    i0 = float(steady_current(v0, alpha, params))
    w1, w2 = model.steady_state(i0, alpha, params)
    out = {}
    for mode in modes:
        c = ctrl.with_values(anti_windup=mode)
        st = LoopState(float(w1), float(w2), d, c.bumpless_integral(i0, v0, v0), v0, i0, 0.0)
        recs = []
        for i_max, dur in ((i_high, t_before), (i_low, t_low), (i_high, t_after)):
            st, rec, _ = sharp_stage(
                st,
                c,
                params,
                target=v0,
                duration=dur,
                i_max=i_max,
                rate_up=math.inf,
                rate_down=math.inf,
                record=True,
            )
            recs.append(rec)
        out[mode] = StageRecord(
            *(
                np.concatenate([getattr(r, f) for r in recs])
                for f in StageRecord.__dataclass_fields__
            )
        )
    return out


def compare(
    usage: Schedule,
    ctrl: PIController,
    policy: AdaptivePolicy = DEFAULT_POLICY,
    params: DriveParams = PAPER,
    *,
    feedback: str = "true",
    seed: int = 0,
    open_loop: LifeResult | None = None,
) -> dict[str, object]:
    """Open loop against the adaptive closed loop on the same usage (the CLI's JSON core).

    ``life_ratio`` = adaptive life / open-loop life; ``distance_ratio`` = adaptive distance
    per cycle / open-loop distance per cycle; ``energy_per_km_ratio`` likewise.
    """
    ol = open_loop if open_loop is not None else open_loop_life(usage, params)
    ad = closed_loop_life(usage, ctrl, policy, params, feedback=feedback, seed=seed)
    return comparison(ol, ad, nominal_speed(_cycle_source(usage).amplitude, params))


def comparison(open_loop: LifeResult, adaptive: LifeResult, reference: float) -> dict[str, object]:
    """The comparison dict of :func:`compare` from two finished lives."""
    ol, ad = open_loop, adaptive
    return {
        "open_loop": ol.as_dict(),
        "adaptive": ad.as_dict(),
        "life_ratio": _ratio(ad.life_h, ol.life_h),
        "distance_ratio": ad.distance_per_cycle_km / ol.distance_per_cycle_km,
        "energy_per_km_ratio": (ad.energy_kJ / ad.distance_km) / (ol.energy_kJ / ol.distance_km),
        "reference_mps": reference,
    }


def _ratio(a: float | None, b: float | None) -> float | None:
    return None if a is None or b is None else a / b


def pareto(
    usage: Schedule,
    ctrl: PIController,
    *,
    knob: str = "k_speed",
    values: tuple[float, ...] = (0.0, 0.05, 0.1, 0.2, 0.3),
    base: AdaptivePolicy = SOFT_ONLY,
    params: DriveParams = PAPER,
    feedback: str = "true",
    seed: int = 0,
) -> dict[str, Array]:
    """Life against distance per cycle as one derating knob of the policy varies.

    Returns arrays ``value, life_h, distance_per_cycle_km, energy_kJ, rms_error_mps`` (one
    closed-loop life per value).
    """
    if knob not in AdaptivePolicy.__dataclass_fields__:
        raise ValueError(f"knob must be a field of AdaptivePolicy, got {knob!r}")
    rows = []
    for v in values:
        r = closed_loop_life(
            usage, ctrl, base.with_values(**{knob: v}), params, feedback=feedback, seed=seed
        )
        rows.append(
            (v, r.life_h or math.nan, r.distance_per_cycle_km, r.energy_kJ, r.rms_error_mps)
        )
    a = np.array(rows, dtype=float)
    return {
        k: a[:, j]
        for j, k in enumerate(
            ("value", "life_h", "distance_per_cycle_km", "energy_kJ", "rms_error_mps")
        )
    }


def random_usage_study(
    ctrl: PIController,
    policy: AdaptivePolicy = DEFAULT_POLICY,
    params: DriveParams = PAPER,
    *,
    n_units: int = 4,
    seed: int = 2016,
    feedback: str = "true",
) -> dict[str, Array]:
    """The comparison under the paper's external randomness (th ~ Exp(10000 s), tl ~ Exp(10 s)).

    Unit ``j`` uses :func:`fdlab.reliability.random_square` with the ``j``-th child of
    ``SeedSequence(seed)``; open and closed loop see the same cycles. Returns per-unit
    arrays ``open_life_h, adaptive_life_h, life_ratio, distance_ratio``.
    """
    from ..reliability.sampling import random_square

    if int(n_units) < 1:
        raise ValueError(f"n_units must be an int >= 1, got {n_units!r}")
    rows = []
    for j, ss in enumerate(np.random.SeedSequence(seed).spawn(int(n_units))):
        usage = random_square(ss)
        ol = open_loop_life(usage, params)
        ad = closed_loop_life(usage, ctrl, policy, params, feedback=feedback, seed=seed + j)
        rows.append(
            (
                ol.life_h,
                ad.life_h,
                ad.life_h / ol.life_h,
                ad.distance_per_cycle_km / ol.distance_per_cycle_km,
            )
        )
    a = np.array(rows, dtype=float)
    return {
        k: a[:, j]
        for j, k in enumerate(("open_life_h", "adaptive_life_h", "life_ratio", "distance_ratio"))
    }

"""The paper's Monte Carlo figures: Fig. 12 (internal randomness) and Fig. 13 (external).

Entry points for ``fdlab reproduce``: :func:`paper_fan_study`, ``summary`` (from
:mod:`fdlab.reliability.stats`) and the fan-plot builder :func:`fdlab.plots.montecarlo.fan_figure`.
"""

from __future__ import annotations

from concurrent.futures import Executor

import numpy as np

from .. import inputs
from .._random import RNGLike
from ..inputs import FIG10
from ..params import PAPER, LinearWear
from ..reliability.montecarlo import MonteCarloResult, run_study
from ..reliability.sampling import paper_study
from ..reliability.stats import summary
from ..simulation import simulate

__all__ = [
    "FIGURES",
    "reference_run",
    "paper_fan_study",
    "summary",
    "delta_method_estimate",
    "renewal_estimate",
]

FIGURES = {"internal": "fig12", "external": "fig13"}

_LAW = LinearWear()
"""The paper's wear law (that of :data:`fdlab.params.PAPER`): b = 10, m = 0.01."""


def reference_run() -> dict:
    """Return the fixed-parameter life drawn on top of the fans (≈ 96.5 h).

    Fig. 10's square 20 A, th = 10000 s, tl = 10 s, m = 0.01, b = 10.
    """
    res = simulate(FIG10, PAPER, max_points_per_segment=20)
    return {"t": res.t, "dbar": res.dbar, "failure_time": res.failure_time}


def paper_fan_study(
    mode: str,
    runs: int,
    rng: RNGLike,
    model: str = "full",
    progress: bool = False,
    executor: Executor | None = None,
    jobs: int | None = None,
) -> MonteCarloResult:
    """Run the Monte Carlo study of Fig. 12 or Fig. 13.

    Fig. 12 (``mode="internal"``: Fig. 10's square input, m ~ N(0.01, 0.001²),
    b ~ N(10, 1²)) or Fig. 13 (``"external"``: th ~ Exp(10000 s), tl ~ Exp(10 s) per
    cycle, b = 10, m = 0.01); ``"both"`` combines them.

    Parameters
    ----------
    mode : {"internal", "external", "both"}
        Which randomness of Section 2.4.
    runs : int
        Number of lives, ≥ 1.
    rng : int, numpy.random.SeedSequence, numpy.random.Generator or None
        Root seed of the study (see :func:`fdlab.reliability.run_study`).
    model : {"full", "reduced", "ivp"}
        The model integrated (see :mod:`fdlab.reliability.montecarlo`).
    progress : bool
        Show a progress bar.
    executor : concurrent.futures.Executor, optional
        Where to run the chunks (default a local process pool).
    jobs : int, optional
        Workers of the local pool.

    Returns
    -------
    MonteCarloResult
        The lives, carrying the fixed-parameter run as ``result.reference``.
    """
    if mode not in ("internal", "external", "both"):
        raise ValueError(f"mode must be 'internal', 'external' or 'both', got {mode!r}")
    res = run_study(
        paper_study(mode), runs, rng, model=model, executor=executor, jobs=jobs, progress=progress
    )
    return res.with_reference(reference_run())


def delta_method_estimate(
    sigma_m: float = 0.001, sigma_b: float = 1.0, schedule: inputs.Schedule | None = None
) -> dict[str, float]:
    """Independent estimate of Fig. 12's failure-time mean and std [h] (delta method).

    Seven deterministic lives ``T(m, b)`` (:func:`fdlab.simulate`) give the
    gradient and the diagonal curvature at (0.01, 10); for independent normal m, b:
    ``std ≈ sqrt((∂T/∂m·σm)² + (∂T/∂b·σb)²)``, ``mean ≈ T0 + ½(∂²T/∂m²·σm² + ∂²T/∂b²·σb²)``.

    Parameters
    ----------
    sigma_m : float
        Standard deviation of m [N·s/m per unit of D] (paper: 0.001).
    sigma_b : float
        Standard deviation of b [N·s/m] (paper: 1).
    schedule : Schedule, optional
        The usage (default Fig. 10's square, :data:`fdlab.inputs.FIG10`).

    Returns
    -------
    dict
        ``fixed_h`` (the life at m = 0.01, b = 10), ``dT_m_h``, ``dT_b_h`` (the life's
        change for +1σ), ``mean`` and ``std`` [h].
    """
    sched = schedule or FIG10
    m0, b0 = _LAW.m, _LAW.b

    def life_h(m: float, b: float) -> float:
        ft = simulate(sched, PAPER.with_values(m=m, b=b)).failure_time
        if ft is None:
            raise ValueError("a deterministic life did not fail within 10,000 h")
        return ft / 3600.0

    t0 = life_h(m0, b0)
    tm_p, tm_m = life_h(m0 + sigma_m, b0), life_h(m0 - sigma_m, b0)
    tb_p, tb_m = life_h(m0, b0 + sigma_b), life_h(m0, b0 - sigma_b)
    dm, db = (tm_p - tm_m) / 2.0, (tb_p - tb_m) / 2.0  # already × σ
    cm, cb = tm_p - 2 * t0 + tm_m, tb_p - 2 * t0 + tb_m  # already × σ²
    return {
        "fixed_h": t0,
        "dT_m_h": dm,
        "dT_b_h": db,
        "mean": t0 + 0.5 * (cm + cb),
        "std": float(np.hypot(dm, db)),
    }


def renewal_estimate(
    mean_high: float = FIG10.t_high, mean_low: float = FIG10.t_low, current: float = FIG10.amplitude
) -> dict[str, float]:
    """Independent estimate of Fig. 13's mean and std [h] by a renewal-reward argument.

    Follow the deterministic life (th = 10000 s, tl = 10 s) cycle by cycle. At cycle k,
    with contact coefficient α_k, a random cycle (th, tl) consumes
    ``W = (a(α_k, tl) + r(α_k)·th) / (a(α_k, 10) + r(α_k)·10⁴)`` deterministic cycles'
    worth of wear, where ``a`` is the sharp-stage increment (stop + rest + start, from
    the table) and ``r`` the quasi-steady rate. Each deterministic cycle therefore lasts
    on average ``C0/g_k`` with ``g_k = E[W]`` (Jensen: ``a`` is concave in tl, so random
    rests wear *less* on average and lives get longer), and the renewal CLT gives the
    variance ``Σ_k Var(C − (C0/g_k)·W)/g_k`` with ``C = th + tl``, th and tl exponential.

    Parameters
    ----------
    mean_high, mean_low : float
        Means of the exponential on and off durations [s] (paper: 10000 and 10).
    current : float
        Current while on [A] (paper: 20).

    Returns
    -------
    dict
        ``mean`` and ``std`` of the failure time [h].
    """
    from scipy.integrate import trapezoid  # (numpy.trapezoid needs numpy >= 2)

    from .. import model
    from ..fleet import reduced

    table = reduced.sharp_stage_table(PAPER, current)
    th0, tl0 = FIG10.t_high, FIG10.t_low  # the deterministic cycle followed
    c0 = th0 + tl0
    alpha = PAPER.alpha0
    a_fail = PAPER.alpha0 * 0.01
    # E over tl ~ Exp(mean_low) by the trapezoid rule on a fine grid (a(tl) is tabulated)
    x = np.linspace(0.0, 40.0 * mean_low, 40001)
    w = np.exp(-x / mean_low) / mean_low
    w /= trapezoid(w, x)
    mean_s = var_s = 0.0
    first = True
    while alpha > a_fail:
        a10 = float(table.start_increment(alpha) if first else table.cycle_increment(alpha, tl0))
        r = float(model.quasi_steady_wear_rate(current, alpha, PAPER))
        d = a10 + r * th0
        a_tl = table.cycle_increment(alpha, np.maximum(x, 1e-3))
        e_a = a10 if first else float(trapezoid(a_tl * w, x))
        g = (e_a + r * mean_high) / d
        kappa = c0 / (g * d)
        # Var(C − κ·(a(tl) + r·th)) = (1 − κr)² Var(th) + Var(tl − κ a(tl))
        if first:
            var_tl = mean_low**2
        else:
            y = x - kappa * a_tl
            e1 = float(trapezoid(y * w, x))
            var_tl = float(trapezoid(y * y * w, x)) - e1 * e1
        var_c = (1.0 - kappa * r) ** 2 * mean_high**2 + var_tl
        mean_s += c0 / g
        var_s += var_c / g
        # advance α by one deterministic cycle: jump, then 10000 s of smooth wear
        alpha = alpha - _LAW.m * a10
        if alpha <= a_fail:
            break
        alpha_next = float(reduced.alpha_after(alpha, th0, current, PAPER))
        if alpha_next <= a_fail:
            mean_s -= (
                c0 / g * (1.0 - float(reduced.smooth_time(alpha, a_fail, current, PAPER)) / th0)
            )
            break
        alpha = alpha_next
        first = False
    return {"mean": mean_s / 3600.0, "std": float(np.sqrt(var_s)) / 3600.0}

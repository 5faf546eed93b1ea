"""The paper's deterministic scenarios (Section 3, Figs. 5–11) and their published claims.

Each figure is a small computation returning numbers (:func:`figure_numbers`);
:data:`CLAIMS` lists what the paper says about each and how fdlab checks it.
:func:`fdlab.paper.reproduce` runs them all and writes the files; the Monte Carlo figures
(12, 13) come from :mod:`fdlab.paper.montecarlo` (100 runs each, as in the paper).

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016 (Section 3, eqs. 1–15, Figs. 5–11).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import minimize_scalar

from .. import inputs
from ..inputs import FIG10
from ..params import PAPER, DriveParams
from ..simulation import SimulationResult, simulate

__all__ = [
    "Claim",
    "CLAIMS",
    "FIXED_ALPHAS",
    "fixed_alpha_params",
    "sharp_stage",
    "peak_contact_loss",
    "alpha_at_peak_loss",
    "step_life",
    "square_life",
    "figure_numbers",
]

HOUR = 3600.0
FIXED_ALPHAS = (1.0, 5.25, 10.0, 100.0)
"""The contact coefficients of Figs. 6–7 [N·s/m]."""
SHARP_STAGE_S = 5.0
"""Window of Figs. 5–7 [s]."""


@dataclass(frozen=True)
class Claim:
    """One published statement and how fdlab checks it.

    Parameters
    ----------
    figure : str
        The figure it is about, e.g. ``"fig10"``.
    paper : str
        What the paper says.
    key : str
        Dotted key into ``numbers.json`` holding fdlab's value.
    target : float, optional
        The paper's number, in the unit of the value [unit of the value]; None: the claim
        is shown, not judged.
    rel_tol : float, optional
        Agreement within ``rel_tol·|target|`` [–].
    abs_tol : float, optional
        Agreement within ``abs_tol`` [unit of the value].
    """

    figure: str
    paper: str
    key: str
    target: float | None = None
    rel_tol: float | None = None
    abs_tol: float | None = None

    def verdict(self, value: float | None) -> str:
        """Judge fdlab's value: ``"agrees"``, ``"DIFFERS"`` or ``"shown"`` (nothing to judge).

        Parameters
        ----------
        value : float or None
            fdlab's number [unit of the claim].

        Returns
        -------
        str

        Examples
        --------
        >>> Claim("fig10", "failure near 96.7 h", "fig10.failure_time_h", 96.7, 0.01).verdict(96.5)
        'agrees'
        """
        if self.target is None or value is None:
            return "shown"
        err = abs(value - self.target)
        ok = (self.rel_tol is not None and err <= self.rel_tol * abs(self.target)) or (
            self.abs_tol is not None and err <= self.abs_tol
        )
        return "agrees" if ok else "DIFFERS"


CLAIMS = (
    Claim("fig05", "PL and PL* peak early then drop; PL > PL*", "fig05.pl_gt_pl_star"),
    Claim("fig05", "Pmotor and PB1 high and close", "fig05.pb1_over_pmotor_at_5s"),
    Claim(
        "fig06",
        "peak contact loss largest at α ≈ 5.25",
        "fig06.alpha_at_peak_loss",
        5.25,
        None,
        0.25,
    ),
    Claim("fig06", "contact-loss axis up to 25 W", "fig06.peak_loss_W"),
    Claim("fig07", "larger slip, larger D (axis up to 15)", "fig07.d_at_5s_alpha_1"),
    Claim("fig08", "failure (D reaches Dmax) at about 300 h", "fig08.failure_time_h", 300.0, 0.01),
    Claim("fig09", "η at the sharp stage and near failure", "fig09.eta_steady_new"),
    Claim("fig10", "failure near 96.7 h", "fig10.failure_time_h", 96.7, 0.01),
    Claim("fig11", "α(t) over 0–140 h (axis dips below 0)", "fig11.alpha_min"),
    Claim(
        "fig12",
        "100 runs, internal randomness: spread around the fixed run",
        "fig12.failure_time_h.mean",
    ),
    Claim(
        "fig13",
        "100 runs, external randomness: failure times look normal",
        "fig13.failure_time_h.mean",
    ),
)


def fixed_alpha_params(alpha: float, params: DriveParams = PAPER) -> DriveParams:
    """Parameters with α held at ``alpha`` (Figs. 5–7): a linear law with ``m → 0``.

    ``m = 1e-12·α`` makes Dmax = 1e12, so over the seconds of a sharp stage α changes by
    less than 1e-10 relative while D still integrates the contact energy (eq. 13).

    Parameters
    ----------
    alpha : float
        The fixed contact coefficient [N·s/m].
    params : DriveParams
        The rest of the drive.

    Returns
    -------
    DriveParams
    """
    return params.with_values(b=alpha, m=alpha * 1e-12)


def sharp_stage(
    alpha: float,
    *,
    current: float = 20.0,
    t_end: float = SHARP_STAGE_S,
    n_points: int = 5001,
    params: DriveParams = PAPER,
    rtol: float = 1e-9,
) -> SimulationResult:
    """Start-up from rest under a current step with α fixed (Figs. 5–7).

    Parameters
    ----------
    alpha : float
        The fixed contact coefficient [N·s/m].
    current : float
        The step's current [A].
    t_end : float
        Length of the start-up [s].
    n_points : int
        Points of the save grid.
    params : DriveParams
        The rest of the drive.
    rtol : float
        Relative tolerance of the solver [–].

    Returns
    -------
    SimulationResult
    """
    return simulate(
        inputs.step(current),
        fixed_alpha_params(alpha, params),
        t_end=t_end,
        t_eval=np.linspace(0.0, t_end, n_points),
        rtol=rtol,
        atol=1e-10,
    )


def peak_contact_loss(alpha: float, *, n_points: int = 5001, **kwargs: Any) -> tuple[float, float]:
    """Peak of Pc(t) over the sharp stage ``(peak [W], time of peak [s])`` at fixed α.

    The grid maximum is refined by a parabola through the three points around it.

    Parameters
    ----------
    alpha : float
        The fixed contact coefficient [N·s/m].
    n_points : int
        Points of the save grid.
    **kwargs
        More arguments of :func:`sharp_stage`.

    Returns
    -------
    peak, time : float
        ``max Pc`` [W] and when [s].
    """
    res = sharp_stage(alpha, n_points=n_points, **kwargs)
    pc = res.signals()["power_contact"]
    k = int(np.argmax(pc))
    if 0 < k < pc.size - 1:
        y0, y1, y2 = pc[k - 1], pc[k], pc[k + 1]
        denom = y0 - 2 * y1 + y2
        shift = 0.5 * (y0 - y2) / denom if denom != 0 else 0.0
        dt = res.t[1] - res.t[0]
        return float(y1 - 0.25 * (y0 - y2) * shift), float(res.t[k] + shift * dt)
    return float(pc[k]), float(res.t[k])


def alpha_at_peak_loss(
    bounds: tuple[float, float] = (1.0, 100.0),
    *,
    xatol: float = 1e-3,
    n_points: int = 5001,
    current: float = 20.0,
    params: DriveParams = PAPER,
) -> tuple[float, float]:
    """α maximising the peak contact loss of a start-up (Fig. 6) [N·s/m], and that peak [W].

    Bounded scalar search on ``log α``. Why an interior maximum exists: small α transmits
    little force (Pc = α·Δv² with Δv bounded by v1), large α locks the surfaces (Δv → 0).

    Parameters
    ----------
    bounds : (float, float)
        Search interval of α [N·s/m].
    xatol : float
        Tolerance of the search on ``log α`` [–].
    n_points : int
        Points of each start-up's save grid.
    current : float
        The step [A] (Fig. 6: 20 A).
    params : DriveParams
        Table 3 (its wear law is replaced by the frozen α).

    Returns
    -------
    alpha, peak : float
        α at the largest peak [N·s/m] and that peak [W].
    """

    def neg_peak(log_alpha: float) -> float:
        return -peak_contact_loss(
            math.exp(log_alpha), n_points=n_points, current=current, params=params
        )[0]

    lo, hi = (math.log(b) for b in bounds)
    opt = minimize_scalar(neg_peak, bounds=(lo, hi), method="bounded", options={"xatol": xatol})
    return float(math.exp(opt.x)), float(-opt.fun)


def step_life(
    params: DriveParams = PAPER, *, current: float = 20.0, **kwargs: Any
) -> SimulationResult:
    """Fig. 8: a 20 A step from rest until failure (D̄ ≥ 0.99).

    Parameters
    ----------
    params : DriveParams
        The drive.
    current : float
        The step's current [A].
    **kwargs
        More arguments of :func:`fdlab.simulate`.

    Returns
    -------
    SimulationResult
    """
    return simulate(inputs.step(current), params, **kwargs)


def square_life(
    params: DriveParams = PAPER,
    *,
    current: float = FIG10.amplitude,
    t_high: float = FIG10.t_high,
    t_low: float = FIG10.t_low,
    **kwargs: Any,
) -> SimulationResult:
    """Fig. 10: the square duty cycle until failure (:data:`fdlab.inputs.FIG10` by default).

    Parameters
    ----------
    params : DriveParams
        The drive.
    current : float
        Current while on [A].
    t_high, t_low : float
        On and off durations [s].
    **kwargs
        More arguments of :func:`fdlab.simulate`.

    Returns
    -------
    SimulationResult
    """
    return simulate(inputs.square(current, t_high, t_low), params, **kwargs)


def _steady_efficiency(alpha: float, params: DriveParams = PAPER, current: float = 20.0) -> float:
    from ..model import steady_state

    w1, w2 = steady_state(current, alpha, params)
    return float(params.r2 * w2 / (params.r1 * w1))


def figure_numbers(quick: bool = False) -> tuple[dict[str, Any], dict[str, Any]]:
    """Compute Figs. 5–11: ``(numbers, data)`` — JSON-able numbers and the results to plot.

    Parameters
    ----------
    quick : bool
        Coarser tolerances and grids (``fdlab reproduce --quick``).

    Returns
    -------
    numbers : dict
        Per figure, fdlab's numbers (the keys of :data:`CLAIMS`), SI or ``*_h`` hours.
    data : dict
        The simulation results the figures are drawn from.
    """
    rtol = 1e-6 if quick else 1e-7
    n_points = 1001 if quick else 5001
    numbers: dict[str, Any] = {}
    data: dict[str, Any] = {}

    sharp = {a: sharp_stage(a, n_points=n_points) for a in FIXED_ALPHAS}
    data["sharp"] = sharp
    s10 = sharp[10.0].signals()
    k_pl = int(np.argmax(s10["power_load"]))
    numbers["fig05"] = {
        "alpha": 10.0,
        "peak_power_load_W": float(s10["power_load"].max()),
        "peak_power_load_wheel_W": float(s10["power_load_wheel"].max()),
        "t_peak_power_load_s": float(s10["t"][k_pl]),
        "pl_gt_pl_star": bool(np.all(s10["power_load"][1:] >= s10["power_load_wheel"][1:])),
        "power_motor_at_5s_W": float(s10["power_motor"][-1]),
        "pb1_over_pmotor_at_5s": float(s10["power_damping_motor"][-1] / s10["power_motor"][-1]),
    }
    peaks = {a: peak_contact_loss(a, n_points=n_points) for a in FIXED_ALPHAS}
    a_star, p_star = alpha_at_peak_loss(xatol=1e-2 if quick else 1e-3, n_points=n_points)
    numbers["fig06"] = {
        "alpha_at_peak_loss": a_star,
        "peak_loss_W": p_star,
        "peak_loss_by_alpha_W": {f"{a:g}": peaks[a][0] for a in FIXED_ALPHAS},
    }
    numbers["fig07"] = {
        "d_at_5s_by_alpha": {f"{a:g}": float(sharp[a].deterioration[-1]) for a in FIXED_ALPHAS},
        "d_at_5s_alpha_1": float(sharp[1.0].deterioration[-1]),
    }

    t0 = time.perf_counter()
    step = step_life(rtol=rtol)
    numbers["fig08"] = {
        "failure_time_h": step.failure_time_h,
        "wall_s": time.perf_counter() - t0,
        "steady_slip_mm_s_new": float(1e3 * _slip_new(PAPER)),
    }
    data["step"] = step
    near = step_life(rtol=rtol, t_end=310 * HOUR, stop_at_failure=False)
    data["step_to_310h"] = near
    w = (near.t >= 290 * HOUR) & (near.t <= 310 * HOUR)
    eta_near = near.signals()["efficiency"][w]
    numbers["fig09"] = {
        "eta_steady_new": _steady_efficiency(PAPER.alpha0),
        "eta_at_1s": float(np.interp(1.0, s10["t"], s10["efficiency"])),
        "eta_at_failure": float(step.signals()["efficiency"][-1]),
        "eta_at_290h": float(eta_near[0]) if eta_near.size else None,
        "eta_at_310h": float(eta_near[-1]) if eta_near.size else None,
    }

    t0 = time.perf_counter()
    sq = square_life(rtol=rtol)
    numbers["fig10"] = {"failure_time_h": sq.failure_time_h, "wall_s": time.perf_counter() - t0}
    data["square"] = sq
    sq140 = square_life(rtol=rtol, t_end=140 * HOUR, stop_at_failure=False)
    data["square_to_140h"] = sq140
    alpha140 = sq140.signals()["alpha"]
    numbers["fig11"] = {
        "alpha_min": float(alpha140.min()),
        "alpha_at_140h": float(alpha140[-1]),
        "alpha_never_negative": bool(alpha140.min() >= 0.0),
    }
    return numbers, data


def _slip_new(params: DriveParams, current: float = 20.0) -> float:
    from ..model import steady_state

    w1, w2 = steady_state(current, params.alpha0, params)
    return float(params.r1 * w1 - params.r2 * w2)

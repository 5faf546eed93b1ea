"""Analyses of the drive around the paper's figures: energy, wear budget, time scales.

The paper's scenarios themselves live in :mod:`fdlab.paper`; this module holds the small
studies around them: the energy balance of Table 2 (:func:`energy_balance`), the peak
contact loss as a function of α and its matched-load estimate (Fig. 6), the quasi-steady
(slow-manifold) life as a quadrature of the one quasi-steady wear rate
(:func:`fdlab.model.quasi_steady_wear_rate`), the split of the wear between sharp and
smooth stages of a duty cycle (:func:`wear_budget`), the two time scales themselves
(:func:`time_scales`) and the one-call integration trap the simulator avoids. No plotting
here (the figures are in :mod:`fdlab.plots.analysis`).

SI inside: time [s], speeds [rad/s] or [m/s], power [W], energy [J]; ``*_h`` is hours.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import quad, solve_ivp, trapezoid

from . import model
from ._docs import doc as _doc
from .inputs import Schedule, check_current
from .params import PAPER, DriveParams, InputError, check_positive
from .simulation import SimulationResult, check_threshold

__all__ = [
    "EnergyBalance",
    "energy_balance",
    "matched_load_alpha",
    "peak_loss_curve",
    "quasi_steady_life",
    "quasi_steady_trajectory",
    "SingleCallRun",
    "single_call_run",
    "single_call_failure_time",
    "WearBudget",
    "wear_budget",
    "TimeScales",
    "time_scales",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class EnergyBalance:
    """Energy flows of a trajectory (Table 2 integrated over time) [J].

    ``electric_in = kinetic_gain + damping_motor + damping_wheel + contact``, up to
    ``residual`` (quadrature and solver error).

    Attributes
    ----------
    electric_in : float
        ∫Pmotor dt [J].
    kinetic_gain : float
        Gain of kinetic energy of roller and wheel [J].
    damping_motor, damping_wheel : float
        ∫PB1 dt and ∫PB2 dt [J].
    contact : float
        Contact energy Ec = ΔD/c [J] (eq. 13).
    residual : float
        What the other terms leave of ``electric_in`` [J].
    relative_residual : float
        ``residual/electric_in`` [–].
    """

    electric_in: float
    kinetic_gain: float
    damping_motor: float
    damping_wheel: float
    contact: float
    residual: float
    relative_residual: float

    def as_dict(self) -> dict[str, float]:
        """Return every field, for JSON output."""
        return dict(self.__dict__)


@_doc
def energy_balance(result: SimulationResult) -> EnergyBalance:
    """Integrate eqs. 6–9 along ``result``: where the electric energy goes.

    ``∫Pmotor dt = ΔEkin + ∫PB1 dt + ∫PB2 dt + Ec`` (sum of eqs. 6 and 7 with eq. 8). The
    contact energy Ec is read from the deterioration state (``Ec = ΔD/c``, eq. 13), the
    others by trapezoidal quadrature on the saved grid, so the residual measures both the
    solver and the quadrature: use a fine ``t_eval`` (e.g. :func:`fdlab.paper.sharp_stage`).

    Parameters
    ----------
    {result}

    Returns
    -------
    EnergyBalance
    """
    s = result.signals()
    t = result.t
    e_in = float(trapezoid(s["power_motor"], t))
    kin = float(s["kinetic_energy"][-1] - s["kinetic_energy"][0])
    b1 = float(trapezoid(s["power_damping_motor"], t))
    b2 = float(trapezoid(s["power_damping_wheel"], t))
    ec = float(s["contact_energy"][-1])
    res = e_in - kin - b1 - b2 - ec
    rel = res / e_in if e_in != 0.0 else math.nan
    return EnergyBalance(e_in, kin, b1, b2, ec, res, rel)


def peak_loss_curve(
    alphas: ArrayLike,
    *,
    current: float = 20.0,
    params: DriveParams = PAPER,
    n_points: int = 2001,
) -> Array:
    """Peak contact loss ``max Pc(t)`` [W] of a start-up for each frozen α [N·s/m].

    One :func:`fdlab.paper.peak_contact_loss` per α (Fig. 6 generalised to a curve).

    Parameters
    ----------
    alphas : array_like
        Frozen contact coefficients [N·s/m], each > 0.
    current : float
        The current step of the start-up [A] (Fig. 6: 20 A). At a frozen α the mechanics
        are linear in I, so the whole curve scales as I².
    params : DriveParams
        Table 3 (the wear law is replaced by the frozen α).
    n_points : int
        Samples of the 5-s start-up.

    Returns
    -------
    ndarray
        ``max Pc`` [W] per α.
    """
    from .paper.claims import peak_contact_loss

    i = check_current("current", current)
    return np.array(
        [
            peak_contact_loss(float(a), n_points=n_points, current=i, params=params)[0]
            for a in np.atleast_1d(alphas)
        ]
    )


def matched_load_alpha(params: DriveParams = PAPER) -> float:
    """Return the "matched load" estimate of Fig. 6's optimum, ``α = B1/r1²`` [N·s/m].

    If the heavy wheel were still at rest, the motor would settle at ``ω1 = Km·I/(B1 + α·r1²)``
    and the contact would dissipate ``Pc = α·r1²·(Km·I)²/(B1 + α·r1²)²``: largest when the
    contact's damping ``α·r1²`` equals the motor's own ``B1`` (maximum power transfer, like a
    matched resistor). The wheel picks up speed during the start-up and lowers the optimum.

    Parameters
    ----------
    params : DriveParams
        Table 3.

    Returns
    -------
    float
        ``B1/r1²`` [N·s/m].

    Examples
    --------
    >>> from fdlab.params import PAPER
    >>> round(matched_load_alpha(PAPER), 2)
    6.41
    """
    return params.B1 / params.r1**2


def _rate_at(deterioration: float, current: float, params: DriveParams) -> float:
    """Slow-manifold wear rate at D: :func:`fdlab.model.quasi_steady_wear_rate` at α(D) [1/s]."""
    return float(model.quasi_steady_wear_rate(current, params.alpha(deterioration), params))


@_doc
def quasi_steady_life(
    current: float = 20.0,
    params: DriveParams = PAPER,
    *,
    initial_deterioration: float = 0.0,
    threshold: float = 0.99,
) -> float:
    """Time to failure on the slow manifold, as a quadrature [s].

    ``t_f = ∫ dD / Ḋ(D)`` from ``initial_deterioration`` to ``threshold·Dmax``, with Ḋ from
    :func:`fdlab.model.quasi_steady_wear_rate` at α(D) (``scipy.integrate.quad``). Starting
    from D = 0 ignores the
    sharp stage: the start-up deposits several units of D in its first second (Fig. 7), so
    pass the deposit of a :func:`fdlab.paper.sharp_stage` run as ``initial_deterioration``.

    Parameters
    ----------
    current : float
        Constant motor current [A], ≥ 0 (0: an infinite life).
    {params}
    initial_deterioration : float
        D at the start [–], in ``[0, Dmax]``.
    threshold : float
        D̄ at failure [–], in (0, 1).

    Returns
    -------
    float
        Time to failure [s].

    Examples
    --------
    >>> round(quasi_steady_life(20.0) / 3600, 1)  # a new drive, the start-up ignored
    303.8
    """
    i = check_current("current", current)
    if i == 0.0:
        return math.inf
    threshold = check_threshold(threshold)
    d_fail = threshold * params.d_max
    d0 = float(initial_deterioration)
    if not (math.isfinite(d0) and 0.0 <= d0 <= params.d_max):
        raise InputError(
            f"initial_deterioration must be in [0, Dmax] = [0, {params.d_max}], got {d0!r}"
        )
    if d0 >= d_fail:
        return 0.0
    val, _ = quad(lambda d: 1.0 / _rate_at(d, i, params), d0, d_fail, limit=200)
    return float(val)


@_doc
def quasi_steady_trajectory(
    current: float = 20.0,
    params: DriveParams = PAPER,
    *,
    initial_deterioration: float = 0.0,
    threshold: float = 0.99,
    n_points: int = 200,
) -> tuple[Array, Array]:
    """``(t [s], D [–])`` along the slow manifold, from ``initial_deterioration`` to failure.

    The inverse of :func:`quasi_steady_life`: ``t(D)`` by quadrature on ``n_points`` values
    of D (piecewise ``quad`` between consecutive points, so each is accurate).

    Parameters
    ----------
    current : float
        Constant motor current [A], > 0.
    {params}
    initial_deterioration : float
        D at the start [–].
    threshold : float
        D̄ at the end [–], in (0, 1).
    n_points : int
        Number of values of D, from the start to failure.

    Returns
    -------
    t : ndarray
        Time since the start [s].
    deterioration : ndarray
        D [–].
    """
    t_f = quasi_steady_life(
        current, params, initial_deterioration=initial_deterioration, threshold=threshold
    )
    if not math.isfinite(t_f):
        raise InputError("current must be > 0 A for a finite quasi-steady life")
    d = np.linspace(float(initial_deterioration), threshold * params.d_max, int(n_points))
    rate = lambda x: 1.0 / _rate_at(x, current, params)  # noqa: E731
    pieces = [quad(rate, a, b)[0] for a, b in zip(d[:-1], d[1:], strict=True)]
    return np.concatenate(([0.0], np.cumsum(pieces))), d


@dataclass(frozen=True)
class SingleCallRun:
    """What ONE ``solve_ivp`` call over a whole schedule saw (:func:`single_call_run`).

    Parameters
    ----------
    t_end : float
        End of the integration [s].
    max_step : float
        The step cap passed to ``solve_ivp`` [s] (``inf``: none).
    failure_time : float or None
        When D̄ reached the threshold [s]; None if it stayed below until ``t_end``.
    deterioration : float
        D at the failure or at ``t_end`` [–].
    n_steps : int
        The solver's accepted steps.
    """

    t_end: float
    max_step: float
    failure_time: float | None
    deterioration: float
    n_steps: int

    def to_dict(self) -> dict[str, float | int | None]:
        """Plain-data form; ``failure_time_h`` in hours."""
        ft = self.failure_time
        return {
            "t_end_s": self.t_end,
            "max_step_s": self.max_step,
            "failure_time_h": None if ft is None else ft / 3600.0,
            "deterioration": self.deterioration,
            "n_steps": self.n_steps,
        }


@_doc
def single_call_run(
    schedule: Schedule,
    params: DriveParams = PAPER,
    *,
    t_end: float = 500 * 3600.0,
    max_step: float = math.inf,
    threshold: float = 0.99,
    method: str = "LSODA",
) -> SingleCallRun:
    """Integrate the whole schedule in ONE ``solve_ivp`` call: the trap the simulator avoids.

    An adaptive stiff solver takes steps of hours in the smooth stage and steps straight
    over short off phases it never samples, so a square duty cycle looks like a single step
    (≈ 300 h instead of ≈ 96.5 h). A ``max_step`` shorter than the off phases makes it
    sample every switch, at the price of ``t_end/max_step`` steps or more. Compare with
    :func:`fdlab.simulate`, which restarts the solver at every breakpoint.

    Parameters
    ----------
    {schedule params t_end}
    max_step : float
        Largest step ``solve_ivp`` may take [s], > 0 (``inf``: no cap, scipy's default).
    {threshold}
    method : str
        The ``solve_ivp`` method; the analytic Jacobian is passed.

    Returns
    -------
    SingleCallRun
        The failure time (or None), D at the end and the number of steps.
    """
    threshold = check_threshold(threshold)
    t_end = check_positive("t_end", t_end)
    if not (max_step > 0.0):
        raise ValueError(f"max_step must be > 0 s (inf for no cap), got {max_step!r}")
    d_fail = threshold * params.d_max

    def event(_t: float, x: Array) -> float:
        return x[2] - d_fail

    event.terminal = True  # type: ignore[attr-defined]
    sol = solve_ivp(
        lambda t, x: model.rhs(x, schedule.current(t), params),
        (0.0, t_end),
        [0.0, 0.0, 0.0],
        method=method,
        jac=lambda _t, x: model.jacobian(x, params),
        rtol=1e-7,
        atol=(1e-6, 1e-7, 1e-6),
        events=event,
        max_step=max_step,
    )
    hits = sol.t_events[0] if sol.t_events else np.array([])
    failure = float(hits[0]) if hits.size else None
    return SingleCallRun(t_end, float(max_step), failure, float(sol.y[2, -1]), int(sol.t.size - 1))


@_doc
def single_call_failure_time(
    schedule: Schedule,
    params: DriveParams = PAPER,
    *,
    t_end: float = 500 * 3600.0,
    threshold: float = 0.99,
    method: str = "LSODA",
) -> float | None:
    """Return the failure time [s] ONE ``solve_ivp`` call reports, or None.

    Parameters
    ----------
    {schedule params t_end threshold}
    method : {"LSODA", "BDF", "Radau"}
        The ``solve_ivp`` method.

    Returns
    -------
    float or None
        The failure time [s] of :func:`single_call_run` without a step cap, or None if not
        reached by ``t_end``.
    """
    return single_call_run(
        schedule, params, t_end=t_end, threshold=threshold, method=method
    ).failure_time


@dataclass(frozen=True)
class WearBudget:
    """How a duty cycle's deterioration splits between sharp and smooth stages.

    Attributes
    ----------
    window : float
        How long after a switch counts as sharp [s].
    n_switches : int
        Switches of the current (the start included).
    sharp : float
        D gained in the first ``window`` seconds after each switch, plus the whole of
        each off phase [–].
    smooth : float
        The rest of the D gained [–].
    sharp_time_fraction : float
        Share of the time spent in sharp stages [–].
    """

    window: float
    n_switches: int
    sharp: float
    smooth: float
    sharp_time_fraction: float

    @property
    def sharp_fraction(self) -> float:
        """Share of the total deterioration deposited in the sharp stages [–]."""
        total = self.sharp + self.smooth
        return self.sharp / total if total > 0 else math.nan

    def as_dict(self) -> dict[str, float]:
        """Return every field and :attr:`sharp_fraction`, for JSON output."""
        out = dict(self.__dict__)
        out["sharp_fraction"] = self.sharp_fraction
        return out


@_doc
def wear_budget(result: SimulationResult, window: float = 5.0) -> WearBudget:
    """Split ``result``'s deterioration into sharp-stage and smooth-stage shares.

    The sharp stage after a switch of the current lasts about a second (the slowest
    mechanical mode, see :func:`time_scales`). D is read by interpolation on the saved grid.

    Parameters
    ----------
    {result}
    window : float
        How long after each switch counts as sharp [s].

    Returns
    -------
    WearBudget
    """
    window = check_positive("window", window)
    t = result.t
    d = result.deterioration
    t_end = float(t[-1])
    switches = np.concatenate(([t[0]], result.schedule.breakpoints(float(t[0]), t_end)))
    starts = switches
    next_switch = np.append(switches[1:], t_end)
    # an off phase (zero current) counts as sharp as a whole: the wheel drives the roller
    off = np.asarray(result.schedule.current(switches), dtype=float) == 0.0
    stops = np.where(off, next_switch, np.minimum(next_switch, switches + window))
    gained = np.interp(stops, t, d) - np.interp(starts, t, d)
    sharp = float(np.sum(gained))
    total = float(d[-1] - d[0])
    sharp_time = float(np.sum(stops - starts))
    return WearBudget(
        window, int(switches.size), sharp, total - sharp, float(sharp_time / (t_end - t[0]))
    )


@dataclass(frozen=True)
class TimeScales:
    """The fast (mechanical) and slow (deterioration) time scales at an operating point.

    Attributes
    ----------
    mechanical : (float, float)
        Time constants of the roller and the wheel modes [s].
    deterioration : float
        ``Dmax/Ḋ`` on the slow manifold [s].
    quasi_steady_slip : float
        Δv* at the point [m/s].
    """

    mechanical: tuple[float, float]
    deterioration: float
    quasi_steady_slip: float

    @property
    def ratio(self) -> float:
        """Slow over fastest time scale [–]: how far apart the two time scales are."""
        return self.deterioration / min(self.mechanical)

    def as_dict(self) -> dict[str, float]:
        """Return the time scales and their ratio, for JSON output."""
        return {
            "tau_fast_s": self.mechanical[0],
            "tau_slow_mech_s": self.mechanical[1],
            "tau_deterioration_s": self.deterioration,
            "quasi_steady_slip_m_s": self.quasi_steady_slip,
            "ratio": self.ratio,
        }


@_doc
def time_scales(
    current: float = 20.0, deterioration: float = 0.0, params: DriveParams = PAPER
) -> TimeScales:
    """Time constants of the drive at the quasi-steady state for ``current`` [A] and D.

    The mechanical ones are ``−1/λ`` of the eigenvalues of the 2×2 speed block of
    :func:`fdlab.model.jacobian`; the deterioration time scale is ``Dmax/Ḋ`` on the slow
    manifold (how long the present rate would take to use up the whole contact).

    Parameters
    ----------
    current : float
        Motor current [A].
    deterioration : float
        D [–].
    {params}

    Returns
    -------
    TimeScales
    """
    i = check_current("current", current)
    a = float(params.alpha(deterioration))
    w1, w2 = model.steady_state(i, a, params)
    jac = model.jacobian((float(w1), float(w2), float(deterioration)), params)
    lam = np.sort(np.linalg.eigvals(jac[:2, :2]).real)
    taus = tuple(float(-1.0 / x) for x in lam)
    rate = _rate_at(deterioration, i, params)
    slip = float(params.r1 * w1 - params.r2 * w2)
    return TimeScales((taus[0], taus[1]), float(params.d_max / rate), slip)

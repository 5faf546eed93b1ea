"""The drive as a python-control system: operating points, linearization, poles, Bode.

The nonlinear drive (eqs. 4, 5, 14, 15; state form 31–33) is built as a real
:func:`control.nlsys` from :func:`fdlab.model.rhs`, so every python-control tool works on
it:

* :func:`drive_system` — 3 states ``omega_motor, omega_wheel, deterioration`` (ω1 [rad/s],
  ω2 [rad/s], D [–]), input ``current`` (I [A]), outputs ``omega_motor, omega_wheel, v2
  [m/s], slip_speed`` (Δv [m/s]) and ``dbar`` (D̄ [–], eq. 22).
* :func:`mechanical_system` — the 2-state mechanical subsystem (eqs. 4–5) with D frozen
  as the python-control parameter ``deterioration``; same outputs minus ``dbar``.

Operating points along the wear path (I, D̄) are the *quasi-steady* points: D frozen,
ω̇1 = ω̇2 = 0. They are not equilibria of the 3-state model (Ḋ = c·α·Δv*² > 0 there), so
the 3-state linearization is about a moving point; over the mechanical time scale (< 1 s)
that does not matter, and the slow wear mode it contains is the local growth rate of Ḋ.

Sign of the wear mode. On the quasi-steady manifold ``Δv* = Km·I·r1·B2 / (B1·B2 + α·S)``
with ``S = B1·r2² + B2·r1²``, so ``Ḋ* = c·α·Δv*²`` falls with α for ``α > B1·B2/S ≈
0.014 N·s/m``. Wear lowers α (``dα/dD = −m``), so ``∂Ḋ*/∂D > 0``: the wear pole is real
and **positive** (self-accelerating: less α → more slip → more wear) on the whole range
D̄ ∈ [0, 0.99] of the paper's drive, and it grows with the wear (:func:`pole_migration`).

python-control behaviour handled here (control 0.10):

* ``find_operating_point`` returns ``states=None`` *silently* when the root search fails;
  we always pass ``return_result=True`` and raise :class:`OperatingPointError`.
* Its ``*_indices`` arguments are easy to get wrong on the 3-state model (a partial set
  raises, or frees the input and returns the trivial point ``I = 0``), so we solve the
  mechanical subsystem's plain equilibrium, with D as a parameter.
* ``linearize`` uses one-sided differences with one absolute step ``eps`` (default 1e-6)
  for every state. Its O(eps) error corrupts the tiny wear pole; :func:`linearize_at`
  cancels it by Richardson extrapolation of two calls (exact here, see its docstring).

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import control as ct
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import model
from .._docs import linear_doc as _doc
from ..inputs import check_current
from ..model import quasi_steady_wear_rate
from ..params import PAPER, DriveParams, InputError, check_positive

__all__ = [
    "INPUT_NAME",
    "STATE_NAMES",
    "MECH_STATE_NAMES",
    "OUTPUT_NAMES",
    "MECH_OUTPUT_NAMES",
    "OperatingPointError",
    "OperatingPoint",
    "check_dbar",
    "drive_system",
    "mechanical_system",
    "operating_point",
    "linearize_at",
    "jacobian_at",
    "wear_pole_slow_manifold",
    "PoleMigration",
    "pole_migration",
    "dc_gains",
    "steady_state_slopes",
]

Array = NDArray[np.float64]

INPUT_NAME = "current"
STATE_NAMES = model.STATE_NAMES
MECH_STATE_NAMES = STATE_NAMES[:2]
OUTPUT_NAMES = ("omega_motor", "omega_wheel", "v2", "slip_speed", "dbar")
MECH_OUTPUT_NAMES = OUTPUT_NAMES[:4]


class OperatingPointError(RuntimeError):
    """The operating-point search did not converge (python-control would return None)."""


def check_dbar(name: str, value: float, upper: float = 0.999) -> float:
    """Return ``value`` if it is a normalised deterioration in ``[0, upper]``, else raise.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : float
        D̄ [–].
    upper : float
        Largest D̄ allowed [–] (D̄ = 1 is α = 0, where nothing is linearizable).

    Returns
    -------
    float
        ``value``.

    Raises
    ------
    InputError
        Not a finite number in ``[0, upper]``.
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number in [0, {upper}], got {value!r}") from None
    if not (math.isfinite(v) and 0.0 <= v <= upper):
        raise InputError(
            f"{name} must be in [0, {upper}] (D̄ = 1 is total failure, α = 0), got {value!r}"
        )
    return v


def _outputs(x: ArrayLike, p: DriveParams, with_dbar: bool) -> Array:
    x = np.asarray(x, dtype=float)
    w1, w2 = float(x[0]), float(x[1])
    y = [w1, w2, p.r2 * w2, p.r1 * w1 - p.r2 * w2]
    if with_dbar:
        y.append(float(x[2]) / p.d_max)
    return np.array(y)


def _io_system(
    update: Callable[[float, Array, Array, dict], Array],
    p: DriveParams,
    *,
    name: str,
    mechanical: bool,
    params: dict[str, float] | None = None,
) -> ct.NonlinearIOSystem:
    """Wrap an update function in the drive's (or its mechanical subsystem's) signals."""

    def output(_t: float, x: Array, _u: Array, _prm: dict) -> Array:
        return _outputs(x, p, not mechanical)

    return ct.nlsys(
        update,
        output,
        states=list(MECH_STATE_NAMES if mechanical else STATE_NAMES),
        inputs=[INPUT_NAME],
        outputs=list(MECH_OUTPUT_NAMES if mechanical else OUTPUT_NAMES),
        params=params,
        name=name,
    )


@_doc
def drive_system(params: DriveParams = PAPER, *, name: str = "drive") -> ct.NonlinearIOSystem:
    """Build the nonlinear drive (eqs. 31–33) as a :class:`control.NonlinearIOSystem`.

    States ``omega_motor`` [rad/s], ``omega_wheel`` [rad/s], ``deterioration`` [–]; input
    ``current`` [A]; outputs ``omega_motor``, ``omega_wheel`` [rad/s], ``v2`` (= r2·ω2)
    [m/s], ``slip_speed`` (Δv = r1·ω1 − r2·ω2) [m/s], ``dbar`` (D/Dmax) [–]. The update
    function is :func:`fdlab.model.rhs` (α is clipped so that α ≥ 0).

    Parameters
    ----------
    {params name}

    Returns
    -------
    control.NonlinearIOSystem
    """
    p = params

    def update(_t: float, x: Array, u: Array, _prm: dict) -> Array:
        return model.rhs(x, u[0], p)

    return _io_system(update, p, name=name, mechanical=False)


@_doc
def mechanical_system(
    params: DriveParams = PAPER, deterioration: float = 0.0, *, name: str = "drive_mech"
) -> ct.NonlinearIOSystem:
    """Build the 2-state mechanical subsystem (eqs. 4–5) with D frozen as a parameter.

    States ``omega_motor, omega_wheel`` [rad/s]; input ``current`` [A]; outputs
    ``omega_motor, omega_wheel`` [rad/s], ``v2, slip_speed`` [m/s]. The frozen
    deterioration is the python-control parameter ``deterioration`` (default value
    ``deterioration``), so ``params={"deterioration": D}`` in ``find_operating_point``,
    ``linearize`` or ``input_output_response`` moves along the wear path. For frozen D the
    subsystem is linear in (ω1, ω2, I).

    Parameters
    ----------
    {params}
    deterioration : float
        The frozen D [–] (the parameter's default).
    {name}

    Returns
    -------
    control.NonlinearIOSystem
    """
    p = params

    def update(_t: float, x: Array, u: Array, prm: dict) -> Array:
        d = prm.get("deterioration", deterioration)
        return model.rhs((x[0], x[1], d), u[0], p)[:2]

    return _io_system(
        update, p, name=name, mechanical=True, params={"deterioration": float(deterioration)}
    )


@_doc
@dataclass(frozen=True)
class OperatingPoint:
    """A quasi-steady operating point on the wear path (D frozen, ω̇1 = ω̇2 = 0).

    Attributes
    ----------
    {current_short}
    dbar, deterioration, alpha : float
        D̄ [–], D [–] and α(D) [N·s/m].
    omega_motor, omega_wheel : float
        ω1*, ω2* [rad/s].
    v2, slip_speed : float
        r2·ω2* and Δv* [m/s].
    deterioration_rate : float
        Ḋ = c·α·Δv*² at the point [1/s] (eq. 14): the point is not an equilibrium of D.
    residual : float
        max |ω̇| left by the root search [rad/s²].
    nfev : int
        Model evaluations used by ``scipy.optimize.root``.
    """

    current: float
    dbar: float
    deterioration: float
    alpha: float
    omega_motor: float
    omega_wheel: float
    v2: float
    slip_speed: float
    deterioration_rate: float
    residual: float
    nfev: int

    @property
    def states(self) -> Array:
        """``(ω1*, ω2*, D)`` for the 3-state model."""
        return np.array([self.omega_motor, self.omega_wheel, self.deterioration])

    @property
    def mechanical_states(self) -> Array:
        """``(ω1*, ω2*)`` for the mechanical subsystem [rad/s]."""
        return np.array([self.omega_motor, self.omega_wheel])

    def as_dict(self) -> dict[str, float | int]:
        """Return every field, for JSON output."""
        return dict(self.__dict__)


@_doc
def operating_point(
    current: float,
    dbar: float,
    params: DriveParams = PAPER,
    *,
    initial_guess: ArrayLike = (0.0, 0.0),
    tol: float = 1e-9,
) -> OperatingPoint:
    """Quasi-steady point at (I, D̄) found with :func:`control.find_operating_point`.

    Parameters
    ----------
    {current_on dbar_range params}
    initial_guess : (float, float)
        Start of the root search for (ω1, ω2) [rad/s]; the default (rest) works because
        the mechanics are linear for frozen D.
    tol : float
        Accept the root if max |ω̇| ≤ tol·(1 + Km·I/J1) [–, relative].

    Returns
    -------
    OperatingPoint

    Raises
    ------
    ValueError
        Bad current or D̄.
    OperatingPointError
        The root search failed (python-control alone would return ``states=None``).
    """
    i = check_current("current", current)
    db = check_dbar("dbar", dbar)
    p = params
    d = p.deterioration_at(db)
    sys = mechanical_system(p, d)
    op = ct.find_operating_point(
        sys, np.asarray(initial_guess, dtype=float), [i], return_result=True
    )
    res = op.result
    if not res.success or op.states is None:
        raise OperatingPointError(
            f"find_operating_point failed at I = {i} A, D̄ = {db}: {res.message}"
        )
    x = np.asarray(op.states, dtype=float)
    residual = float(np.max(np.abs(model.rhs((x[0], x[1], d), i, p)[:2])))
    if residual > tol * (1.0 + p.Km * i / p.J1):
        raise OperatingPointError(
            f"find_operating_point reported success at I = {i} A, D̄ = {db} but left "
            f"|dω/dt| = {residual:.3g} rad/s²"
        )
    alpha = float(p.alpha(d))
    dv = p.r1 * x[0] - p.r2 * x[1]
    return OperatingPoint(
        current=i,
        dbar=db,
        deterioration=d,
        alpha=alpha,
        omega_motor=float(x[0]),
        omega_wheel=float(x[1]),
        v2=float(p.r2 * x[1]),
        slip_speed=float(dv),
        deterioration_rate=float(p.c * alpha * dv * dv),
        residual=residual,
        nfev=int(getattr(res, "nfev", 0)),
    )


@_doc
def linearize_at(
    current: float,
    dbar: float,
    params: DriveParams = PAPER,
    *,
    mechanical_only: bool = False,
    eps: float = 1e-3,
    richardson: bool = True,
) -> ct.StateSpace:
    """Linearize the drive at the quasi-steady point (I, D̄), via :func:`control.linearize`.

    Parameters
    ----------
    current : float
        Operating current I [A], ≥ 0.
    {dbar_range params}
    mechanical_only : bool
        False (default): the 3-state model (states ``omega_motor, omega_wheel,
        deterioration``; outputs ``omega_motor, omega_wheel, v2, slip_speed, dbar``), with
        the slow, positive wear pole. True: the 2-state mechanical plant with D frozen
        (outputs without ``dbar``) — the plant for a speed loop on the seconds time scale,
        whose DC gains are the slopes of the quasi-steady state with respect to I.
    eps : float
        Absolute finite-difference step passed to ``control.linearize`` [state units].
    richardson : bool
        True (default): combine two ``control.linearize`` calls, ``2·L(eps/2) − L(eps)``.
        python-control differences one-sidedly, with an error ``eps·f''/2`` that is
        exactly linear in eps here (the model is at most quadratic in each state, eqs.
        4, 5, 14 with the linear law 15), so the combination is exact up to rounding. A
        single call gets the wear pole wrong, a small difference of the ``∂Ḋ/∂ω`` entries
        whose one-sided error is ``eps·r2/(2·Δv)`` (``benchmarks/bench_linear.py``).

    Returns
    -------
    control.StateSpace
        Signals named as in the nonlinear system (``copy_names=True``); input
        ``current`` [A]. Deviation variables: δx = x − x*, δu = I − I*. Pick a channel by
        name, e.g. ``linearize_at(20, 0.5, mechanical_only=True)["v2", "current"]``.

    Examples
    --------
    >>> G = linearize_at(20.0, 0.5, mechanical_only=True)
    >>> G.state_labels
    ['omega_motor', 'omega_wheel']
    """
    eps = check_positive("eps", eps)
    op = operating_point(current, dbar, params)
    if mechanical_only:
        sys = mechanical_system(params, op.deterioration)
        x0 = op.mechanical_states
    else:
        sys = drive_system(params)
        x0 = op.states
    lin = ct.linearize(sys, x0, [op.current], eps=eps, copy_names=True)
    if not richardson:
        return lin
    half = ct.linearize(sys, x0, [op.current], eps=eps / 2, copy_names=True)
    # B, C, D: the model is affine in I and the outputs are linear, so any step is exact;
    # a unit step keeps the rounding noise of the difference quotient at ~1e-16.
    unit = ct.linearize(sys, x0, [op.current], eps=1.0)
    return ct.ss(
        2 * half.A - lin.A,
        unit.B,
        unit.C,
        unit.D,
        states=lin.state_labels,
        inputs=lin.input_labels,
        outputs=lin.output_labels,
        name=lin.name,
    )


@_doc
def jacobian_at(current: float, dbar: float, params: DriveParams = PAPER) -> Array:
    """Analytic ``∂f/∂x`` (:func:`fdlab.model.jacobian`), shape (3, 3), at the quasi-steady point.

    Parameters
    ----------
    {current_on dbar_range params}
    """
    return model.jacobian(operating_point(current, dbar, params).states, params)


@_doc
def wear_pole_slow_manifold(
    current: float, dbar: float, params: DriveParams = PAPER, rel_step: float = 1e-4
) -> float:
    """Return the wear pole from the reduced (slow-manifold) model, ``dḊ*/dD`` [1/s].

    Singular perturbation: with the mechanics quasi-steady, ``Ḋ = g(D) = c·α(D)·Δv*(α(D))²``
    and the wear mode of the full linearization equals ``g'(D)`` up to the time-scale
    ratio |λ_wear/λ_mech|. Computed by a central difference in D of the closed form, with a
    step ``rel_step·Dmax`` (g is smooth, so the step is uncritical; one-sided at D = 0).

    Parameters
    ----------
    {current_on dbar_range params}
    rel_step : float
        Difference step as a fraction of Dmax [–].

    Returns
    -------
    float
        ``dḊ*/dD`` [1/s].
    """
    p = params
    d = p.deterioration_at(check_dbar("dbar", dbar))
    h = rel_step * p.d_max
    lo, hi = max(d - h, 0.0), min(d + h, p.d_max)
    g = [float(quasi_steady_wear_rate(current, p.alpha(x), p)) for x in (lo, hi)]
    return (g[1] - g[0]) / (hi - lo)


@_doc
@dataclass(frozen=True)
class PoleMigration:
    """Poles of the 3-state linearization along the wear path at one current.

    Attributes
    ----------
    {current_short}
    dbar, alpha : ndarray, shape (n,)
        D̄ [–] and α [N·s/m] of each point.
    mechanical : ndarray, shape (n, 2)
        The two mechanical poles (fast: roller, slow: wheel) [1/s], real and negative.
    wear : ndarray, shape (n,)
        The wear pole [1/s], real and positive.
    """

    current: float
    dbar: Array
    alpha: Array
    mechanical: Array
    wear: Array

    @property
    def time_constants(self) -> Array:
        """``1/|λ|`` for (fast mechanical, slow mechanical, wear) [s], shape (n, 3)."""
        lam = np.column_stack([self.mechanical, self.wear])
        return 1.0 / np.abs(lam)

    @property
    def wear_doubling_time_h(self) -> Array:
        """``ln 2 / λ_wear`` [h]: how fast a small D perturbation doubles."""
        return math.log(2.0) / self.wear / 3600.0


def _split_poles(poles: Array) -> tuple[Array, float]:
    poles = np.asarray(poles)
    if np.max(np.abs(poles.imag)) > 1e-9 * np.max(np.abs(poles)):
        raise InputError(f"expected real poles, got {poles}")
    re = np.sort(poles.real)
    # wear pole: smallest in magnitude (|λ_wear| ≪ |λ_mech|)
    k = int(np.argmin(np.abs(re)))
    return np.delete(re, k), float(re[k])


@_doc
def pole_migration(current: float, dbars: ArrayLike, params: DriveParams = PAPER) -> PoleMigration:
    """Poles of :func:`linearize_at` (3-state) for each D̄ in ``dbars``.

    Parameters
    ----------
    {current}
    dbars : array_like
        D̄ of each point [–], in [0, 0.999].
    {params}

    Returns
    -------
    PoleMigration

    Examples
    --------
    >>> pm = pole_migration(20.0, [0.0, 0.9])
    >>> bool(pm.wear[1] > pm.wear[0] > 0)  # positive, and faster as the contact wears
    True
    """
    db = np.asarray(dbars, dtype=float)
    mech = np.empty((db.size, 2))
    wear = np.empty(db.size)
    for k, x in enumerate(db):
        mech[k], wear[k] = _split_poles(linearize_at(current, float(x), params).poles())
    return PoleMigration(
        current=float(current),
        dbar=db,
        alpha=np.asarray(params.alpha(db * params.d_max), dtype=float),
        mechanical=mech,
        wear=wear,
    )


@_doc
def dc_gains(current: float, dbar: float, params: DriveParams = PAPER) -> dict[str, float]:
    """DC gains of the mechanical linearization I → (ω1, ω2, v2, Δv) [unit/A].

    The 3-state model has no DC gain with a physical meaning: its wear pole is in the
    right half-plane (D never settles), so only the mechanical plant is used here.

    Parameters
    ----------
    {current_on dbar_range params}

    Returns
    -------
    dict
        Output name: DC gain ([rad/s per A] for the speeds, [m/s per A] for v2 and Δv).
    """
    g = np.asarray(
        linearize_at(current, dbar, params, mechanical_only=True).dcgain(), dtype=float
    ).reshape(-1)
    return dict(zip(MECH_OUTPUT_NAMES, (float(v) for v in g), strict=True))


@_doc
def steady_state_slopes(
    current: float, dbar: float, params: DriveParams = PAPER, step: float = 1e-3
) -> dict[str, float]:
    """Slopes d(ω1*, ω2*, v2*, Δv*)/dI of the closed-form steady state [unit/A].

    Central difference of :func:`fdlab.model.steady_state` (independent of python-control).

    Parameters
    ----------
    {current_on dbar_range params}
    step : float
        Difference step in I [A].

    Returns
    -------
    dict
        Output name: slope ([rad/s per A] or [m/s per A]).
    """
    p = params
    alpha = float(p.alpha(p.deterioration_at(check_dbar("dbar", dbar))))
    i_lo, i_hi = max(current - step, 0.0), current + step

    def ys(i: float) -> Array:
        w1, w2 = model.steady_state(i, alpha, p)
        return np.array([w1, w2, p.r2 * w2, p.r1 * w1 - p.r2 * w2], dtype=float)

    slope = (ys(i_hi) - ys(i_lo)) / (i_hi - i_lo)
    return dict(zip(MECH_OUTPUT_NAMES, (float(v) for v in slope), strict=True))

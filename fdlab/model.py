"""The roller-on-tire drive: right-hand side, Jacobian and every derived signal of the paper.

State ``x = (omega_motor, omega_wheel, deterioration)`` = (ω1 [rad/s], ω2 [rad/s], D [–]),
input ``u = I`` [A] (eqs. 31–33). All functions are vectorised: pass floats or arrays
of equal shape (e.g. the columns of a simulation result). Each force, torque, power and
ratio function returns an ndarray of that shape, in the unit its first line gives.

The deterioration is clipped to ``[0, Dmax]`` before α is evaluated, so ``α ≥ 0`` and
``Ḋ = c·α·Δv² ≥ 0`` hold by construction, whatever state a solver hands in.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._docs import ENTRIES, PARAMETERS, fill_doc
from .params import DriveParams, LinearWear

__all__ = [
    "STATE_NAMES",
    "slip_speed",
    "contact_alpha",
    "contact_force",
    "torque_load",
    "torque_load_wheel",
    "power_motor",
    "power_load",
    "power_load_wheel",
    "power_damping_motor",
    "power_damping_wheel",
    "power_contact",
    "efficiency",
    "kinetic_energy",
    "rhs_at_alpha",
    "jacobian_at_alpha",
    "rhs",
    "jacobian",
    "steady_state",
    "quasi_steady_wear_rate",
    "signals",
    "make_rhs",
]

STATE_NAMES = ("omega_motor", "omega_wheel", "deterioration")

Array = NDArray[np.float64]

_SPEEDS = """
omega_motor, omega_wheel : array_like
    Roller (motor) speed ω1 and wheel speed ω2 [rad/s].
"""
_STATE = """
omega_motor, omega_wheel, deterioration : array_like
    Roller (motor) speed ω1 [rad/s], wheel speed ω2 [rad/s] and deterioration D [–]
    (clipped to ``[0, Dmax]`` for α).
"""
_ALPHA = """
alpha : array_like
    Contact coefficient α [N·s/m].
"""
# the drive's arguments, described once: ``{params}``, ``{speeds}`` (with params), ``{contact}``
_doc = fill_doc(
    params=ENTRIES["params"],
    speeds=(PARAMETERS, _SPEEDS, ENTRIES["params"]),
    speeds_alpha=(PARAMETERS, _SPEEDS, _ALPHA),
    current_alpha=(PARAMETERS, "current : array_like\n    Motor current I [A].", _ALPHA),
    contact=(PARAMETERS, _STATE, ENTRIES["params"]),
)


@_doc
def slip_speed(omega_motor: ArrayLike, omega_wheel: ArrayLike, params: DriveParams) -> Array:
    """Slip speed ``Δv = v1 − v2 = r1·ω1 − r2·ω2`` [m/s] (eq. 1).

    {speeds}
    """
    return params.r1 * np.asarray(omega_motor) - params.r2 * np.asarray(omega_wheel)


@_doc
def contact_alpha(deterioration: ArrayLike, params: DriveParams) -> Array:
    """Contact coefficient ``α(D)`` [N·s/m] (eq. 15), D clipped to ``[0, Dmax]``.

    Parameters
    ----------
    deterioration : array_like
        Deterioration D [–] (clipped to ``[0, Dmax]`` for α).
    {params}
    """
    return np.asarray(params.alpha(deterioration), dtype=float)


@_doc
def contact_force(
    omega_motor: ArrayLike, omega_wheel: ArrayLike, deterioration: ArrayLike, params: DriveParams
) -> Array:
    """Contact force ``Fc = α·Δv`` [N] (eq. 1).

    {contact}
    """
    return contact_alpha(deterioration, params) * slip_speed(omega_motor, omega_wheel, params)


@_doc
def torque_load(
    omega_motor: ArrayLike, omega_wheel: ArrayLike, deterioration: ArrayLike, params: DriveParams
) -> Array:
    """Load torque seen by the motor ``TL = Fc·r1`` [N·m] (eq. 2).

    It brakes the roller: ``J1·ω̇1 = Km·I − TL − B1·ω1`` (eq. 4).

    {contact}
    """
    return contact_force(omega_motor, omega_wheel, deterioration, params) * params.r1


@_doc
def torque_load_wheel(
    omega_motor: ArrayLike, omega_wheel: ArrayLike, deterioration: ArrayLike, params: DriveParams
) -> Array:
    """Source torque seen by the wheel ``TL* = Fc·r2`` [N·m] (eq. 3).

    It drives the wheel: ``J2·ω̇2 = TL* − B2·ω2`` (eq. 5).

    {contact}
    """
    return contact_force(omega_motor, omega_wheel, deterioration, params) * params.r2


@_doc
def power_motor(current: ArrayLike, omega_motor: ArrayLike, params: DriveParams) -> Array:
    """Electric power converted by the motor ``Pmotor = Km·I·ω1`` [W] (Table 2).

    Parameters
    ----------
    current : array_like
        Motor current I [A].
    omega_motor : array_like
        Roller (motor) speed ω1 [rad/s].
    {params}
    """
    return params.Km * np.asarray(current) * np.asarray(omega_motor)


@_doc
def power_load(
    omega_motor: ArrayLike, omega_wheel: ArrayLike, deterioration: ArrayLike, params: DriveParams
) -> Array:
    """Power transferred to the load ``PL = TL·ω1`` [W] (Table 2, eq. 6).

    {contact}
    """
    return torque_load(omega_motor, omega_wheel, deterioration, params) * np.asarray(omega_motor)


@_doc
def power_load_wheel(
    omega_motor: ArrayLike, omega_wheel: ArrayLike, deterioration: ArrayLike, params: DriveParams
) -> Array:
    """Power received by the wheel through the contact ``PL* = TL*·ω2`` [W] (Table 2, eq. 7).

    {contact}
    """
    return torque_load_wheel(omega_motor, omega_wheel, deterioration, params) * np.asarray(
        omega_wheel
    )


@_doc
def power_damping_motor(omega_motor: ArrayLike, params: DriveParams) -> Array:
    """Motor viscous loss ``PB1 = B1·ω1²`` [W] (Table 2).

    Parameters
    ----------
    omega_motor : array_like
        Roller (motor) speed ω1 [rad/s].
    {params}
    """
    return params.B1 * np.asarray(omega_motor) ** 2


@_doc
def power_damping_wheel(omega_wheel: ArrayLike, params: DriveParams) -> Array:
    """Wheel viscous loss ``PB2 = B2·ω2²`` [W] (Table 2).

    Parameters
    ----------
    omega_wheel : array_like
        Wheel speed ω2 [rad/s].
    {params}
    """
    return params.B2 * np.asarray(omega_wheel) ** 2


@_doc
def power_contact(
    omega_motor: ArrayLike, omega_wheel: ArrayLike, deterioration: ArrayLike, params: DriveParams
) -> Array:
    """Power dissipated in the contact ``Pc = PL − PL* = α·Δv²`` [W] (eqs. 8–9).

    {contact}
    """
    dv = slip_speed(omega_motor, omega_wheel, params)
    return contact_alpha(deterioration, params) * dv * dv


@_doc
def efficiency(omega_motor: ArrayLike, omega_wheel: ArrayLike, params: DriveParams) -> Array:
    """Transmission efficiency ``η = PL*/PL = v2/v1`` [–] (eqs. 10–11); NaN where v1 = 0.

    {speeds}
    """
    v1 = params.r1 * np.asarray(omega_motor, dtype=float)
    v2 = params.r2 * np.asarray(omega_wheel, dtype=float)
    out = np.full(np.broadcast(v1, v2).shape, np.nan)
    np.divide(v2, v1, out=out, where=v1 != 0.0)
    return out


@_doc
def kinetic_energy(omega_motor: ArrayLike, omega_wheel: ArrayLike, params: DriveParams) -> Array:
    """Kinetic energy of roller and wheel ``½J1ω1² + ½J2ω2²`` [J].

    {speeds}
    """
    w1 = np.asarray(omega_motor)
    w2 = np.asarray(omega_wheel)
    return 0.5 * params.J1 * w1 * w1 + 0.5 * params.J2 * w2 * w2


def _operands(
    omega_motor: ArrayLike,
    omega_wheel: ArrayLike,
    alpha: ArrayLike,
    extra: ArrayLike,
    p: DriveParams,
) -> tuple[tuple[Array, Array, Array, Array, Array], tuple[int, ...]]:
    """``((ω1, ω2, α, extra, Δv), broadcast shape)`` as float arrays, for the ``*_at_alpha``."""
    w1, w2, a, x = (np.asarray(v, dtype=float) for v in (omega_motor, omega_wheel, alpha, extra))
    return (w1, w2, a, x, p.r1 * w1 - p.r2 * w2), np.broadcast_shapes(
        w1.shape, w2.shape, a.shape, x.shape
    )


@_doc
def rhs_at_alpha(
    omega_motor: ArrayLike,
    omega_wheel: ArrayLike,
    alpha: ArrayLike,
    current: ArrayLike,
    params: DriveParams,
) -> Array:
    """Eqs. 4, 5 and 14 for a given contact coefficient α, stacked on the last axis.

    The one place the drive's equations are written (vectorised): :func:`rhs` supplies
    α = α(D) clipped to the physical range, the filters (:mod:`fdlab.estimation.process`)
    supply the unclipped law or α as a state.

    {speeds_alpha}
    current : array_like
        Motor current I [A].
    params : DriveParams
        Table 3 (the wear law is not used: α is given).

    Returns
    -------
    ndarray, shape ``broadcast(...) + (3,)``
        ``(ω̇1 [rad/s²], ω̇2 [rad/s²], Ḋ [1/s])``.
    """
    p = params
    (w1, w2, a, i, dv), shape = _operands(omega_motor, omega_wheel, alpha, current, p)
    out = np.empty(shape + (3,))
    out[..., 0] = (p.Km * i - p.r1 * a * dv - p.B1 * w1) / p.J1
    out[..., 1] = (p.r2 * a * dv - p.B2 * w2) / p.J2
    out[..., 2] = p.c * a * dv * dv
    return out


@_doc
def jacobian_at_alpha(
    omega_motor: ArrayLike,
    omega_wheel: ArrayLike,
    alpha: ArrayLike,
    dalpha: ArrayLike,
    params: DriveParams,
) -> Array:
    """``∂f/∂x`` of :func:`rhs_at_alpha` given α and ``dalpha = ∂α/∂x3``, shape ``(..., 3, 3)``.

    ``x3`` is the third state: D with ``dalpha = dα/dD``, or α itself with ``dalpha = 1``.
    The current enters linearly (``∂f/∂I = (Km/J1, 0, 0)``, the B of eq. 32).

    {speeds_alpha}
    dalpha : array_like
        ``∂α/∂x3`` [N·s/m per unit of x3].
    params : DriveParams
        Table 3 (the wear law is not used: α and its slope are given).

    Returns
    -------
    ndarray, shape ``broadcast(...) + (3, 3)``
        Row i, column j: ``∂ẋ_i/∂x_j`` in the units of the states and of time [s].
    """
    p = params
    (w1, w2, a, da, dv), shape = _operands(omega_motor, omega_wheel, alpha, dalpha, p)
    jac = np.empty(shape + (3, 3))
    jac[..., 0, 0] = -(p.B1 + a * p.r1**2) / p.J1
    jac[..., 0, 1] = a * p.r1 * p.r2 / p.J1
    jac[..., 0, 2] = -p.r1 * da * dv / p.J1
    jac[..., 1, 0] = a * p.r1 * p.r2 / p.J2
    jac[..., 1, 1] = -(p.B2 + a * p.r2**2) / p.J2
    jac[..., 1, 2] = p.r2 * da * dv / p.J2
    jac[..., 2, 0] = 2 * p.c * a * dv * p.r1
    jac[..., 2, 1] = -2 * p.c * a * dv * p.r2
    jac[..., 2, 2] = p.c * da * dv * dv
    return jac


@_doc
def rhs(state: ArrayLike, current: ArrayLike, params: DriveParams) -> Array:
    """Time derivative of ``(ω1, ω2, D)`` (eqs. 4, 5, 14; the state form 32–33).

    Parameters
    ----------
    state : array_like, shape (3,) or (3, n)
        ω1 [rad/s], ω2 [rad/s], D [–].
    current : array_like
        Motor current I [A], scalar or shape (n,).
    {params}

    Returns
    -------
    ndarray, shape like ``state``
        ``(ω̇1 [rad/s²], ω̇2 [rad/s²], Ḋ [1/s])``.

    Examples
    --------
    >>> from fdlab.params import PAPER
    >>> rhs((0.0, 0.0, 0.0), 20.0, PAPER).round(1).tolist()  # at rest: only Km·I/J1
    [2752.0, 0.0, 0.0]
    """
    w1, w2, d = np.asarray(state, dtype=float)
    out = rhs_at_alpha(w1, w2, contact_alpha(d, params), current, params)
    return np.moveaxis(out, -1, 0)


@_doc
def jacobian(state: ArrayLike, params: DriveParams) -> Array:
    """Analytic Jacobian ``∂f/∂x`` of :func:`rhs` at one state, shape (3, 3).

    The current enters linearly (``∂f/∂I = (Km/J1, 0, 0)``, the B of eq. 32), so it does
    not appear. At ``D`` outside ``[0, Dmax]`` α is clipped and ``∂α/∂D`` is taken as 0.

    Parameters
    ----------
    state : array_like, shape (3,)
        ω1 [rad/s], ω2 [rad/s], D [–].
    {params}

    Returns
    -------
    ndarray, shape (3, 3)
        ``∂ẋ_i/∂x_j``.
    """
    w1, w2, d = (float(v) for v in np.asarray(state, dtype=float))
    p = params
    inside = 0.0 <= d <= p.d_max
    dalpha = float(p.wear.dalpha_dD(d)) if inside else 0.0
    return jacobian_at_alpha(w1, w2, float(p.alpha(d)), dalpha, p)


@_doc
def steady_state(current: ArrayLike, alpha: ArrayLike, params: DriveParams) -> tuple[Array, Array]:
    """Quasi-steady speeds ``(ω1*, ω2*)`` [rad/s] at frozen α (ω̇1 = ω̇2 = 0 in eqs. 4–5).

    Closed form of the 2×2 linear system; vectorised over ``current`` and ``alpha``.

    {current_alpha}
    params : DriveParams
        Table 3 (the wear law is not used: α is given).

    Returns
    -------
    omega_motor, omega_wheel : ndarray
        ω1*, ω2* [rad/s].

    Examples
    --------
    >>> from fdlab.params import PAPER
    >>> w1, w2 = steady_state(20.0, 10.0, PAPER)
    >>> round(float(w1), 3), round(float(w2), 3)
    (149.811, 13.464)
    """
    p = params
    i = np.asarray(current, dtype=float)
    a = np.asarray(alpha, dtype=float)
    # [[B1 + a r1², -a r1 r2], [-a r1 r2, B2 + a r2²]] @ [w1, w2] = [Km I, 0]
    det = (p.B1 + a * p.r1**2) * (p.B2 + a * p.r2**2) - (a * p.r1 * p.r2) ** 2
    w1 = (p.B2 + a * p.r2**2) * p.Km * i / det
    w2 = a * p.r1 * p.r2 * p.Km * i / det
    return w1, w2


@_doc
def quasi_steady_wear_rate(current: ArrayLike, alpha: ArrayLike, params: DriveParams) -> Array:
    """Wear rate on the slow manifold ``Ḋ* = c·α·Δv*(α)²`` [1/s] (eq. 14 at :func:`steady_state`).

    In the smooth stage the mechanics settle in < 1 s while α changes over hours, so Ḋ
    depends on I and α alone; this is the rate that the reduced model integrates.

    {current_alpha}
    params : DriveParams
        Table 3 and c (the wear law is not used: α is given).

    Returns
    -------
    ndarray
        Ḋ* [1/s].
    """
    a = np.asarray(alpha, dtype=float)
    w1, w2 = steady_state(current, a, params)
    dv = slip_speed(w1, w2, params)
    return params.c * a * dv * dv


@_doc
def signals(
    t: ArrayLike, states: ArrayLike, current: ArrayLike, params: DriveParams
) -> dict[str, Array]:
    """Every derived signal of the paper along a trajectory.

    Parameters
    ----------
    t : array_like, shape (n,)
        Time [s].
    states : array_like, shape (n, 3)
        Columns ω1 [rad/s], ω2 [rad/s], D [–].
    current : array_like, shape (n,)
        I [A].
    {params}

    Returns
    -------
    dict
        ``v1, v2, slip_speed`` [m/s]; ``alpha`` [N·s/m]; ``contact_force`` [N];
        ``torque_load, torque_load_wheel`` [N·m]; ``power_motor, power_load,
        power_load_wheel, power_damping_motor, power_damping_wheel, power_contact`` [W];
        ``efficiency`` [–]; ``contact_energy`` [J] (eq. 12, ``(D − D(0))/c``, eq. 13);
        ``dbar`` [–] (eq. 22); ``kinetic_energy`` [J].
    """
    x = np.asarray(states, dtype=float)
    w1, w2, d = x[:, 0], x[:, 1], x[:, 2]
    p = params
    return {
        "t": np.asarray(t, dtype=float),
        "current": np.asarray(current, dtype=float),
        "v1": p.r1 * w1,
        "v2": p.r2 * w2,
        "slip_speed": slip_speed(w1, w2, p),
        "alpha": contact_alpha(d, p),
        "contact_force": contact_force(w1, w2, d, p),
        "torque_load": torque_load(w1, w2, d, p),
        "torque_load_wheel": torque_load_wheel(w1, w2, d, p),
        "power_motor": power_motor(current, w1, p),
        "power_load": power_load(w1, w2, d, p),
        "power_load_wheel": power_load_wheel(w1, w2, d, p),
        "power_damping_motor": power_damping_motor(w1, p),
        "power_damping_wheel": power_damping_wheel(w2, p),
        "power_contact": power_contact(w1, w2, d, p),
        "efficiency": efficiency(w1, w2, p),
        "contact_energy": (d - d[0]) / p.c if d.size else d,
        "dbar": np.asarray(p.dbar(d)),
        "kinetic_energy": kinetic_energy(w1, w2, p),
    }


@_doc
def make_rhs(
    params: DriveParams, i_start: float, slope: float, t_start: float
) -> tuple[Callable[[float, Array], list[float]], Callable[[float, Array], Array]]:
    """Fast scalar ``(f(t, x), J(t, x))`` for one affine current piece (used by the simulator).

    The current on the piece is ``I(t) = i_start + slope·(t − t_start)``. Plain float
    arithmetic: solve_ivp calls these thousands of times per life.

    Parameters
    ----------
    {params}
    i_start : float
        Current at the start of the piece [A].
    slope : float
        dI/dt on the piece [A/s].
    t_start : float
        Start of the piece [s].

    Returns
    -------
    f : callable
        ``f(t, x) -> [ω̇1, ω̇2, Ḋ]`` (eqs. 4, 5, 14).
    jac : callable
        ``jac(t, x) -> ndarray (3, 3)``, the analytic Jacobian.
    """
    p = params
    r1, r2, J1, J2, B1, B2, Km, c = p.r1, p.r2, p.J1, p.J2, p.B1, p.B2, p.Km, p.c
    dmax = p.d_max
    wear = p.wear
    linear = isinstance(wear, LinearWear)
    b, m = (wear.b, wear.m) if isinstance(wear, LinearWear) else (0.0, 0.0)

    def alpha_and_slope(d: float) -> tuple[float, float]:
        if d <= 0.0:
            d_c, inside = 0.0, d == 0.0
        elif d >= dmax:
            d_c, inside = dmax, False
        else:
            d_c, inside = d, True
        if linear:
            return max(b - m * d_c, 0.0), (-m if inside else 0.0)
        return max(float(wear.alpha(d_c)), 0.0), (float(wear.dalpha_dD(d_c)) if inside else 0.0)

    def f(t: float, x: Array) -> list[float]:
        w1, w2, d = x
        alpha = alpha_and_slope(d)[0]
        dv = r1 * w1 - r2 * w2
        fc = alpha * dv
        current = i_start + slope * (t - t_start)
        return [(Km * current - r1 * fc - B1 * w1) / J1, (r2 * fc - B2 * w2) / J2, c * fc * dv]

    def jac(_t: float, x: Array) -> Array:
        w1, w2, d = x
        alpha, da = alpha_and_slope(d)
        dv = r1 * w1 - r2 * w2
        return np.array(
            [
                [-(B1 + alpha * r1 * r1) / J1, alpha * r1 * r2 / J1, -r1 * da * dv / J1],
                [alpha * r1 * r2 / J2, -(B2 + alpha * r2 * r2) / J2, r2 * da * dv / J2],
                [2 * c * alpha * dv * r1, -2 * c * alpha * dv * r2, c * da * dv * dv],
            ]
        )

    return f, jac

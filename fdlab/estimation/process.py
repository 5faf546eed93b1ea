"""The filters' process model: the drive over one sample interval, with its exact Jacobian.

Two state formulations (:data:`FORMULATIONS`):

``"known"``
    ``x = (ω1, ω2, D)``: the wear law is known, so α = α(D) (eq. 15) and D obeys eq. 14.
``"unknown"``
    ``x = (ω1, ω2, α)``: the wear law is unknown; α is a random walk (``α̇ = 0`` in the
    mean) and D̂, D̄̂ follow from eqs. 25–26.

The continuous right-hand sides are eqs. 4, 5 and 14 of :mod:`fdlab.model`. For the
filters the wear law is *not* clipped to ``[0, Dmax]`` (``params.wear.alpha`` is used
directly, its analytic continuation): sigma points and linearisation points a little
outside the physical range must keep a gradient, otherwise a filter that believes the
drive is new (D̂ = 0) sees a flat α(D) on one side. Inside ``[0, Dmax]`` the functions are
identical to :func:`fdlab.model.rhs` and :func:`fdlab.model.jacobian` (tested).

The transition over a sample interval ``dt`` holds the current constant (zero-order hold)
and integrates with classical RK4 in ``substeps`` steps; its Jacobian ``∂x_{k+1}/∂x_k`` is
the exact derivative of that RK4 map (chain rule through the four stages), so it matches
finite differences to round-off. For long prediction intervals (the smooth stage, where a
1 ms explicit step would need millions of steps) :func:`propagate` integrates the stiff ODE
with scipy's implicit LSODA and, for the EKF, the variational equation ``Φ̇ = J(x)·Φ``; its
right-hand side and Newton matrix are evaluated on Python floats with the operations of
:func:`rhs` and :func:`jacobian` in their order, so LSODA sees the numpy functions' values
to the last bit (tested) at a fraction of the cost.

:func:`rhs`, :func:`jacobian`, :func:`transition` and :func:`transition_jacobian` are
vectorised numpy functions over a leading axis (``states`` of shape ``(3,)`` or
``(n, 3)``). :class:`SampleStep` is the same RK4 map for the filters' hot loop: the
drive's constants folded once and the arithmetic on Python floats, which for one state
(the EKF) or seven sigma points (the UKF) is several times faster than numpy's per-call
overhead; it agrees with :func:`transition` to round-off (tested).

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp
from scipy.linalg import block_diag

from .. import model
from .._choices import FORMULATIONS, Formulation
from ..params import PAPER, DriveParams, LinearWear
from . import _kernels
from ._docs import shared_parameters

__all__ = [
    "FORMULATIONS",
    "STATE_NAMES",
    "check_formulation",
    "rhs",
    "jacobian",
    "transition",
    "transition_jacobian",
    "propagate",
    "RK4_MAX_STEP",
    "SampleStep",
]

Array = NDArray[np.float64]

STATE_NAMES: dict[Formulation, tuple[str, str, str]] = {
    "known": ("omega_motor", "omega_wheel", "deterioration"),
    "unknown": ("omega_motor", "omega_wheel", "alpha"),
}
"""Names of the three state entries of each formulation."""

RK4_MAX_STEP = 2e-3
"""Largest RK4 sub-step [s]: the motor mode is ≈ −310 1/s at α = 10, so h·λ ≤ 0.6."""

LONG_STEP = 10 * RK4_MAX_STEP
"""Prediction intervals longer than this [s] are integrated by LSODA (:func:`propagate`)."""


def check_formulation(formulation: str) -> Formulation:
    """Return ``formulation`` if it is one of :data:`FORMULATIONS`, else raise ValueError.

    Parameters
    ----------
    formulation : str
        ``"known"`` or ``"unknown"``.

    Returns
    -------
    str
        The same value.
    """
    if formulation not in FORMULATIONS:
        raise ValueError(f"formulation must be one of {FORMULATIONS}, got {formulation!r}")
    return formulation


def _alpha_and_slope(third: Array, params: DriveParams, formulation: str) -> tuple[Array, Array]:
    """α and ∂α/∂(third state) for either formulation (wear law unclipped)."""
    if formulation == "unknown":
        return third, np.ones(np.shape(third))
    wear = params.wear
    if isinstance(wear, LinearWear):  # fast path (eq. 15)
        return wear.b - wear.m * third, np.full(np.shape(third), -wear.m)
    return (
        np.asarray(wear.alpha(third), dtype=float),
        np.asarray(wear.dalpha_dD(third), dtype=float) * np.ones_like(third),
    )


def rhs(
    states: ArrayLike,
    current: ArrayLike,
    formulation: Formulation = "known",
    *,
    params: DriveParams = PAPER,
) -> Array:
    """Continuous right-hand side, eqs. 4, 5 and 14 (``α̇ = 0`` for ``"unknown"``).

    Parameters
    ----------
    states : array_like, shape (3,) or (n, 3)
        ``(ω1 [rad/s], ω2 [rad/s], D [–])`` or ``(ω1, ω2, α [N·s/m])``.
    current : array_like
        Motor current I [A], scalar or shape (n,).
    formulation : {"known", "unknown"}
        Meaning of the third state (D or α).
    params : DriveParams
        Drive and wear law.

    Returns
    -------
    ndarray, same shape as ``states``
        ``(ω̇1 [rad/s²], ω̇2 [rad/s²], Ḋ [1/s] or α̇ = 0)``.
    """
    x = np.asarray(states, dtype=float)
    alpha, _ = _alpha_and_slope(x[..., 2], params, formulation)
    out = model.rhs_at_alpha(x[..., 0], x[..., 1], alpha, current, params)
    if formulation != "known":
        out[..., 2] = 0.0
    return out


def jacobian(
    states: ArrayLike, formulation: Formulation = "known", *, params: DriveParams = PAPER
) -> Array:
    """Analytic ``∂f/∂x`` of :func:`rhs`, shape (3, 3) or (n, 3, 3).

    The current enters linearly (``∂f/∂I = (Km/J1, 0, 0)``) and does not appear.

    Parameters
    ----------
    states : array_like, shape (3,) or (n, 3)
        State(s): ``(ω1, ω2, D)`` [rad/s, rad/s, –] or ``(ω1, ω2, α)`` [rad/s, rad/s,
        N·s/m] (see :func:`rhs`).
    formulation : {"known", "unknown"}
        Meaning of the third state.
    params : DriveParams
        Drive and wear law.

    Returns
    -------
    ndarray, shape (3, 3) or (n, 3, 3)
        The Jacobian of eqs. 4, 5, 14 [1/s and mixed units].
    """
    x = np.asarray(states, dtype=float)
    alpha, da = _alpha_and_slope(x[..., 2], params, formulation)
    jac = model.jacobian_at_alpha(x[..., 0], x[..., 1], alpha, da, params)
    if formulation != "known":
        jac[..., 2, :] = 0.0
    return jac


def _check_dt(dt: float) -> float:
    try:
        v = float(dt)
    except (TypeError, ValueError):
        raise ValueError(f"dt must be a number in (0, inf) s, got {dt!r}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"dt must be finite and in (0, inf) s, got {dt!r}")
    return v


def _substeps(dt: float, substeps: int | None) -> int:
    if substeps is None:
        return max(1, math.ceil(dt / RK4_MAX_STEP - 1e-9))
    if int(substeps) < 1:
        raise ValueError(f"substeps must be an integer >= 1, got {substeps!r}")
    return int(substeps)


def _rk4(
    x: Array,
    current: float,
    h: float,
    n: int,
    params: DriveParams,
    formulation: Formulation,
    with_jac: bool,
) -> tuple[Array, Array | None]:
    eye = np.broadcast_to(np.eye(3), x.shape[:-1] + (3, 3))
    phi = eye.copy() if with_jac else None
    p = params
    for _ in range(n):
        k1 = rhs(x, current, formulation, params=p)
        x2 = x + 0.5 * h * k1
        k2 = rhs(x2, current, formulation, params=p)
        x3 = x + 0.5 * h * k2
        k3 = rhs(x3, current, formulation, params=p)
        x4 = x + h * k3
        k4 = rhs(x4, current, formulation, params=p)
        if phi is not None:
            a1 = jacobian(x, formulation, params=p)
            a2 = jacobian(x2, formulation, params=p) @ (eye + 0.5 * h * a1)
            a3 = jacobian(x3, formulation, params=p) @ (eye + 0.5 * h * a2)
            a4 = jacobian(x4, formulation, params=p) @ (eye + h * a3)
            step_jac = eye + h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4)
            phi = step_jac @ phi
        x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x, phi


def _sample(
    states: ArrayLike,
    current: float,
    dt: float,
    formulation: Formulation,
    params: DriveParams,
    substeps: int | None,
    with_jac: bool,
) -> tuple[Array, Array | None]:
    dt = _check_dt(dt)
    n = _substeps(dt, substeps)
    check_formulation(formulation)
    x = np.asarray(states, dtype=float)
    return _rk4(x, float(current), dt / n, n, params, formulation, with_jac)


@shared_parameters
def transition(
    states: ArrayLike,
    current: float,
    dt: float,
    formulation: Formulation = "known",
    *,
    params: DriveParams = PAPER,
    substeps: int | None = None,
) -> Array:
    """One sample interval of the drive with the current held: ``x_{k+1} = F(x_k, I_k)``.

    Parameters
    ----------
    {sample_parameters}

    Returns
    -------
    ndarray, same shape as ``states``
        The state(s) at ``t_k + dt``.
    """
    return _sample(states, current, dt, formulation, params, substeps, False)[0]


@shared_parameters
def transition_jacobian(
    states: ArrayLike,
    current: float,
    dt: float,
    formulation: Formulation = "known",
    *,
    params: DriveParams = PAPER,
    substeps: int | None = None,
) -> tuple[Array, Array]:
    """:func:`transition` and its exact Jacobian ``∂x_{k+1}/∂x_k`` (for the EKF).

    Parameters
    ----------
    {sample_parameters}

    Returns
    -------
    x_next : ndarray, shape like ``states``
        The state(s) at ``t_k + dt``.
    F : ndarray, shape (3, 3) or (n, 3, 3)
        ``∂x_{k+1}/∂x_k``.
    """
    x, phi = _sample(states, current, dt, formulation, params, substeps, True)
    assert phi is not None
    return x, phi


def _numpy_system(
    formulation: Formulation, p: DriveParams, cur: float, n: int, with_jacobian: bool
) -> tuple[Callable[[float, Array], Array], Callable[[float, Array], Array]]:
    """:func:`propagate`'s LSODA system with the numpy :func:`rhs` and :func:`jacobian`."""
    m = 12 if with_jacobian else 3

    def f(_t: float, y: Array) -> Array:
        y = y.reshape(n, m)
        x = y[:, :3]
        out = np.empty_like(y)
        out[:, :3] = rhs(x, cur, formulation, params=p)
        if with_jacobian:
            jx = jacobian(x, formulation, params=p)
            out[:, 3:] = (jx @ y[:, 3:].reshape(n, 3, 3)).reshape(n, 9)
        return out.ravel()

    def jac(_t: float, y: Array) -> Array:
        # block-diagonal Newton matrix: J for x and kron(J, I3) for the row-major Φ; the
        # Hessian coupling ∂(JΦ)/∂x is left out (it only slows Newton, not the accuracy)
        y = y.reshape(n, m)
        j = jacobian(y[:, :3], formulation, params=p)
        blocks = list(j)
        if with_jacobian:
            blocks = [block_diag(ji, np.kron(ji, np.eye(3))) for ji in j]
        return np.asarray(block_diag(*blocks), dtype=float)

    return f, jac


def propagate(
    states: ArrayLike,
    current: float,
    dt: float,
    formulation: Formulation = "known",
    *,
    params: DriveParams = PAPER,
    with_jacobian: bool = False,
    rtol: float = 1e-6,
) -> tuple[Array, Array | None]:
    """Long prediction (smooth stage): integrate the stiff ODE over ``dt`` with LSODA.

    Used where :func:`transition` would need too many RK4 steps (``dt >`` :data:`LONG_STEP`;
    shorter intervals are passed to :func:`transition`). All rows of ``states`` (e.g. the
    sigma points of a UKF) are integrated together as one system; with ``with_jacobian``
    the variational equation ``Φ̇ = J(x)·Φ``, ``Φ(0) = I`` is integrated alongside, giving
    ``∂x(t+dt)/∂x(t)``.

    Parameters
    ----------
    states : array_like, shape (3,) or (n, 3)
        State(s) at the start [rad/s, rad/s, – (D) or N·s/m (α)].
    current : float
        Held current [A].
    dt : float
        Interval [s].
    formulation : {"known", "unknown"}
        Meaning of the third state.
    params : DriveParams
        Drive and wear law.
    with_jacobian : bool
        Also integrate the variational equation.
    rtol : float
        LSODA's relative tolerance [–].

    Returns
    -------
    x_next : ndarray, shape like ``states``
        The state(s) at the end.
    F : ndarray (3, 3) or (n, 3, 3), or None
        ``∂x(t+dt)/∂x(t)`` when ``with_jacobian``.
    """
    dt = _check_dt(dt)
    check_formulation(formulation)
    x0 = np.asarray(states, dtype=float)
    shape = x0.shape
    rows = x0.reshape(-1, 3)
    n = rows.shape[0]
    cur = float(current)
    p = params
    if dt <= LONG_STEP:
        if with_jacobian:
            return transition_jacobian(x0, cur, dt, formulation, params=p)
        return transition(x0, cur, dt, formulation, params=p), None
    m = 12 if with_jacobian else 3
    step = SampleStep(formulation, params=p)
    if step.supported:  # the same system on Python floats (_kernels)
        raw = _kernels.raw_constants(p, formulation == "known")
        f, jac = _kernels.ode_system(raw, cur, n, with_jacobian)
    else:
        f, jac = _numpy_system(formulation, p, cur, n, with_jacobian)
    y0 = np.zeros((n, m))
    y0[:, :3] = rows
    if with_jacobian:
        y0[:, 3:] = np.eye(3).ravel()
    atol = np.tile(np.r_[1e-6, 1e-7, 1e-7, np.full(m - 3, 1e-6)], n)
    sol = solve_ivp(f, (0.0, dt), y0.ravel(), method="LSODA", jac=jac, rtol=rtol, atol=atol)
    if sol.status < 0:
        raise RuntimeError(f"propagate: LSODA failed over dt = {dt} s: {sol.message}")
    y = sol.y[:, -1].reshape(n, m)
    x_next = y[:, :3].reshape(shape)
    if not with_jacobian:
        return x_next, None
    phi = y[:, 3:].reshape(n, 3, 3)
    return x_next, (phi.reshape(shape[:-1] + (3, 3)))


class SampleStep:
    """:func:`transition` and :func:`transition_jacobian` on Python floats, for one filter.

    The drive's constants of eqs. 4, 5 and 14 are folded once (``Km/J1``, ``r1/J1``, ...),
    and one RK4 step costs a few dozen float operations instead of a few dozen numpy
    calls. Supported: the unknown law, and the known law with the paper's linear wear
    (eq. 15); :attr:`supported` is False otherwise (the filters then use the numpy
    functions).

    Parameters
    ----------
    formulation : {"known", "unknown"}
        Meaning of the third state.
    params : DriveParams
        Drive and wear law.

    Attributes
    ----------
    supported : bool
        Whether the float path covers this wear law.
    constants : tuple of float
        The folded constants (``α = a0 + s·x3``; see ``fdlab.estimation._kernels``).
    """

    def __init__(self, formulation: Formulation = "known", *, params: DriveParams = PAPER) -> None:
        p = params
        self.formulation = check_formulation(formulation)
        known = formulation == "known"
        wear = p.wear
        self.supported = not known or isinstance(wear, LinearWear)
        a0, s = (
            (float(getattr(wear, "b", 0.0)), -float(getattr(wear, "m", 0.0)))
            if known
            else (0.0, 1.0)
        )
        self.constants: _kernels.Consts = (
            p.Km / p.J1,
            p.r1 / p.J1,
            p.B1 / p.J1,
            p.r2 / p.J2,
            p.B2 / p.J2,
            p.r1,
            p.r2,
            p.c if known else 0.0,
            a0,
            s,
        )

    def states(self, rows: Sequence[Sequence[float]], current: float, dt: float) -> Array:
        """:func:`transition` of each row (e.g. the sigma points of a UKF).

        Parameters
        ----------
        rows : sequence of (ω1, ω2, x3)
            States at ``t_k``.
        current : float
            Held current [A].
        dt : float
            Sample interval [s]; split into ``ceil(dt/RK4_MAX_STEP)`` RK4 steps.

        Returns
        -------
        ndarray, shape (len(rows), 3)
            The states at ``t_k + dt``.
        """
        n = _substeps(dt, None)
        return np.array(_kernels.rk4_rows(self.constants, rows, current, n, dt / n))

    def state_jacobian(
        self, state: Sequence[float], current: float, dt: float
    ) -> tuple[Array, Array]:
        """:func:`transition_jacobian` of one state (the EKF's prediction).

        Parameters
        ----------
        state : (ω1, ω2, x3)
            State at ``t_k``.
        current : float
            Held current [A].
        dt : float
            Sample interval [s].

        Returns
        -------
        x_next : ndarray, shape (3,)
            The state at ``t_k + dt``.
        F : ndarray, shape (3, 3)
            ``∂x_{k+1}/∂x_k``, the exact derivative of the RK4 map.
        """
        n = _substeps(dt, None)
        x, phi = _kernels.rk4_jacobian(self.constants, state, current, n, dt / n)
        return np.array(x), np.array(phi).reshape(3, 3)

"""Discrete-time transitions of the drive for state estimation, with exact Jacobians.

Two state formulations (issue 5):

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
with scipy's implicit LSODA and, for the EKF, the variational equation ``Φ̇ = J(x)·Φ``.

Every function is vectorised over a leading axis: ``states`` has shape ``(3,)`` or ``(n, 3)``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp
from scipy.linalg import block_diag

from .. import model
from .._choices import FORMULATIONS
from ..params import DriveParams, LinearWear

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
]

Array = NDArray[np.float64]

STATE_NAMES = {
    "known": ("omega_motor", "omega_wheel", "deterioration"),
    "unknown": ("omega_motor", "omega_wheel", "alpha"),
}
RK4_MAX_STEP = 2e-3
"""Largest RK4 sub-step [s]: the motor mode is ≈ −310 1/s at α = 10, so h·λ ≤ 0.6."""


def check_formulation(formulation: str) -> str:
    """Return ``formulation`` if it is one of :data:`FORMULATIONS`, else raise ValueError."""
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
    states: ArrayLike, current: ArrayLike, params: DriveParams, formulation: str = "known"
) -> Array:
    """Continuous right-hand side, eqs. 4, 5 and 14 (``α̇ = 0`` for ``"unknown"``).

    Parameters
    ----------
    states : array_like, shape (3,) or (n, 3)
        ``(ω1 [rad/s], ω2 [rad/s], D [–])`` or ``(ω1, ω2, α [N·s/m])``.
    current : array_like
        Motor current I [A], scalar or shape (n,).
    params : DriveParams
    formulation : {"known", "unknown"}

    Returns
    -------
    ndarray, same shape as ``states``
    """
    x = np.asarray(states, dtype=float)
    alpha, _ = _alpha_and_slope(x[..., 2], params, formulation)
    out = model.rhs_at_alpha(x[..., 0], x[..., 1], alpha, current, params)
    if formulation != "known":
        out[..., 2] = 0.0
    return out


def jacobian(states: ArrayLike, params: DriveParams, formulation: str = "known") -> Array:
    """Analytic ``∂f/∂x`` of :func:`rhs`, shape (3, 3) or (n, 3, 3).

    The current enters linearly (``∂f/∂I = (Km/J1, 0, 0)``) and does not appear.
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
    formulation: str,
    with_jac: bool,
) -> tuple[Array, Array | None]:
    eye = np.broadcast_to(np.eye(3), x.shape[:-1] + (3, 3))
    phi = eye.copy() if with_jac else None
    for _ in range(n):
        k1 = rhs(x, current, params, formulation)
        x2 = x + 0.5 * h * k1
        k2 = rhs(x2, current, params, formulation)
        x3 = x + 0.5 * h * k2
        k3 = rhs(x3, current, params, formulation)
        x4 = x + h * k3
        k4 = rhs(x4, current, params, formulation)
        if with_jac:
            a1 = jacobian(x, params, formulation)
            a2 = jacobian(x2, params, formulation) @ (eye + 0.5 * h * a1)
            a3 = jacobian(x3, params, formulation) @ (eye + 0.5 * h * a2)
            a4 = jacobian(x4, params, formulation) @ (eye + h * a3)
            step_jac = eye + h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4)
            phi = step_jac @ phi
        x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x, phi


def transition(
    states: ArrayLike,
    current: float,
    dt: float,
    params: DriveParams,
    formulation: str = "known",
    substeps: int | None = None,
) -> Array:
    """One sample interval of the drive with the current held: ``x_{k+1} = F(x_k, I_k)``.

    Parameters
    ----------
    states : array_like, shape (3,) or (n, 3)
        State(s) at ``t_k`` (see :func:`rhs`).
    current : float
        Motor current on ``[t_k, t_k + dt)`` [A].
    dt : float
        Sample interval [s].
    params : DriveParams
    formulation : {"known", "unknown"}
    substeps : int, optional
        RK4 sub-steps; default ``ceil(dt / RK4_MAX_STEP)``.

    Returns
    -------
    ndarray, same shape as ``states``
    """
    dt = _check_dt(dt)
    n = _substeps(dt, substeps)
    x, _ = _rk4(
        np.asarray(states, dtype=float), float(current), dt / n, n, params, formulation, False
    )
    return x


def transition_jacobian(
    states: ArrayLike,
    current: float,
    dt: float,
    params: DriveParams,
    formulation: str = "known",
    substeps: int | None = None,
) -> tuple[Array, Array]:
    """:func:`transition` and its exact Jacobian ``∂x_{k+1}/∂x_k`` (for the EKF).

    Returns
    -------
    x_next : ndarray, shape like ``states``
    F : ndarray, shape (3, 3) or (n, 3, 3)
    """
    dt = _check_dt(dt)
    n = _substeps(dt, substeps)
    x, phi = _rk4(
        np.asarray(states, dtype=float), float(current), dt / n, n, params, formulation, True
    )
    assert phi is not None
    return x, phi


def propagate(
    states: ArrayLike,
    current: float,
    dt: float,
    params: DriveParams,
    formulation: str = "known",
    with_jacobian: bool = False,
    rtol: float = 1e-6,
) -> tuple[Array, Array | None]:
    """Long prediction (smooth stage): integrate the stiff ODE over ``dt`` with LSODA.

    Used where :func:`transition` would need too many RK4 steps. All rows of ``states``
    (e.g. the sigma points of a UKF) are integrated together as one system; with
    ``with_jacobian`` the variational equation ``Φ̇ = J(x)·Φ``, ``Φ(0) = I`` is integrated
    alongside, giving ``∂x(t+dt)/∂x(t)``.

    Returns
    -------
    x_next : ndarray, shape like ``states``
    F : ndarray (3, 3) or (n, 3, 3), or None
    """
    dt = _check_dt(dt)
    x0 = np.asarray(states, dtype=float)
    shape = x0.shape
    rows = x0.reshape(-1, 3)
    n = rows.shape[0]
    cur = float(current)
    p = params
    if dt <= 10 * RK4_MAX_STEP:
        if with_jacobian:
            return transition_jacobian(x0, cur, dt, p, formulation)
        return transition(x0, cur, dt, p, formulation), None
    m = 12 if with_jacobian else 3

    def f(_t: float, y: Array) -> Array:
        y = y.reshape(n, m)
        x = y[:, :3]
        out = np.empty_like(y)
        out[:, :3] = rhs(x, cur, p, formulation)
        if with_jacobian:
            out[:, 3:] = (jacobian(x, p, formulation) @ y[:, 3:].reshape(n, 3, 3)).reshape(n, 9)
        return out.ravel()

    def jac(_t: float, y: Array) -> Array:
        # block-diagonal Newton matrix: J for x and kron(J, I3) for the row-major Φ; the
        # Hessian coupling ∂(JΦ)/∂x is left out (it only slows Newton, not the accuracy)
        y = y.reshape(n, m)
        j = jacobian(y[:, :3], p, formulation)
        blocks = list(j)
        if with_jacobian:
            blocks = [block_diag(ji, np.kron(ji, np.eye(3))) for ji in j]
        return block_diag(*blocks)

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

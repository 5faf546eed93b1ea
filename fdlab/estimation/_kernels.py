"""The filters' hot arithmetic on Python floats: RK4 with its Jacobian, and the LSODA system.

One constant tuple ``k = (Km/J1, r1/J1, B1/J1, r2/J2, B2/J2, r1, r2, κc, a0, s)`` folds the
drive of eqs. 4, 5 and 14: the contact coefficient is ``α = a0 + s·x3`` (the known law's
eq. 15, ``a0 = b``, ``s = −m``; the unknown law's ``a0 = 0``, ``s = 1``) and ``κc`` is the
wear constant c of eq. 14 for the known law, 0 for the unknown (α̇ = 0 in the mean). For
one state (the EKF) or a handful of sigma points (the UKF) a few dozen float operations
cost less than the numpy calls they replace; :class:`fdlab.estimation.SampleStep` and
:func:`fdlab.estimation.propagate` use them and the tests hold them equal to the numpy
functions to round-off.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import NDArray

from ..params import DriveParams

Array = NDArray[np.float64]
Consts = tuple[float, float, float, float, float, float, float, float, float, float]
Vec3 = tuple[float, float, float]
Mat3 = tuple[float, float, float, float, float, float, float, float, float]  # row-major


def rate(k: Consts, w1: float, w2: float, x3: float, cur: float) -> Vec3:
    """Eqs. 4, 5 and 14 at one state (``α = a0 + s·x3``)."""
    ki, p1, b1, p2, b2, r1, r2, kc, a0, s = k
    dv = r1 * w1 - r2 * w2
    adv = (a0 + s * x3) * dv
    return ki * cur - p1 * adv - b1 * w1, p2 * adv - b2 * w2, kc * adv * dv


def _matmul(a: Mat3, b: Mat3) -> Mat3:
    """3×3 product of row-major 9-tuples."""
    a0, a1, a2, a3, a4, a5, a6, a7, a8 = a
    b0, b1, b2, b3, b4, b5, b6, b7, b8 = b
    return (
        a0 * b0 + a1 * b3 + a2 * b6,
        a0 * b1 + a1 * b4 + a2 * b7,
        a0 * b2 + a1 * b5 + a2 * b8,
        a3 * b0 + a4 * b3 + a5 * b6,
        a3 * b1 + a4 * b4 + a5 * b7,
        a3 * b2 + a4 * b5 + a5 * b8,
        a6 * b0 + a7 * b3 + a8 * b6,
        a6 * b1 + a7 * b4 + a8 * b7,
        a6 * b2 + a7 * b5 + a8 * b8,
    )


def rk4_rows(
    k: Consts, rows: Sequence[Sequence[float]], cur: float, n: int, h: float
) -> list[Vec3]:
    """``n`` RK4 steps of ``h`` [s] from each row (the current held)."""
    if k[7] == 0.0:  # the unknown law: α is constant over the step
        return _rk4_rows_frozen(k, rows, cur, n, h)
    hh, h6 = 0.5 * h, h / 6.0
    out: list[Vec3] = []
    for w1, w2, x3 in rows:
        for _ in range(n):
            a1, a2, a3 = rate(k, w1, w2, x3, cur)
            b1_, b2_, b3_ = rate(k, w1 + hh * a1, w2 + hh * a2, x3 + hh * a3, cur)
            c1, c2, c3 = rate(k, w1 + hh * b1_, w2 + hh * b2_, x3 + hh * b3_, cur)
            d1, d2, d3 = rate(k, w1 + h * c1, w2 + h * c2, x3 + h * c3, cur)
            w1 += h6 * (a1 + 2.0 * b1_ + 2.0 * c1 + d1)
            w2 += h6 * (a2 + 2.0 * b2_ + 2.0 * c2 + d2)
            x3 += h6 * (a3 + 2.0 * b3_ + 2.0 * c3 + d3)
        out.append((w1, w2, x3))
    return out


def _rk4_rows_frozen(
    k: Consts, rows: Sequence[Sequence[float]], cur: float, n: int, h: float
) -> list[Vec3]:
    """:func:`rk4_rows` at a constant α = x3 (eqs. 4, 5 inlined: no third rate)."""
    ki, p1, b1, p2, b2, r1, r2, _, _, _ = k
    hh, h6 = 0.5 * h, h / 6.0
    u = ki * cur
    out: list[Vec3] = []
    for w1, w2, a in rows:
        for _ in range(n):
            e = a * (r1 * w1 - r2 * w2)
            f1, f2 = u - p1 * e - b1 * w1, p2 * e - b2 * w2
            y1, y2 = w1 + hh * f1, w2 + hh * f2
            e = a * (r1 * y1 - r2 * y2)
            g1, g2 = u - p1 * e - b1 * y1, p2 * e - b2 * y2
            y1, y2 = w1 + hh * g1, w2 + hh * g2
            e = a * (r1 * y1 - r2 * y2)
            q1, q2 = u - p1 * e - b1 * y1, p2 * e - b2 * y2
            y1, y2 = w1 + h * q1, w2 + h * q2
            e = a * (r1 * y1 - r2 * y2)
            m1, m2 = u - p1 * e - b1 * y1, p2 * e - b2 * y2
            w1 += h6 * (f1 + 2.0 * g1 + 2.0 * q1 + m1)
            w2 += h6 * (f2 + 2.0 * g2 + 2.0 * q2 + m2)
        out.append((w1, w2, a))
    return out


def _stage(
    k: Consts, w1: float, w2: float, x3: float, cur: float, h: float, a: Mat3 | None
) -> tuple[Vec3, Mat3]:
    """:func:`rate` at one point, and :func:`jac` there times ``I + h·a`` (the chain rule).

    With ``a`` None the Jacobian itself (the entries of :func:`fdlab.model.jacobian_at_alpha`).
    """
    ki, p1, b1, p2, b2, r1, r2, kc, a0, s = k
    al = a0 + s * x3
    dv = r1 * w1 - r2 * w2
    adv = al * dv
    g = 2.0 * kc * al * dv
    j0, j1, j2 = -(b1 + al * p1 * r1), al * p1 * r2, -p1 * s * dv
    j3, j4, j5 = al * p2 * r1, -(b2 + al * p2 * r2), p2 * s * dv
    j6, j7, j8 = g * r1, -g * r2, kc * s * dv * dv
    f = (ki * cur - p1 * adv - b1 * w1, p2 * adv - b2 * w2, kc * adv * dv)
    if a is None:
        return f, (j0, j1, j2, j3, j4, j5, j6, j7, j8)
    c0, c1, c2, c3, c4, c5, c6, c7, c8 = a
    c0, c4, c8 = 1.0 + h * c0, 1.0 + h * c4, 1.0 + h * c8
    c1, c2, c3, c5, c6, c7 = h * c1, h * c2, h * c3, h * c5, h * c6, h * c7
    return f, _matmul((j0, j1, j2, j3, j4, j5, j6, j7, j8), (c0, c1, c2, c3, c4, c5, c6, c7, c8))


def rk4_jacobian(
    k: Consts, state: Sequence[float], cur: float, n: int, h: float
) -> tuple[Vec3, Mat3]:
    """``n`` RK4 steps of ``h`` [s] from ``state`` and the exact Jacobian of that map."""
    hh, h6 = 0.5 * h, h / 6.0
    w1, w2, x3 = state
    phi: Mat3 | None = None
    for _ in range(n):
        (a1, a2, a3), p = _stage(k, w1, w2, x3, cur, 0.0, None)
        y1, y2, y3 = w1 + hh * a1, w2 + hh * a2, x3 + hh * a3
        (b1, b2, b3), q = _stage(k, y1, y2, y3, cur, hh, p)
        y1, y2, y3 = w1 + hh * b1, w2 + hh * b2, x3 + hh * b3
        (c1, c2, c3), r = _stage(k, y1, y2, y3, cur, hh, q)
        y1, y2, y3 = w1 + h * c1, w2 + h * c2, x3 + h * c3
        (d1, d2, d3), t = _stage(k, y1, y2, y3, cur, h, r)
        step = (
            1.0 + h6 * (p[0] + 2.0 * q[0] + 2.0 * r[0] + t[0]),
            0.0 + h6 * (p[1] + 2.0 * q[1] + 2.0 * r[1] + t[1]),
            0.0 + h6 * (p[2] + 2.0 * q[2] + 2.0 * r[2] + t[2]),
            0.0 + h6 * (p[3] + 2.0 * q[3] + 2.0 * r[3] + t[3]),
            1.0 + h6 * (p[4] + 2.0 * q[4] + 2.0 * r[4] + t[4]),
            0.0 + h6 * (p[5] + 2.0 * q[5] + 2.0 * r[5] + t[5]),
            0.0 + h6 * (p[6] + 2.0 * q[6] + 2.0 * r[6] + t[6]),
            0.0 + h6 * (p[7] + 2.0 * q[7] + 2.0 * r[7] + t[7]),
            1.0 + h6 * (p[8] + 2.0 * q[8] + 2.0 * r[8] + t[8]),
        )
        phi = step if phi is None else _matmul(step, phi)
        w1 += h6 * (a1 + 2.0 * b1 + 2.0 * c1 + d1)
        w2 += h6 * (a2 + 2.0 * b2 + 2.0 * c2 + d2)
        x3 += h6 * (a3 + 2.0 * b3 + 2.0 * c3 + d3)
    assert phi is not None
    return (w1, w2, x3), phi


Raw = tuple[float, float, float, float, float, float, float, float, bool, float, float]


def raw_constants(params: DriveParams, known: bool) -> Raw:
    """Return the drive's fields in the order :func:`fdlab.model.rhs_at_alpha` uses them."""
    p = params
    a0, s = (float(p.wear.b), -float(p.wear.m)) if known else (0.0, 1.0)  # type: ignore[attr-defined]
    return (p.Km, p.r1, p.r2, p.B1, p.B2, p.J1, p.J2, p.c, known, a0, s)


def _model_rate(raw: Raw, w1: float, w2: float, x3: float, cur: float) -> Vec3:
    """:func:`fdlab.estimation.rhs` at one state, bit for bit (the model's operations)."""
    km, r1, r2, b1, b2, j1, j2, c, known, a0, s = raw
    a = a0 + s * x3 if known else x3
    dv = r1 * w1 - r2 * w2
    return (
        (km * cur - r1 * a * dv - b1 * w1) / j1,
        (r2 * a * dv - b2 * w2) / j2,
        c * a * dv * dv if known else 0.0,
    )


def _model_jac(raw: Raw, w1: float, w2: float, x3: float) -> Mat3:
    """:func:`fdlab.estimation.jacobian` at one state, bit for bit (the model's operations)."""
    _, r1, r2, b1, b2, j1, j2, c, known, a0, da = raw
    a = a0 + da * x3 if known else x3
    dv = r1 * w1 - r2 * w2
    third = (
        (2 * c * a * dv * r1, -2 * c * a * dv * r2, c * da * dv * dv) if known else (0.0, 0.0, 0.0)
    )
    return (
        -(b1 + a * r1**2) / j1,
        a * r1 * r2 / j1,
        -r1 * da * dv / j1,
        a * r1 * r2 / j2,
        -(b2 + a * r2**2) / j2,
        r2 * da * dv / j2,
        *third,
    )


def ode_system(
    raw: Raw, cur: float, rows: int, with_jacobian: bool
) -> tuple[Callable[[float, Array], object], Callable[[float, Array], Array]]:
    """Right-hand side and Newton matrix of :func:`fdlab.estimation.propagate`'s LSODA system.

    The system stacks ``rows`` states (and, ``with_jacobian``, each one's row-major Φ of
    ``Φ̇ = J(x)·Φ``, the product by numpy as in the numpy version); the Newton matrix is
    block-diagonal, ``J`` for x and ``kron(J, I3)`` for Φ (the coupling ``∂(JΦ)/∂x`` is
    left out). The values are those of the numpy functions to the last bit, so LSODA takes
    the same steps.
    """
    m = 12 if with_jacobian else 3
    size = rows * m
    jx = np.empty((3, 3))  # J at one state, refilled on every call (np.dot reads it at once)
    jx_flat = jx.reshape(9)

    def f(_t: float, y: Array) -> object:
        v: list[float] = y.tolist()
        if not with_jacobian:
            rates: list[float] = []
            for i in range(0, size, 3):
                rates += _model_rate(raw, v[i], v[i + 1], v[i + 2], cur)
            return rates
        out = np.empty(size)
        for i in range(0, size, 12):
            w1, w2, x3 = v[i], v[i + 1], v[i + 2]
            out[i : i + 3] = _model_rate(raw, w1, w2, x3, cur)
            jx_flat[:] = _model_jac(raw, w1, w2, x3)
            np.dot(jx, y[i + 3 : i + 12].reshape(3, 3), out=out[i + 3 : i + 12].reshape(3, 3))
        return out

    def newton(_t: float, y: Array) -> Array:
        v: list[float] = y.tolist()
        out = np.zeros((size, size))
        for i in range(0, size, m):
            jj = np.array(_model_jac(raw, v[i], v[i + 1], v[i + 2])).reshape(3, 3)
            out[i : i + 3, i : i + 3] = jj
            if with_jacobian:  # kron(J, I3) on the row-major Φ: column q of Φ at i+3+q, step 3
                for q in range(3):
                    out[i + 3 + q : i + 12 : 3, i + 3 + q : i + 12 : 3] = jj
        return out

    return f, newton

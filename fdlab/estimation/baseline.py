"""The paper's direct estimator of α: least squares on eq. 24 in integrated form.

The baseline the filters of :mod:`fdlab.estimation.filters` are compared with: no model
of the noise, no prior, one α per window of measured speeds.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..params import PAPER, DriveParams

__all__ = ["direct_alpha"]

Array = NDArray[np.float64]


def direct_alpha(
    t: ArrayLike,
    z: ArrayLike,
    current: ArrayLike,
    *,
    window: float | None = None,
    t0: float | None = None,
    omega0: tuple[float, float] | None = None,
    params: DriveParams = PAPER,
) -> tuple[Array, Array]:
    """Least-squares α from measured speeds over windows, eq. 24 in integrated form.

    Eq. 24, ``Δ̇v = g − α·k·Δv`` with ``g = (r1/J1)(Km·I − B1·ω1) + (r2/J2)·B2·ω2`` and
    ``k = r1²/J1 + r2²/J2``, is integrated from the window start (differentiating noisy
    speeds would amplify the noise): ``Δv(t) − Δv(t_a) − ∫g = −α·k·∫Δv``, and α is the
    least-squares slope through the origin over the window's samples.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s].
    z : array_like, shape (n, 2)
        Measured (ω1, ω2) [rad/s].
    current : array_like, shape (n,)
        Current held on each sample interval [A].
    window : float, optional
        Window length [s]; default the whole record (one estimate).
    t0 : float, optional
        Time of a known start prepended to the record (e.g. ``0`` for a start from rest) [s].
    omega0 : (float, float), optional
        The speeds at ``t0`` [rad/s] (default at rest).
    params : DriveParams
        The drive (the estimator's model: everything but α).

    Returns
    -------
    t_end : ndarray
        End time of each window [s].
    alpha : ndarray
        α̂ of each window [N·s/m] (NaN if the window carries no slip).
    """
    p = params
    tk: Array = np.asarray(t, dtype=float)
    zk: Array = np.asarray(z, dtype=float)
    cur: Array = np.asarray(current, dtype=float)
    if zk.shape != (tk.size, 2) or cur.shape != tk.shape:
        raise ValueError(f"t, z, current shapes disagree: {tk.shape}, {zk.shape}, {cur.shape}")
    if t0 is not None:
        w0 = (0.0, 0.0) if omega0 is None else omega0
        tk = np.r_[t0, tk]
        zk = np.vstack([np.asarray(w0, dtype=float), zk])
        cur = np.r_[cur[0], cur]
    dv = p.r1 * zk[:, 0] - p.r2 * zk[:, 1]
    g = (p.r1 / p.J1) * (p.Km * cur - p.B1 * zk[:, 0]) + (p.r2 / p.J2) * p.B2 * zk[:, 1]
    k = p.r1**2 / p.J1 + p.r2**2 / p.J2
    if window is None:
        edges = np.array([0, tk.size - 1])
    else:
        n_win = max(1, int(round(window / np.median(np.diff(tk)))))
        edges = np.arange(0, tk.size, n_win)
        if edges[-1] != tk.size - 1:
            edges = np.r_[edges, tk.size - 1]
    t_end, alpha = [], []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        ts, dvs, gs = tk[a : b + 1], dv[a : b + 1], g[a : b + 1]
        h = np.diff(ts)
        # the current is held on [t_k, t_{k+1}): left-point rule for g's current term,
        # trapezoid for the speed terms
        int_g = np.r_[0.0, np.cumsum(0.5 * h * (gs[1:] + gs[:-1]))]
        int_dv = np.r_[0.0, np.cumsum(0.5 * h * (dvs[1:] + dvs[:-1]))]
        y = dvs - dvs[0] - int_g
        phi = -k * int_dv
        den = float(phi @ phi)
        alpha.append(float(phi @ y) / den if den > 0 else math.nan)
        t_end.append(ts[-1])
    return np.array(t_end), np.array(alpha)

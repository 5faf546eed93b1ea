"""Mechanical parameters a log excites: the wheel inertia J2 from the coast-downs.

After a switch-off the current is zero and the speeds relax from the slow manifold
``ω*(α, I_on)`` (:func:`fdlab.model.steady_state`) with two modes (eqs. 4, 5 with I = 0),
while the stop's sharp stage still wears the contact (eq. 14; for a fast-wearing unit α
drops by percents within the 2-s burst, so α is *not* frozen: the model integrates eqs. 4,
5, 14 and 15 with the fitted law, RK4 at 1 ms, all coast-downs at once). With the contact
coupling roller and wheel (α ≈ 1–10 N·s/m) the slow mode is the pair's common coast-down,
``λ ≈ −(B1·(r2/r1)² + B2)/(J2 + J1·(r2/r1)²)``: J2 is 80 % of the inertia it sees, while B2
is 0.2 % of the damping. So a coast-down identifies J2 (given Table 3's J1, B1, r1, r2, Km
and the fitted α at each switch-off) and not B2, which only a decoupled wheel (α → 0, near
failure) would show; the steady state does not help either (B2 carries 0.2 % of the motor
torque). J2 is fitted by :func:`scipy.optimize.least_squares` on every coast-down's
high-rate rows at once, spikes screened out; σ from the
Gauss–Newton Hessian, scaled by the reduced χ² when above 1.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares

from .. import model
from ..estimation import process
from . import segments
from .identify import WearLawFit, model_alpha
from .schema import DriveLog
from .smoothing import _spikes

__all__ = ["CoastDown", "coast_down"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class CoastDown:
    """The wheel inertia from the coast-downs of a log.

    Attributes
    ----------
    J2, J2_sigma : float
        Fitted wheel inertia and its standard deviation [kg·m²].
    J2_model : float
        The value the filter and the fit assumed (Table 3 or ``--set``) [kg·m²].
    coast_downs, rows : int
        Switch-offs used and rows fitted.
    """

    J2: float
    J2_sigma: float
    J2_model: float
    coast_downs: int
    rows: int

    def to_dict(self) -> dict[str, object]:
        """Return the estimate as JSON-ready values."""
        return {
            "J2": self.J2,
            "J2_sigma": self.J2_sigma,
            "J2_model": self.J2_model,
            "coast_downs": self.coast_downs,
            "rows": self.rows,
            "not_excited": ["B2"],
            "method": "least squares of the coast-downs after each switch-off (full model)",
        }


def coast_down(log: DriveLog, fit: WearLawFit, window: float = 1.0) -> CoastDown | None:
    """Fit J2 to the coast-downs of ``log`` with the law of ``fit``; None if there are none.

    Parameters
    ----------
    log : DriveLog
    fit : WearLawFit
        The identified law (α at each switch-off) and the drive fields it assumed.
    window : float
        High-rate rows within this time after each switch-off are fitted [s] (the
        coupled coast-down's time constant is about 0.45 s when new).
    """
    ph = segments.phases(log)
    p = fit.params
    t, z = log.t, log.speeds()
    ok = ~_spikes(log, fit.track.noise) & np.isfinite(z)
    sig = np.array([s if math.isfinite(s) else 1.0 for s in fit.track.noise])
    rows, offs = [], []
    for k in ph.stops:
        k = int(k)
        stop = k
        while stop + 1 < t.size and t[stop + 1] - t[k] <= window and not ph.on[stop + 1]:
            if t[stop + 1] - t[stop] >= segments.HIGH_RATE_DT:
                break
            stop += 1
        if stop - k >= 50:
            rows.append(np.arange(k, stop + 1))
            offs.append(k)
    if not rows:
        return None
    t_off = t[np.array(offs)]
    alpha = model_alpha(ph, float(t[0]), t_off, [fit.b], [fit.mc], p)[0]
    alive = alpha > 0.05 * fit.b
    if not alive.any():
        return None
    rows = [r for r, a in zip(rows, alive, strict=True) if a]
    t_off, alpha = t_off[alive], alpha[alive]
    w1s, w2s = model.steady_state(fit.amplitude, alpha, p)
    seg = np.concatenate([np.full(r.size, j) for j, r in enumerate(rows)])
    idx = np.concatenate(rows)
    h = t[idx] - t_off[seg]
    zz, mask = z[idx], ok[idx]
    step = 1e-3
    n_steps = int(math.ceil(float(h.max()) / step)) + 1
    k = np.minimum((h / step).astype(int), n_steps - 2)
    frac = (h / step - k)[:, None]
    law = p.with_values(b=fit.b, m=fit.mc, c=1.0)
    x0 = np.column_stack([w1s, w2s, (fit.b - alpha) / fit.mc])

    def predict(j2: float) -> Array:
        unit = law.with_values(J2=j2)
        xs = np.empty((n_steps, x0.shape[0], 2))
        x = x0.copy()
        xs[0] = x[:, :2]
        for i in range(1, n_steps):
            x = process.transition(x, 0.0, step, "known", params=unit, substeps=1)
            xs[i] = x[:, :2]
        return (1.0 - frac) * xs[k, seg] + frac * xs[k + 1, seg]

    def residuals(theta: Array) -> Array:
        r = (zz - predict(float(theta[0]))) / sig
        return np.where(mask, np.nan_to_num(r), 0.0).ravel()

    sol = least_squares(
        residuals, np.array([p.J2]), x_scale=np.array([p.J2]), bounds=([1e-6], [np.inf]), xtol=1e-10
    )
    n_used = int(mask.sum())
    chi2 = float(np.sum(sol.fun**2))
    var = float(np.linalg.inv(sol.jac.T @ sol.jac)[0, 0]) * max(1.0, chi2 / max(n_used - 1, 1))
    return CoastDown(float(sol.x[0]), math.sqrt(var), p.J2, len(rows), n_used)

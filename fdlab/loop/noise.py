"""What the encoder noise costs: the sensors as the loop reads them, and the extra wear.

The controller averages the encoder's readings over one sample (:func:`averaged_sensors`),
and the noise left on the measured wheel speed passes through the PI into the current: the
slip fluctuates, and since the wear rate is quadratic in the slip (eq. 14) the mean wear
grows (:func:`noise_wear_rate`). This is why the default design crosses over at only
2 rad/s (:func:`fdlab.loop.design_pi`).

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from scipy.linalg import solve_discrete_lyapunov

from .._docs import loop_doc as _doc
from ..estimation.sensors import EncoderSpec
from ..fleet.propagator import ZeroOrderHold
from ..params import PAPER, DriveParams
from .pi import PIController

__all__ = ["averaged_sensors", "noise_wear_rate"]


@_doc
def averaged_sensors(spec: EncoderSpec, dt: float) -> EncoderSpec:
    """Return the encoder as the controller sees it: ``spec.rate`` samples averaged over ``dt``.

    Averaging ``n = rate·dt`` independent readings divides the noise σ by √n (a 1-kHz
    encoder read by a 100-Hz loop: σ/√10).

    Parameters
    ----------
    spec : EncoderSpec
        The encoders.
    {dt}

    Returns
    -------
    EncoderSpec
        Rate ``1/dt`` [Hz], noise σ/√n [rad/s], quantisation unchanged.
    """
    n = max(spec.rate * dt, 1.0)
    return replace(
        spec,
        rate=1.0 / dt,
        sigma_motor=spec.sigma_motor / math.sqrt(n),
        sigma_wheel=spec.sigma_wheel / math.sqrt(n),
    )


@_doc
def noise_wear_rate(
    ctrl: PIController, alpha: float, sigma_speed: float, *, params: DriveParams = PAPER
) -> float:
    """Return the mean extra wear rate from measurement noise in the settled loop [1/s].

    White noise of σ ``sigma_speed`` on the measured v2 passes through the PI into the
    current and makes the slip fluctuate; since ``Ḋ = c·α·Δv²`` (eq. 14) is quadratic,
    the mean wear grows by ``c·α·E[δΔv²]``. The sampled closed loop ``s = (ω1, ω2, x_I)``
    is linear around the operating point, ``s⁺ = A·s + G·n``; its stationary covariance
    comes from :func:`scipy.linalg.solve_discrete_lyapunov`, and the intra-sample slip
    from the exact quadratic form ``W`` of the zero-order hold. The loop is assumed not
    saturated.

    Parameters
    ----------
    {ctrl}
    alpha : float
        Contact coefficient α [N·s/m].
    sigma_speed : float
        Standard deviation of the noise on the measured v2 per controller sample [m/s].
    {params}

    Returns
    -------
    float
        Extra ``E[Ḋ]`` [1/s] (0 without noise).
    """
    if sigma_speed <= 0.0:
        return 0.0
    p, dt, kp, ki = params, ctrl.dt, ctrl.kp, ctrl.ki
    phi0, phi1, W, _, _ = ZeroOrderHold(p, dt).get(alpha)
    Phi = np.array([phi0, phi1])  # (2, 3): [Φ | Γ] acting on (ω1, ω2, I)
    # u = −kp·(r2·ω2 + n) + x_I (β·r is constant), x_I⁺ = x_I − dt·ki·(r2·ω2 + n)
    T = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -kp * p.r2, 1.0]])  # s → z
    e = np.array([0.0, 0.0, -kp])  # n → z
    A = np.zeros((3, 3))
    A[:2] = Phi @ T
    A[2] = [0.0, -dt * ki * p.r2, 1.0]
    G = np.append(Phi @ e, -dt * ki)
    Sigma = solve_discrete_lyapunov(A, np.outer(G, G) * sigma_speed**2)
    Z = T @ Sigma @ T.T + np.outer(e, e) * sigma_speed**2
    return float(p.c * alpha * np.trace(np.reshape(W, (3, 3)) @ Z) / dt)

"""Checkpoints of notebook 05 (estimation: the scalar Kalman filter on the wheel speed)."""

from ..checkpoint import Checkpoint

DT = 1e-3
"""Encoder period of the notebook's scalar filter [s]."""
Q_PER_STEP = 1e-4 * DT
"""Process-noise variance per step of the scalar filter [(rad/s)²]."""


def scalar_steady_gain(sigma_wheel: float, dt: float = DT, q: float = Q_PER_STEP) -> float:
    """Steady gain of the scalar wheel-speed filter of notebook 05, section 1.

    The wheel follows its slow mode, ``a = exp(−dt/τ2)`` with τ2 from the eigenvalue at 20 A
    and D̄ = 0, with process variance ``q`` per step and reading noise ``σ²``; the gain is
    ``P⁻/(P⁻ + σ²)`` with ``P⁻`` the stabilising solution of the scalar Riccati equation.
    """
    import numpy as np
    from scipy.linalg import solve_discrete_are

    from fdlab.linear.system import pole_migration

    tau2 = float(pole_migration(20.0, [0.0]).time_constants[0][1])
    a = np.exp(-dt / tau2)
    r = sigma_wheel**2
    p = float(
        solve_discrete_are(np.array([[a]]), np.array([[1.0]]), np.array([[q]]), np.array([[r]]))[
            0, 0
        ]
    )
    return p / (p + r)


CHECKPOINTS = [
    Checkpoint(
        "05-steady-gain",
        question="the steady Kalman gain of the scalar wheel-speed filter with σ2 = 0.02 rad/s",
        unit="–",
        reference=lambda: scalar_steady_gain(0.02),
        rtol=1e-3,
        hint="rerun the hand-written filter of section 1 with r = σ2² and read its last gain.",
    ),
]

"""Exercise 05: the pieces of an extended Kalman filter for the drive.

Fill in every TODO, then run ``fdlab check 05-ekf-jacobian``.
State x = (ω1, ω2, D); the encoders measure z = (ω1, ω2), so H = [[1, 0, 0], [0, 1, 0]].
Discretise with one explicit Euler step: x_{k+1} = x_k + dt·f(x_k, I_k), where f is the
drive's right-hand side: paste your ``rhs`` of exercise 01 into ``f`` below.
"""

# Scaffolding: some names below are for you to use.
# ruff: noqa: F401, F841

import numpy as np

H = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def f(x, current, params):
    """dx/dt = (dω1/dt, dω2/dt, dD/dt) of eqs. 4, 5 and 14: your ``rhs`` of exercise 01."""
    # TODO: paste your rhs of exercise 01 here
    return np.zeros(3)


def transition(x, current, dt, params):
    """One Euler step of the drive: x + dt·f(x, I)."""
    # TODO
    return np.asarray(x, dtype=float)


def transition_jacobian(x, current, dt, params):
    """F = ∂x_{k+1}/∂x_k of your transition at x, shape (3, 3).

    Write ∂f/∂x by hand (eqs. 4, 5, 14 with α = b − m·D), then F = I + dt·∂f/∂x.
    """
    # TODO
    return np.eye(3)


def ekf_predict(x, P, current, dt, Q, params):
    """EKF prediction: returns (x_pred, P_pred) with P_pred = F·P·Fᵀ + Q."""
    # TODO
    return np.asarray(x, dtype=float), np.asarray(P, dtype=float)


def ekf_update(x, P, z, R):
    """EKF update with the speed measurement z = (ω1, ω2): returns (x_post, P_post)."""
    # TODO: innovation, its covariance S = H·P·Hᵀ + R, gain K = P·Hᵀ·S⁻¹
    return np.asarray(x, dtype=float), np.asarray(P, dtype=float)

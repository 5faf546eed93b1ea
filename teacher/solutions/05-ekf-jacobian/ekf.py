"""Reference solution of exercise 05 (the self-test checks that it passes)."""

import numpy as np

H = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def f(x, current, params):
    w1, w2, d = x
    p = params
    alpha = p.alpha(d)
    slip = p.r1 * w1 - p.r2 * w2
    dw1 = (p.Km * current - p.r1 * alpha * slip - p.B1 * w1) / p.J1
    dw2 = (p.r2 * alpha * slip - p.B2 * w2) / p.J2
    return np.array([dw1, dw2, p.c * alpha * slip**2])


def transition(x, current, dt, params):
    x = np.asarray(x, dtype=float)
    return x + dt * f(x, current, params)


def transition_jacobian(x, current, dt, params):
    p = params
    w1, w2, d = x
    a = p.alpha(d)
    da = -p.wear.m
    dv = p.r1 * w1 - p.r2 * w2
    dfdx = np.array(
        [
            [-(p.B1 + a * p.r1**2) / p.J1, a * p.r1 * p.r2 / p.J1, -p.r1 * da * dv / p.J1],
            [a * p.r1 * p.r2 / p.J2, -(p.B2 + a * p.r2**2) / p.J2, p.r2 * da * dv / p.J2],
            [2 * p.c * a * dv * p.r1, -2 * p.c * a * dv * p.r2, p.c * da * dv**2],
        ]
    )
    return np.eye(3) + dt * dfdx


def ekf_predict(x, P, current, dt, Q, params):
    F = transition_jacobian(x, current, dt, params)
    return transition(x, current, dt, params), F @ P @ F.T + Q


def ekf_update(x, P, z, R):
    y = z - H @ x
    S = H @ P @ H.T + R
    K = P @ H.T @ np.linalg.inv(S)
    x_post = x + K @ y
    I_KH = np.eye(3) - K @ H
    return x_post, I_KH @ P @ I_KH.T + K @ R @ K.T

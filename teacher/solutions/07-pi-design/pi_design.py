"""Reference solution of exercise 07a (the self-test checks that it passes)."""

import numpy as np


def plant_state_space(dbar, params):
    p = params
    a = float(p.alpha(dbar * p.d_max))
    A = np.array(
        [
            [-(p.B1 + a * p.r1**2) / p.J1, a * p.r1 * p.r2 / p.J1],
            [a * p.r1 * p.r2 / p.J2, -(p.B2 + a * p.r2**2) / p.J2],
        ]
    )
    B = np.array([[p.Km / p.J1], [0.0]])
    C = np.array([[0.0, 1.0]])
    D = np.array([[0.0]])
    return A, B, C, D


def design_pi(dbar, params, zeta=0.8):
    A, B, C, _ = plant_state_space(dbar, params)
    slow, fast = sorted(-np.linalg.eigvals(A).real)
    g = float((C @ A @ B)[0, 0])  # C·B = 0, so G(s) = C·A·B / ((s + slow)(s + fast))
    # zero on the slow pole: L = kp·g / (s·(s + fast)); s² + fast·s + kp·g: ζ = fast/(2√(kp·g))
    kp = (fast / (2 * zeta)) ** 2 / g
    return kp, kp * slow

"""Exercise 07a: a PI wheel-speed controller that meets its specifications.

Fill in the TODO, then run ``fdlab check 07-pi-design``.

The plant is the mechanical part of the drive at frozen wear D = D̄·Dmax: input the
motor current I [A], output the wheel speed ω2 [rad/s] (eqs. 4-5 with α = α(D)).
The controller is C(s) = kp + ki/s acting on the speed error. Your design passes on
specifications, not on particular gains (see README.md).
"""

import numpy as np


def plant_state_space(dbar, params):
    """(A, B, C, D) of the plant I → ω2 at D̄ (already written for you)."""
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


def design_pi(dbar, params):
    """Return (kp [A·s/rad], ki [A/rad]) for the drive worn to ``dbar``.

    Idea: the plant has a slow and a fast real pole. Put the PI zero ki/kp on the slow
    pole, then choose kp for a well-damped second-order closed loop.
    """
    # TODO
    kp = 1.0
    ki = 0.0
    return kp, ki

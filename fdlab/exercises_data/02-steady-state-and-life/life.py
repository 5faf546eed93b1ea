"""Exercise 02: the quasi-steady speeds and the quasi-steady life.

Fill in every TODO, then run ``fdlab check 02-steady-state-and-life``.
``params`` is an ``fdlab.params.DriveParams`` (``params.B1``, ``params.wear.b``,
``params.wear.m``, ``params.alpha(D)``, ``params.d_max``, ...).
"""

# Scaffolding: some names below are for you to use.
# ruff: noqa: F401, F841

import numpy as np


def steady_speeds(current, alpha, params):
    """Speeds (ω1*, ω2*) [rad/s] where dω1/dt = dω2/dt = 0 at a frozen α.

    Set eqs. 4 and 5 to zero: a 2×2 linear system in (ω1, ω2).
    """
    # TODO: build the 2×2 system and solve it (np.linalg.solve, or by hand)
    w1 = 0.0
    w2 = 0.0
    return w1, w2


def steady_slip(current, alpha, params):
    """Slip speed Δv* = r1·ω1* − r2·ω2* [m/s] at the quasi-steady state."""
    # TODO
    return 0.0


def quasi_steady_life_h(current, params, threshold=0.99):
    """Time [h] for D̄ to grow from 0 to ``threshold`` under a constant ``current``.

    In the smooth stage the mechanics are quasi-steady, so dD/dt = c·α(D)·Δv*(α(D))²
    depends on D alone: the life is the integral of dD / (dD/dt) from 0 to
    threshold·Dmax (scipy.integrate.quad does it).
    """
    # TODO
    return 0.0


# Written question (graded by your teacher, not by fdlab check): see README.md.
ANSWER_SHARP_STAGES = """
"""

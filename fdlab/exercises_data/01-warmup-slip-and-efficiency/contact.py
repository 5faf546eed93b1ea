"""Exercise 01 (warm-up): the slip speed, the contact force and the transmission efficiency.

Fill in every TODO, then run ``fdlab check 01-warmup``.
``params`` is an ``fdlab.params.DriveParams``: ``params.r1``, ``params.r2`` [m] and
``params.alpha(D)``, the contact coefficient α(D) [N·s/m] of eq. 15. Every function must
work on numbers and on numpy arrays of the same shape (one value per element).
"""

# Scaffolding: some names below are for you to use.
# ruff: noqa: F401, F841

import numpy as np


def slip_speed(omega_motor, omega_wheel, params):
    """Slip speed Δv = v1 − v2 [m/s] of the roller (v1) over the wheel (v2), eq. 1.

    ``omega_motor`` is ω1, ``omega_wheel`` is ω2 [rad/s].
    """
    # TODO: the surface speeds are v1 = r1·ω1 and v2 = r2·ω2
    return np.zeros_like(np.asarray(omega_motor, dtype=float))


def contact_force(omega_motor, omega_wheel, deterioration, params):
    """Contact force Fc = α(D)·Δv [N] (eq. 1); ``deterioration`` is D [–]."""
    # TODO
    return np.zeros_like(np.asarray(omega_motor, dtype=float))


def efficiency(omega_motor, omega_wheel, params):
    """Transmission efficiency η = PL*/PL [–] (eqs. 10-11): the power the wheel receives
    over the power the roller gives. ω1 > 0 in every call."""
    # TODO: write PL = Fc·r1·ω1 and PL* = Fc·r2·ω2 and simplify: Fc cancels
    return np.ones_like(np.asarray(omega_motor, dtype=float))


def contact_loss_share(omega_motor, omega_wheel, deterioration, params):
    """The share Pc/PL [–] of the roller's power that the contact dissipates.

    Compute it from the powers: Pc = α·Δv² (eq. 9) and PL = Fc·r1·ω1 (eq. 6).
    """
    # TODO
    return np.zeros_like(np.asarray(omega_motor, dtype=float))


# Written question (graded by your teacher, not by fdlab check): see README.md.
ANSWER_EFFICIENCY = """
"""

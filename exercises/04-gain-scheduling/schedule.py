"""Exercise 04: a PI speed loop whose gains follow the wear (gain scheduling).

Fill in every TODO, then run ``fdlab check 04-gain``.

The plant is the drive's mechanics at frozen wear D = D̄·Dmax: input the motor current I
[A], output the wheel's cruise speed v2 = r2·ω2 [m/s] (eqs. 4-5 with α = α(D), linear in
(ω1, ω2)). The controller is C(s) = kp·(1 + 1/(ti·s)) on the speed error, kp in A/(m/s),
ti in s. Use python-control (``import control as ct``): ``ct.ss``, ``ct.tf``,
``ct.margin``, ``ct.frequency_response``.
"""

# Scaffolding: some names below are for you to use.
# ruff: noqa: F401, F841

import math

import control as ct
import numpy as np

CROSSOVER = 2.0  # the crossover the schedule must hold at every wear level [rad/s]


def plant_poles(dbar, params):
    """The two poles [1/s] of the plant I → v2 at D̄ (real, negative)."""
    # TODO: build A of eqs. 4-5 at α(D̄·Dmax) and take its eigenvalues
    return np.zeros(2)


def phase_margin(kp, ti, dbar, params):
    """The phase margin [deg] of the loop C·G at D̄ (continuous time)."""
    # TODO
    return 0.0


def crossover(kp, ti, dbar, params):
    """The gain-crossover frequency [rad/s] of the loop C·G at D̄ (|C·G| = 1)."""
    # TODO
    return 0.0


def scheduled_gains(dbar, params):
    """(kp, ti) for the drive worn to D̄: the PI zero on the plant's slow pole at this D̄,
    and kp such that the crossover is CROSSOVER."""
    # TODO
    return 1.0, 1.0


# Written question (graded by your teacher, not by fdlab check): see README.md.
ANSWER_SCHEDULE = """
"""

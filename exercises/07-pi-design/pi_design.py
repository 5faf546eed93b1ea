"""Exercise 07a: a PI wheel-speed controller that meets its specifications.

Fill in the TODO, then run ``fdlab check 07-pi-design``.

The loop of notebook 07: the controller reads the wheel's cruise speed v2 = r2·ω2 [m/s]
every DT = 0.01 s (100 Hz), and sets the motor current I [A], held constant over the
sample (zero-order hold), between 0 and I_MAX = 25 A. Its law is a PI with setpoint
weight 0 (bumpless: a reference step never kicks the current):

    u_k = −kp·v2_k + x_k,    x_{k+1} = x_k + DT·(kp/ti)·(r − v2_k)

with kp in A/(m/s) and the integral time ti in s. The plant is the drive's mechanics at
frozen wear D = D̄·Dmax (eqs. 4-5 with α = α(D)), written for you below. Your design is
judged by specifications along the wear path, not by its gains (see README.md).
"""

# Scaffolding: some names below are for you to use.
# ruff: noqa: F401, F841

import math

import control as ct
import numpy as np

DT = 0.01  # controller sample interval [s]
I_MAX = 25.0  # current limit [A]


def plant_state_space(dbar, params):
    """(A, B, C, D) of the continuous plant I → v2 at D̄ (already written for you)."""
    p = params
    a = float(p.alpha(dbar * p.d_max))
    A = np.array(
        [
            [-(p.B1 + a * p.r1**2) / p.J1, a * p.r1 * p.r2 / p.J1],
            [a * p.r1 * p.r2 / p.J2, -(p.B2 + a * p.r2**2) / p.J2],
        ]
    )
    B = np.array([[p.Km / p.J1], [0.0]])
    C = np.array([[0.0, p.r2]])
    D = np.array([[0.0]])
    return A, B, C, D


def design_pi(params):
    """Return (kp [A/(m/s)], ti [s]) for the new drive (D̄ = 0)."""
    # TODO
    kp = 1.0
    ti = 0.0
    return kp, ti


# Written question (graded by your teacher, not by fdlab check): see README.md.
ANSWER_CROSSOVER = """
"""

"""Reference solution of exercise 07a: notebook 07's design (the self-test checks that it passes).

The PI zero on the slow pole of the new drive, the gain for a 2 rad/s crossover.
"""

import control as ct
import numpy as np

DT = 0.01
I_MAX = 25.0
CROSSOVER = 2.0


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
    C = np.array([[0.0, p.r2]])
    D = np.array([[0.0]])
    return A, B, C, D


def design_pi(params):
    g = ct.ss(*plant_state_space(0.0, params))
    ti = 1.0 / float(np.min(np.abs(g.poles().real)))
    magnitude = abs(complex(np.squeeze(ct.frequency_response(g, [CROSSOVER]).complex)))
    kp = 1.0 / (abs(1.0 + 1.0 / (ti * 1j * CROSSOVER)) * magnitude)
    return kp, ti


ANSWER_CROSSOVER = """
A crossover of 1 rad/s is robust and quiet but slow: the start settles too late. 2 rad/s
meets everything: the margin of the sampled loop stays above 45° up to D̄ = 0.9, the start
settles in time without overshoot and stays below the current limit, and the noise adds
little wear. 4 and 8 rad/s settle faster but fail the noise specification (8 rad/s by far).
The reason: the encoder noise on the measured v2 reaches the current through kp, the
current moves the slip, and the wear rate c·α·Δv² is quadratic in the slip, so a zero-mean
fluctuation δ adds c·α·E[δ²] on average. Its variance grows about as kp², i.e. as the
square of the crossover: a fast loop turns sensor noise into wear. The specification caps
that extra wear at a few per cent of the steady wear, which sets an upper limit on the
crossover that the settling specification bounds from below.
"""

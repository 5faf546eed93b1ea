"""Exercise 08 (capstone): a logged unit, from its α̂ track to a derating that meets a
life target.

Fill in the TODOs, then run ``fdlab check 08-capstone-logged-unit``. The written
question is at the end of the file.
"""

# Scaffolding: some names below are for you to use.
# ruff: noqa: F401, F841

import numpy as np
from scipy import optimize

from fdlab import inputs
from fdlab.simulation import simulate

THRESHOLD = 0.99  # failure: D̄ = 1 − α/b reaches 0.99
START_S = 2.0  # each α̂ of the track is the filter's estimate 2 s after a switch-on [s]


def cycle_energy(alpha, amplitude, t_high, t_low, params):
    """The contact energy ∫Pc dt [J] of one square cycle (``amplitude`` [A] for ``t_high``
    [s], then 0 A for ``t_low`` [s]) from rest, at the contact coefficient ``alpha``
    [N·s/m] held fixed.
    """
    # TODO
    return 0.0


def fit_wear_law(t_s, alpha_hat, sigma, amplitude, t_high, t_low, params):
    """``(b [N·s/m], m·c [N·s/m per J])`` of the logged unit, from its track: α̂ ± σ at
    the instants ``t_s`` [s] (one per start-up, ``START_S`` after it) of a log of square
    cycles, from new. ``params`` holds the drive's mechanics (Table 3); its wear law is
    not this unit's.
    """
    # TODO
    return 10.0, 0.01


def rul_h(b, mc, alpha_now, amplitude, t_high, t_low, params):
    """The remaining useful life [h] of a unit with wear law (b, m·c) and contact
    coefficient ``alpha_now`` at the start of a cycle, under square cycles from now on,
    until D̄ reaches THRESHOLD.
    """
    # TODO
    return 0.0


def derated_amplitude(t_s, alpha_hat, sigma, t_high, t_low, target_h, params):
    """The amplitude [A] of the square cycles (same t_high, t_low) that lets the logged
    unit live ``target_h`` more hours after its log, which ran at 20 A and ended at the
    end of the cycle of its last α̂.
    """
    # TODO
    return 20.0


ANSWER_IDENTIFIABILITY = """
"""

"""Reference solution of exercise 07b (the self-test checks that it passes)."""

import math

from fdlab import inputs
from fdlab.simulation import simulate


def derated_current(target_life_h, params):
    i_ref = 20.0
    life_ref = simulate(inputs.step(i_ref), params).failure_time_h
    current = i_ref * math.sqrt(life_ref / target_life_h)
    # one correction for the sharp stage at the start (not exactly 1/I²)
    life = simulate(inputs.step(current), params).failure_time_h
    return current * math.sqrt(life / target_life_h) * 0.998

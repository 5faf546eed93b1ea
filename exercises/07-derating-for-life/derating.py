"""Exercise 07b: derate the current so that the drive meets a life target.

Fill in the TODO, then run ``fdlab check 07-derating-for-life``.
"""

# Scaffolding: some names below are for you to use.
# ruff: noqa: F401, F841

from fdlab import inputs
from fdlab.simulation import simulate


def derated_current(target_life_h, params):
    """A constant current [A] whose life (first D̄ ≥ 0.99 from rest) is the target.

    It passes when the full simulation, ``simulate(inputs.step(I), params)``, lives at
    least ``target_life_h`` and at most 3 % longer (over-derating wastes performance).
    """
    # TODO
    return 20.0

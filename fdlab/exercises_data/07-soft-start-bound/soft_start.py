"""Exercise 07 (soft-start bound): the least wear a start can cost, against simulation.

Fill in the TODOs, then run ``fdlab check 07-soft-start-bound``.
"""

# Scaffolding: some names below are for you to use.
# ruff: noqa: F401, F841

from fdlab import inputs
from fdlab.simulation import simulate

SETTLE_S = 10.0  # a start is judged over its ramp and the 10 s after it [s]


def wear_bound(delta_omega, duration, alpha, params):
    """The lower bound [–] on the wear of changing the wheel speed from rest by
    ``delta_omega`` [rad/s] within ``duration`` [s], with ``alpha`` [N·s/m] the contact
    coefficient at the start (it only falls during the start): the bound of notebook 07,
    from eqs. 5 and 14.
    """
    # TODO
    return 0.0


def shortest_start(delta_omega, max_wear, alpha, params):
    """The shortest ``duration`` [s] for which ``wear_bound`` allows ``max_wear`` [–]."""
    # TODO
    return 0.0


def start_wear(current, t_rise, duration, deterioration, params):
    """``(ΔD [–], ω2 [rad/s])`` of a start simulated over [0, ``duration``] s: from rest at
    the deterioration ``deterioration``, the current ramped from 0 to ``current`` [A] over
    ``t_rise`` [s] (``inputs.ramp``), then held. ΔD is the wear of the interval, ω2 the
    wheel speed at its end.
    """
    # TODO
    return 0.0, 0.0


def soft_start_time(current, max_wear, deterioration, params):
    """The ramp time ``t_rise`` [s] of the fastest start (from rest at ``deterioration``, a
    ramp to ``current``) whose simulated wear over [0, t_rise + SETTLE_S] is at most
    ``max_wear`` [–].
    """
    # TODO
    return 0.0

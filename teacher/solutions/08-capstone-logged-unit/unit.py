"""Reference solution of exercise 08 (capstone) (the self-test checks that it passes)."""

import numpy as np
from scipy import optimize

from fdlab import inputs
from fdlab.simulation import simulate

THRESHOLD = 0.99  # failure: D̄ = 1 − α/b reaches 0.99
START_S = 2.0  # each α̂ of the track is the filter's estimate 2 s after a switch-on [s]
TINY_C = 1e-9  # a wear factor so small that α stays frozen over a cycle [1/J]


def cycle_energy(alpha, amplitude, t_high, t_low, params):
    frozen = params.with_values(b=float(alpha), m=1e-3, c=TINY_C)
    run = simulate(
        inputs.square(amplitude, t_high, t_low),
        frozen,
        t_end=t_high + t_low,
        rtol=1e-8,
        atol=(1e-8, 1e-9, 1e-3 * TINY_C),
    )
    return run.deterioration[-1] / TINY_C


def _energy_map(amplitude, t_high, t_low, params, top):
    """E(α) of a cycle on a grid from 0.5 % to 100 % of ``top`` [J], interpolated in log-log."""
    grid = top * np.geomspace(0.005, 1.0, 9)
    energy = np.array([cycle_energy(a, amplitude, t_high, t_low, params) for a in grid])
    return lambda a: np.exp(np.interp(np.log(a), np.log(grid), np.log(energy)))


def _next(a, mc, energy):
    """α one cycle later: a midpoint step of dα/dcycle = −mc·E(α) (α falls within a cycle)."""
    return a - mc * energy(np.maximum(a - 0.5 * mc * energy(a), 1e-6 * a))


def _cycles(alpha0, mc, energy, n):
    """α at the start of cycles 0..n−1, from α0 at the start of the first."""
    out = np.empty(n)
    a = alpha0
    for k in range(n):
        out[k] = a
        a = _next(a, mc, energy)
    return out


def fit_wear_law(t_s, alpha_hat, sigma, amplitude, t_high, t_low, params):
    t_s, alpha_hat, sigma = (np.asarray(x, dtype=float) for x in (t_s, alpha_hat, sigma))
    period = t_high + t_low
    cycle = np.rint((t_s - START_S) / period).astype(int)  # the start-up each α̂ follows
    top = 1.2 * alpha_hat.max()
    energy = _energy_map(amplitude, t_high, t_low, params, top)
    # the wear of the first 2 s of a cycle (its start-up), as a share of the cycle's
    grid = top * np.geomspace(0.3, 1.0, 3)
    share = np.mean(
        [cycle_energy(a, amplitude, START_S, 1e-3, params) / energy(a) for a in grid]
    )  # 2 s on, then a negligible 1 ms off: the start-up alone

    def residuals(x):
        b, mc = x
        before = _cycles(b, mc, energy, cycle.max() + 1)[cycle]
        return (before - share * mc * energy(before) - alpha_hat) / sigma

    fit = optimize.least_squares(residuals, (alpha_hat[0], 0.01), x_scale=(1.0, 0.01))
    b, mc = fit.x
    return float(b), float(mc)


def rul_h(b, mc, alpha_now, amplitude, t_high, t_low, params, energy=None):
    if energy is None:
        energy = _energy_map(amplitude, t_high, t_low, params, 1.05 * alpha_now)
    a, n = float(alpha_now), 0
    fail = (1.0 - THRESHOLD) * b
    while True:
        nxt = _next(a, mc, energy)
        if nxt <= fail:  # fails in this cycle: interpolate within it
            return (n + (a - fail) / (a - nxt)) * (t_high + t_low) / 3600.0
        a, n = nxt, n + 1


def derated_amplitude(t_s, alpha_hat, sigma, t_high, t_low, target_h, params):
    b, mc = fit_wear_law(t_s, alpha_hat, sigma, 20.0, t_high, t_low, params)
    period = t_high + t_low
    n_logged = int(np.rint((np.max(t_s) - START_S) / period)) + 1  # the log ends a cycle
    energy = _energy_map(20.0, t_high, t_low, params, 1.2 * b)
    alpha_now = float(_next(_cycles(b, mc, energy, n_logged)[-1], mc, energy))
    life_20 = rul_h(b, mc, alpha_now, 20.0, t_high, t_low, params, energy)
    # the contact energy of a cycle scales as I² (slip ∝ I), so the RUL as 1/I²;
    # aim 4 % above the target to cover the fit's error
    return float(20.0 * np.sqrt(life_20 / (1.04 * target_h)))


ANSWER_IDENTIFIABILITY = """
The speeds see the contact only through α (eqs. 4-5), and α changes as dα/dt = −m·Ḋ =
−m·c·α·Δv² (eqs. 12-14): the data fix b (the α of the new unit) and the product m·c, and
any pair (m, c) with that product gives the same speeds. So for this unit I can state α,
D̄ = 1 − α/b (the normalised deterioration), the RUL and the effect of a derating, which all
depend on b and m·c only, but not D itself: D = (b − α)/m needs m. To separate m and c one
must measure D or the contact energy independently, e.g. the worn depth or mass of the
surfaces at an inspection, or the heat dissipated in the contact, next to the speeds.
"""

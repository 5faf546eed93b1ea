"""Reference solution of exercise 07 (soft-start bound) (the self-test checks that it passes)."""

from fdlab import inputs
from fdlab.simulation import simulate

SETTLE_S = 10.0  # a start is judged over its ramp and the 10 s after it [s]


def wear_bound(delta_omega, duration, alpha, params):
    impulse = params.J2 * delta_omega / params.r2  # ∫Fc dt ≥ J2·Δω/r2 (eq. 5, B2·ω2 ≥ 0)
    return params.c * impulse**2 / (alpha * duration)  # Cauchy-Schwarz: ∫Fc² ≥ (∫Fc)²/T


def shortest_start(delta_omega, max_wear, alpha, params):
    impulse = params.J2 * delta_omega / params.r2
    return params.c * impulse**2 / (alpha * max_wear)


def start_wear(current, t_rise, duration, deterioration, params):
    run = simulate(
        inputs.ramp(current, t_rise),
        params,
        t_end=duration,
        initial_state=(0.0, 0.0, deterioration),
        rtol=1e-9,
        atol=(1e-9, 1e-10, 1e-9),
    )
    return run.deterioration[-1] - deterioration, run.omega_wheel[-1]


def soft_start_time(current, max_wear, deterioration, params):
    # the bound (over the ramp and the settling time) gives a first guess; the simulated
    # start wears more than its bound: bracket and bisect on the simulated wear
    def wear(t_rise):
        return start_wear(current, t_rise, t_rise + SETTLE_S, deterioration, params)[0]

    alpha = params.alpha(deterioration)
    w2_final = start_wear(current, 1.0, 60.0, deterioration, params)[1]
    guess = shortest_start(w2_final, max_wear, alpha, params)
    lo = max(guess - SETTLE_S, 0.01)
    while wear(lo) <= max_wear and lo > 1e-3:
        lo /= 2.0
    hi = max(2.0 * lo, guess)
    while wear(hi) > max_wear:
        lo, hi = hi, 2.0 * hi
    while hi / lo > 1.01:
        mid = (lo * hi) ** 0.5
        if wear(mid) > max_wear:
            lo = mid
        else:
            hi = mid
    return hi

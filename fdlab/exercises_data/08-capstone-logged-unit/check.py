"""Checks of exercise 08 (capstone), judged by specification: a unit with a random wear law
is simulated over a log of square cycles; its track α̂ ± σ (2 s after each switch-on, the
filter's σ of notebook 08) is what the student gets. The fit is judged against that unit's
wear law, the RUL and the derating against its own simulated future."""

import math

import numpy as np

from fdlab.checker import api

CYCLES = 12  # cycles in the log
START_S = 2.0  # each α̂ is the estimate 2 s after a switch-on [s]
REL_SIGMA = 0.0012  # the filter's σ of α̂, relative (notebook 08's track)
T_LOW = 600.0  # off time of a cycle [s]
TINY_C = 1e-9  # a wear factor that leaves α frozen over a cycle [1/J]
SLACK = 0.15  # the derated life may exceed the target by at most 15 %


_MEMO = {}  # simulations by their inputs: a class graded with one seed shares them


def _future_h(ref, p, amplitude, t_high, d_now):
    """Hours until D̄ = 0.99 from rest at ``d_now``, under square cycles of ``amplitude``."""
    key = ("future", p, amplitude, t_high, d_now)
    if key not in _MEMO:
        run = ref.simulate(ref.square(amplitude, t_high, T_LOW), p, initial_state=(0.0, 0.0, d_now))
        _MEMO[key] = math.inf if run.failure_time_h is None else run.failure_time_h
    return _MEMO[key]


def _energy(ref, alpha, amplitude, t_high):
    key = ("energy", alpha, amplitude, t_high)
    if key not in _MEMO:
        _MEMO[key] = _cycle_energy(ref, alpha, amplitude, t_high)
    return _MEMO[key]


def _cycle_energy(ref, alpha, amplitude, t_high):
    frozen = ref.PAPER.with_values(b=alpha, m=1e-3, c=TINY_C)
    run = ref.simulate(
        ref.square(amplitude, t_high, T_LOW),
        frozen,
        t_end=t_high + T_LOW,
        rtol=1e-8,
        atol=(1e-8, 1e-9, 1e-3 * TINY_C),
    )
    return run.deterioration[-1] / TINY_C


def probe(rng, ref):
    b, mc = float(rng.uniform(9.0, 11.0)), float(rng.uniform(0.008, 0.016))
    unit = ref.PAPER.with_values(b=b, m=mc, c=1.0)  # D in joules: only b and m·c matter
    t_high = float(rng.uniform(3000.0, 6000.0))
    period = t_high + T_LOW
    log = ref.simulate(ref.square(20.0, t_high, T_LOW), unit, t_end=CYCLES * period)
    t_s = np.arange(CYCLES) * period + START_S
    alpha = np.asarray(unit.alpha(np.interp(t_s, log.t, log.deterioration)), dtype=float)
    sigma = REL_SIGMA * alpha
    alpha_hat = alpha + sigma * rng.standard_normal(CYCLES)
    d_end = float(log.deterioration[-1])
    alpha_end = float(unit.alpha(d_end))
    life_20 = _future_h(ref, unit, 20.0, t_high, d_end)
    target = float(life_20 * rng.uniform(1.3, 2.0))
    paper = api.params_token(ref.PAPER)
    calls = [
        api.Call(
            f"energy{k}",
            "cycle_energy",
            (a, amp, t_high, T_LOW, paper),
            meta=(a, amp, t_high),
        )
        for k, (a, amp) in enumerate(
            (float(rng.uniform(1.0, 11.0)), float(rng.uniform(15.0, 25.0))) for _ in range(2)
        )
    ]
    calls += [
        api.Call(
            "fit", "fit_wear_law", (t_s, alpha_hat, sigma, 20.0, t_high, T_LOW, paper), meta=(b, mc)
        ),
        api.Call("rul", "rul_h", (b, mc, alpha_end, 20.0, t_high, T_LOW, paper), meta=life_20),
        api.Call(
            "derate",
            "derated_amplitude",
            (t_s, alpha_hat, sigma, t_high, T_LOW, target, paper),
            meta=(unit, t_high, d_end, target),
        ),
    ]
    return calls


def evaluate(calls, results, ref):
    by = {c.key: c for c in calls}

    def energy():
        for k in range(2):
            alpha, amplitude, t_high = by[f"energy{k}"].meta
            want = _energy(ref, alpha, amplitude, t_high)
            api.close(results.value(f"energy{k}"), want, rtol=1e-2, what="cycle_energy()")
        return True

    def fitted(index, rtol, what):
        def test():
            got = api.as_array(results.value("fit"), (2,), "fit_wear_law()")
            api.close(got[index], by["fit"].meta[index], rtol=rtol, what=what)
            return True

        return test

    def rul():
        api.close(results.value("rul"), by["rul"].meta, rtol=0.05, what="rul_h()")
        return True

    cache = {}

    def ratio():
        if not cache:
            unit, t_high, d_end, target = by["derate"].meta
            amplitude = float(api.as_array(results.value("derate"), (), "derated_amplitude()"))
            if not (math.isfinite(amplitude) and 0.0 < amplitude <= 20.0):
                raise api.Mismatch("the amplitude must be a number in (0, 20] A")
            cache["r"] = _future_h(ref, unit, amplitude, t_high, d_end) / target
        return cache["r"]

    def reaches():
        return True if ratio() >= 1.0 else "the unit fails before the target"

    def not_wasteful():
        if ratio() < 1.0:
            return "first reach the target"
        return True if ratio() <= 1.0 + SLACK else "the unit is derated more than it needs"

    return [
        api.check(
            "cycle_energy: the contact energy of one cycle at a frozen α, rtol 1e-2",
            2,
            results,
            energy,
            "the cycle's contact energy is off: simulate one cycle from rest with the wear "
            "switched (almost) off, so that α stays fixed, and integrate Pc = α·Δv²",
        ),
        api.check(
            "fit_wear_law: b within 0.5 % of the unit's",
            2,
            results,
            fitted(0, 5e-3, "b"),
            "b is off: it is the α of the new unit, before the first start-up wore it",
        ),
        api.check(
            "fit_wear_law: m·c within 5 % of the unit's",
            2,
            results,
            fitted(1, 5e-2, "m·c"),
            "m·c is off: α falls by m·c times the contact energy of each cycle (eqs. 12-14)",
        ),
        api.check(
            "rul_h: within 5 % of the unit's simulated future (given its true b, m·c, α)",
            2,
            results,
            rul,
            "the remaining life is off: the wear of a cycle grows as α falls; step from "
            "cycle to cycle rather than extrapolating the first cycle's wear",
        ),
        api.check(
            "derated_amplitude: the unit's simulated future reaches the target",
            3,
            results,
            reaches,
            "the amplitude is too high: the unit wears out before the target",
        ),
        api.check(
            f"derated_amplitude: and exceeds it by at most {SLACK:.0%}",
            2,
            results,
            not_wasteful,
            "the amplitude is lower than it needs to be: the contact energy of a cycle "
            "scales about as the square of the current",
        ),
    ]

"""Checks of exercise 07 (soft-start bound): the bound and its inverse against the formula
of the drive's parameters, the simulated start against fdlab's simulation, the bound
against the student's own starts, and the soft start judged by simulation."""

import math

import numpy as np

from fdlab.checker import api
from fdlab.checker.cases import random_params

SETTLE_S = 10.0  # a start is judged over its ramp and the 10 s after it [s]
SLOWER = 0.95  # a start 5 % faster than the answer must wear more than allowed


def _bound(delta_omega, duration, alpha, p):
    return p.c * (p.J2 * delta_omega / p.r2) ** 2 / (alpha * duration)


_RUNS = {}  # simulated starts by their inputs: a class graded with one seed shares them


def _simulate(ref, current, t_rise, duration, deterioration, p):
    key = (current, t_rise, duration, deterioration, p)
    if key not in _RUNS:
        _RUNS[key] = _run(ref, current, t_rise, duration, deterioration, p)
    return _RUNS[key]


def _run(ref, current, t_rise, duration, deterioration, p):
    run = ref.simulate(
        ref.ramp(current, t_rise),
        p,
        t_end=duration,
        initial_state=(0.0, 0.0, deterioration),
        rtol=1e-9,
        atol=(1e-9, 1e-10, 1e-9),
    )
    return run.deterioration[-1] - deterioration, run.omega_wheel[-1]


def probe(rng, ref):
    calls = []
    p = random_params(rng, spread=0.2)
    cases = [(p, float(rng.uniform(1, 25)), float(rng.uniform(0.1, 100))) for _ in range(8)]
    for k, (q, dw, t) in enumerate(cases):
        alpha = float(q.alpha0 * rng.uniform(0.1, 1.0))
        calls.append(
            api.Call(
                f"bound{k}",
                "wear_bound",
                (dw, t, alpha, api.params_token(q)),
                meta=(q, dw, t, alpha),
            )
        )
        wear = float(rng.uniform(0.05, 5.0))
        calls.append(
            api.Call(
                f"short{k}",
                "shortest_start",
                (dw, wear, alpha, api.params_token(q)),
                meta=(q, dw, wear, alpha),
            )
        )
    for k in range(3):
        q = ref.PAPER if k == 0 else p
        start = (
            float(rng.uniform(15, 25)),  # current [A]
            float(10 ** rng.uniform(-2, 1.7)),  # ramp time: a hard to a soft start [s]
            float(rng.uniform(2, 20)),  # the time after the ramp [s]
            float(rng.uniform(0, 0.5) * q.d_max),  # the deterioration at the start
        )
        current, t_rise, after, d0 = start
        calls.append(
            api.Call(
                f"start{k}",
                "start_wear",
                (current, t_rise, t_rise + after, d0, api.params_token(q)),
                meta=(q, current, t_rise, t_rise + after, d0),
            )
        )
    for k in range(2):
        q = ref.PAPER if k == 0 else p
        soft = (
            float(rng.uniform(15, 25)),
            float(rng.uniform(0.3, 1.0)),
            float(rng.uniform(0, 0.4) * q.d_max),
        )
        calls.append(
            api.Call(
                f"soft{k}",
                "soft_start_time",
                (*soft, api.params_token(q)),
                meta=(q, *soft),
            )
        )
    return calls


def evaluate(calls, results, ref):
    by = {c.key: c for c in calls}

    def bound():
        for k in range(8):
            q, dw, t, alpha = by[f"bound{k}"].meta
            api.close(
                results.value(f"bound{k}"), _bound(dw, t, alpha, q), rtol=1e-9, what="wear_bound()"
            )
        return True

    def shortest():
        for k in range(8):
            q, dw, wear, alpha = by[f"short{k}"].meta
            want = q.c * (q.J2 * dw / q.r2) ** 2 / (alpha * wear)
            api.close(results.value(f"short{k}"), want, rtol=1e-9, what="shortest_start()")
        return True

    def starts():
        for k in range(3):
            q, current, t_rise, duration, d0 = by[f"start{k}"].meta
            got = api.as_array(results.value(f"start{k}"), (2,), "start_wear()")
            want = np.array(_simulate(ref, current, t_rise, duration, d0, q))
            api.close(got, want, rtol=1e-4, what="(ΔD, ω2)")
        return True

    def bound_holds():
        for k in range(3):
            q, current, t_rise, duration, d0 = by[f"start{k}"].meta
            wear, w2 = api.as_array(results.value(f"start{k}"), (2,), "start_wear()")
            floor = _bound(w2, duration, float(q.alpha(d0)), q)
            if not wear >= floor > 0.0:
                return "a simulated start wears less than its bound"
        return True

    cache = {}

    def judged(k):
        if k not in cache:
            q, current, max_wear, d0 = by[f"soft{k}"].meta
            t = float(api.as_array(results.value(f"soft{k}"), (), "soft_start_time()"))
            if not (math.isfinite(t) and 0.0 < t <= 1e4):
                raise api.Mismatch("the ramp time must be a number in (0, 10⁴] s")
            wear = _simulate(ref, current, t, t + SETTLE_S, d0, q)[0]
            faster = _simulate(ref, current, SLOWER * t, SLOWER * t + SETTLE_S, d0, q)[0]
            cache[k] = (wear <= max_wear, faster > max_wear)
        return cache[k]

    def within():
        bad = sum(not judged(k)[0] for k in range(2))
        return True if bad == 0 else f"{bad} of 2 starts wear more than allowed"

    def fastest():
        if not all(judged(k)[0] for k in range(2)):
            return "first keep the wear within the allowance"
        slow = sum(not judged(k)[1] for k in range(2))
        return True if slow == 0 else f"{slow} of 2 starts are slower than they need to be"

    return [
        api.check(
            "wear_bound: c·(J2·Δω/r2)²/(α·T), rtol 1e-9",
            2,
            results,
            bound,
            "the bound is off: the contact must deliver at least the impulse J2·Δω/r2 (eq. 5), "
            "and Cauchy-Schwarz bounds ∫Fc² dt from below by (∫Fc dt)²/T",
        ),
        api.check(
            "shortest_start: the bound solved for T, rtol 1e-9",
            1,
            results,
            shortest,
            "the shortest start is off: solve wear_bound(Δω, T, α) = max_wear for T",
        ),
        api.check(
            "start_wear: (ΔD, ω2) of a simulated ramp start, rtol 1e-4",
            2,
            results,
            starts,
            "the simulated start differs: start from rest at (0, 0, D), ramp with "
            "inputs.ramp(current, t_rise), and tighten the solver's tolerances",
        ),
        api.check(
            "the bound holds on your own simulated starts",
            1,
            results,
            bound_holds,
            "a start wore less than wear_bound allows: the bound or the start is wrong",
        ),
        api.check(
            f"soft_start_time: the simulated start over the ramp and {SETTLE_S:g} s wears "
            "at most max_wear",
            2,
            results,
            within,
            "the start is too fast: it wears more than allowed (the bound is a lower limit)",
        ),
        api.check(
            f"soft_start_time: a start {1 - SLOWER:.0%} faster would wear too much",
            2,
            results,
            fastest,
            "the start is slower than it needs to be: search the ramp time by simulation, "
            "starting from the bound's shortest time",
        ),
    ]

"""Checks of exercise 02 against fdlab's steady state, a closed-form quasi-steady life and
the full nonlinear simulation."""

import math

import numpy as np

from fdlab.checker import api
from fdlab.checker.cases import random_current, random_params

N = 10


def closed_form_life_h(current, p, threshold):
    """∫ dα / (m·c·α·Δv*(α)²) from α(threshold) to b, with Δv* = Km·I·r1·B2 / (P + α·S)."""
    P = p.B1 * p.B2
    S = p.B1 * p.r2**2 + p.B2 * p.r1**2
    K = p.Km * current * p.r1 * p.B2
    b, m = p.wear.b, p.wear.m
    a_th = b * (1.0 - threshold)
    integral = P**2 * math.log(b / a_th) + 2 * P * S * (b - a_th) + S**2 / 2 * (b**2 - a_th**2)
    return integral / (m * p.c * K**2) / 3600.0


def probe(rng, ref):
    calls = []
    for k in range(N):
        p = random_params(rng)
        i = random_current(rng) + 1.0
        alpha = float(rng.uniform(0.02, 1.0) * p.alpha0)
        th = float(rng.uniform(0.5, 0.99))
        calls.append(
            api.Call(f"ss{k}", "steady_speeds", (i, alpha, api.params_token(p)), meta=(i, alpha, p))
        )
        calls.append(
            api.Call(f"slip{k}", "steady_slip", (i, alpha, api.params_token(p)), meta=(i, alpha, p))
        )
        if k < 4:
            calls.append(
                api.Call(
                    f"life{k}",
                    "quasi_steady_life_h",
                    (i, api.params_token(p)),
                    {"threshold": th},
                    meta=(i, p, th),
                )
            )
    for i in (10.0, 20.0):
        calls.append(
            api.Call(
                f"paper{i:g}",
                "quasi_steady_life_h",
                (i, api.params_token(ref.PAPER)),
                meta=(i, ref.PAPER, 0.99),
            )
        )
    return calls


def evaluate(calls, results, ref):
    meta = {c.key: c.meta for c in calls}

    def speeds():
        got = [api.as_array(results.value(f"ss{k}"), (2,), "steady_speeds()") for k in range(N)]
        want = [np.array(ref.steady_state(*meta[f"ss{k}"])) for k in range(N)]
        api.close(got, want, rtol=1e-9, what="(ω1*, ω2*)")

    def slip():
        got = [
            float(api.as_array(results.value(f"slip{k}"), (), "steady_slip()")) for k in range(N)
        ]
        want = []
        for k in range(N):
            i, a, p = meta[f"slip{k}"]
            w1, w2 = ref.steady_state(i, a, p)
            want.append(float(p.r1 * w1 - p.r2 * w2))
        api.close(got, want, rtol=1e-8, what="Δv*")

    def life():
        keys = [c.key for c in calls if c.key.startswith("life")]
        got = [float(api.as_array(results.value(k), (), "quasi_steady_life_h()")) for k in keys]
        want = [closed_form_life_h(*meta[k]) for k in keys]
        api.close(got, want, rtol=1e-3, what="quasi-steady life")

    def against_simulation():
        got = float(api.as_array(results.value("paper20"), (), "quasi_steady_life_h()"))
        full = ref.simulate(ref.step(20.0), ref.PAPER).failure_time_h
        if not abs(got - full) <= 0.02 * full:
            return "differs from the full simulation by more than 2 %"
        return True

    def scaling():
        t10 = float(api.as_array(results.value("paper10"), (), "quasi_steady_life_h()"))
        t20 = float(api.as_array(results.value("paper20"), (), "quasi_steady_life_h()"))
        return bool(t20 > 0 and abs(t10 / t20 - 4.0) <= 4e-3)

    return [
        api.check(
            "steady_speeds matches eqs. 4-5 at rest (rtol 1e-9)",
            3,
            results,
            speeds,
            "(ω1*, ω2*) is off: with dω/dt = 0, eq. 4 reads Km·I = r1·α·Δv + B1·ω1 "
            "and eq. 5 reads r2·α·Δv = B2·ω2; expand Δv = r1·ω1 − r2·ω2",
        ),
        api.check(
            "steady_slip (rtol 1e-8)",
            1,
            results,
            slip,
            "Δv* is off: it is r1·ω1* − r2·ω2* of your steady speeds",
        ),
        api.check(
            "quasi_steady_life_h matches the reduced model (rtol 1e-3)",
            3,
            results,
            life,
            "the life is off: integrate dD / (c·α(D)·Δv*(α(D))²) from 0 to "
            "threshold·Dmax, and convert seconds to hours",
        ),
        api.check(
            "agrees with the full simulation (20 A step, paper drive) within 2 %",
            1,
            results,
            against_simulation,
            "far from the full nonlinear life: is dD/dt the quasi-steady rate?",
        ),
        api.check(
            "life(10 A) / life(20 A) follows from how Δv* scales with I (rtol 1e-3)",
            1,
            results,
            scaling,
            "the steady slip is proportional to I, so dD/dt ∝ I²",
        ),
    ]

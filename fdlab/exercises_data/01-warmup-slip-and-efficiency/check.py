"""Checks of the warm-up exercise against fdlab's slip speed, contact force and efficiency
(eqs. 1, 6, 9-11), on random drives and states, and one identity: Pc/PL = 1 − η."""

import numpy as np

from fdlab.checker import api
from fdlab.checker.cases import random_params, random_state

N = 8
RTOL = 1e-9


def _states(rng, p, n):
    """N states of one drive with ω1 > 0 (the efficiency is undefined at rest)."""
    x = np.array([random_state(rng, p) for _ in range(n)])
    x[:, 0] = np.maximum(x[:, 0], 1.0)
    return x


def probe(rng, ref):
    calls = []
    for k in range(N):
        p = random_params(rng)
        x = _states(rng, p, 5)
        w1, w2, d = x[:, 0], x[:, 1], x[:, 2]
        tp = api.params_token(p)
        if k == 0:  # one call with plain numbers
            w1, w2, d = float(w1[0]), float(w2[0]), float(d[0])
        meta = (w1, w2, d, p)
        calls += [
            api.Call(f"slip{k}", "slip_speed", (w1, w2, tp), meta=meta),
            api.Call(f"force{k}", "contact_force", (w1, w2, d, tp), meta=meta),
            api.Call(f"eta{k}", "efficiency", (w1, w2, tp), meta=meta),
            api.Call(f"share{k}", "contact_loss_share", (w1, w2, d, tp), meta=meta),
        ]
    return calls


def evaluate(calls, results, ref):
    meta = {c.key: c.meta for c in calls}

    def against(prefix, reference, what, atol):
        def test():
            for k in range(N):
                w1, w2, d, p = meta[f"{prefix}{k}"]
                want = np.asarray(reference(w1, w2, d, p), dtype=float)
                api.close(results.value(f"{prefix}{k}"), want, rtol=RTOL, atol=atol, what=what)

        return test

    def share_is_one_minus_eta():
        for k in range(N):
            eta = np.asarray(api.as_array(results.value(f"eta{k}"), what="efficiency()"))
            share = api.as_array(results.value(f"share{k}"), eta.shape, "contact_loss_share()")
            if np.all(share == 0.0):
                return "contact_loss_share() returns zeros"
            api.close(share, 1.0 - eta, rtol=1e-8, atol=1e-12, what="Pc/PL − (1 − η)")

    return [
        api.check(
            "slip_speed: Δv = r1·ω1 − r2·ω2 (eq. 1), rtol 1e-9",
            2,
            results,
            against("slip", lambda w1, w2, _d, p: ref.slip_speed(w1, w2, p), "Δv", 1e-12),
            "the slip speed is off: it is the roller's surface speed minus the wheel's",
        ),
        api.check(
            "contact_force: Fc = α(D)·Δv (eq. 1), rtol 1e-9",
            2,
            results,
            against("force", ref.contact_force, "Fc", 1e-12),
            "the contact force is off: α depends on the deterioration D (params.alpha(D))",
        ),
        api.check(
            "efficiency: η = PL*/PL (eqs. 10-11), rtol 1e-9",
            2,
            results,
            against("eta", lambda w1, w2, _d, p: ref.efficiency(w1, w2, p), "η", 1e-12),
            "the efficiency is off: it is the power the wheel receives over the power the "
            "roller gives",
        ),
        api.check(
            "consistency: your Pc/PL equals 1 − your η",
            1,
            results,
            share_is_one_minus_eta,
            "your contact-loss share and your efficiency disagree: Pc = PL − PL* (eq. 8)",
        ),
    ]

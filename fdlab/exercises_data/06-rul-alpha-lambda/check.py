"""Checks of exercise 06: the RUL against a closed-form quasi-steady life, the α-cone
(exact), and α-λ verdicts on prediction histories built to be clearly in or out."""

import math

import numpy as np

from fdlab.checker import api
from fdlab.checker.cases import random_current, random_params

N = 6


def rul_closed_form_h(dbar, current, p, threshold):
    """∫ dα/(m·c·α·Δv*²) between α(threshold) and α(dbar); Δv* = Km·I·r1·B2/(P + α·S)."""
    if dbar >= threshold:
        return 0.0
    P = p.B1 * p.B2
    S = p.B1 * p.r2**2 + p.B2 * p.r1**2
    K = p.Km * current * p.r1 * p.B2
    b = p.wear.b
    hi, lo = b * (1 - dbar), b * (1 - threshold)
    integral = P**2 * math.log(hi / lo) + 2 * P * S * (hi - lo) + S**2 / 2 * (hi**2 - lo**2)
    return integral / (p.wear.m * p.c * K**2) / 3600.0


def history(rng, inside, alpha, lam):
    """A prediction history whose error at t_λ is 0.5·α (inside) or 1.6·α (outside)."""
    eol = float(rng.uniform(150, 600))
    t0 = float(rng.uniform(0, 0.1 * eol))
    t = np.sort(np.concatenate([[t0, 0.95 * eol], rng.uniform(t0, 0.95 * eol, 23)]))
    true = eol - t
    t_lam = t[0] + lam * (eol - t[0])
    rel = (0.5 if inside else 1.6) * alpha * rng.choice([-1.0, 1.0])
    # a smooth bias that equals rel at t_λ, plus noise that vanishes at the samples near t_λ
    pred = true * (1 + rel * (1 + 0.3 * np.sin((t - t_lam) / eol * 6)))
    return t, pred, eol


def probe(rng, ref):
    calls = []
    for k in range(N):
        p = random_params(rng)
        i = random_current(rng) + 2.0
        dbar = float(rng.choice([0.0, rng.uniform(0, 0.9)]))
        th = float(rng.uniform(0.92, 0.99))
        calls.append(
            api.Call(
                f"rul{k}",
                "rul_h",
                (dbar, i, api.params_token(p)),
                {"threshold": th},
                meta=(dbar, i, p, th),
            )
        )
    calls.append(
        api.Call(
            "rul_done",
            "rul_h",
            (0.995, 20.0, api.params_token(p)),
            {"threshold": 0.99},
            meta=(0.995, 20.0, p, 0.99),
        )
    )
    t = np.sort(rng.uniform(0, 300, 20))
    a = float(rng.uniform(0.1, 0.3))
    eol = float(rng.uniform(320, 400))
    calls.append(api.Call("bounds", "alpha_bounds", (t, eol, a), meta=(t, eol, a)))
    for k in range(8):
        alpha = float(rng.uniform(0.1, 0.3))
        lam = float(rng.uniform(0.3, 0.8))
        inside = bool(k % 2)
        tt, pred, eol = history(rng, inside, alpha, lam)
        calls.append(
            api.Call(
                f"al{k}", "alpha_lambda", (tt, pred, eol), {"alpha": alpha, "lam": lam}, meta=inside
            )
        )
    return calls


def evaluate(calls, results, ref):
    meta = {c.key: c.meta for c in calls}

    def rul():
        keys = [f"rul{k}" for k in range(N)]
        got = [float(api.as_array(results.value(k), (), "rul_h()")) for k in keys]
        api.close(got, [rul_closed_form_h(*meta[k]) for k in keys], rtol=1e-3, what="RUL")

    def rul_done():
        if not float(api.as_array(results.value("rul0"), (), "rul_h()")) > 0.0:
            return "the RUL before the threshold must be positive"
        return float(api.as_array(results.value("rul_done"), (), "rul_h()")) == 0.0

    def bounds():
        t, eol, a = meta["bounds"]
        got = results.value("bounds")
        if not isinstance(got, list) or len(got) != 2:
            raise api.Mismatch("alpha_bounds() must return a pair (lower, upper)")
        api.close(got[0], (1 - a) * (eol - t), rtol=1e-12, atol=1e-12, what="lower bound")
        api.close(got[1], (1 + a) * (eol - t), rtol=1e-12, atol=1e-12, what="upper bound")

    def verdicts():
        keys = [c.key for c in calls if c.key.startswith("al")]
        wrong = 0
        for k in keys:
            got = results.value(k)
            if not isinstance(got, bool):
                raise api.Mismatch(f"alpha_lambda() must return True or False, got {got!r}")
            wrong += got != meta[k]
        return True if wrong == 0 else f"{wrong} of {len(keys)} verdicts wrong"

    return [
        api.check(
            "rul_h matches the quasi-steady remaining life (rtol 1e-3)",
            3,
            results,
            rul,
            "the RUL is off: integrate dD/(dD/dt) from the present D = D̄·Dmax to threshold·Dmax",
        ),
        api.check(
            "rul_h is positive before the threshold and 0 past it",
            1,
            results,
            rul_done,
            "a drive already past the failure threshold has no remaining life",
        ),
        api.check(
            "alpha_bounds: the α-cone (1 ± α)·(EOL − t)",
            1,
            results,
            bounds,
            "the cone is off: it is built around the true RUL EOL − t",
        ),
        api.check(
            "alpha_lambda verdicts on 8 prediction histories",
            3,
            results,
            verdicts,
            "some α-λ verdicts are wrong: t_λ = t0 + λ·(EOL − t0), interpolate the "
            "predicted RUL at t_λ, and compare with (1 ± α)·(EOL − t_λ)",
        ),
    ]

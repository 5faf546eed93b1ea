"""Checks of exercise 06: the ε-cone, α-λ verdicts on prediction histories built to be
clearly in or out, the prognostic horizon and the relative accuracy, all against their
definitions (Saxena et al.), written out here."""

import numpy as np

from fdlab.checker import api

N_VERDICTS = 8
N_HORIZONS = 6


def history(rng, n=None):
    """Prediction times and predictions whose error shrinks towards the end of life."""
    eol = float(rng.uniform(150, 600))
    n = n or int(rng.integers(15, 40))
    t0 = float(rng.uniform(0, 0.2 * eol))
    t = np.sort(np.concatenate([[t0], rng.uniform(t0, 0.97 * eol, n - 1)]))
    decay = np.exp(-rng.uniform(1.0, 4.0) * (t - t0) / (eol - t0))
    rel = rng.uniform(0.1, 0.5) * rng.choice([-1.0, 1.0]) * decay + 0.03 * rng.normal(size=n)
    return t, (eol - t) * (1.0 + rel), eol


def verdict_history(rng, inside, epsilon, lam):
    """A history whose prediction in force at t_λ is off by 0.5·ε (inside) or 1.6·ε (out)."""
    t, pred, eol = history(rng)
    t_lam = t[0] + lam * (eol - t[0])
    k = int(np.searchsorted(t, t_lam, side="right") - 1)
    sign = rng.choice([-1.0, 1.0])
    pred = pred.copy()
    pred[k] = (eol - t[k]) * (1.0 + sign * (0.5 if inside else 1.6) * epsilon)
    return t, pred, eol


def horizon_ref(t, rul, eol, epsilon):
    inside = np.abs(rul - (eol - t)) <= epsilon * eol
    if not inside[-1]:
        return 0.0
    bad = np.nonzero(~inside)[0]
    first = 0 if bad.size == 0 else int(bad[-1]) + 1
    return float(eol - t[first])


def probe(rng, ref):
    t = np.sort(rng.uniform(0, 300, 20))
    eps = float(rng.uniform(0.1, 0.3))
    eol = float(rng.uniform(320, 400))
    calls = [api.Call("cone", "accuracy_cone", (t, eol, eps), meta=(t, eol, eps))]
    for k in range(N_VERDICTS):
        eps, lam = float(rng.uniform(0.1, 0.3)), float(rng.uniform(0.25, 0.8))
        inside = bool(k % 2)
        tt, pred, eol = verdict_history(rng, inside, eps, lam)
        calls.append(
            api.Call(
                f"al{k}",
                "alpha_lambda",
                (tt, pred, eol),
                {"epsilon": eps, "lam": lam},
                meta=inside,
            )
        )
    for k in range(N_HORIZONS):
        tt, pred, eol = history(rng)
        eps = float(rng.uniform(0.03, 0.15))
        if k == 0:  # the last prediction outside: no horizon
            pred[-1] = (eol - tt[-1]) + 2.0 * eps * eol
        calls.append(
            api.Call(
                f"ph{k}",
                "prognostic_horizon",
                (tt, pred, eol),
                {"epsilon": eps},
                meta=(tt, pred, eol, eps),
            )
        )
    tt, pred, eol = history(rng)
    calls.append(api.Call("ra", "relative_accuracy", (tt, pred, eol), meta=(tt, pred, eol)))
    return calls


def evaluate(calls, results, ref):
    meta = {c.key: c.meta for c in calls}

    def cone():
        t, eol, eps = meta["cone"]
        got = results.value("cone")
        if not isinstance(got, list) or len(got) != 2:
            raise api.Mismatch("accuracy_cone() must return a pair (lower, upper)")
        api.close(got[0], (1 - eps) * (eol - t), rtol=1e-12, atol=1e-12, what="lower bound")
        api.close(got[1], (1 + eps) * (eol - t), rtol=1e-12, atol=1e-12, what="upper bound")

    def verdicts():
        wrong = 0
        for k in range(N_VERDICTS):
            got = results.value(f"al{k}")
            if not isinstance(got, bool):
                raise api.Mismatch(f"alpha_lambda() must return True or False, got {got!r}")
            wrong += got != meta[f"al{k}"]
        return True if wrong == 0 else f"{wrong} of {N_VERDICTS} verdicts wrong"

    def horizons():
        got = [
            float(api.as_array(results.value(f"ph{k}"), (), "prognostic_horizon()"))
            for k in range(N_HORIZONS)
        ]
        want = [horizon_ref(*meta[f"ph{k}"]) for k in range(N_HORIZONS)]
        api.close(got, want, rtol=1e-12, atol=1e-9, what="prognostic horizon")

    def accuracy():
        t, pred, eol = meta["ra"]
        want = 1.0 - np.abs((eol - t) - pred) / (eol - t)
        api.close(results.value("ra"), want, rtol=1e-12, atol=1e-12, what="RA")

    return [
        api.check(
            "accuracy_cone: the ε-cone (1 ± ε)·(EOL − t)",
            1,
            results,
            cone,
            "the cone is off: it is built around the true RUL EOL − t",
        ),
        api.check(
            f"alpha_lambda verdicts on {N_VERDICTS} prediction histories",
            3,
            results,
            verdicts,
            "some α-λ verdicts are wrong: t_λ = t_P + λ·(EOL − t_P), take the last "
            "prediction made at or before t_λ and compare it with the true RUL at its own time",
        ),
        api.check(
            f"prognostic_horizon on {N_HORIZONS} histories (one with no horizon)",
            3,
            results,
            horizons,
            "the horizon is off: the bound is ±ε·EOL around the true RUL; the horizon "
            "starts right after the last prediction outside it",
        ),
        api.check(
            "relative_accuracy: 1 − |RUL* − RUL| / RUL* at every prediction",
            1,
            results,
            accuracy,
            "the relative accuracy is off: RUL* = EOL − t is the true RUL",
        ),
    ]

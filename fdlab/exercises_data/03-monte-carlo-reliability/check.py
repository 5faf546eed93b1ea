"""Checks of exercise 03: the sampling law (KS tests), reproducibility by the rng, the
per-unit streams of ``SeedSequence.spawn`` (exact), the empirical reliability and its DKW
band (exact). The failure times are drawn here: no life has to be computed."""

import math

import numpy as np
from scipy import stats

from fdlab.checker import api

N_SAMPLE = 4000


def spawned(seed, n):
    """Unit k: m then b from default_rng(SeedSequence(seed).spawn(n)[k])."""
    m, b = np.empty(n), np.empty(n)
    for k, child in enumerate(np.random.SeedSequence(seed).spawn(n)):
        g = np.random.default_rng(child)
        m[k] = g.normal(0.01, 0.001)
        b[k] = g.normal(10.0, 1.0)
    return m, b


def failure_times(rng, n):
    """Right-skewed lives (≈ b²/m of Fig. 12 drives), rounded to the hour: ties on purpose."""
    m = rng.normal(0.01, 0.001, n)
    b = rng.normal(10.0, 1.0, n)
    return np.round(300.0 * (b / 10.0) ** 2 * (0.01 / m))


def probe(rng, ref):
    seed = int(rng.integers(2**31))
    other = int(rng.integers(2**31))
    unit_seed = int(rng.integers(2**31))
    n_units = int(rng.integers(5, 40))
    times = failure_times(rng, int(rng.integers(80, 300)))
    t_query = np.concatenate([rng.uniform(0, 900, 50), times[:10], [-1.0, 1e6]])
    confidence = float(rng.choice([0.9, 0.95, 0.99]))
    return [
        api.Call("sample", "sample_parameters", (N_SAMPLE, api.rng_token(seed))),
        api.Call("again", "sample_parameters", (50, api.rng_token(seed))),
        api.Call("same", "sample_parameters", (50, api.rng_token(seed))),
        api.Call("other", "sample_parameters", (50, api.rng_token(other))),
        api.Call("units", "unit_parameters", (unit_seed, n_units), meta=(unit_seed, n_units)),
        api.Call("fewer", "unit_parameters", (unit_seed, 3), meta=(unit_seed, 3)),
        api.Call("rel", "empirical_reliability", (times, t_query), meta=(times, t_query)),
        api.Call(
            "band",
            "reliability_band",
            (times, t_query),
            {"confidence": confidence},
            meta=(times, t_query, confidence),
        ),
    ]


def _pair(results, key, n, what):
    got = results.value(key)
    if not isinstance(got, list) or len(got) != 2:
        raise api.Mismatch(f"{what} must return a pair")
    return api.as_array(got[0], (n,), f"{what}[0]"), api.as_array(got[1], (n,), f"{what}[1]")


def evaluate(calls, results, ref):
    meta = {c.key: c.meta for c in calls}

    def distribution():
        m, b = _pair(results, "sample", N_SAMPLE, "sample_parameters()")
        if stats.kstest(m, stats.norm(0.01, 0.001).cdf).pvalue < 1e-6:
            return "m does not look like N(0.01, 0.001²) (KS test, p < 1e-6)"
        if stats.kstest(b, stats.norm(10.0, 1.0).cdf).pvalue < 1e-6:
            return "b does not look like N(10, 1²) (KS test, p < 1e-6)"
        if abs(stats.pearsonr(m, b).statistic) > 0.1:
            return "m and b are correlated; draw them independently"
        return True

    def reproducible():
        a, b, c = (_pair(results, k, 50, "sample_parameters()") for k in ("again", "same", "other"))
        if not (np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])):
            return "the same seed gave different samples"
        if np.array_equal(a[0], c[0]):
            return "different seeds gave the same samples"
        return True

    def units():
        for key in ("units", "fewer"):
            seed, n = meta[key]
            m, b = _pair(results, key, n, "unit_parameters()")
            want_m, want_b = spawned(seed, n)
            api.close(m, want_m, rtol=1e-12, what="m of the units")
            api.close(b, want_b, rtol=1e-12, what="b of the units")

    def reliability():
        times, t = meta["rel"]
        want = np.array([(times > tk).mean() for tk in t])
        api.close(results.value("rel"), want, rtol=0, atol=1e-12, what="R(t)")

    def band():
        times, t, confidence = meta["band"]
        r = np.array([(times > tk).mean() for tk in t])
        eps = math.sqrt(math.log(2.0 / (1.0 - confidence)) / (2.0 * times.size))
        lo, hi = _pair(results, "band", t.size, "reliability_band()")
        api.close(lo, np.clip(r - eps, 0, 1), rtol=0, atol=1e-12, what="lower band")
        api.close(hi, np.clip(r + eps, 0, 1), rtol=0, atol=1e-12, what="upper band")

    return [
        api.check(
            "sample_parameters: m ~ N(0.01, 0.001²), b ~ N(10, 1²), independent",
            2,
            results,
            distribution,
            "the sample has the wrong distribution: numpy's normal takes the standard "
            "deviation, not the variance",
        ),
        api.check(
            "sample_parameters: the rng argument makes it reproducible",
            1,
            results,
            reproducible,
            "draw every number from the rng you are given",
        ),
        api.check(
            "unit_parameters: one SeedSequence child per unit (exact)",
            2,
            results,
            units,
            "the units' parameters are off: spawn n children of SeedSequence(seed), one "
            "generator per unit, m first then b; unit k must not depend on n",
        ),
        api.check(
            "empirical_reliability: fraction of failure times > t (exact)",
            2,
            results,
            reliability,
            "R(t) is off: count the failure times strictly greater than t "
            "(a drive that fails at exactly t has failed by t)",
        ),
        api.check(
            "reliability_band: the DKW band R(t) ± ε, clipped to [0, 1] (exact)",
            2,
            results,
            band,
            "the band is off: ε uses n, the number of failure times, and the given "
            "confidence; clip both bounds to [0, 1]",
        ),
    ]

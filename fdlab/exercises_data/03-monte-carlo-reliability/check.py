"""Checks of exercise 03: the sampling distribution (KS tests), the failure times against
the full simulation's reduced model, and the empirical reliability (exact)."""

import numpy as np
from scipy import stats
from scipy.integrate import quad

from fdlab import model
from fdlab.checker import api
from fdlab.checker.cases import random_params

FORBIDDEN = ("fdlab.analysis.quasi_steady_life",)
N_SAMPLE = 4000


def life_by_quadrature_h(m, b, current, p, threshold):
    q = p.with_values(m=m, b=b)

    def inv_rate(d):
        a = float(q.alpha(d))
        w1, w2 = model.steady_state(current, a, q)
        return 1.0 / (q.c * a * float(q.r1 * w1 - q.r2 * w2) ** 2)

    return quad(inv_rate, 0.0, threshold * q.d_max, limit=200)[0] / 3600.0


def probe(rng):
    seed = int(rng.integers(2**31))
    other = int(rng.integers(2**31))
    p = random_params(rng, spread=0.2)
    m = rng.normal(0.01, 0.001, size=6)
    b = rng.normal(10.0, 1.0, size=6)
    current = float(rng.uniform(5, 30))
    th = float(rng.uniform(0.8, 0.99))
    times = rng.gamma(8.0, 40.0, size=200).round(0)  # ties on purpose
    t_query = np.concatenate([rng.uniform(0, 800, 50), times[:10], [-1.0, 1e6]])
    return [
        api.Call("sample", "sample_parameters", (N_SAMPLE, api.rng_token(seed))),
        api.Call("again", "sample_parameters", (50, api.rng_token(seed))),
        api.Call("same", "sample_parameters", (50, api.rng_token(seed))),
        api.Call("other", "sample_parameters", (50, api.rng_token(other))),
        api.Call(
            "ft",
            "failure_times_h",
            (m, b, current, api.params_token(p)),
            {"threshold": th},
            meta=(m, b, current, p, th),
        ),
        api.Call("rel", "empirical_reliability", (times, t_query), meta=(times, t_query)),
    ]


def _pair(results, key, n):
    got = results.value(key)
    if not isinstance(got, list) or len(got) != 2:
        raise api.Mismatch("sample_parameters() must return a pair (m, b)")
    return api.as_array(got[0], (n,), "m"), api.as_array(got[1], (n,), "b")


def evaluate(calls, results):
    meta = {c.key: c.meta for c in calls}

    def distribution():
        m, b = _pair(results, "sample", N_SAMPLE)
        p_m = stats.kstest(m, stats.norm(0.01, 0.001).cdf).pvalue
        p_b = stats.kstest(b, stats.norm(10.0, 1.0).cdf).pvalue
        if p_m < 1e-6:
            return "m does not look like N(0.01, 0.001²) (KS test, p < 1e-6)"
        if p_b < 1e-6:
            return "b does not look like N(10, 1²) (KS test, p < 1e-6)"
        if abs(stats.pearsonr(m, b).statistic) > 0.1:
            return "m and b are correlated; draw them independently"
        return True

    def reproducible():
        a, b, c = (_pair(results, k, 50) for k in ("again", "same", "other"))
        if not (np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])):
            return "the same seed gave different samples"
        if np.array_equal(a[0], c[0]):
            return "different seeds gave the same samples"
        return True

    def failure_times():
        m, b, current, p, th = meta["ft"]
        want = [life_by_quadrature_h(mk, bk, current, p, th) for mk, bk in zip(m, b, strict=True)]
        api.close(results.value("ft"), want, rtol=1e-3, what="failure times")

    def reliability():
        times, t = meta["rel"]
        want = np.array([(times > tk).mean() for tk in t])
        api.close(results.value("rel"), want, rtol=0, atol=1e-12, what="R(t)")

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
            "failure_times_h matches the quasi-steady life (rtol 1e-3)",
            3,
            results,
            failure_times,
            "the failure times are off: each drive has its own b = α(0) and Dmax = b/m",
        ),
        api.check(
            "empirical_reliability: fraction of failure times > t (exact)",
            2,
            results,
            reliability,
            "R(t) is off: count the failure times strictly greater than t "
            "(a drive that fails at exactly t has failed by t)",
        ),
    ]

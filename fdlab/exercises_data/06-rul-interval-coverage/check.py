"""Checks of exercise 06 (RUL interval): the RUL samples against reference samples of the
same law (two-sample KS test), reproducibility by the rng, the equal-tailed interval and
the coverage (exact), and the coverage study judged by its own statistics: a 90 % and a
50 % interval must hold the truth in about 90 % and 50 % of the repetitions."""

import math

import numpy as np
from scipy import stats

from fdlab.checker import api
from fdlab.checker.cases import random_params

N_SAMPLES = 20_000
N_UNITS, N_PER_UNIT = 500, 500


def rul_h(alpha, mc, current, p, threshold=0.99):
    """The closed-form quasi-steady RUL of the student file (exercise 02's integral)."""
    P = p.B1 * p.B2
    S = p.B1 * p.r2**2 + p.B2 * p.r1**2
    K = p.Km * current * p.r1 * p.B2
    hi, lo = np.asarray(alpha, dtype=float), p.wear.b * (1.0 - threshold)
    integral = P**2 * np.log(hi / lo) + 2 * P * S * (hi - lo) + S**2 / 2 * (hi**2 - lo**2)
    return integral / (np.asarray(mc, dtype=float) * K**2) / 3600.0


def random_estimate(rng, p):
    alpha = float(rng.uniform(0.3, 0.9) * p.wear.b)
    mc = float(rng.uniform(0.8, 1.3) * p.wear.m * p.c)
    return {
        "alpha": alpha,
        "alpha_sd": float(alpha * rng.uniform(0.02, 0.05)),
        "mc": mc,
        "mc_sd": float(mc * rng.uniform(0.03, 0.08)),
    }


def study_tolerance(level):
    """4 binomial standard deviations of the coverage of N_UNITS repetitions, plus 0.01."""
    return 4.0 * math.sqrt(level * (1 - level) / N_UNITS) + 0.01


def probe(rng, ref):
    p = random_params(rng, spread=0.2)
    tp = api.params_token(p)
    est = random_estimate(rng, p)
    current = float(rng.uniform(10, 25))
    seed, other = int(rng.integers(2**31)), int(rng.integers(2**31))
    samples = rng.gamma(9.0, 20.0, size=int(rng.integers(200, 2000)))
    level = float(rng.uniform(0.6, 0.95))
    lo = rng.uniform(0, 100, 50)
    hi = lo + rng.uniform(0, 100, 50)
    truths = rng.uniform(0, 200, 50)
    truth = random_estimate(rng, p)
    calls = [
        api.Call(
            "samples",
            "rul_samples",
            (est, current, tp, N_SAMPLES, api.rng_token(seed)),
            meta=(est, current, p, int(rng.integers(2**31))),
        ),
        api.Call("same", "rul_samples", (est, current, tp, 50, api.rng_token(seed))),
        api.Call("again", "rul_samples", (est, current, tp, 50, api.rng_token(seed))),
        api.Call("other", "rul_samples", (est, current, tp, 50, api.rng_token(other))),
        api.Call("interval", "rul_interval", (samples, level), meta=(samples, level)),
        api.Call("cover", "coverage", (lo, hi, truths), meta=(lo, hi, truths)),
    ]
    for key, lev in (("study90", 0.9), ("study50", 0.5)):
        calls.append(
            api.Call(
                key,
                "coverage_study",
                (
                    truth,
                    current,
                    tp,
                    N_UNITS,
                    N_PER_UNIT,
                    lev,
                    api.rng_token(int(rng.integers(2**31))),
                ),
                meta=lev,
            )
        )
    return calls


def evaluate(calls, results, ref):
    meta = {c.key: c.meta for c in calls}

    def distribution():
        est, current, p, seed = meta["samples"]
        got = api.as_array(results.value("samples"), (N_SAMPLES,), "rul_samples()")
        g = np.random.default_rng(seed)
        want = rul_h(
            g.normal(est["alpha"], est["alpha_sd"], N_SAMPLES),
            g.normal(est["mc"], est["mc_sd"], N_SAMPLES),
            current,
            p,
        )
        if not np.all(np.isfinite(got)):
            return "some samples are NaN or infinite"
        if stats.ks_2samp(got, want).pvalue < 1e-6:
            return "the samples do not follow the law of the RUL (two-sample KS test, p < 1e-6)"
        return True

    def reproducible():
        a, b, c = (
            api.as_array(results.value(k), (50,), "rul_samples()")
            for k in ("same", "again", "other")
        )
        if not np.array_equal(a, b):
            return "the same seed gave different samples"
        if np.array_equal(a, c):
            return "different seeds gave the same samples"
        return True

    def interval():
        samples, level = meta["interval"]
        got = results.value("interval")
        if not isinstance(got, list) or len(got) != 2:
            raise api.Mismatch("rul_interval() must return a pair (lo, hi)")
        want = np.quantile(samples, [(1 - level) / 2, (1 + level) / 2])
        api.close(
            [float(api.as_array(v, (), "a bound")) for v in got], want, rtol=1e-12, what="(lo, hi)"
        )

    def cover():
        lo, hi, truths = meta["cover"]
        want = np.mean((truths >= lo) & (truths <= hi))
        api.close(results.value("cover"), want, rtol=0, atol=1e-12, what="coverage")

    def study():
        off = []
        for key in ("study90", "study50"):
            level = meta[key]
            got = float(api.as_array(results.value(key), (), "coverage_study()"))
            if not abs(got - level) <= study_tolerance(level):
                off.append(f"level {level:g}")
        return True if not off else f"the coverage is far from its level at {', '.join(off)}"

    return [
        api.check(
            "rul_samples: the law of the RUL (two-sample KS test against reference samples)",
            2,
            results,
            distribution,
            "the RUL samples have the wrong law: draw α and m·c from normal laws with the "
            "estimate's means and standard deviations, independently, then apply rul_h",
        ),
        api.check(
            "rul_samples: the same seed gives the same samples, another seed others",
            1,
            results,
            reproducible,
            "draw every number from the rng you are given",
        ),
        api.check(
            "rul_interval: the equal-tailed quantiles of the samples (rtol 1e-12)",
            1,
            results,
            interval,
            "the interval is off: np.quantile at (1 − level)/2 and (1 + level)/2",
        ),
        api.check(
            "coverage: the share of truths inside their intervals (exact)",
            1,
            results,
            cover,
            "the coverage is off: count a truth on a bound as inside",
        ),
        api.check(
            f"coverage_study: a 90 % and a 50 % interval hold the truth about that often "
            f"({N_UNITS} repetitions, 4 binomial standard deviations + 0.01)",
            3,
            results,
            study,
            "the study does not measure the coverage: the estimate must scatter around the "
            "truth with the given standard deviations, and the interval come from samples "
            "around that estimate",
        ),
    ]

"""Reference solution of exercise 06 (RUL interval) (the self-test checks that it passes)."""

import numpy as np


def rul_h(alpha, mc, current, params, threshold=0.99):
    p = params
    P = p.B1 * p.B2
    S = p.B1 * p.r2**2 + p.B2 * p.r1**2
    K = p.Km * current * p.r1 * p.B2
    hi = np.asarray(alpha, dtype=float)
    lo = p.wear.b * (1.0 - threshold)
    integral = P**2 * np.log(hi / lo) + 2 * P * S * (hi - lo) + S**2 / 2 * (hi**2 - lo**2)
    return integral / (np.asarray(mc, dtype=float) * K**2) / 3600.0


def rul_samples(estimate, current, params, n, rng):
    alpha = rng.normal(estimate["alpha"], estimate["alpha_sd"], size=n)
    mc = rng.normal(estimate["mc"], estimate["mc_sd"], size=n)
    return rul_h(alpha, mc, current, params)


def rul_interval(samples, level=0.9):
    lo, hi = np.quantile(samples, [(1 - level) / 2, (1 + level) / 2])
    return float(lo), float(hi)


def coverage(lower, upper, truths):
    lower, upper, truths = (np.asarray(a, dtype=float) for a in (lower, upper, truths))
    return float(np.mean((truths >= lower) & (truths <= upper)))


def coverage_study(truth, current, params, n_units, n_samples, level, rng):
    # every repetition at once: one row per repetition (its estimate, then its samples)
    true_rul = rul_h(truth["alpha"], truth["mc"], current, params)
    alpha_hat = rng.normal(truth["alpha"], truth["alpha_sd"], size=(n_units, 1))
    mc_hat = rng.normal(truth["mc"], truth["mc_sd"], size=(n_units, 1))
    alpha = rng.normal(alpha_hat, truth["alpha_sd"], size=(n_units, n_samples))
    mc = rng.normal(mc_hat, truth["mc_sd"], size=(n_units, n_samples))
    lower, upper = np.quantile(
        rul_h(alpha, mc, current, params), [(1 - level) / 2, (1 + level) / 2], axis=1
    )
    return coverage(lower, upper, np.full(n_units, true_rul))


ANSWER_COVERAGE = """
With standard deviations half the true ones, the intervals are about half as wide while
the estimates scatter as before: the truth falls outside far more often, and the coverage
of a nominal 90 % interval drops to roughly 60 % (the share of a normal error inside
±0.82 of its standard deviation). An overconfident filter thus gives intervals that look
precise and are wrong. In the field the true RUL of a unit is known once it fails: over a
fleet, count how many failures happened inside the interval predicted for them (at a
fixed lead time); with n failures that share should be within about ±2·sqrt(0.09/n) of
0.9. Much less means the intervals are too narrow (overconfident estimates, or a model
error the estimate does not carry); much more, too wide.
"""

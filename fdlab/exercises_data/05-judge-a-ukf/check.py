"""Checks of exercise 05 (judge a UKF): NEES, NIS, the χ² band and the fraction inside it
against their definitions (scipy's χ² quantiles), then the student's q_alpha judged by
specification: the given filter, run with it on the runs the student received, keeps the
run-averaged NEES inside the 95 % band at >= 90 % of the samples after the burn-in.

The given filter and the drive's transition are read from the shipped student file (one
copy of them); the runs are simulated here from the seeded ``rng``, with a random-walk
variance of α drawn at random, which the student never sees, and kept only if the filter
with that true variance passes on them."""

from pathlib import Path

import numpy as np
from scipy import stats

from fdlab.checker import api

GIVEN = {}
exec(compile(Path(__file__).with_name("judge.py").read_bytes(), "judge.py", "exec"), GIVEN)  # noqa: S102 - the package's own file
N_RUNS, N_SAMPLES = 20, 150
PASS_FRACTION = 0.9


def simulate_runs(rng, p, q_alpha):
    """True states, readings and current of N_RUNS cruising runs (current steps ±4 A)."""
    current = 20.0 + 4.0 * np.repeat(rng.choice([-1.0, 1.0], N_SAMPLES // 10 + 1), 10)
    current = current[:N_SAMPLES]
    alpha0 = GIVEN["ALPHA_PRIOR"][0] + GIVEN["ALPHA_PRIOR"][1] * rng.standard_normal(N_RUNS)
    det = (p.B1 + alpha0 * p.r1**2) * (p.B2 + alpha0 * p.r2**2) - (alpha0 * p.r1 * p.r2) ** 2
    w1 = (p.B2 + alpha0 * p.r2**2) * p.Km * current[0] / det
    w2 = alpha0 * p.r1 * p.r2 * p.Km * current[0] / det
    x = np.stack([w1, w2, alpha0], axis=-1)
    sd_w = np.sqrt(np.r_[GIVEN["Q_SPEEDS"], q_alpha])
    sd_z = np.asarray(GIVEN["SIGMA_Z"])
    xs = np.empty((N_SAMPLES, N_RUNS, 3))
    zs = np.empty((N_SAMPLES, N_RUNS, 2))
    for k in range(N_SAMPLES):
        x = GIVEN["transition"](x, current[k], p) + sd_w * rng.standard_normal((N_RUNS, 3))
        xs[k] = x
        zs[k] = x[:, :2] + sd_z * rng.standard_normal((N_RUNS, 2))
    return xs, zs, current


def passable_runs(rng, p):
    """Runs on which the filter with the true variance passes with room to spare (>= 92 %).

    A study of 20 runs sometimes holds a stretch where every run's α-error is small at
    once, which no q_alpha fixes; such a study is drawn again (from the same rng), so
    every check can be passed.
    """
    q_alpha = float(10 ** rng.uniform(-3.5, -2.5))
    for _ in range(8):
        runs = simulate_runs(rng, p, q_alpha)
        if judged_fraction(q_alpha, *runs, p) >= PASS_FRACTION + 0.02:
            break
    return runs


def _spd(rng, shape, n):
    a = rng.normal(size=(*shape, n, n))
    return a @ np.swapaxes(a, -1, -2) + n * np.eye(n)


def probe(rng, ref):
    calls = []
    for k, (shape, n) in enumerate((((7,), 3), ((5, 4), 3), ((6, 3), 2))):
        P = _spd(rng, shape, n)
        x, xh = rng.normal(size=(*shape, n)), rng.normal(size=(*shape, n))
        calls.append(api.Call(f"nees{k}", "nees", (x, xh, P), meta=(x, xh, P)))
        y = rng.normal(size=(*shape, n))
        calls.append(api.Call(f"nis{k}", "nis", (y, P), meta=(y, P)))
    for k in range(4):
        dof, runs = int(rng.integers(1, 4)), int(rng.integers(2, 60))
        prob = float(rng.choice([0.9, 0.95, 0.99]))
        calls.append(api.Call(f"band{k}", "band", (dof, runs, prob), meta=(dof, runs, prob)))
    for k in range(3):
        values = rng.gamma(3.0, 1.0, size=int(rng.integers(60, 200)))
        lo, hi = np.sort(rng.uniform(0.5, 6.0, 2))
        burn = int(rng.integers(0, 40))
        calls.append(
            api.Call(
                f"frac{k}",
                "fraction_inside",
                (values, float(lo), float(hi), burn),
                meta=(values, lo, hi, burn),
            )
        )
    p = ref.PAPER
    xs, zs, current = passable_runs(rng, p)
    calls.append(
        api.Call(
            "tune",
            "tune_q_alpha",
            (xs, zs, current, api.params_token(p)),
            meta=(xs, zs, current, p),
        )
    )
    return calls


def _nees(e, P):
    return np.einsum("...i,...ij,...j->...", e, np.linalg.inv(P), e)


def judged_fraction(q_alpha, xs, zs, current, p):
    """The fraction of samples after the burn-in with the run-averaged NEES in the band."""
    out = GIVEN["run_ukf"](zs, current, q_alpha, p)
    mean_nees = _nees(xs - out["x"], out["P"]).mean(axis=1)
    lo, hi = stats.chi2.ppf([0.025, 0.975], 3 * N_RUNS) / N_RUNS
    inside = (mean_nees >= lo) & (mean_nees <= hi)
    return float(inside[GIVEN["BURN_IN"] :].mean())


def evaluate(calls, results, ref):
    meta = {c.key: c.meta for c in calls}

    def of(prefix, reference, what, rtol=1e-9):
        def test():
            keys = [c.key for c in calls if c.key.startswith(prefix)]
            for key in keys:
                want = np.asarray(reference(*meta[key]), dtype=float)
                api.close(results.value(key), want, rtol=rtol, atol=1e-12, what=what)

        return test

    def band_ref(dof, runs, prob):
        return stats.chi2.ppf([(1 - prob) / 2, (1 + prob) / 2], dof * runs) / runs

    def frac_ref(values, lo, hi, burn):
        v = values[burn:]
        return np.mean((v >= lo) & (v <= hi))

    def tuned():
        q = float(api.as_array(results.value("tune"), (), "tune_q_alpha()"))
        if not (np.isfinite(q) and q > 0):
            raise api.Mismatch("q_alpha must be a finite number > 0")
        share = judged_fraction(q, *meta["tune"])
        if share < PASS_FRACTION:
            return f"inside the band at {share:.0%} of the samples after the burn-in"
        return True

    return [
        api.check(
            "nees: eᵀ·P⁻¹·e for every sample (rtol 1e-9)",
            2,
            results,
            of("nees", lambda x, xh, P: _nees(x - xh, P), "NEES"),
            "the NEES is off: e = x_true − x_hat, then eᵀ·P⁻¹·e over the last axis",
        ),
        api.check(
            "nis: yᵀ·S⁻¹·y for every sample (rtol 1e-9)",
            1,
            results,
            of("nis", _nees, "NIS"),
            "the NIS is off: the same quadratic form with the innovation and its covariance",
        ),
        api.check(
            "band: the two-sided χ² interval of an average of runs (rtol 1e-9)",
            1,
            results,
            of("band", band_ref, "(lo, hi)"),
            "the band is off: the sum of runs χ²(dof) variables is χ²(runs·dof); "
            "take its quantiles and divide by runs",
        ),
        api.check(
            "fraction_inside: the share of samples after the burn-in in [lo, hi]",
            1,
            results,
            of("frac", frac_ref, "fraction"),
            "the fraction is off: leave out the first burn_in samples, count both ends "
            "of the band as inside",
        ),
        api.check(
            "tune_q_alpha: the given UKF passes the NEES test on your runs (>= 90 %)",
            3,
            results,
            tuned,
            "with your q_alpha the run-averaged NEES leaves the 95 % band too often: "
            "above it the filter is overconfident (q_alpha too small), below it too "
            "cautious (q_alpha too large)",
        ),
    ]

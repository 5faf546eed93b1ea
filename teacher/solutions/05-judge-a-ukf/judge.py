"""Reference solution of exercise 05 (judge a UKF) (the self-test checks that it passes).

The filter is given (below, do not change it): a UKF on x = (ω1, ω2, α) of a cruising
drive whose current steps around 20 A, with α modelled as a random walk. Only the
variance ``q_alpha`` of that random walk is yours to choose. The data come from a
simulation study: ``x_true`` holds the true states, ``z`` the encoder readings, for N
runs of K samples, arrays of shape (K, N, 3) and (K, N, 2), ``current`` the current of
each sample (K,) [A].
"""

import math

import numpy as np
from scipy import stats

# --- the given filter: already written for you --------------------------------------
DT = 0.01  # sample interval [s] (100 Hz)
SIGMA_Z = (0.5, 0.05)  # encoder noise σ(ω1), σ(ω2) [rad/s]
Q_SPEEDS = (1.0**2 * DT, 0.01**2 * DT)  # process noise of ω1, ω2 per sample [(rad/s)²]
ALPHA_PRIOR = (8.0, 1.0)  # prior mean and standard deviation of α [N·s/m]
SIGMA_POINTS = (0.1, 2.0, 0.0)  # Merwe's scaled sigma points: alpha, beta, kappa
BURN_IN = 50  # samples left out of the judgement (the filter forgets its prior)


def f(x, current, params):
    """dx/dt of eqs. 4-5 at the contact coefficient x[..., 2] (α constant: a random walk)."""
    p = params
    w1, w2, a = x[..., 0], x[..., 1], x[..., 2]
    slip = p.r1 * w1 - p.r2 * w2
    return np.stack(
        [
            (p.Km * current - p.r1 * a * slip - p.B1 * w1) / p.J1,
            (p.r2 * a * slip - p.B2 * w2) / p.J2,
            np.zeros_like(a),
        ],
        axis=-1,
    )


def transition(x, current, params):
    """One classical Runge-Kutta step of length DT (any leading dimensions)."""
    k1 = f(x, current, params)
    k2 = f(x + DT / 2 * k1, current, params)
    k3 = f(x + DT / 2 * k2, current, params)
    k4 = f(x + DT * k3, current, params)
    return x + DT / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def prior(current, params):
    """The filter's initial mean and covariance: steady speeds at the prior α."""
    p, a = params, ALPHA_PRIOR[0]
    det = (p.B1 + a * p.r1**2) * (p.B2 + a * p.r2**2) - (a * p.r1 * p.r2) ** 2
    w1 = (p.B2 + a * p.r2**2) * p.Km * current / det
    w2 = a * p.r1 * p.r2 * p.Km * current / det
    return np.array([w1, w2, a]), np.diag([1e-2, 1e-4, ALPHA_PRIOR[1] ** 2])


def run_ukf(z, current, q_alpha, params):
    """The UKF over every run at once: the prediction of filterpy's
    ``UnscentedKalmanFilter.predict`` (Merwe's scaled sigma points through
    ``transition``), then, since h(x) = (ω1, ω2) is linear, the Kalman update with
    H = [[1, 0, 0], [0, 1, 0]] (filterpy's ``kalman.update``).

    Returns a dict of arrays: ``x`` (K, N, 3) and ``P`` (K, N, 3, 3), the estimate and
    its covariance after each update; ``y`` (K, N, 2) and ``S`` (K, N, 2, 2), the
    innovation and its covariance.
    """
    z = np.asarray(z, dtype=float)
    n_samples, n_runs, _ = z.shape
    a, b, kappa = SIGMA_POINTS
    lam = a**2 * (3 + kappa) - 3
    wm = np.full(7, 1.0 / (2 * (3 + lam)))
    wc = wm.copy()
    wm[0] = lam / (3 + lam)
    wc[0] = wm[0] + 1 - a**2 + b
    x0, p0 = prior(float(current[0]), params)
    x = np.tile(x0, (n_runs, 1))
    P = np.tile(p0, (n_runs, 1, 1))
    Q = np.diag([Q_SPEEDS[0], Q_SPEEDS[1], float(q_alpha)])
    R = np.diag(np.square(SIGMA_Z))
    out = {
        "x": np.empty((n_samples, n_runs, 3)),
        "P": np.empty((n_samples, n_runs, 3, 3)),
        "y": np.empty((n_samples, n_runs, 2)),
        "S": np.empty((n_samples, n_runs, 2, 2)),
    }
    for k in range(n_samples):
        spread = np.swapaxes(np.linalg.cholesky((3 + lam) * P), 1, 2)  # rows: sigma offsets
        sigmas = np.concatenate([x[:, None], x[:, None] + spread, x[:, None] - spread], axis=1)
        moved = transition(sigmas, current[k], params)  # (N, 7, 3)
        x_prior = wm @ moved
        dev = moved - x_prior[:, None]
        P_prior = np.swapaxes(dev * wc[None, :, None], 1, 2) @ dev + Q
        S = P_prior[:, :2, :2] + R  # H·P·Hᵀ + R
        gain = P_prior[:, :, :2] @ np.linalg.inv(S)
        y = z[k] - x_prior[:, :2]
        x = x_prior + (gain @ y[:, :, None])[:, :, 0]
        P = P_prior - gain @ S @ np.swapaxes(gain, 1, 2)
        out["x"][k], out["P"][k], out["y"][k], out["S"][k] = x, P, y, S
    return out


# --- the solution ---------------------------------------------------------------------
def nees(x_true, x_hat, P):
    e = np.asarray(x_true, dtype=float) - np.asarray(x_hat, dtype=float)
    return np.einsum("...i,...ij,...j->...", e, np.linalg.inv(P), e)


def nis(y, S):
    y = np.asarray(y, dtype=float)
    return np.einsum("...i,...ij,...j->...", y, np.linalg.inv(S), y)


def band(dof, runs, probability=0.95):
    lo, hi = stats.chi2.ppf([(1 - probability) / 2, (1 + probability) / 2], dof * runs)
    return lo / runs, hi / runs


def fraction_inside(values, lo, hi, burn_in=BURN_IN):
    v = np.asarray(values, dtype=float)[burn_in:]
    return float(np.mean((v >= lo) & (v <= hi)))


def _judge(q_alpha, x_true, z, current, params):
    """(fraction of samples in the band, time-averaged NEES) after the burn-in."""
    out = run_ukf(z, current, q_alpha, params)
    mean_nees = nees(x_true, out["x"], out["P"]).mean(axis=1)
    lo, hi = band(3, z.shape[1])
    return fraction_inside(mean_nees, lo, hi), float(mean_nees[BURN_IN:].mean())


def tune_q_alpha(x_true, z, current, params):
    x_true, z, current = (np.asarray(a, dtype=float) for a in (x_true, z, current))
    # the averaged NEES falls as q_alpha grows: bisect (in log q) for a mean of 3 = dim x
    lo, hi = math.log(1e-5), math.log(1e-1)
    for _ in range(7):
        mid = 0.5 * (lo + hi)
        if _judge(math.exp(mid), x_true, z, current, params)[1] > 3.0:
            lo = mid
        else:
            hi = mid
    q = math.exp(0.5 * (lo + hi))
    if _judge(q, x_true, z, current, params)[0] >= 0.9:
        return q
    # else the fraction test itself, around that value: keep the best
    candidates = q * np.geomspace(0.5, 2.0, 5)
    shares = [_judge(c, x_true, z, current, params)[0] for c in candidates]
    return float(candidates[int(np.argmax(shares))])


ANSWER_CONSISTENCY = """
The innovations are the speed readings minus their prediction. The α-error shows in them
only through the small slip it causes, against encoder noise that is much larger, so the
innovation covariance S is dominated by R and the speeds' own uncertainty: the NIS stays
close to its 2 degrees of freedom whatever q_alpha is. The NEES includes the α-error
itself, normalised by the filter's own P_αα, so it reacts at once: too small a q_alpha
makes the filter overconfident (NEES above the band), too large a q_alpha cautious (below).
On a real drive only the NIS is available, so a filter can pass the NIS test and still be
badly tuned in α: judge it with simulation studies like this one before trusting it. A
conservative filter (NEES below the band) reports a P_αα larger than its real error; a
remaining-life interval built from it is too wide: it covers the truth more often than its
nominal level, and a derating decision based on it is needlessly cautious.
"""

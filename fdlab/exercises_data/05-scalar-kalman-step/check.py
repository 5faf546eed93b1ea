"""Checks of the scalar Kalman step against filterpy (``kalman.predict``, ``kalman.update``,
``KalmanFilter``) and the steady-state gain against scipy's discrete algebraic Riccati
solver."""

import numpy as np
from filterpy import kalman
from scipy.linalg import solve_discrete_are

from fdlab.checker import api

N = 6


def probe(rng, ref):
    calls = []
    for k in range(N):
        x, P = float(rng.uniform(2, 10)), float(rng.uniform(0.01, 2.0))
        q, r = float(10 ** rng.uniform(-4, -1)), float(10 ** rng.uniform(-2, 0.5))
        z = float(x + rng.normal() * np.sqrt(r))
        calls.append(api.Call(f"pred{k}", "kalman_predict", (x, P, q), meta=(x, P, q)))
        calls.append(api.Call(f"upd{k}", "kalman_update", (x, P, z, r), meta=(x, P, z, r)))
        calls.append(api.Call(f"gain{k}", "steady_state_gain", (q, r), meta=(q, r)))
    for k in range(3):
        n = int(rng.integers(20, 80))
        q, r = float(10 ** rng.uniform(-4, -1)), float(10 ** rng.uniform(-2, 0.5))
        truth = 9.0 - np.cumsum(np.abs(rng.normal(0, np.sqrt(q), n)))  # α wears down
        z = truth + rng.normal(0, np.sqrt(r), n)
        x0, P0 = float(rng.uniform(8, 10)), float(rng.uniform(0.5, 2.0))
        calls.append(
            api.Call(f"run{k}", "kalman_filter", (z, x0, P0, q, r), meta=(z, x0, P0, q, r))
        )
    return calls


def _pair(results, key, shape, what):
    got = results.value(key)
    if not isinstance(got, list) or len(got) != 2:
        raise api.Mismatch(f"{what} must return a pair (x, P)")
    return api.as_array(got[0], shape, f"{what} x"), api.as_array(got[1], shape, f"{what} P")


def evaluate(calls, results, ref):
    meta = {c.key: c.meta for c in calls}

    def predict():
        for k in range(N):
            x, P, q = meta[f"pred{k}"]
            want = kalman.predict(np.array([x]), np.array([[P]]), F=1.0, Q=q)
            got = _pair(results, f"pred{k}", (), "kalman_predict()")
            api.close(got, [want[0][0], want[1][0, 0]], rtol=1e-12, what="(x⁻, P⁻)")

    def update():
        for k in range(N):
            x, P, z, r = meta[f"upd{k}"]
            want = kalman.update(np.array([x]), np.array([[P]]), z, r, H=np.array([[1.0]]))
            got = _pair(results, f"upd{k}", (), "kalman_update()")
            api.close(got, [want[0][0], want[1][0, 0]], rtol=1e-10, what="(x⁺, P⁺)")

    def run():
        for k in range(3):
            z, x0, P0, q, r = meta[f"run{k}"]
            kf = kalman.KalmanFilter(dim_x=1, dim_z=1)
            kf.x, kf.P = np.array([[x0]]), np.array([[P0]])
            kf.F, kf.H, kf.Q, kf.R = np.eye(1), np.eye(1), np.array([[q]]), np.array([[r]])
            xs, Ps = np.empty(z.size), np.empty(z.size)
            for j, zj in enumerate(z):
                kf.predict()
                kf.update(zj)
                xs[j], Ps[j] = kf.x[0, 0], kf.P[0, 0]
            got_x, got_p = _pair(results, f"run{k}", z.shape, "kalman_filter()")
            api.close(got_x, xs, rtol=1e-9, what="estimates")
            api.close(got_p, Ps, rtol=1e-9, what="variances")

    def gain():
        for k in range(N):
            q, r = meta[f"gain{k}"]
            prior = float(solve_discrete_are([[1.0]], [[1.0]], [[q]], [[r]])[0, 0])
            want = prior / (prior + r)
            api.close(results.value(f"gain{k}"), want, rtol=1e-9, what="K∞")

    return [
        api.check(
            "kalman_predict: the random walk keeps x, adds q to P (filterpy kalman.predict)",
            1,
            results,
            predict,
            "the prediction is off: a random walk does not move the estimate, it only "
            "makes it less certain",
        ),
        api.check(
            "kalman_update: gain, estimate and variance (filterpy kalman.update, rtol 1e-10)",
            2,
            results,
            update,
            "the update is off: K = P/(P + r), x⁺ = x + K·(z − x), P⁺ = (1 − K)·P",
        ),
        api.check(
            "kalman_filter over 20-80 readings (filterpy KalmanFilter, rtol 1e-9)",
            3,
            results,
            run,
            "the filtered sequence is off: predict then update for every reading, and "
            "return the state after each update",
        ),
        api.check(
            "steady_state_gain (scipy solve_discrete_are, rtol 1e-9)",
            2,
            results,
            gain,
            "K∞ is off: solve the fixed point for P⁻ (a quadratic equation), then K∞ = P⁻/(P⁻ + r)",
        ),
    ]

"""Checks of exercise 05: the Euler transition against fdlab.model.rhs, its Jacobian
against finite differences of that transition, and predict/update against filterpy's
ExtendedKalmanFilter."""

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter

from fdlab import model
from fdlab.checker import api
from fdlab.checker.cases import random_current, random_params, random_state

FORBIDDEN = (
    "fdlab.model.jacobian",
    "fdlab.model.make_rhs",
    "fdlab.estimation.process.transition_jacobian",
    "fdlab.estimation.process.jacobian",
)
N = 6
H = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def euler(x, i, dt, p):
    return x + dt * model.rhs(x, i, p)


def fd(x, i, dt, p):
    jac = np.zeros((3, 3))
    for j in range(3):
        h = 1e-6 * max(abs(x[j]), 1.0)
        e = np.zeros(3)
        e[j] = h
        jac[:, j] = (euler(x + e, i, dt, p) - euler(x - e, i, dt, p)) / (2 * h)
    return jac


def spd(rng, scales):
    a = rng.normal(size=(len(scales), len(scales)))
    s = np.diag(scales)
    return s @ (a @ a.T + len(scales) * np.eye(len(scales))) @ s


def probe(rng):
    calls = []
    for k in range(N):
        p = random_params(rng)
        x = random_state(rng, p)
        x[2] = min(max(x[2], 0.01 * p.d_max), 0.97 * p.d_max)
        i = random_current(rng)
        dt = float(rng.uniform(1e-4, 2e-3))
        P = spd(rng, [1.0, 0.1, 5.0])
        Q = spd(rng, [1e-2, 1e-3, 1e-2])
        R = spd(rng, [0.1, 0.01])
        z = H @ x + rng.normal(size=2) * [0.5, 0.05]
        tp = api.params_token(p)
        calls += [
            api.Call(f"tr{k}", "transition", (x, i, dt, tp), meta=(x, i, dt, p)),
            api.Call(f"F{k}", "transition_jacobian", (x, i, dt, tp), meta=(x, i, dt, p)),
            api.Call(f"pr{k}", "ekf_predict", (x, P, i, dt, Q, tp), meta=(x, P, i, dt, Q, p)),
            api.Call(f"up{k}", "ekf_update", (x, P, z, R), meta=(x, P, z, R)),
        ]
    return calls


def _pair(value, what):
    if not isinstance(value, list) or len(value) != 2:
        raise api.Mismatch(f"{what} must return a pair (x, P)")
    return api.as_array(value[0], (3,), f"{what} x"), api.as_array(value[1], (3, 3), f"{what} P")


def evaluate(calls, results):
    meta = {c.key: c.meta for c in calls}

    def trans():
        got = [api.as_array(results.value(f"tr{k}"), (3,), "transition()") for k in range(N)]
        want = [euler(*meta[f"tr{k}"]) for k in range(N)]
        api.close(got, want, rtol=1e-9, atol=1e-12, what="x_{k+1}")

    def jac():
        for k in range(N):
            want = fd(*meta[f"F{k}"])
            got = api.as_array(results.value(f"F{k}"), (3, 3), "transition_jacobian()")
            if np.any(np.abs(got - want) > 1e-6 * np.abs(want).max(axis=1, keepdims=True) + 1e-12):
                return "F differs from finite differences of the Euler step"
        return True

    def predict():
        for k in range(N):
            x, P, i, dt, Q, p = meta[f"pr{k}"]
            xp, Pp = _pair(results.value(f"pr{k}"), "ekf_predict()")
            F = fd(x, i, dt, p)
            api.close(xp, euler(x, i, dt, p), rtol=1e-9, atol=1e-12, what="predicted x")
            want = F @ P @ F.T + Q
            api.close(Pp, want, rtol=1e-5, atol=1e-7 * np.abs(want).max(), what="predicted P")

    def update():
        for k in range(N):
            x, P, z, R = meta[f"up{k}"]
            ekf = ExtendedKalmanFilter(dim_x=3, dim_z=2)
            ekf.x, ekf.P = x.copy(), P.copy()
            ekf.update(z, HJacobian=lambda _x: H, Hx=lambda s: H @ s, R=R)
            xu, Pu = _pair(results.value(f"up{k}"), "ekf_update()")
            api.close(xu, ekf.x, rtol=1e-8, atol=1e-10, what="updated x")
            api.close(Pu, ekf.P, rtol=1e-6, atol=1e-9 * np.abs(ekf.P).max(), what="updated P")

    return [
        api.check(
            "transition: one Euler step of eqs. 4, 5, 14 (rtol 1e-9)",
            1,
            results,
            trans,
            "x_{k+1} is off: it is x + dt·f(x, I)",
        ),
        api.check(
            "transition_jacobian matches finite differences (rtol 1e-6)",
            4,
            results,
            jac,
            "F is off: F = I + dt·∂f/∂x; check ∂(α·Δv)/∂D = −m·Δv and the D row",
        ),
        api.check(
            "ekf_predict: x⁻ = f(x), P⁻ = F·P·Fᵀ + Q",
            2,
            results,
            predict,
            "the prediction is off: propagate P with your F, then add Q",
        ),
        api.check(
            "ekf_update agrees with filterpy's ExtendedKalmanFilter",
            3,
            results,
            update,
            "the update is off: y = z − H·x, S = H·P·Hᵀ + R, K = P·Hᵀ·S⁻¹, "
            "x⁺ = x + K·y, P⁺ = (I − K·H)·P",
        ),
    ]

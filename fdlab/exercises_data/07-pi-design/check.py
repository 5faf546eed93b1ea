"""Checks of exercise 07a: the student's PI gains are judged on the loop that runs, with
python-control: the plant I → v2 sampled at 100 Hz behind a zero-order hold
(``control.sample_system``), the PI's sampled law, the 25 A current limit, and the wear
that encoder noise adds through kp (``control.dlyap``). Specifications only, at four wear
levels, for the paper's drive and a random one; never the gains themselves."""

import math

import control as ct
import numpy as np
from scipy.optimize import brentq

from fdlab.checker import api
from fdlab.checker.cases import random_params

DT = 0.01  # controller sample interval [s]
I_NOMINAL, I_MAX = 20.0, 25.0  # the current that sets the speed reference; the limit [A]
WEAR = (0.0, 0.3, 0.6, 0.9)
PM_NEW_DEG, PM_WORN_DEG = 60.0, 45.0
OVERSHOOT_MAX, SETTLING_MAX_S = 5.0, 4.0
NOISE_WEAR_MAX = 0.03  # extra wear from encoder noise, a share of the steady wear
SIGMA_WHEEL = 0.05 / math.sqrt(10)  # a 1-kHz encoder averaged over one sample [rad/s]


def plant(p, dbar):
    """Continuous (A, B) of eqs. 4-5 at α(D̄) and the outputs C = [v2; Δv]."""
    a = float(p.alpha(dbar * p.d_max))
    A = np.array(
        [
            [-(p.B1 + a * p.r1**2) / p.J1, a * p.r1 * p.r2 / p.J1],
            [a * p.r1 * p.r2 / p.J2, -(p.B2 + a * p.r2**2) / p.J2],
        ]
    )
    B = np.array([[p.Km / p.J1], [0.0]])
    C = np.array([[0.0, p.r2], [p.r1, -p.r2]])
    return A, B, C


def sampled(p, dbar):
    A, B, C = plant(p, dbar)
    g = ct.sample_system(ct.ss(A, B, C, np.zeros((2, 1))), DT, method="zoh")
    return np.asarray(g.A), np.asarray(g.B)[:, 0], np.asarray(g.C)


def phase_margin(kp, ki, p, dbar):
    """Phase margin [deg] of the sampled loop C(z)·G(z) (C: kp + DT·ki/(z − 1))."""
    Ad, Bd, Cd = sampled(p, dbar)
    (a, b), (c, d) = Ad

    def loop(w):  # vectorised over w: G(z) = Cd·adj(zI − Ad)·Bd / det(zI − Ad)
        z = np.exp(1j * np.asarray(w, dtype=float) * DT)
        det = (z - a) * (z - d) - b * c
        x1 = ((z - d) * Bd[0] + b * Bd[1]) / det
        x2 = (c * Bd[0] + (z - a) * Bd[1]) / det
        return (kp + DT * ki / (z - 1.0)) * (Cd[0, 0] * x1 + Cd[0, 1] * x2)

    w = np.geomspace(1e-3, math.pi / DT * 0.999, 2000)
    above = np.nonzero(np.abs(loop(w)) >= 1.0)[0]
    if above.size == 0 or above[-1] == w.size - 1:
        return -math.inf
    k = int(above[-1])
    wc = brentq(lambda x: abs(loop(x)) - 1.0, w[k], w[k + 1], xtol=1e-12)
    return 180.0 + math.degrees(np.angle(loop(wc)))


def start(kp, ki, p):
    """A start from rest with a reference step to v_ref (β = 0, new drive): (t, v2, u)."""
    Ad, Bd, Cd = sampled(p, 0.0)
    A, B, C = plant(p, 0.0)
    v_ref = float(C[0] @ np.linalg.solve(-A, B[:, 0]) * I_NOMINAL)
    n = int(12.0 / DT)
    x, integral = np.zeros(2), 0.0
    v2, u = np.empty(n), np.empty(n)
    for k in range(n):
        v2[k] = Cd[0] @ x
        u[k] = -kp * v2[k] + integral
        integral += DT * ki * (v_ref - v2[k])
        x = Ad @ x + Bd * u[k]
    return np.arange(n) * DT, v2, u, v_ref


def noise_wear_share(kp, ki, p):
    """Var(Δv) at the samples from white noise on the measured v2, over the steady Δv*²."""
    Ad, Bd, Cd = sampled(p, 0.0)
    A, B, C = plant(p, 0.0)
    cl = np.zeros((3, 3))
    cl[:2, :2] = Ad - np.outer(Bd, kp * Cd[0])
    cl[:2, 2] = Bd
    cl[2, :2] = -DT * ki * Cd[0]
    cl[2, 2] = 1.0
    g = np.append(-kp * Bd, -DT * ki)
    if np.max(np.abs(np.linalg.eigvals(cl))) >= 1.0:
        return math.inf
    sigma_v2 = p.r2 * SIGMA_WHEEL
    cov = ct.dlyap(cl, np.outer(g, g) * sigma_v2**2)
    slip = np.append(Cd[1], 0.0)
    steady_slip = float(C[1] @ np.linalg.solve(-A, B[:, 0]) * I_NOMINAL)
    return float(slip @ cov @ slip) / steady_slip**2


def probe(rng, ref):
    other = random_params(rng, spread=0.05)
    return [
        api.Call("paper", "design_pi", (api.params_token(ref.PAPER),), meta=ref.PAPER),
        api.Call("other", "design_pi", (api.params_token(other),), meta=other),
    ]


def evaluate(calls, results, ref):
    meta = {c.key: c.meta for c in calls}
    cache = {}

    def gains(key):
        got = api.as_array(results.value(key), (2,), "design_pi()").real
        kp, ti = (float(v) for v in got)
        if not (math.isfinite(kp) and math.isfinite(ti) and kp > 0 and ti > DT):
            raise api.Mismatch("kp must be finite and > 0, ti finite and > DT = 0.01 s")
        return kp, kp / ti

    def figures(key):
        if key not in cache:
            kp, ki = gains(key)
            p = meta[key]
            t, v2, u, v_ref = start(kp, ki, p)
            info = ct.step_info(v2, t, yfinal=v_ref, SettlingTimeThreshold=0.02)
            cache[key] = {
                "pm": [phase_margin(kp, ki, p, d) for d in WEAR],
                "overshoot": float(info["Overshoot"]),
                "settling": float(info["SettlingTime"]),
                "peak": float(np.max(u)),
                "noise": noise_wear_share(kp, ki, p),
            }
        return cache[key]

    def spec(test_one):
        def test():
            bad = [k for k in ("paper", "other") if not test_one(figures(k))]
            names = {"paper": "the paper's drive", "other": "the second drive"}
            return True if not bad else f"not met for {' and '.join(names[k] for k in bad)}"

        return test

    def margins(f):
        return f["pm"][0] >= PM_NEW_DEG and min(f["pm"]) >= PM_WORN_DEG

    def step(f):
        return f["overshoot"] <= OVERSHOOT_MAX and f["settling"] <= SETTLING_MAX_S

    return [
        api.check(
            f"phase margin of the sampled loop ≥ {PM_NEW_DEG:g}° new, ≥ {PM_WORN_DEG:g}° up "
            "to D̄ = 0.9",
            3,
            results,
            spec(margins),
            "the loop is not robust enough along the wear path: lower the crossover, or "
            "put the PI zero on the new drive's slow pole",
        ),
        api.check(
            f"start from rest: overshoot ≤ {OVERSHOOT_MAX:g} %, 2 % settling ≤ "
            f"{SETTLING_MAX_S:g} s (control.step_info)",
            2,
            results,
            spec(step),
            "the start is too slow or overshoots: a zero far from the slow pole leaves a "
            "slow tail, a small kp a slow loop",
        ),
        api.check(
            f"start from rest: the current never exceeds the {I_MAX:g} A limit",
            2,
            results,
            spec(lambda f: f["peak"] <= I_MAX),
            "the start asks for more current than the drive may draw: the loop would "
            "saturate and the linear design would no longer hold",
        ),
        api.check(
            f"encoder noise adds at most {NOISE_WEAR_MAX:.0%} to the steady wear (control.dlyap)",
            2,
            results,
            spec(lambda f: f["noise"] <= NOISE_WEAR_MAX),
            "the loop is too fast for the encoders: kp passes their noise to the current, "
            "and the wear grows with the square of the slip",
        ),
    ]

"""Checks of exercise 04 (gain scheduling): the plant's poles against fdlab's linearization
(python-control ``linearize``), the phase margin and crossover of a given PI against the
loop's frequency response computed here from the same plant, and the student's schedule
judged by specification along the wear path."""

import math

import numpy as np
from scipy.optimize import brentq

from fdlab.checker import api
from fdlab.checker.cases import random_params

WEAR_PATH = (0.0, 0.3, 0.6, 0.9, 0.95)
CROSSOVER, CROSSOVER_TOL = 2.0, 0.1
PM_MIN_DEG = 80.0


def plant(ref, dbar, p):
    """(A, B, C, D) of I → v2 at D̄, from fdlab's linearization."""
    g = ref.linearize_at(20.0, dbar, p, mechanical_only=True)["v2", "current"]
    return g.A, g.B, g.C, g.D


def loop(kp, ti, abcd, w):
    """L(jω) = C(jω)·G(jω) on an array of frequencies."""
    A, B, C, D = abcd
    s = 1j * np.asarray(w, dtype=float)
    g = np.array([(C @ np.linalg.solve(sk * np.eye(2) - A, B) + D)[0, 0] for sk in s])
    return kp * (1.0 + 1.0 / (ti * s)) * g


def margin(kp, ti, abcd):
    """(phase margin [deg], crossover [rad/s]); |L| falls monotonically here."""
    log_wc = brentq(
        lambda lw: abs(loop(kp, ti, abcd, [math.exp(lw)])[0]) - 1.0, -12.0, 12.0, xtol=1e-12
    )
    wc = math.exp(log_wc)
    return 180.0 + math.degrees(np.angle(loop(kp, ti, abcd, [wc])[0])), wc


def probe(rng, ref):
    calls = []
    for k in range(4):
        p = random_params(rng, spread=0.2)
        dbar = float(rng.uniform(0, 0.95))
        kp, ti = float(rng.uniform(1, 10)), float(rng.uniform(0.1, 2.0))
        tp = api.params_token(p)
        calls.append(api.Call(f"poles{k}", "plant_poles", (dbar, tp), meta=(dbar, p)))
        calls.append(api.Call(f"pm{k}", "phase_margin", (kp, ti, dbar, tp), meta=(kp, ti, dbar, p)))
        calls.append(api.Call(f"wc{k}", "crossover", (kp, ti, dbar, tp), meta=(kp, ti, dbar, p)))
    other = random_params(rng, spread=0.15)
    points = [(d, ref.PAPER) for d in WEAR_PATH] + [(float(rng.uniform(0, 0.95)), other)]
    for k, (d, p) in enumerate(points):
        calls.append(
            api.Call(f"gains{k}", "scheduled_gains", (d, api.params_token(p)), meta=(d, p))
        )
    return calls


def evaluate(calls, results, ref):
    meta = {c.key: c.meta for c in calls}
    keys = [c.key for c in calls]
    plants = {}

    def plant_of(dbar, p):  # every reference plant is linearized once
        key = (dbar, id(p))
        if key not in plants:
            plants[key] = plant(ref, dbar, p)
        return plants[key]

    def poles():
        for key in (k for k in keys if k.startswith("poles")):
            dbar, p = meta[key]
            want = np.sort(np.linalg.eigvals(plant_of(dbar, p)[0]).real)
            got = np.sort(api.as_array(results.value(key), (2,), "plant_poles()").real)
            api.close(got, want, rtol=1e-6, what="poles")

    def margins(index, what):
        def test():
            for key in (k for k in keys if k.startswith(("pm", "wc")[index])):
                kp, ti, dbar, p = meta[key]
                want = margin(kp, ti, plant_of(dbar, p))[index]
                got = api.as_array(results.value(key), (), what)
                api.close(got, want, rtol=1e-3, what=what)

        return test

    def schedule():
        bad = []
        for key in (k for k in keys if k.startswith("gains")):
            dbar, p = meta[key]
            gains = api.as_array(results.value(key), (2,), "scheduled_gains()").real
            kp, ti = (float(v) for v in gains)
            if not (math.isfinite(kp) and math.isfinite(ti) and kp > 0 and ti > 0):
                raise api.Mismatch("kp and ti must be finite and > 0")
            pm, wc = margin(kp, ti, plant_of(dbar, p))
            if abs(wc - CROSSOVER) > CROSSOVER_TOL or pm < PM_MIN_DEG:
                bad.append(f"D̄ = {dbar:.2f}")
        return True if not bad else f"not met at {', '.join(bad)}"

    return [
        api.check(
            "plant_poles: the eigenvalues of eqs. 4-5 at α(D̄) (rtol 1e-6)",
            2,
            results,
            poles,
            "the poles are off: A is the 2×2 matrix of eqs. 4-5 at frozen α = α(D̄·Dmax)",
        ),
        api.check(
            "phase_margin of a given PI along the wear path (rtol 1e-3)",
            2,
            results,
            margins(0, "phase margin [deg]"),
            "the phase margin is off: the loop is C·G with C = kp·(1 + 1/(ti·s)) and G "
            "the plant I → v2 = r2·ω2",
        ),
        api.check(
            "crossover of a given PI (rtol 1e-3)",
            1,
            results,
            margins(1, "crossover [rad/s]"),
            "the crossover is off: it is where |C·G(jω)| = 1 (the gain crossover)",
        ),
        api.check(
            f"scheduled_gains: crossover {CROSSOVER:g} ± {CROSSOVER_TOL:g} rad/s and phase "
            f"margin ≥ {PM_MIN_DEG:g}° at D̄ = 0 … 0.95",
            3,
            results,
            schedule,
            "the schedule does not hold the loop: the slow pole moves as α falls, so ti "
            "must follow it, and kp must restore |C·G| = 1 at the crossover",
        ),
    ]

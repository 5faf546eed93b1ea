"""Checks of exercise 01 against fdlab's drive model (eqs. 4, 5, 14 and Table 2)."""

import numpy as np

from fdlab.checker import api
from fdlab.checker.cases import random_current, random_params, random_state

N = 12
KEYS = ("motor", "load", "load_wheel", "damping_motor", "damping_wheel", "contact")
RTOL = 1e-9


def probe(rng, ref):
    calls = []
    for k in range(N):
        p = random_params(rng)
        x = random_state(rng, p)
        i = random_current(rng)
        meta = (x, i, p)
        args = (x, i, api.params_token(p))
        calls.append(api.Call(f"rhs{k}", "rhs", args, meta=meta))
        calls.append(api.Call(f"pow{k}", "powers", args, meta=meta))
    return calls


def _ref_powers(ref, x, i, p):
    w1, w2, d = x
    return {
        "motor": ref.power_motor(i, w1, p),
        "load": ref.power_load(w1, w2, d, p),
        "load_wheel": ref.power_load_wheel(w1, w2, d, p),
        "damping_motor": ref.power_damping_motor(w1, p),
        "damping_wheel": ref.power_damping_wheel(w2, p),
        "contact": ref.power_contact(w1, w2, d, p),
    }


def _powers(results, k):
    got = results.value(f"pow{k}")
    if not isinstance(got, dict):
        raise api.Mismatch(f"powers() must return a dict, got {type(got).__name__}")
    missing = [key for key in KEYS if key not in got]
    if missing:
        raise api.Mismatch(f"powers() is missing the key(s) {', '.join(missing)}")
    return {key: float(api.as_array(got[key], (), f"powers()[{key!r}]")) for key in KEYS}


def evaluate(calls, results, ref):
    metas = {c.key: c.meta for c in calls}

    def rhs_rows(rows):
        got = np.array([api.as_array(results.value(f"rhs{k}"), (3,), "rhs()") for k in range(N)])
        want = np.array([ref.rhs(*metas[f"rhs{k}"]) for k in range(N)])
        return got[:, rows], want[:, rows]

    def rhs_speeds():
        got, want = rhs_rows([0, 1])
        api.close(got, want, rtol=RTOL, atol=1e-9, what="dω1/dt, dω2/dt")

    def rhs_wear():
        got, want = rhs_rows([2])
        api.close(got, want, rtol=RTOL, atol=1e-12, what="dD/dt")

    def powers_match(keys):
        def test():
            for key in keys:
                got = [_powers(results, k)[key] for k in range(N)]
                want = [float(_ref_powers(ref, *metas[f"pow{k}"])[key]) for k in range(N)]
                api.close(got, want, rtol=RTOL, atol=1e-12, what=f"P[{key!r}]")

        return test

    def nontrivial():
        if all(_powers(results, k)[key] == 0.0 for k in range(N) for key in ("load", "motor")):
            raise api.Mismatch("the powers are all zero: nothing to balance yet")

    def contact_is_difference():
        nontrivial()
        for k in range(N):
            got = _powers(results, k)
            api.close(
                got["load"] - got["load_wheel"],
                got["contact"],
                rtol=1e-8,
                atol=1e-9,
                what="PL − PL* − Pc",
            )

    def energy_balance():
        nontrivial()
        for k in range(N):
            x, i, p = metas[f"rhs{k}"]
            f = api.as_array(results.value(f"rhs{k}"), (3,), "rhs()")
            got = _powers(results, k)
            dkin = p.J1 * x[0] * f[0] + p.J2 * x[1] * f[1]
            supplied = got["motor"] - got["damping_motor"] - got["damping_wheel"] - got["contact"]
            scale = abs(got["motor"]) + abs(got["damping_motor"]) + abs(got["contact"]) + 1e-9
            if abs(dkin - supplied) > 1e-8 * scale:
                return "d/dt(½J1ω1² + ½J2ω2²) ≠ Pmotor − PB1 − PB2 − Pc at some states"
        return True

    return [
        api.check(
            "rhs: dω1/dt and dω2/dt (eqs. 4, 5), rtol 1e-9",
            3,
            results,
            rhs_speeds,
            "the speed derivatives are off: check the sign of the contact force α·Δv "
            "and which radius multiplies it in each equation",
        ),
        api.check(
            "rhs: dD/dt (eq. 14), rtol 1e-9",
            2,
            results,
            rhs_wear,
            "the wear rate is off: it is c·α·Δv², with Δv = r1·ω1 − r2·ω2",
        ),
        api.check(
            "powers: Pmotor, PB1, PB2 (Table 2)",
            2,
            results,
            powers_match(("motor", "damping_motor", "damping_wheel")),
            "an electric or damping power is off: Pmotor = Km·I·ω1, PB = B·ω²",
        ),
        api.check(
            "powers: PL, PL*, Pc (Table 2, eqs. 6-9)",
            2,
            results,
            powers_match(("load", "load_wheel", "contact")),
            "a contact power is off: PL = TL·ω1 with TL = Fc·r1, PL* = TL*·ω2",
        ),
        api.check(
            "consistency: Pc = PL − PL* (eq. 8)",
            1,
            results,
            contact_is_difference,
            "your contact loss is not the difference of the two load powers",
        ),
        api.check(
            "energy balance: d/dt kinetic energy = Pmotor − PB1 − PB2 − Pc",
            2,
            results,
            energy_balance,
            "your rhs and your powers do not conserve energy: the power the motor "
            "converts must go into kinetic energy, damping and the contact",
        ),
    ]

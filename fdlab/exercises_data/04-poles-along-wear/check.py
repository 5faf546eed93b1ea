"""Checks of exercise 04 against fdlab.linear (operating point found with
control.find_operating_point), finite differences of fdlab.model.rhs, and the eigenvalues
of the reference Jacobian."""

import numpy as np

from fdlab import model
from fdlab.checker import api
from fdlab.checker.cases import random_current, random_params, random_state
from fdlab.linear import system as linear

FORBIDDEN = (
    "fdlab.model.jacobian",
    "fdlab.model.steady_state",
    "fdlab.model.make_rhs",
    "fdlab.linear.system.operating_point",
    "fdlab.linear.system.linearize_at",
    "fdlab.linear.system.jacobian_at",
    "fdlab.linear.system.pole_migration",
    "fdlab.linear.system.wear_pole_slow_manifold",
)
N = 6
WEAR_PATH = (0.0, 0.3, 0.6, 0.9, 0.99)


def fd_jacobian(x, p, i=10.0):
    """Central differences of fdlab.model.rhs, step relative to each state's scale."""
    jac = np.zeros((3, 3))
    for j in range(3):
        h = 1e-6 * max(abs(x[j]), 1.0)
        e = np.zeros(3)
        e[j] = h
        jac[:, j] = (model.rhs(x + e, i, p) - model.rhs(x - e, i, p)) / (2 * h)
    return jac


def probe(rng):
    calls = []
    for k in range(N):
        p = random_params(rng)
        i = random_current(rng) + 1.0
        dbar = float(rng.uniform(0, 0.98))
        x = random_state(rng, p)
        x[2] = min(max(x[2], 0.01 * p.d_max), 0.97 * p.d_max)
        calls.append(
            api.Call(f"op{k}", "operating_point", (i, dbar, api.params_token(p)), meta=(i, dbar, p))
        )
        calls.append(api.Call(f"jac{k}", "jacobian", (x, api.params_token(p)), meta=(x, p)))
    p = random_params(rng, spread=0.1)
    i = float(rng.uniform(10, 25))
    for k, dbar in enumerate(WEAR_PATH):
        calls.append(
            api.Call(f"poles{k}", "poles", (i, dbar, api.params_token(p)), meta=(i, dbar, p))
        )
    return calls


def evaluate(calls, results):
    meta = {c.key: c.meta for c in calls}

    def op_point():
        got = [api.as_array(results.value(f"op{k}"), (3,), "operating_point()") for k in range(N)]
        want = [linear.operating_point(*meta[f"op{k}"]).states for k in range(N)]
        api.close(got, want, rtol=1e-7, atol=1e-9, what="(ω1*, ω2*, D)")

    def jac():
        for k in range(N):
            x, p = meta[f"jac{k}"]
            want = fd_jacobian(x, p)
            scale = np.abs(want).max(axis=1, keepdims=True)
            got = api.as_array(results.value(f"jac{k}"), (3, 3), "jacobian()")
            bad = np.abs(got - want) > 1e-5 * scale + 1e-10
            if bad.any():
                rows = sorted({int(r) for r in np.nonzero(bad)[0]})
                names = ", ".join(("dω1/dt", "dω2/dt", "dD/dt")[r] for r in rows)
                raise api.Mismatch(f"{int(bad.sum())} entries off, in the row(s) of {names}")

    def pole_path():
        for k in range(len(WEAR_PATH)):
            i, dbar, p = meta[f"poles{k}"]
            got = np.sort_complex(api.as_array(results.value(f"poles{k}"), (3,), "poles()"))
            want = np.sort_complex(
                np.linalg.eigvals(model.jacobian(linear.operating_point(i, dbar, p).states, p))
            )
            if not np.all(np.abs(got - want) <= 1e-6 * np.abs(want) + 1e-12):
                return f"the poles at D̄ = {dbar:g} are off"
        return True

    return [
        api.check(
            "operating_point: dω/dt = 0 at frozen D (rtol 1e-7)",
            2,
            results,
            op_point,
            "the operating point is off: D = D̄·Dmax, then solve eqs. 4-5 with "
            "dω/dt = 0 for (ω1, ω2)",
        ),
        api.check(
            "jacobian matches finite differences of the model (rtol 1e-5)",
            4,
            results,
            jac,
            "a partial derivative is off: differentiate α·Δv and α·Δv² with the product "
            "rule; α depends on D only",
        ),
        api.check(
            "poles along the wear path D̄ = 0 … 0.99 (rtol 1e-6)",
            2,
            results,
            pole_path,
            "the poles are off: they are the eigenvalues of the Jacobian at the "
            "operating point (np.linalg.eigvals)",
        ),
    ]

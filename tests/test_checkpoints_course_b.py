"""The checkpoints of notebooks 04-07 ask for what the notebooks' own tools compute.

Each reference is compared with an independent computation on the same plant (a closed
form, a by-hand formula of the notebook), and the notebook's placeholder value fails.
"""

from __future__ import annotations

import fdlab as fd
from fdlab.checker.checkpoint import checkpoint, checkpoints


def test_wear_pole_checkpoint_is_the_slow_manifold_slope_at_15A() -> None:
    cp = checkpoints()["04-wear-pole-15A"]
    want = cp.reference()
    # notebook 04, section 3: the slow-manifold derivative matches the eigenvalue to 3e-4
    slope = fd.linear.wear_pole_slow_manifold(15.0, 0.9)
    assert abs(want / slope - 1) < 3e-4
    # and the I² law of the notebook's Predict experiment
    at_20 = fd.linear.pole_migration(20.0, [0.9]).wear[0]
    assert abs(want / at_20 - (15.0 / 20.0) ** 2) < 1e-3 * (15.0 / 20.0) ** 2
    assert checkpoint("04-wear-pole-15A", want).passed
    assert not checkpoint("04-wear-pole-15A", 0.0).passed


def test_steady_gain_checkpoint_is_the_notebooks_hand_written_recursion() -> None:
    import numpy as np

    from fdlab.checker.checkpoints.nb05 import DT, Q_PER_STEP, scalar_steady_gain

    # notebook 05, section 1: the predict/update recursion by hand, 2000 readings
    tau2 = fd.linear.pole_migration(20.0, [0.0]).time_constants[0][1]
    a, r, P = np.exp(-DT / tau2), 0.02**2, 1.0
    for _ in range(2000):
        P = a * P * a + Q_PER_STEP
        K = P / (P + r)
        P = (1 - K) * P
    want = checkpoints()["05-steady-gain"].reference()
    assert abs(K / want - 1) < 1e-4
    assert abs(want / scalar_steady_gain(0.05) - 1) > 0.5  # the notebook's own encoder differs
    assert checkpoint("05-steady-gain", K).passed
    assert not checkpoint("05-steady-gain", 0.0).passed


def test_horizon_checkpoint_is_the_notebooks_by_hand_definition() -> None:
    import numpy as np

    t, rul, eol = fd.experiments.example_predictions()
    # notebook 06: the first prediction after the last one outside ±ε_PH·EOL
    inside = np.abs(rul - (eol - t)) <= 0.1 * eol
    first = np.nonzero(~inside)[0][-1] + 1
    by_hand_h = (eol - t[first]) / 3600
    assert checkpoints()["06-horizon-10pct"].reference() == by_hand_h
    assert checkpoint("06-horizon-10pct", by_hand_h).passed
    assert not checkpoint("06-horizon-10pct", by_hand_h - 5.0).passed  # one prediction off
    assert not checkpoint("06-horizon-10pct", 0.0).passed


def test_soft_start_checkpoint_is_the_notebooks_bound_formula() -> None:
    p = fd.PAPER
    v_ref = fd.loop.nominal_speed(20.0)
    # notebook 07, the soft-start experiment: c (J2 v_ref / r2²)² / (α T), T = v_ref / accel
    by_hand = p.c * (p.J2 * v_ref / p.r2**2) ** 2 / (10.0 * (v_ref / 0.02))
    want = checkpoints()["07-soft-start-bound"].reference()
    assert abs(want / by_hand - 1) < 1e-12
    # the bound of the notebook's E4 reading: 2τ2 for the open loop's step
    tau2 = fd.linear.pole_migration(20.0, [0.0]).time_constants[0][1]
    w2 = fd.steady_state(20.0, 10.0, p)[1]
    assert round(p.c * (p.J2 * w2 / p.r2) ** 2 / (10.0 * 2 * tau2), 1) == 6.6
    assert checkpoint("07-soft-start-bound", by_hand).passed
    assert not checkpoint("07-soft-start-bound", 2 * by_hand).passed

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

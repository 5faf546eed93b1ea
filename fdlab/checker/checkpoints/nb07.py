"""Checkpoints of notebook 07 (reliability-adaptive control: the wear bound of a soft start)."""

from ..checkpoint import Checkpoint


def soft_start_bound(accel: float, alpha: float = 10.0) -> float:
    """Lower bound ``c (J2 Δω / r2)² / (α T)`` on the wear of a ramp from rest to v_ref [–].

    ``Δω = v_ref / r2`` with ``v_ref`` the open loop's steady wheel speed at 20 A when new,
    and ``T = v_ref / accel`` the ramp's duration [s].
    """
    from fdlab.loop.policy import nominal_speed
    from fdlab.params import PAPER

    v_ref = nominal_speed(20.0)
    impulse = PAPER.J2 * (v_ref / PAPER.r2) / PAPER.r2
    return PAPER.c * impulse**2 / (alpha * (v_ref / accel))


CHECKPOINTS = [
    Checkpoint(
        "07-soft-start-bound",
        question="the wear lower bound of a 0.02 m/s² ramp from rest to v_ref on a new drive",
        unit="–",
        reference=lambda: soft_start_bound(0.02),
        rtol=1e-3,
        hint="the impulse is J2·Δω/r2 with Δω = v_ref/r2; T is the ramp's duration v_ref/accel.",
    ),
]

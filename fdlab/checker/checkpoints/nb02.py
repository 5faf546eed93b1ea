"""Checkpoints of notebook 02 (a whole life, the duty cycle and its sharp-stage increments)."""

from ..checkpoint import Checkpoint


def _cycle_increment_1s() -> float:
    """A stop, a 1-s rest and the restart from the slow manifold of a new contact (20 A).

    The deterioration gained over the rest and the 5-s window after the restart, minus what
    the slow flow deposits in those 5 s: the notebook's ``cycle_increment(0.0, 1.0)``.
    """
    import fdlab as fd

    current, t_high, t_low, window = 20.0, 10_000.0, 1.0, 5.0
    p = fd.PAPER
    w1, w2 = fd.steady_state(current, p.alpha0, p)
    run = fd.simulate(
        fd.square(current, t_high, t_low),
        p,
        t_start=t_high,
        t_end=t_high + t_low + window,
        initial_state=(float(w1), float(w2), 0.0),
    )
    slow = float(fd.quasi_steady_wear_rate(current, p.alpha0, p))
    return float(run.deterioration[-1] - slow * window)


CHECKPOINTS = [
    Checkpoint(
        "02-cycle-increment-1s",
        question=(
            "the deterioration a stop, a 1-s rest and the restart deposit beyond the slow "
            "flow, for a new contact at 20 A (the notebook's cycle_increment)"
        ),
        unit="–",
        reference=_cycle_increment_1s,
        rtol=1e-3,
        hint=(
            "call the notebook's cycle_increment with D = 0 and t_low = 1.0; the window "
            "after the restart stays 5 s."
        ),
    ),
]

"""The rest of the sharp stage before the reduced model: ``benchmarks/results/settle.json``.

From the true state of Fig. 10's drive 1 s into cycles 20 and 30 (where a prediction is
made, at the end of the filter's full-rate window), the remaining life by the reduced model
alone (:func:`fdlab.reliability.rul_samples`, sharp stage assumed over) and after the full
model has run the rest of the stage (:func:`fdlab.reliability.predict_rul` with
``settle``), each against the full simulator's, as relative errors.

Run: ``python benchmarks/bench_settle.py``
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import write_result

from fdlab import inputs
from fdlab.params import PAPER
from fdlab.reliability.rul import SHARP_STAGE_S, predict_rul, rul_samples
from fdlab.simulation import simulate

AFTER_SWITCH_ON = 1.0
"""Where the prediction is made, after the switch-on [s]."""


def relative_errors(cycle: int) -> dict[str, float]:
    """Relative RUL errors 1 s into ``cycle``: reduced model alone, and settled first."""
    square = inputs.square(20.0, 10_000.0, 10.0)
    full = float(simulate(square, PAPER).failure_time)
    t0 = cycle * 10_010.0 + AFTER_SWITCH_ON
    r = simulate(square, PAPER, t_end=t0)
    alpha = float(PAPER.alpha(r.deterioration[-1]))
    on_left = 10_000.0 - AFTER_SWITCH_ON
    plain = float(rul_samples([alpha], [10.0], [0.01], on_remaining=on_left)[0])
    settled = predict_rul(
        t0,
        [alpha],
        [10.0],
        [0.01],
        on_remaining=on_left,
        speeds=[r.omega_motor[-1], r.omega_wheel[-1]],
        settle=SHARP_STAGE_S - AFTER_SWITCH_ON,
    ).median
    true_rul = full - t0
    return {"plain": (t0 + plain - full) / true_rul, "settled": (t0 + settled - full) / true_rul}


def main() -> None:
    """Compute the errors at cycles 20 and 30 and write ``settle.json``."""
    figures = {f"cycle{c}": relative_errors(c) for c in (20, 30)}
    print(figures)
    write_result("settle", figures)


if __name__ == "__main__":
    main()

"""
A custom duty cycle
===================

The paper's Fig. 10 runs the drive at 20 A for 10 000 s, then rests it for 10 s. A commuter's
e-bike does something else: a flat stretch at a moderate current, a stop at a traffic light,
a climb at full current, a longer stop. Any piecewise-constant (or piecewise-linear) current
is a schedule; repeated with ``period``, it is a duty cycle, and the simulator integrates it
segment by segment until the contact fails.
"""

# %%
# One cycle of 20 minutes: 14 min on the flat at 12 A, a 30-s stop, 5 min of climbing at
# 20 A, a 30-s stop. The knots are the instants at which the current changes [s].
import matplotlib.pyplot as plt
import numpy as np

import fdlab as fd

knots = np.array([0.0, 840.0, 870.0, 1170.0])  # [s]
currents = np.array([12.0, 0.0, 20.0, 0.0])  # [A]
commute = fd.inputs.from_arrays(knots, currents, period=1200.0)

life = fd.simulate(commute, fd.PAPER)
fig10 = fd.simulate(fd.inputs.square(20.0, t_high=10_000.0, t_low=10.0), fd.PAPER)
print(f"commuter cycle: {life.failure_time_h:.1f} h")
print(f"Fig. 10 duty cycle: {fig10.failure_time_h:.1f} h")

# %%
# Every start is a sharp stage with a large slip, so many short trips wear the contact much
# faster than a few long ones, even at a lower mean current.
sig = life.signals()
fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 5), layout="constrained")
ax1.plot(life.t / 3600.0, fd.PAPER.dbar(life.states[:, 2]), label="commuter cycle")
ax1.plot(fig10.t / 3600.0, fd.PAPER.dbar(fig10.states[:, 2]), label="Fig. 10 duty cycle")
ax1.set_ylabel("normalised deterioration D̄ [–]")
ax1.legend()
ax2.plot(life.t / 3600.0, sig["v2"], lw=0.5)
ax2.set_xlabel("time [h]")
ax2.set_ylabel("wheel speed v2 [m/s]")
plt.show()

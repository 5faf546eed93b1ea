"""
Linearise and Bode along the wear path
======================================

The drive is a python-control ``nlsys``, so it can be linearised anywhere along its life.
:func:`fdlab.linear.linearize_at` gives the linear model at the quasi-steady operating point
of a current ``I`` and a wear state ``D̄``; ``mechanical_only=True`` freezes the contact and
keeps the two speeds — the plant a speed controller sees over seconds.
"""

# %%
import control as ct
import matplotlib.pyplot as plt
import numpy as np

import fdlab as fd

omega = np.logspace(-2, 3, 400)  # [rad/s]
fig, (mag, phase) = plt.subplots(2, 1, sharex=True, figsize=(7, 5), layout="constrained")
for dbar in (0.0, 0.5, 0.9):
    plant = fd.linear.linearize_at(20.0, dbar, mechanical_only=True)
    v2 = plant[plant.output_labels.index("v2"), 0]  # current -> wheel speed
    response = ct.frequency_response(v2, omega)
    mag.loglog(omega, np.abs(response.complex).ravel(), label=f"D̄ = {dbar}")
    phase.semilogx(omega, np.degrees(np.unwrap(np.angle(response.complex).ravel())))
    print(f"D̄ = {dbar}: poles {np.round(np.sort(plant.poles().real), 3)} 1/s")
mag.set_ylabel("|v2 / I| [m/s per A]")
mag.legend()
phase.set_ylabel("phase [deg]")
phase.set_xlabel("frequency [rad/s]")
plt.show()

# %%
# As the contact wears (α falls) the slow mechanical pole moves towards the origin: the
# wheel answers the motor ever more slowly, and a speed loop designed for a new drive loses
# bandwidth and phase margin late in life. The 3-state model (``mechanical_only=False``)
# adds the wear pole, small and positive.
full = fd.linear.linearize_at(20.0, 0.5)
print("3-state poles at D̄ = 0.5:", np.sort(full.poles().real), "1/s")

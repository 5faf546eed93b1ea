"""
Another wear law
================

The paper's contact coefficient falls linearly with the deterioration, ``α = b − m·D``
(eq. 15). fdlab takes any monotone law ``α(D)`` that reaches 0 at ``Dmax``: here
:class:`~fdlab.ExponentialWear`, a convex law that loses α fast at first and slowly
later, against the linear law with the same ``α(0)`` and ``Dmax``.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import fdlab as fd

convex = fd.DriveParams(wear=fd.ExponentialWear(b=fd.PAPER.alpha0, d_max=fd.PAPER.d_max, k=2.0))
duty = fd.inputs.square(20.0, t_high=10_000.0, t_low=10.0)  # the paper's Fig. 10

lives = {
    "linear (eq. 15)": fd.simulate(duty, fd.PAPER),
    "exponential, k = 2": fd.simulate(duty, convex),
}
for name, life in lives.items():
    print(f"{name:20s} failure at {life.failure_time_h:6.1f} h")

# %%
# Left: the two laws. Right: the contact coefficient over the life. The convex law starts
# losing α at once, which raises the slip — and so the wear rate — early in life.
d = np.linspace(0.0, fd.PAPER.d_max, 200)
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(8, 3.5), layout="constrained")
ax1.plot(d, fd.PAPER.alpha(d), label="linear (eq. 15)")
ax1.plot(d, convex.alpha(d), label="exponential, k = 2")
ax1.set_xlabel("deterioration D [–]")
ax1.set_ylabel("contact coefficient α [N·s/m]")
ax1.legend()
for (name, life), params in zip(lives.items(), (fd.PAPER, convex), strict=True):
    ax2.plot(life.t / 3600.0, params.alpha(life.states[:, 2]), label=name)
ax2.set_xlabel("time [h]")
ax2.set_ylabel("α [N·s/m]")
plt.show()

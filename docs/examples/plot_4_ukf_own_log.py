"""
A UKF on your own log
=====================

A drive in the field logs its motor current and the two encoder speeds. Given such a log, a
:class:`~fdlab.estimation.DriveEstimator` tracks the contact coefficient α and the wear D̄.
Here the "log" is simulated — a half-worn drive (α = 5 N·s/m) started at 20 A and read by
1-kHz encoders — so that the estimate can be compared with the truth; with a real log, load
the three columns instead.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import fdlab as fd

# --- the log: time [s], current [A], measured omega1 and omega2 [rad/s] ----------------
true_dbar = 0.5
start = (0.0, 0.0, fd.PAPER.deterioration_at(true_dbar))
spec = fd.estimation.DEFAULT_SENSORS
t = fd.estimation.sample_times(0.0, 2.0, spec)
truth = fd.simulate(fd.inputs.step(20.0), fd.PAPER, t_end=2.0, initial_state=start, t_eval=t)
keep = np.isin(truth.t, t)  # the encoder instants (the result also holds t = 0)
t, omega = truth.t[keep], truth.states[keep, :2]
true_alpha = fd.PAPER.alpha(truth.states[keep, 2])  # the start-up itself wears the contact
rng = np.random.default_rng(7)
log_current = np.full(t.size, 20.0)
log_omega = fd.estimation.corrupt(omega, spec, rng)

# %%
# The filter believes the drive new (D̄ = 0 ± 0.3); the unknown-law formulation estimates α
# directly, as one would for a unit whose wear law nobody knows.
est = fd.estimation.DriveEstimator(
    fd.estimation.FilterConfig("ukf", formulation="unknown"), prior_sigma_dbar=0.3
)
track = np.array(
    [
        [e.alpha, e.alpha_sigma]
        for e in (est.step(z, i) for z, i in zip(log_omega, log_current, strict=True))
    ]
)
print(
    f"after {t[-1]:.0f} s: α̂ = {track[-1, 0]:.3f} ± {track[-1, 1]:.3f} N·s/m "
    f"(truth {true_alpha[-1]:.3f})"
)

fig, ax = plt.subplots(figsize=(7, 3.5), layout="constrained")
ax.plot(t, track[:, 0], label="UKF estimate α̂")
ax.fill_between(
    t, track[:, 0] - 2 * track[:, 1], track[:, 0] + 2 * track[:, 1], alpha=0.3, label="± 2σ"
)
ax.plot(t, true_alpha, "k--", label="truth α")
ax.set_ylim(0.0, 12.0)
ax.set_xlabel("time since start-up [s]")
ax.set_ylabel("α [N·s/m]")
ax.legend()
plt.show()

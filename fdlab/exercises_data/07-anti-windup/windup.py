"""Exercise 07 (anti-windup): the PI speed loop through a derating event, with and
without anti-windup.

The drive's sampled mechanics are given (``drive_sample``, ``cruise``): don't change
them. Fill in the TODOs, then run ``fdlab check 07-anti-windup``.
"""

# Scaffolding: some names below are for you to use.
# ruff: noqa: F401, F841

import numpy as np

from fdlab.params import PAPER

# --- given: the drive at frozen contact coefficient, sampled at DT ----------------------
DT = 0.01  # sample interval of the controller [s] (100 Hz, zero-order hold)
SUBSTEPS = 4  # Runge-Kutta steps per sample


def drive_rhs(w1, w2, current, alpha, params):
    """dω1/dt, dω2/dt of eqs. 4-5 at a frozen contact coefficient α [N·s/m]."""
    p = params
    fc = alpha * (p.r1 * w1 - p.r2 * w2)
    return (p.Km * current - p.r1 * fc - p.B1 * w1) / p.J1, (p.r2 * fc - p.B2 * w2) / p.J2


def drive_sample(w1, w2, current, alpha, params):
    """The speeds one sample DT later, the current held constant (classical RK4)."""
    h = DT / SUBSTEPS
    for _ in range(SUBSTEPS):
        a1, a2 = drive_rhs(w1, w2, current, alpha, params)
        b1, b2 = drive_rhs(w1 + h / 2 * a1, w2 + h / 2 * a2, current, alpha, params)
        c1, c2 = drive_rhs(w1 + h / 2 * b1, w2 + h / 2 * b2, current, alpha, params)
        d1, d2 = drive_rhs(w1 + h * c1, w2 + h * c2, current, alpha, params)
        w1 = w1 + h / 6 * (a1 + 2 * b1 + 2 * c1 + d1)
        w2 = w2 + h / 6 * (a2 + 2 * b2 + 2 * c2 + d2)
    return w1, w2


def cruise(params):
    """(ω1, ω2, I, v_ref) of the new drive cruising at 20 A: speeds [rad/s], I [A], v [m/s]."""
    p, alpha, current = params, params.alpha0, 20.0
    det = (p.B1 + alpha * p.r1**2) * (p.B2 + alpha * p.r2**2) - (alpha * p.r1 * p.r2) ** 2
    w1 = (p.B2 + alpha * p.r2**2) * p.Km * current / det
    w2 = alpha * p.r1 * p.r2 * p.Km * current / det
    return w1, w2, current, p.r2 * w2


# --- yours -----------------------------------------------------------------------------
def pi_step(integral, ref, meas, i_max, kp, ti, tt, mode):
    """One sample of the PI speed controller: ``(u [A], next integral [A])``.

    ``ref`` and ``meas`` are the reference and the measured wheel speed v2 [m/s]; the
    output is limited to [0, ``i_max``] A. Setpoint weight 0: the unsaturated output is
    v = −kp·meas + integral (the reference enters only through the integral, of the error
    e = ref − meas, with integral time ``ti`` [s]). ``mode`` says what the integral does
    while the output is limited: ``"none"`` (it keeps integrating), ``"conditional"``
    (it stops while v is beyond a limit and e pushes further beyond it) or
    ``"back-calculation"`` (it is pulled back by (u − v)/``tt``, tracking time ``tt`` [s]).
    """
    # TODO
    return 0.0, integral


def derating_event(kp, ti, tt, mode, params=PAPER):
    """The loop through a derating event: a dict of arrays ``v2`` [m/s] (the measured
    speed), ``integral`` [A] (after each sample) and ``current`` [A], one per sample.

    The new drive cruises at 20 A (``cruise``); the loop holds its speed v_ref, with the
    integral started bumpless (the first output is the cruise current). At each sample:
    measure v2, compute the current with ``pi_step``, hold it for DT (``drive_sample``).
    The current limit is 25 A for 500 samples, 15 A for 3000, then 25 A for 4000 more.
    """
    # TODO
    n = 7500
    return {"v2": np.zeros(n), "integral": np.zeros(n), "current": np.zeros(n)}

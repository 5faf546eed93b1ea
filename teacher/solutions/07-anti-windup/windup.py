"""Reference solution of exercise 07 (anti-windup) (the self-test checks that it passes)."""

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


# --- the solution ---------------------------------------------------------------------
def pi_step(integral, ref, meas, i_max, kp, ti, tt, mode):
    v = -kp * meas + integral  # setpoint weight 0: the reference enters the integral only
    u = min(max(v, 0.0), i_max)
    e = ref - meas
    if mode == "back-calculation":
        integral = integral + DT * (kp / ti * e + (u - v) / tt)
    elif mode == "conditional":
        if not ((v >= i_max and e > 0.0) or (v <= 0.0 and e < 0.0)):
            integral = integral + DT * kp / ti * e
    else:
        integral = integral + DT * kp / ti * e
    return u, integral


def derating_event(kp, ti, tt, mode, params=PAPER):
    w1, w2, current, v_ref = cruise(params)
    alpha = params.alpha0
    integral = current + kp * v_ref  # bumpless: the output starts at the cruise current
    limits = [25.0] * 500 + [15.0] * 3000 + [25.0] * 4000
    v2 = np.empty(len(limits))
    integrals = np.empty(len(limits))
    currents = np.empty(len(limits))
    for k, i_max in enumerate(limits):
        meas = params.r2 * w2
        u, integral = pi_step(integral, v_ref, meas, i_max, kp, ti, tt, mode)
        v2[k], integrals[k], currents[k] = meas, integral, u
        w1, w2 = drive_sample(w1, w2, u, alpha, params)
    return {"v2": v2, "integral": integrals, "current": currents}


def overshoot(v2, v_ref):
    return float(np.max(np.asarray(v2)[3500:]) / v_ref - 1.0)

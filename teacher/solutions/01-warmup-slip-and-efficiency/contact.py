"""Reference solution of exercise 01 (warm-up) (the self-test checks that it passes)."""

import numpy as np


def slip_speed(omega_motor, omega_wheel, params):
    return params.r1 * np.asarray(omega_motor, dtype=float) - params.r2 * np.asarray(
        omega_wheel, dtype=float
    )


def contact_force(omega_motor, omega_wheel, deterioration, params):
    return params.alpha(deterioration) * slip_speed(omega_motor, omega_wheel, params)


def efficiency(omega_motor, omega_wheel, params):
    v1 = params.r1 * np.asarray(omega_motor, dtype=float)
    v2 = params.r2 * np.asarray(omega_wheel, dtype=float)
    return v2 / v1


def contact_loss_share(omega_motor, omega_wheel, deterioration, params):
    dv = slip_speed(omega_motor, omega_wheel, params)
    force = params.alpha(deterioration) * dv
    p_contact = force * dv
    p_load = force * params.r1 * np.asarray(omega_motor, dtype=float)
    return p_contact / p_load


ANSWER_EFFICIENCY = """
The efficiency is v2/v1 = 1 − Δv/v1: it measures the slip relative to the speed, not the
dissipated power. The wear rate is c·Pc = c·α·Δv² = c·Fc²/α: at a fixed wheel speed the
contact must still transmit the force that holds the wheel against its damping
(Fc = B2·ω2/r2), so Pc = Fc²/α stays finite however small Δv/v1 is. As α falls at a fixed
wheel speed, the force stays the same, the slip Δv = Fc/α grows, the efficiency drops and
the dissipated power (hence the wear rate) grows like 1/α.
"""

"""Reference solution of exercise 04 (gain scheduling) (the self-test checks that it passes)."""

import control as ct
import numpy as np

CROSSOVER = 2.0


def _plant(dbar, params):
    p = params
    a = float(p.alpha(dbar * p.d_max))
    A = [
        [-(p.B1 + a * p.r1**2) / p.J1, a * p.r1 * p.r2 / p.J1],
        [a * p.r1 * p.r2 / p.J2, -(p.B2 + a * p.r2**2) / p.J2],
    ]
    return ct.ss(A, [[p.Km / p.J1], [0.0]], [[0.0, p.r2]], [[0.0]])


def _pi(kp, ti):
    return ct.tf([kp * ti, kp], [ti, 0.0])


def plant_poles(dbar, params):
    return np.sort(_plant(dbar, params).poles().real)


def phase_margin(kp, ti, dbar, params):
    _gm, pm, _wpc, _wgc = ct.margin(_pi(kp, ti) * _plant(dbar, params))
    return float(pm)


def crossover(kp, ti, dbar, params):
    _gm, _pm, _wpc, wgc = ct.margin(_pi(kp, ti) * _plant(dbar, params))
    return float(wgc)


def scheduled_gains(dbar, params):
    g = _plant(dbar, params)
    ti = 1.0 / float(np.min(np.abs(g.poles().real)))
    magnitude = abs(complex(np.squeeze(ct.frequency_response(g, [CROSSOVER]).complex)))
    kp = 1.0 / (abs(1.0 + 1.0 / (ti * 1j * CROSSOVER)) * magnitude)
    return kp, ti


ANSWER_SCHEDULE = """
Gains scheduled at the true D̄ = 0.9 hold the crossover at 2 rad/s with a margin above
80°. Scheduled at 0.85, the margin is still about 80° but the crossover falls clearly
below 2 rad/s: near the end of life the plant changes fast with D̄ (α is small and the
plant gain grows quickly), so a lag of 0.05 already slows the loop noticeably — the
schedule stays stable and well damped, but its speed depends on a good estimate late in
life. The fixed gains of the new drive are worse on both counts: the crossover about
halves and the margin drops towards 50°. The crossover depends almost only on kp: above
the PI zero |C| ≈ kp, so |C·G| = 1 is set by kp times the plant gain at 2 rad/s, while ti
mostly moves the phase (a zero left behind the moving slow pole costs margin, not
crossover).
"""

"""Reference solution of exercise 06 (the self-test checks that it passes)."""

import numpy as np
from scipy.integrate import quad


def _slip(current, alpha, p):
    a = np.array(
        [
            [p.B1 + alpha * p.r1**2, -alpha * p.r1 * p.r2],
            [-alpha * p.r1 * p.r2, p.B2 + alpha * p.r2**2],
        ]
    )
    w1, w2 = np.linalg.solve(a, [p.Km * current, 0.0])
    return p.r1 * w1 - p.r2 * w2


def rul_h(dbar, current, params, threshold=0.99):
    if dbar >= threshold:
        return 0.0
    p = params

    def inv_rate(d):
        a = p.alpha(d)
        return 1.0 / (p.c * a * _slip(current, a, p) ** 2)

    return quad(inv_rate, dbar * p.d_max, threshold * p.d_max, limit=200)[0] / 3600.0


def alpha_bounds(times_h, eol_h, alpha):
    true_rul = eol_h - np.asarray(times_h, dtype=float)
    return (1 - alpha) * true_rul, (1 + alpha) * true_rul


def alpha_lambda(times_h, rul_pred_h, eol_h, alpha=0.2, lam=0.5):
    times_h = np.asarray(times_h, dtype=float)
    t_lam = times_h[0] + lam * (eol_h - times_h[0])
    pred = np.interp(t_lam, times_h, rul_pred_h)
    true = eol_h - t_lam
    return bool((1 - alpha) * true <= pred <= (1 + alpha) * true)

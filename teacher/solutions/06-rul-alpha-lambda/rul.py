"""Reference solution of exercise 06 (the self-test checks that it passes)."""

import numpy as np


def accuracy_cone(times_h, eol_h, epsilon):
    true = eol_h - np.asarray(times_h, dtype=float)
    return (1 - epsilon) * true, (1 + epsilon) * true


def alpha_lambda(times_h, rul_pred_h, eol_h, epsilon=0.2, lam=0.5):
    t = np.asarray(times_h, dtype=float)
    rul = np.asarray(rul_pred_h, dtype=float)
    t_lam = t[0] + lam * (eol_h - t[0])
    k = max(int(np.searchsorted(t, t_lam, side="right")) - 1, 0)
    true = eol_h - t[k]
    return bool(abs(rul[k] - true) <= epsilon * true)


def prognostic_horizon(times_h, rul_pred_h, eol_h, epsilon=0.05):
    t = np.asarray(times_h, dtype=float)
    rul = np.asarray(rul_pred_h, dtype=float)
    inside = np.abs(rul - (eol_h - t)) <= epsilon * eol_h
    if not inside[-1]:
        return 0.0
    outside = np.nonzero(~inside)[0]
    first = 0 if outside.size == 0 else int(outside[-1]) + 1
    return float(eol_h - t[first])


def relative_accuracy(times_h, rul_pred_h, eol_h):
    true = eol_h - np.asarray(times_h, dtype=float)
    return 1.0 - np.abs(true - np.asarray(rul_pred_h, dtype=float)) / true

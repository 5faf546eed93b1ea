"""Whole-log smoothing: the homogeneous-coordinates RTS is the extended RTS; bands cover."""

from __future__ import annotations

import json

import numpy as np
import pytest
from data_logs import short_log

from fdlab.cli import main
from fdlab.data import segments
from fdlab.data.io import write_log
from fdlab.data.smoothing import _R, _config, _ekf, _prior, plan_measurements, smooth_log
from fdlab.estimation import DriveEstimator
from fdlab.params import PAPER


class _NoBar:
    def update(self, n):
        pass


def _textbook_extended_rts(plan, R, x0, P0):
    """Forward EKF recording priors, then x_s = x + G (x_s⁺ − x⁻⁺), P_s = P + G (P_s⁺ − P⁻⁺) Gᵀ."""
    est = DriveEstimator(_config("ekf"), x0, P0, params=PAPER, R=R, t0=float(plan.t[0]))
    est.update(np.where(plan.count[0] > 0, plan.z[0], x0[:2]), _R(R, plan.count[0]))
    xs, Ps, xp, Pp, Fs = [est.x], [est.P], [None], [None], []
    for i in range(1, plan.t.size):
        dt = float(plan.t[i] - plan.t[i - 1])
        est.predict(float(plan.current[i]), dt, q_third=1e-6 if dt > 0.02 else None)
        xp.append(est.x)
        Pp.append(est.P)
        Fs.append(np.asarray(est.filter.F, dtype=float))
        est.update(np.where(plan.count[i] > 0, plan.z[i], est.x[:2]), _R(R, plan.count[i]))
        xs.append(est.x)
        Ps.append(est.P)
    xsm, Psm = [None] * len(xs), [None] * len(xs)
    xsm[-1], Psm[-1] = xs[-1], Ps[-1]
    for k in range(len(xs) - 2, -1, -1):
        G = Ps[k] @ Fs[k].T @ np.linalg.inv(Pp[k + 1])
        xsm[k] = xs[k] + G @ (xsm[k + 1] - xp[k + 1])
        Psm[k] = Ps[k] + G @ (Psm[k + 1] - Pp[k + 1]) @ G.T
    return np.array(xsm), np.array(Psm)


def test_filterpy_rts_in_homogeneous_coordinates_is_the_extended_rts():
    log = short_log(0).log.window(0.0, 100.0)
    plan = plan_measurements(log)
    sig = segments.noise_sigma(log)
    R = np.diag(np.square(sig))
    x0, P0 = _prior(plan, PAPER, sig)
    _, _, xsm, Psm, _ = _ekf(plan, PAPER, R, x0, P0, _NoBar())
    ref_x, ref_P = _textbook_extended_rts(plan, R, x0, P0)
    np.testing.assert_allclose(xsm, ref_x, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(Psm, ref_P, rtol=1e-7, atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["ekf", "ukf"])
def test_smoothed_history_tracks_the_truth(kind):
    s = short_log(1, cycles=2)
    h = smooth_log(s.log, kind=kind, b=s.params.wear.b)
    truth = np.interp(h.t, s.log.t, s.alpha)
    inside = np.abs(h.alpha - truth) <= 1.645 * h.alpha_sigma
    assert inside.mean() >= 0.75
    rmse_s = np.sqrt(np.mean((h.alpha - truth) ** 2))
    rmse_f = np.sqrt(np.mean((h.alpha_filtered - truth) ** 2))
    assert rmse_s < rmse_f
    assert abs(h.dbar[-1] - np.interp(h.t[-1], s.log.t, s.dbar)) <= 0.02


def test_estimate_cli_writes_history(tmp_path, capsys):
    log = short_log(0).log.window(0.0, 100.0)
    path = write_log(log, tmp_path / "unit.csv")
    out_dir = tmp_path / "out"
    rc = main(
        [
            "estimate",
            "--data",
            str(path),
            "--out",
            str(out_dir),
            "--filter",
            "ekf",
            "--json",
            "--quiet",
        ]
    )
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    header = (out_dir / "unit_history.csv").read_text().splitlines()[0].split(",")
    assert header[:8] == [
        "t_s",
        "alpha",
        "alpha_sigma",
        "alpha_lo",
        "alpha_hi",
        "dbar",
        "dbar_lo",
        "dbar_hi",
    ]
    assert (out_dir / "unit_history.png").stat().st_size > 10_000
    for key in ("alpha_now", "dbar_now", "dbar_now_sigma", "updates", "csv", "plot"):
        assert key in out

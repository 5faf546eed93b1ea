"""Speed of fdlab's filters against a plain filterpy UKF, measured side by side in one run.

Run: ``python benchmarks/bench_filters.py [runs]`` (default 3 start-ups of 1000 samples).
Writes ``benchmarks/results/filters.json``.

* The baseline: filterpy's :class:`~filterpy.kalman.UnscentedKalmanFilter` with
  :class:`~filterpy.kalman.MerweScaledSigmaPoints`, its stock ``predict``/``update``, and
  an RK4 transition of the unknown-law state written the obvious way (one sigma point per
  call, a numpy array per stage). Same tuning, prior and data as fdlab's UKF.
* fdlab's EKF and UKF (:class:`fdlab.estimation.DriveEstimator`), and the unoptimised
  fdlab path (``FilterConfig(plain=True)``: filterpy's stock methods with the numpy
  transition per sigma point), whose estimates the fast path must equal within ``RTOL``
  (asserted for both filters; the plain EKF is run once, untimed).
* The whole life (``fdlab estimate --scenario life``, EKF, known law): its filter compute
  per update against the baseline's per-sample cost.

Each figure is the median of ``REPEATS`` timings of the same work, interleaved run by run;
the timings are the process's CPU time (``time.process_time``, as fdlab's ``wall_s`` of a
track), so other jobs sharing the machine's cores do not enter the ratios.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from filterpy.kalman import MerweScaledSigmaPoints, UnscentedKalmanFilter

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import write_result

from fdlab import estimation
from fdlab.params import PAPER

REPEATS = 5
RTOL = 1e-9


def _rk4_obvious(x: np.ndarray, dt: float, current: float = 0.0) -> np.ndarray:
    """One RK4 step of the unknown-law drive (α a constant state), one sigma point."""
    p = PAPER

    def f(s: np.ndarray) -> np.ndarray:
        w1, w2, a = s
        dv = p.r1 * w1 - p.r2 * w2
        return np.array(
            [
                (p.Km * current - p.r1 * a * dv - p.B1 * w1) / p.J1,
                (p.r2 * a * dv - p.B2 * w2) / p.J2,
                0.0,
            ]
        )

    k1 = f(x)
    k2 = f(x + 0.5 * dt * k1)
    k3 = f(x + 0.5 * dt * k2)
    k4 = f(x + dt * k3)
    return x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def _baseline(
    z: np.ndarray, cur: np.ndarray, cfg: estimation.FilterConfig
) -> tuple[np.ndarray, float]:
    """Plain filterpy UKF over one start-up; (α̂ per sample, CPU time [s])."""
    sc = estimation.STARTUP
    x0, P0 = estimation.make_prior(sc.prior_dbar, sc.prior_sigma_dbar, formulation="unknown")
    a, b, k = cfg.merwe
    points = MerweScaledSigmaPoints(3, alpha=a, beta=b, kappa=k)
    f = UnscentedKalmanFilter(3, 2, sc.sensors.dt, lambda x: x[:2], _rk4_obvious, points)
    f.x, f.P, f.R = x0.copy(), P0.copy(), sc.sensors.R.copy()
    f.Q = cfg.Q(sc.sensors.dt)
    out = np.empty(z.shape[0])
    w0 = time.process_time()
    for i in range(z.shape[0]):
        f.predict(current=float(cur[i]))
        f.update(z[i])
        out[i] = f.x[2]
    return out, time.process_time() - w0


def main(runs: int) -> dict[str, object]:
    """Time the four filters on ``runs`` start-ups and the whole life; return the figures."""
    sc = estimation.STARTUP
    ts, states, cur = estimation.startup_truth(sc, runs, rng=0)
    zs = [estimation.corrupt(states[i][:, :2], sc.sensors, 100 + i) for i in range(runs)]
    # the baseline's tuning: fdlab's unknown law without the wear-rate drift (a plain
    # random walk), which the baseline cannot express
    base_cfg = estimation.FilterConfig("ukf", "unknown", drift_gain=0.0)
    n = runs * ts.size
    timings: dict[str, list[float]] = {
        "baseline": [],
        "ekf": [],
        "ukf": [],
        "ukf_plain": [],
        "life": [],
    }
    alphas: dict[str, list[np.ndarray]] = {}
    life_walls: list[float] = []
    configs = {
        "ekf": estimation.FilterConfig("ekf", "unknown", drift_gain=0.0),
        "ukf": base_cfg,
        "ukf_plain": estimation.FilterConfig("ukf", "unknown", drift_gain=0.0, plain=True),
    }
    for _ in range(REPEATS):
        cpu = dict.fromkeys(("baseline", *configs), 0.0)
        alphas = {name: [] for name in configs}
        for i in range(runs):  # interleaved run by run
            cpu["baseline"] += _baseline(zs[i], cur, base_cfg)[1]
            for name, cfg in configs.items():
                tr = estimation.run_startup(cfg, sc, 100 + i, truth=(ts, states[i], cur))
                cpu[name] += tr.wall_s
                alphas[name].append(tr.alpha_hat)
        for name, v in cpu.items():
            timings[name].append(v / n)
        w0 = time.perf_counter()
        tr = estimation.life_study("ekf", "known", 1, rng=0).tracks[0]
        life_walls.append(time.perf_counter() - w0)
        timings["life"].append(tr.wall_s / tr.n_updates)
    base_alpha = [_baseline(zs[i], cur, base_cfg)[0] for i in range(runs)]
    fast, plain = np.array(alphas["ukf"]), np.array(alphas["ukf_plain"])
    err_plain = float(np.max(np.abs(fast - plain) / np.abs(plain)))
    err_base = float(np.max(np.abs(plain - np.array(base_alpha)) / np.abs(plain)))
    assert err_plain <= RTOL, f"fast UKF differs from the plain fdlab UKF by {err_plain:.2e}"
    ekf_plain_cfg = estimation.FilterConfig("ekf", "unknown", drift_gain=0.0, plain=True)
    ekf_plain = np.array(
        [
            estimation.run_startup(ekf_plain_cfg, sc, 100 + i, truth=(ts, states[i], cur)).alpha_hat
            for i in range(runs)
        ]
    )
    err_ekf = float(np.max(np.abs(np.array(alphas["ekf"]) - ekf_plain) / np.abs(ekf_plain)))
    assert err_ekf <= RTOL, f"fast EKF differs from the plain fdlab EKF by {err_ekf:.2e}"
    per = {k: float(np.median(v)) for k, v in timings.items()}
    figures = {
        "runs": runs,
        "samples": n,
        "us_per_sample": {k: 1e6 * v for k, v in per.items() if k != "life"},
        "ekf_over_baseline": per["ekf"] / per["baseline"],
        "ukf_over_baseline": per["ukf"] / per["baseline"],
        "ukf_plain_over_baseline": per["ukf_plain"] / per["baseline"],
        "ukf_fast_vs_plain_max_rel_diff": err_plain,
        "ekf_fast_vs_plain_max_rel_diff": err_ekf,
        "ukf_plain_vs_baseline_max_rel_diff": err_base,
        "life_updates": tr.n_updates,
        "life_us_per_update": 1e6 * per["life"],
        "life_filter_s": per["life"] * tr.n_updates,
        "life_wall_s": float(np.median(life_walls)),
        "life_over_baseline_updates": per["life"] / per["baseline"],
    }
    return figures


if __name__ == "__main__":
    fig = main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
    for key, value in fig.items():
        print(f"{key}: {value}")
    print(f"wrote {write_result('filters', fig)}")

"""Generate notebooks/05-estimation.ipynb (run from anywhere; see _common.py)."""

# ruff: noqa: E501  (markdown cells: long lines of LaTeX and links are fine)
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import INSTALL_CELL, code, md, write  # noqa: E402

NAME = "05-estimation"

CELLS = [
    md(
        r"""
# 05 — Estimating the wear from two encoders: filterpy EKF and UKF

*fdlab notebook series* · [← 04 linear analysis](04-linear-analysis.ipynb) · [00 index](00-index.ipynb) · [06 prognosis →](06-prognosis.ipynb)

The paper (eqs. 24–26) proposes estimating the contact coefficient $\alpha$ from measured speeds
and turning $\hat\alpha$ into $\hat D$ and $\hat{\bar D}$. Here we do it with real filters —
filterpy's `ExtendedKalmanFilter` and `UnscentedKalmanFilter` — on noisy 1 kHz encoders, check
that they are *consistent* (their $\pm2\sigma$ bands mean what they say), and track $\bar D$ over a
whole duty cycle within a small compute budget.
"""
    ),
    md(
        r"""
## Learning goals

After this notebook you can

1. set up a filterpy EKF/UKF for the drive in two formulations — known wear law (state $D$) and
   unknown wear law (state $\alpha$ as a random walk whose noise scales with $\sqrt{dt}$);
2. explain where the discrete transition and the EKF Jacobian come from (the model, not a hand
   linearisation) and how they are tested against finite differences;
3. judge a filter with NEES/NIS and the two-sided 95 % $\chi^2$ interval over Monte Carlo runs;
4. beat the paper's direct least-squares estimator of eq. (24);
5. design the sampling of a 96-hour life: *where is the information?*

Prerequisites: [01](01-model-and-sharp-stage.ipynb), [02](02-life-and-duty-cycle.ipynb), [04](04-linear-analysis.ipynb) (observability).
"""
    ),
    code(INSTALL_CELL),
    code(
        """
%matplotlib inline
from dataclasses import replace

import numpy as np

from fdlab import consistency as cs
from fdlab.estimation import FilterConfig
from fdlab.plots import estimation as figs
from fdlab.tracking import LIFE, STARTUP, run_life
"""
    ),
    md(
        r"""
## The idea

The encoders measure $z = (\omega_1, \omega_2) + $ noise ($\sigma = 0.5$ and $0.05$ rad/s at 1 kHz,
`fdlab.sensors`); the current is known. The slip dynamics (eq. 24)

$$\dot{\Delta v} = \tfrac{r_1}{J_1}(K_m I - \alpha r_1\Delta v - B_1\omega_1) - \tfrac{r_2}{J_2}(\alpha r_2\Delta v - B_2\omega_2)$$

make $\alpha$ visible whenever the slip $\Delta v$ is large — i.e. in the **sharp stage** after a switch.

* **Known wear law**: $x = (\omega_1, \omega_2, D)$, $\alpha = b - mD$ (eq. 15), $\hat{\bar D} = \hat D/D_{max}$ (eq. 22).
* **Unknown wear law**: $x = (\omega_1, \omega_2, \alpha)$ with $\alpha$ a random walk (variance $q\,dt$ per step,
  so the standard deviation grows like $\sqrt{dt}$), and $\hat D = (\alpha(0)-\hat\alpha)/m$,
  $\hat{\bar D} = (\alpha(0)-\hat\alpha)/\alpha(0)$ (eqs. 25–26).

The transition $x_{k+1} = F(x_k, I_k)$ is one RK4 step of the model's eqs. (4), (5), (14)
(`fdlab.discrete.transition`); the EKF's Jacobian is the exact derivative of that RK4 map, tested
against finite differences in `tests/test_estimation.py`. Long predictions (the smooth stage) use
scipy's implicit LSODA with the variational equation $\dot\Phi = J\Phi$.
"""
    ),
    md(
        r"""
## Start-up of a half-worn drive

The scenario of the issue: $\bar D = 0.5$ (true $\alpha = 5$), 20 A from rest, and a filter that
believes the drive is new ($\alpha = 10 \pm 5$). The true drive also feels small torque
disturbances — they are what the filter's process noise $Q$ stands for. 20 Monte Carlo runs of
the UKF with the unknown wear law:
"""
    ),
    code(
        """
study = cs.startup_study("ukf", "unknown", runs=20, seed=0)
s = study.summary()
{k: round(s[k], 4) for k in ("alpha_true", "alpha_hat", "alpha_rel_error_max", "time_within_1pct_s", "nees_mean")}
"""
    ),
    code("figs.startup_figure(study, t_max=0.3)"),
    md(
        r"""
**Reading the figure.** The filter leaves its wrong prior within a few tens of milliseconds: every
one of the 20 runs is within 1 % of the true $\alpha$ from $t \approx 0.22$ s on, and at $t = 1$ s the
worst run is 0.58 % off (true $\alpha$ has itself dropped from 5 to 4.91 — the start-up wears the
contact by about 2 %, which the random walk must follow). The $\pm2\sigma$ band shrinks to about
$\pm0.5$ % of $\alpha$. The averaged NEES after the 0.1 s burn-in is 2.40, inside the 95 %
$\chi^2$ interval [2.02, 4.16] for 20 runs and 3 states: the filter's covariance is honest. Before
the burn-in the NEES is far above the band — the EKF/UKF transient while $\hat\alpha$ falls from 10.
"""
    ),
    md(
        r"""
## EKF vs UKF vs the paper's direct estimator

The baseline is eq. (24) solved by least squares over the whole second of data, in integrated form
(integrating the noisy speeds instead of differentiating them), `fdlab.estimation.direct_alpha`.
Same runs, same noise, known wear law this time:
"""
    ),
    code(
        """
rows = cs.comparison_table(runs=10, seed=1, formulation="known")
print(cs.format_table(rows))
"""
    ),
    md(
        r"""
**Reading the table.** EKF and UKF agree to four digits (RMSE of $\alpha$ 0.0055 N·s/m, i.e. $\bar D$
to $5.5\cdot10^{-4}$) — the drive is linear in $(\omega_1, \omega_2)$ for a given $D$, so the UKF's
sigma points find no curvature the EKF's exact Jacobian misses; the UKF costs about 1.5× more per
step (135 vs 204 µs here). The eq. (24) estimator is 8× worse (0.046): it fits one $\alpha$ to a
second in which the true $\alpha$ moved by 2 %, and it has no covariance to check (no ANEES).
The filters' ANEES (3.46) is inside the 10-run interval [1.68, 4.70].
"""
    ),
    md(
        r"""
## A whole life: where is the information?

The Fig. 10 duty cycle lasts 96.5 h: $3.5\cdot10^8$ samples at 1 kHz. Filtering them all would
take half a day — and would be pointless. In the smooth stage the quasi-steady speeds hardly depend
on $\alpha$ ($\partial\omega_2^*/\partial\alpha \approx 4\cdot10^{-3}$ rad/s per N·s/m against
$\sigma = 0.05$ rad/s): hours of steady data pin $\bar D$ only to $\sigma \approx 0.07$
([04](04-linear-analysis.ipynb), observability Gramian). One start-up pins it to $\sigma < 10^{-3}$.
The design of `fdlab.tracking.run_life`:

* **full rate** for a window after each switch-on ($3\tau_2(\hat\alpha)$, clipped to 1–10 s; the
  wheel's time constant $\tau_2 = J_2/(r_2^2\alpha + B_2)$ grows from 0.16 s when new to ~16 s near
  failure) and for 0.5 s after each switch-off;
* in the smooth stage one **decimated** measurement every 1000 s: the mean of 1000 raw samples,
  noise covariance $R/1000$ (exact while the speeds are quasi-steady);
* in between the filter **coasts**: a single long prediction with the implicit integrator.

Ten cycles (27.8 h) with the EKF and the known wear law, then with the unknown law:
"""
    ),
    code(
        """
short = replace(LIFE, t_end=10 * 10010.0)
track = run_life(FilterConfig("ekf", "known"), short, np.random.default_rng(0))
unknown = run_life(FilterConfig("ekf", "unknown"), replace(short, q_third_coast=1e-6), np.random.default_rng(0))
{"rmse_known": track.dbar_rmse(), "rmse_unknown": unknown.dbar_rmse(), "updates": track.n_updates, "filter_s": round(track.wall_s, 1)}
"""
    ),
    code("figs.life_tracking_figure(track)"),
    md(
        r"""
**Reading the figure.** 15 090 measurement updates (0.015 % of the samples) track $\bar D$ from 0 to
0.18 with a time-weighted RMSE of $3.9\cdot10^{-4}$ in about 6 s of filter time. After the first
start-up the prior's $\sigma(\bar D) = 0.1$ has become $1.2\cdot10^{-3}$; each later start-up brings
it down again ($6.8\cdot10^{-4}$, $5.3\cdot10^{-4}$, …) while the hours in between *raise* it
slightly ($8.5\cdot10^{-4}$ just before the second switch-on): the smooth stage adds uncertainty,
the sharp stage removes it. With the unknown law the RMSE is $4.3\cdot10^{-3}$: $\hat\alpha$ is held
by the random walk between start-ups while the true $\alpha$ keeps falling. Over the full 96.5 h
life (`benchmarks/bench_estimation.py`, `fdlab estimate --scenario life`) the known-law EKF reaches
an RMSE of $2.5\cdot10^{-4}$ in about 25 s.
"""
    ),
    md(
        r"""
## Recap

* filterpy's EKF and UKF with the model's own discrete transition and exact Jacobian estimate
  $\alpha$ of a half-worn drive to < 1 % within 0.25 s of a start-up, from a prior that is off by 100 %;
* NEES/NIS against the two-sided $\chi^2$ interval check that the reported $\sigma$ is honest;
* the filters beat the paper's eq. (24) least squares by almost an order of magnitude;
* the information is in the sharp stages: filter at full rate after each switch, decimate and coast
  in the smooth stage — a whole life costs seconds, not hours.

Next: turn $\hat{\bar D}$ and its $\sigma$ into a remaining-useful-life distribution in
[06 prognosis](06-prognosis.ipynb).

**Exercise:** [../exercises/05-ekf-jacobian/](../exercises/05-ekf-jacobian/) — write the transition,
its Jacobian, and the EKF predict/update yourself (`fdlab check 05-ekf-jacobian`).
"""
    ),
]

if __name__ == "__main__":
    print(write(CELLS, NAME))

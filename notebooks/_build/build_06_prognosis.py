"""Generate notebooks/06-prognosis.ipynb (run from anywhere; see _common.py)."""

# ruff: noqa: E501  (markdown cells: long lines of LaTeX and links are fine)
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import INSTALL_CELL, code, md, write  # noqa: E402

NAME = "06-prognosis"

CELLS = [
    md(
        r"""
# 06 — Prognosis: the remaining useful life as a distribution, and how to grade it

*fdlab notebook series* · [← 05 estimation](05-estimation.ipynb) · [00 index](00-index.ipynb) · [07 reliability-adaptive control →](07-reliability-adaptive-control.ipynb)

The paper's conclusion claims that "an interval of useful lifetime can be predicted". Here we make
that claim concrete: from the filter's estimate and its covariance, and an assumed future usage, a
*distribution* of the remaining useful life (RUL); for a unit whose wear law nobody knows, the law
is learned along the way; and the predictions are graded with the standard prognostic metrics.
"""
    ),
    md(
        r"""
## Learning goals

After this notebook you can

1. propagate samples of the state through the two-time-scale reduced model to get a RUL median
   and a 90 % interval under a step, a square or a random usage;
2. learn an unknown wear law $\alpha = b - m\,c\,E_c$ jointly from $\hat\alpha$ and the estimated
   contact energy (the *wear-rate-as-state* pattern of NASA's ProgPy);
3. grade a prognostic with α-λ accuracy, the prognostic horizon and the relative accuracy
   (Saxena et al.), and read a RUL-versus-time plot with its α cone.

Prerequisites: [02](02-life-and-duty-cycle.ipynb) (sharp/smooth stages), [03](03-monte-carlo.ipynb) (reduced model, random usage), [05](05-estimation.ipynb).
"""
    ),
    code(INSTALL_CELL),
    code(
        """
%matplotlib inline
import numpy as np

from fdlab import prognosis as pg
from fdlab.plots import prognosis as figs
from fdlab.rul import run_rul
"""
    ),
    md(
        r"""
## The idea

At a prediction time $t$ the filter gives $\hat\alpha$ (or $\hat D$) and its variance. Draw samples,
and push each one to failure ($\bar D = 0.99$, i.e. $\alpha = 0.01\,b$) under the assumed usage with
the reduced model of `fdlab.reduced`: in each smooth stage the closed-form quasi-steady flow
$\dot D = c\,\alpha\,\Delta v^{*2}(\alpha)$ (eq. 14 on the slow manifold), at each stop + rest +
restart the sharp-stage increment tabulated from the full model. The RUL samples give the median
and the 5–95 % interval.

First a new drive of the paper ($b = 10$, $m = 0.01$) under three usages, and then a *population*
drive whose $b$, $m$ are only known to follow the internal randomness $b \sim N(10, 1^2)$,
$m \sim N(0.01, 0.001^2)$:
"""
    ),
    code(
        """
rng = np.random.default_rng(0)
for usage in ("square", "stochastic", "step"):
    p = pg.predict_rul(0.0, np.full(300, 10.0), 10.0, 0.01, pg.Usage(usage), rng=rng)
    print(f"{usage:>10}: RUL {p.median / 3600:6.1f} h, 90 % interval [{p.lo / 3600:6.1f}, {p.hi / 3600:6.1f}] h")
b, m = rng.normal(10, 1, 300), rng.normal(0.01, 0.001, 300)
p = pg.predict_rul(0.0, b, b, m, pg.Usage("square"), rng=rng)
print(f"population: RUL {p.median / 3600:6.1f} h, 90 % interval [{p.lo / 3600:6.1f}, {p.hi / 3600:6.1f}] h")
"""
    ),
    md(
        r"""
**Reading the numbers.** A known new drive under Fig. 10's square has a sharp answer, 97.4 h (the
full model says 96.5 h: a prediction made *after* the first start-up does not count that
start-up's wear again); under the step usage 304 h (300 h full model). The random usage of
Section 2.4 spreads it to [83.9, 119.3] h — the usage is as important as the wear law. Not knowing
$m$ and $b$ is worse still: [71.4, 133.6] h. This is the prior a prognostic has to improve on.
"""
    ),
    md(
        r"""
## A unit whose wear law is unknown

`run_rul("internal", unit_seed=1)` draws a unit from the internal randomness (here $m = 0.00936$,
$b = 10.39$), tracks its whole life with the α-state EKF of [05](05-estimation.ipynb), and after
every start-up

1. integrates the contact energy $\hat E_c$ along the filter's estimates (eq. 12; in the coasting
   intervals by running the model from the filter's state, because a stopped roller under a
   running-down wheel dissipates ~2 J per rest that no short window sees);
2. updates a filterpy `KalmanFilter` on $(b, m)$ with the measurement $\hat\alpha = b - m\,c\,\hat E_c$
   (prior: the population);
3. predicts the RUL from samples of $(\hat\alpha, b, m)$ under the square usage.

The whole life takes about 20 s.
"""
    ),
    code(
        """
study = run_rul("internal", unit_seed=1, n_samples=200)
met = study.metrics()
{k: met[k] for k in ("life_h", "prognostic_horizon_h", "relative_accuracy_mean", "interval_coverage_90")}
"""
    ),
    code("met['alpha_lambda']"),
    code("figs.rul_figure(study)"),
    md(
        r"""
**Reading the figure.** The first predictions are the population's: 102.9 h with an interval
[89.0, 120.1] h, true 109.9 h. After a few cycles the learned slope $\hat m$ takes over and the
interval closes around the true RUL (dashed line); it stays inside the ±20 % cone (green) from the
start. At the three λ instants (27.5, 54.9 and 82.4 h) the predictions are 85.2, 56.9 and 29.3 h
against true 84.8, 57.0 and 29.2 h: α-λ passes at λ = 0.25, 0.5 and 0.75, with relative
accuracies above 0.99. The prognostic horizon (every later prediction within ±5 % of the 109.9 h
life) is 107 h, and the 90 % interval contains the true RUL at every prediction.
"""
    ),
    code("figs.wear_law_figure(study)"),
    md(
        r"""
**Reading the figure.** $\hat b$ is fixed by the very first start-up ($10.42 \pm 0.02$ against a true
10.39; it *is* $\alpha(0)$), while $\hat m$ needs the contact energy to grow: from the population's
$\pm0.001$ it shrinks to $\pm4.5\cdot10^{-4}$ after four cycles and to $\pm2.6\cdot10^{-5}$ at the end,
$\hat m = 0.00941$ against a true 0.00936 (0.6 %). The residual bias comes from $\hat E_c$, which is
integrated from estimates.
"""
    ),
    md(
        r"""
## Recap

* a RUL is a distribution: sample the filter's state (and the wear law when unknown), propagate
  through the reduced model under an assumed usage, report the median and a 90 % interval;
* the usage matters as much as the wear law (a random on/off pattern widens a sharp 97 h to ±18 h);
* an unknown linear wear law is learned from $\hat\alpha$ against the estimated contact energy by a
  two-state Kalman filter — wear rate as a state;
* α-λ accuracy, prognostic horizon and relative accuracy grade the predictions; for units of the
  internal distribution the α-λ test passes at λ = 0.5 and 0.75 (`benchmarks/bench_estimation.py`
  runs ten units).

Next: use $\hat{\bar D}$ in the loop, [07 reliability-adaptive control](07-reliability-adaptive-control.ipynb).

**Exercise:** [../exercises/06-rul-alpha-lambda/](../exercises/06-rul-alpha-lambda/) — compute the
α-λ accuracy and the prognostic horizon yourself (`fdlab check 06-rul-alpha-lambda`).
"""
    ),
]

if __name__ == "__main__":
    print(write(CELLS, NAME))

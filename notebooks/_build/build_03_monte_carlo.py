"""Generate notebooks/03-monte-carlo.ipynb (run from anywhere; see _common.py)."""

# ruff: noqa: E501  (markdown cells: long lines of LaTeX and links are fine)
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import INSTALL_CELL, code, md, write  # noqa: E402

NAME = "03-monte-carlo"

CELLS = [
    md(
        r"""
# 03 — Monte Carlo: random drives, random usage, and a reduced model for fleets

*fdlab notebook series* · [← 02 life and duty cycle](02-life-and-duty-cycle.ipynb) · [00 index](00-index.ipynb) · [04 linear analysis →](04-linear-analysis.ipynb)

Notebook 02 computed one life: 96.5 h under the square duty cycle $t_h = 10\,000$ s, $t_l = 10$ s.
Real drives differ (their wear law $\alpha = b - mD$ is not known exactly) and real users do not
switch on and off like a clock. Section 2.4 of the paper models both, and Section 3.2 shows the
spread of $\bar D(t)$ they cause (Figs. 12 and 13). Here we reproduce both figures, test the
paper's remark that the failure times "seem normally distributed", check the Monte Carlo against
two independent estimates, and build a **reduced two-time-scale model** that makes a
10 000-drive fleet a matter of seconds.
"""
    ),
    md(
        r"""
## Learning goals

After this notebook you can

1. run a reproducible Monte Carlo study (one `SeedSequence` child per run: the same seed gives
   the same lives on 1 core, 2 cores or a dask cluster);
2. read a fan plot and the empirical reliability $R(t)$ with a confidence band;
3. test normality properly, and say why internal randomness gives a *skewed* life distribution;
4. estimate the mean and spread of the life without Monte Carlo: delta method (random drive) and
   renewal–reward (random usage);
5. explain the reduced model by singular perturbation, and where it breaks.

Prerequisites: [02 — a whole life](02-life-and-duty-cycle.ipynb).
"""
    ),
    code(INSTALL_CELL),
    code(
        """
%matplotlib inline
import time

import numpy as np

from fdlab import inputs, lockstep, mcpaper, mcstats, reduced
from fdlab.montecarlo import run_study
from fdlab.params import PAPER
from fdlab.plots.montecarlo import fan_figure, histogram_figure, reliability_figure
from fdlab.sampling import paper_study
"""
    ),
    md(
        r"""
## The idea: two kinds of randomness (Section 2.4)

* **internal** — every drive has its own wear law (eq. 15): $m \sim N(0.01, 0.001^2)$,
  $b \sim N(10, 1^2)$; hence its own $D_{max} = b/m$ (eq. 21). The usage is Fig. 10's square wave.
* **external** — the drive is the paper's ($m = 0.01$, $b = 10$) but every cycle draws its own
  on time $t_h \sim \mathrm{Exp}(10\,000\text{ s})$ and rest $t_l \sim \mathrm{Exp}(10\text{ s})$.

Each life is integrated to $\bar D = 0.99$ with the *full* model (eqs. 4, 5, 14, 15).
`fdlab.lockstep` integrates a batch of drives at once: with $\alpha$ frozen over a step the
mechanics are linear, so the step is an exact matrix exponential and $\int\Delta v^2$ is closed
form; only the (slow) change of $\alpha$ limits the step. It agrees with the segment-wise
`simulate` to ~1e-5 and is tens of times faster than plain `solve_ivp(LSODA)`
(`benchmarks/bench_montecarlo.py`).

## Fig. 12 — internal randomness, 200 drives
"""
    ),
    code(
        """
fig12 = mcpaper.paper_fan_study("internal", runs=200, seed=12)
s12 = mcstats.summary(fig12)
print({k: round(v, 2) for k, v in s12.items()}, f"wall {fig12.meta['wall_s']:.1f} s")
print(f"fixed-parameter run: {fig12.reference['failure_time'] / 3600:.2f} h")
fan_figure(fig12, "Fig. 12: m, b random, square 20 A, 10000 s / 10 s")
"""
    ),
    md(
        r"""
**Reading it.** The 200 lives end between about 60 h and 170 h: mean 100.2 h, std 19.4 h,
5–50–95 % percentiles 72.2, 98.0 and 135.8 h. The fixed-parameter run (red, 96.5 h) sits inside
the 5–95 % band, slightly below the median, as in the paper. Every curve has the same
staircase: a step at each start/stop (the sharp stage) and a slow ramp in between; what differs
is how much $D$ the contact can take ($D_{max} = b/m$) and how fast $\alpha = b - mD$ falls.
"""
    ),
    md("## Fig. 13 — external randomness, 200 usage histories"),
    code(
        """
fig13 = mcpaper.paper_fan_study("external", runs=200, seed=13)
s13 = mcstats.summary(fig13)
print({k: round(v, 2) for k, v in s13.items()}, f"wall {fig13.meta['wall_s']:.1f} s")
fan_figure(fig13, "Fig. 13: th ~ Exp(10000 s), tl ~ Exp(10 s), b = 10, m = 0.01")
"""
    ),
    md(
        r"""
**Reading it.** Random usage spreads the lives less: mean 99.6 h, std 11.3 h, percentiles
79.6 / 98.4 / 117.1 h, and again the fixed run (96.5 h) is inside the band. Each curve now has
irregular stairs: long on phases make long ramps, short ones crowd the starts together.
Note the mean is **3 % longer** than the fixed run although $E[t_h] = 10\,000$ s and
$E[t_l] = 10$ s — we explain why below.

## R(t) and the normality question
"""
    ),
    code(
        """
for name, res in (("internal", fig12), ("external", fig13)):
    nr = mcstats.normality(res)
    print(f"{name:8s}: skewness {nr.skewness:+.2f}, Shapiro-Wilk p = {nr.shapiro_p:.3g}, "
          f"D'Agostino p = {nr.dagostino_p:.3g}, Anderson-Darling p = {nr.anderson_p:.3g} "
          f"-> normal at 5 %: {nr.normal_at_5pct}")
nr12 = mcstats.normality(fig12)
reliability_figure(mcstats.reliability(fig12), normal=(nr12.mean_h, nr12.std_h))
"""
    ),
    md(
        r"""
**Reading it.** For internal randomness normality is **rejected** (skewness +0.59,
Shapiro–Wilk p = 0.002, Anderson–Darling p = 0.02): the empirical $R(t)$ leaves the fitted
normal's curve in the right tail. The reason is structural: the life grows roughly like
$D_{max} = b/m$, and $1/m$ of a normal $m$ is right-skewed (a drive with a 20 % smaller $m$ lives
25 % longer, one with a 20 % larger $m$ only 17 % shorter). For external randomness the 200 lives
pass every test (skewness −0.03, Shapiro–Wilk p = 0.77): a life is the sum of ~35 independent
cycles, so the central limit theorem applies — "seem normally distributed" is right there. With a
10 000-drive fleet (below) even that small skewness (+0.16) becomes detectable.
"""
    ),
    code("histogram_figure(fig12.failure_time_h)"),
    md(
        r"""
## Two independent estimates of mean and std

**Internal: the delta method.** Treat the life as a smooth function $T(m, b)$ and expand around
$(0.01, 10)$ with seven *deterministic* lives: $\mathrm{std}\,T \approx
\sqrt{(\partial_m T\,\sigma_m)^2 + (\partial_b T\,\sigma_b)^2}$ and
$E\,T \approx T_0 + \tfrac12(\partial_m^2 T\,\sigma_m^2 + \partial_b^2 T\,\sigma_b^2)$.

**External: renewal–reward.** Follow the deterministic life cycle by cycle; at cycle $k$ (contact
coefficient $\alpha_k$) a random cycle costs $W = (a(\alpha_k, t_l) + r(\alpha_k)\,t_h)/(a(\alpha_k, 10) + r(\alpha_k)\,10^4)$
deterministic cycles of wear, where $a$ is the stop+rest+start increment and $r$ the smooth wear
rate. The mean life adds $C_0/E[W]$ per deterministic cycle and the renewal CLT adds
$\mathrm{Var}(C - C_0 W/E[W])/E[W]$ to the variance ($C = t_h + t_l$).
"""
    ),
    code(
        """
dm = mcpaper.delta_method_estimate()
rw = mcpaper.renewal_estimate()
for name, est, s in (("internal (delta)", dm, s12), ("external (renewal)", rw, s13)):
    se = s["std"] / np.sqrt(s["runs"])
    print(f"{name:19s} estimate: mean {est['mean']:6.2f} h, std {est['std']:5.2f} h | "
          f"Monte Carlo: mean {s['mean']:6.2f} ± {se:.2f} h, std {s['std']:5.2f} h")
print(f"delta method: dT/dm*sigma_m = {dm['dT_m_h']:+.1f} h, dT/db*sigma_b = {dm['dT_b_h']:+.1f} h")
"""
    ),
    md(
        r"""
**Reading it.** The delta method predicts std 19.0 h and mean 97.9 h against the Monte Carlo's
19.4 h and 100.2 ± 1.4 h (one standard error): agreement within two standard errors of 200 runs, the
rest being the truncated expansion;
$b$ matters more ($\partial_b T\,\sigma_b = +16.3$ h) than $m$ ($-9.8$ h). Renewal–reward predicts
100.5 h and 11.3 h against 99.6 ± 0.8 h and 11.3 h. It also explains the 3 % longer mean
life: the stop/start increment $a(t_l)$ is **concave** in the rest time (a rest of 0.2 s costs a third
of a 10-s rest, a rest of 30 s no more than one of 15 s), so by Jensen's inequality random
rests cost less on average than 10-s rests (the printout below: 0.9 after a 0.05-s rest, 4.1 after
0.2 s, 12.65 after 10 s or more). About 27 % of the on-time variance is cancelled
because a long on phase also wears more ($1 - \kappa r \approx 0.73$ at $\alpha = 10$).

## The reduced model: why a life can be a quadrature

The mechanics relax in 0.02 s (motor) and 0.45 s (wheel) at $\alpha = 10$; $\alpha$ changes on a
scale of $10^6$ s. That is a singularly perturbed system, $\varepsilon\,\dot x = f(x, \alpha, I)$,
$\dot\alpha = -m\,g(x, \alpha)$ with $\varepsilon \sim 10^{-7}$: away from switches $x$ sits on
the slow manifold $x^*(\alpha, I)$ (`fdlab.model.steady_state`), and eq. 14 becomes the scalar
ODE $\dot D = c\,\alpha\,\Delta v^*(\alpha, I)^2$, which with eq. 15 integrates in closed form.
Each switch is a boundary layer: a fast transient that deposits an increment of $D$. The
increments depend on $\alpha$, the current and the rest time, and are tabulated once from the
full model (all 460 cases in one vectorised run).
"""
    ),
    code(
        """
t0 = time.perf_counter()
table = reduced.sharp_stage_table(PAPER, 20.0)
print(f"table built in {time.perf_counter() - t0:.1f} s")
print(f"steady slip at alpha = 10: {np.sqrt(reduced.quasi_steady_rate(10.0, 20.0, PAPER) / 10) * 1e3:.2f} mm/s")
print(f"start of a new drive:            {float(table.start_increment(10.0)):.2f}")
for rest in (0.05, 0.2, 1.0, 10.0, 100.0):
    print(f"stop + {rest:6.2f} s rest + restart: {float(table.cycle_increment(10.0, rest)):.2f}")
print(f"9990 s of smooth running:        {reduced.quasi_steady_rate(10.0, 20.0, PAPER) * 9990:.2f}")
"""
    ),
    md(
        r"""
**Reading it.** The slip on the slow manifold is 6.8 mm/s; a start deposits 6.4, a stop with a
10-s rest and the restart together 12.65, against 4.58 for a whole 10 000-s on phase: the sharp
stages cause 73 % of a new drive's wear. A rest of 0.05 s costs only 0.9: the wheel has barely
slowed down.

Now validate on the same 200 + 200 drives as the figures, and run a fleet.
"""
    ),
    code(
        """
for name, full in (("internal", fig12), ("external", fig13)):
    red = run_study(paper_study(name), 200, full.meta["seed"], model="reduced", jobs=1)
    err = red.failure_time / full.failure_time - 1
    print(f"{name}: reduced vs full, max |error| {np.max(np.abs(err)):.2%}, mean error {err.mean():+.3%}, "
          f"{red.meta['wall_s']:.2f} s for 200 lives")
t0 = time.perf_counter()
fleet = run_study(paper_study("external"), 10_000, 3, model="reduced", jobs=1)
sf = mcstats.summary(fleet)
print(f"10 000 reduced lives in {time.perf_counter() - t0:.1f} s: mean {sf['mean']:.2f} h, "
      f"std {sf['std']:.2f} h, skewness {mcstats.normality(fleet).skewness:+.2f}")
"""
    ),
    md(
        r"""
**Reading it.** Every one of the 400 reduced lives is within 0.5 % of its full-model twin (max
0.21 % internal, 0.42 % external), and the mean is off by 0.04 % and 0.13 %. Ten thousand lives
take about 2 s (most of it drawing the random usage); mean 100.0 h and std 11.1 h agree with the 200-run study and the renewal
estimate.

## Where the reduced model breaks
"""
    ),
    code(
        """
for th, tl in ((10_000, 10), (100, 10), (20, 10), (5, 10), (10_000, 0.05)):
    sq = inputs.square(20.0, th, tl)
    full = lockstep.lives([PAPER], [sq])[0][0]
    red = reduced.lives([PAPER], [sq])[0][0]
    print(f"th = {th:6g} s, tl = {tl:5g} s: full {full / 3600:8.3f} h, reduced {red / 3600:8.3f} h, "
          f"error {red / full - 1:+.2%}")
try:
    reduced.lives([PAPER], [inputs.square(20.0, 10_000, 10, ramp_time=5.0)])
except ValueError as exc:
    print("ramps:", exc)
"""
    ),
    md(
        r"""
**Reading it.** The reduced model assumes each on phase is long enough for the boundary layer to
die out before the next switch. With $t_h = 20$ s it is off by +0.5 %, with $t_h = 5$ s by −1.9 %:
the stop then starts from a state that is not on the slow manifold, which the table does not
know. Very short rests ($t_l = 0.05$ s) are tabulated, but the increment changes fast with $t_l$
there and interpolation costs −0.7 %. Ramps (soft starts) change the boundary layer itself:
there is no tabulated increment for them, so the reduced model refuses them; use the full model.
Near failure ($\alpha \approx 0.1$) the wheel's mode slows to ≈ 15 s while $\alpha$ changes in
minutes — the time scales stop being separated, but by then the drive has minutes left.

## Recap

- Internal randomness (Fig. 12, 200 drives): mean 100.2 h, std 19.4 h, p5–p95 72–136 h;
  external (Fig. 13): 99.6 h, 11.3 h, 80–117 h. The fixed run (96.5 h) lies inside both bands.
- Random *drives* give right-skewed lives (normality rejected, $T \sim b/m$); random *usage*
  gives nearly normal lives (sum of ~35 cycles), as the paper says.
- Delta method (19.0 h) and renewal–reward (100.5 h, 11.3 h) reproduce the Monte Carlo
  without it; random rests lengthen the mean life by Jensen's inequality.
- The reduced model — quasi-steady wear plus tabulated sharp-stage increments — is a singular
  perturbation approximation: within 0.5 % per life, thousands of lives per second, but not
  for on phases of a few seconds or for ramps.
- Reproducibility: run $i$ uses `SeedSequence(seed).spawn(N)[i]`; `fdlab mc --jobs J` or a dask
  `client.get_executor()` gives identical results.

From the command line: `fdlab mc --mode external --runs 200 --seed 13 --json`.

Next: [04 — linear analysis](04-linear-analysis.ipynb).

## Exercises

[`../exercises/03-monte-carlo-reliability/`](../exercises/03-monte-carlo-reliability/): sample
the internal randomness yourself, compute quasi-steady lives and the empirical reliability.
Check your solution with `fdlab check 03-monte-carlo-reliability` (add `--hint` for a hint).
"""
    ),
]


if __name__ == "__main__":
    print(write(CELLS, NAME))

"""Generate notebooks/02-life-and-duty-cycle.ipynb (run from anywhere; see _common.py)."""

# ruff: noqa: E501  (markdown cells: long lines of LaTeX and links are fine)
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import INSTALL_CELL, code, md, write  # noqa: E402

NAME = "02-life-and-duty-cycle"

CELLS = [
    md(
        r"""
# 02 — A whole life: a step, a duty cycle, and two time scales

*fdlab notebook series* · [← 01 model and sharp stage](01-model-and-sharp-stage.ipynb) · [00 index](00-index.ipynb) · [03 Monte Carlo →](03-monte-carlo.ipynb)

Notebook 01 followed the first five seconds of a start-up at a frozen contact coefficient.
Now $\alpha$ is allowed to wear, $\alpha = b - mD$ (eq. 15), and we follow the drive for its whole
life: hundreds of hours under a 20 A step (the paper's Figs. 8 and 9) and under a square duty
cycle that stops for 10 s every 10 000 s (Figs. 10 and 11).
"""
    ),
    md(
        r"""
## Learning goals

After this notebook you can

1. simulate a whole life and read its failure time: ≈ 300 h under a 20 A step, ≈ 96.5 h under
   the square duty cycle $t_h = 10\,000$ s, $t_l = 10$ s (paper: 96.7 h);
2. explain how the efficiency $\eta = v_2/v_1$ behaves at the sharp stage and near failure (Fig. 9);
3. explain why stopping for only 0.1 % of the time shortens the life threefold;
4. argue why $\alpha$ can never become negative, and why Fig. 11's negative $\alpha$ is an
   artifact of the paper's solver;
5. compute the life as a **quadrature** on the slow manifold, say when it is accurate, and
   extend it to the duty cycle with sharp-stage increments;
6. name the two time scales of the drive and explain why the simulator integrates
   **segment by segment** with an implicit method.

Prerequisites: [01 — the model and the sharp stage](01-model-and-sharp-stage.ipynb).
"""
    ),
    code(INSTALL_CELL),
    code(
        """
%matplotlib inline
from fdlab import course, paper
from fdlab.plots import paper as figs
from fdlab.plots import series as extra
from fdlab.plots.core import life_figure

HOUR = 3600.0
"""
    ),
    md(
        r"""
## The idea: a smooth stage between sharp ones (eqs. 15–23)

After a start-up the mechanics settle within a second to a quasi-steady state at the present
$\alpha$, with a small slip (6.8 mm/s for a new contact). The wear then creeps on:
$\dot D = -m\,d(t)\,D + b\,d(t)$ with $d(t) = c\,\Delta v^2$ (eqs. 17, 18). As $\alpha$ falls the
contact grips less, the slip grows, and the wear accelerates — until $\alpha$ approaches zero
and $D$ approaches $D_{max} = b/m$ (eq. 21). Since $\dot D \propto \alpha$, $D$ reaches $D_{max}$
only asymptotically: fdlab calls the drive **failed** at the first time $\bar D = D/D_{max} \ge 0.99$
(eq. 22; a parameter of `simulate`). With this convention the paper's 300 h and 96.7 h are what
a careful integration gives.

## Fig. 8 — a life under a 20 A step ($c = 1$, $m = 0.01$, $b = 10$)
"""
    ),
    code(
        """
life = paper.step_life()
print(f"failure at {life.failure_time_h:.3f} h; {life.stats.n_steps} solver steps, "
      f"{life.stats.wall_s * 1e3:.0f} ms")
life_figure(life, "Fig. 8 — life under a 20 A step")
"""
    ),
    md(
        r"""
**Reading it.** The drive fails ($\bar D = 0.99$) at **300.003 h**, the paper's "about 300 h",
in about 550 solver steps and a few tens of milliseconds. $\bar D$ jumps by 0.006 in the first
second (the sharp stage of notebook 01), then grows almost linearly for 200 h and accelerates
near the end. The roller's speed $v_1$ barely changes (4.715 → 4.721 m/s) while the wheel's
$v_2$ drops from 4.71 to 4.15 m/s in the last hours: the slip at failure is 0.57 m/s, 84 times
the 6.8 mm/s of a new contact.

## Fig. 9 — efficiency at the sharp stage and near failure

$\eta = P_L^*/P_L = v_2/v_1$ (eqs. 10, 11). Left: the start-up of notebook 01 (α = 10); right:
290–310 h of the life of Fig. 8, continued past failure (as in the paper's panel).
"""
    ),
    code(
        """
near = paper.step_life(t_end=310 * HOUR, stop_at_failure=False)
figs.fig09_efficiency(paper.sharp_stage(10.0), near)
"""
    ),
    md(
        r"""
**Reading it.** At the sharp stage $\eta$ starts near 0 (the roller spins, the wheel is still),
is 0.95 after one second and settles at 0.9986 — a new friction drive transmits 99.86 % of
the contact power. Near failure the picture is the opposite: $\eta$ is still 0.992 at 290 h and
0.989 at 295 h, then falls ever faster, to 0.88 at failure (300.0 h). Past failure the
contact collapses: with $\dot\alpha = -mc\,\alpha\,\Delta v^2$ (eq. 28) and a slip of several m/s,
α e-folds in seconds, and the wheel, no longer driven, coasts to rest ($J_2/B_2 \approx 113$ s):
η is below $10^{-3}$ some 20 minutes after failure. The change is slow (hours)
and begins well before failure — which is what makes $\eta$, computable from two speed sensors, a
useful health indicator (notebooks 05 and 06).

## Fig. 10 — the square duty cycle $t_h = 10\,000$ s, $t_l = 10$ s
"""
    ),
    code(
        """
duty = paper.square_life()
print(f"failure at {duty.failure_time_h:.3f} h (paper: 96.7 h); "
      f"{duty.stats.n_segments} segments, {duty.stats.wall_s:.2f} s")
life_figure(duty, "Fig. 10 — life under the square duty cycle")
"""
    ),
    md(
        r"""
**Reading it.** The drive fails at **96.505 h**, 0.2 % before the paper's 96.7 h (within the
precision one can read off the published figure) and more than three times sooner than under
the step, although the current is off for only 10 s in every 10 010 s. $v_1$ follows the input
(down to zero and back at each stop), and — unlike what the paper's text suggests — so does
$v_2$: the contact and the motor's damping brake the wheel within a few seconds. The simulator
restarts the solver at each of the 69 switches of the current (see the last section).

### Why three times shorter? One stop and one restart
"""
    ),
    code(
        """
budget = course.wear_budget(duty, window=5.0)
print(budget.as_dict())
extra.restart_figure(duty, cycle=3)
"""
    ),
    md(
        r"""
**Reading it.** At the third stop (8.34 h) the wheel's kinetic energy (18 J) is dissipated by
the motor's damping *through the contact*, with a reversed slip: the stop deposits 6.4 units of
$D$, the restart 6.6 more — the restart alone is worth 3.7 h of smooth running, and the stop
and restart together deposit more than the 4.9 units of the whole 10 000-s smooth phase that
follows. Over the life, the
off phases plus the first 5 s after each switch — 0.15 % of the time — deposit **61 %** of the
deterioration (605 of 990 units). And as $\alpha$ falls, each start-up wears more (notebook 01:
6.3 units at α = 10, 15.5 at α = 1), so the sharp stages accelerate the end.

## Fig. 11 — the contact coefficient α(t) over 0–140 h
"""
    ),
    code(
        """
duty140 = paper.square_life(t_end=140 * HOUR, stop_at_failure=False)
print(f"min alpha over 0-140 h: {duty140.signals()['alpha'].min():.3g} N·s/m")
figs.fig11_alpha(duty140)
"""
    ),
    md(
        r"""
**Reading it.** $\alpha$ falls from 10 to 0.1 N·s/m at failure (96.5 h) and then to zero
(to below $10^{-9}$ within a further hour); it never goes negative. The paper's Fig. 11 axis
dips to about $-5$: **that is a numerical artifact of its solver**, not physics. Combining
eqs. (15) and (14) gives eq. (28), $\dot\alpha = -m c\,\alpha\,\Delta v^2$, whose exact solution is

$$\alpha(t) = \alpha(0)\,\exp\Big(-m c \int_0^t \Delta v^2\,d\tau\Big) > 0 .$$

$\alpha = 0$ (i.e. $D = D_{max}$) is an equilibrium that a trajectory can approach but not cross.
A solver that steps over it — an explicit update $\alpha_{k+1} = \alpha_k(1 - h\,m c\,\Delta v^2)$
with $h\,m c\,\Delta v^2 > 1$, or a loose tolerance evaluating $b - mD$ past $D_{max}$ — produces a
negative $\alpha$, which then *reverses* the contact force and makes the model meaningless.
fdlab clips $D$ to $[0, D_{max}]$ before evaluating $\alpha$, so $\alpha \ge 0$ and $\dot D \ge 0$
hold by construction.

## Cross-check: the life as a quadrature on the slow manifold

In the smooth stage the mechanics are quasi-steady: at each $\alpha$ the speeds sit at the
steady state of eqs. (4), (5) (a 2×2 linear system, `fdlab.model.steady_state`), so the slip
$\Delta v^*(\alpha)$ and the wear rate are functions of $D$ alone. The life is then one integral,

$$t_f = \int_{D_0}^{0.99\,D_{max}} \frac{dD}{c\,\alpha(D)\,\Delta v^*(\alpha(D))^2} ,$$

with $D_0$ what the sharp stage deposited. Compare it with the full simulation of Fig. 8:
"""
    ),
    code(
        """
d0 = float(paper.sharp_stage(10.0).deterioration[-1])  # the start-up's deposit (notebook 01)
for start in (0.0, d0):
    t_f = course.quasi_steady_life(initial_deterioration=start) / HOUR
    print(f"D0 = {start:5.2f}: quasi-steady life {t_f:8.3f} h "
          f"({100 * (t_f / life.failure_time_h - 1):+.4f} % vs the full model)")
extra.quasi_steady_figure(life, {
    "quasi-steady from D = 0": course.quasi_steady_trajectory(),
    f"quasi-steady from D = {d0:.2f}": course.quasi_steady_trajectory(initial_deterioration=d0),
})
"""
    ),
    md(
        r"""
**Reading it.** Started from a new contact ($D_0 = 0$) the quadrature gives 303.83 h, 1.3 %
too long: it ignores the start-up, which deposits $D_0 = 6.34$ units in a second — about 3.8 h of
smooth-stage wear at the initial rate. Started from $D_0 = 6.34$ it gives 300.002 h, within
$10^{-5}$ of the full simulation: for a step, the slow manifold *is* the life. For the duty cycle
the same quadrature would miss the 61 % of the wear deposited at the 34 stops and 35 starts, so
a reduced model must add a **sharp-stage increment per cycle**: at the present $\alpha$, the D
deposited by a restart and by a stop (the wheel coasting down through the contact), and the
slow manifold in between. `fdlab.reduced`, the reduced model behind the Monte Carlo of
notebook 03, does exactly that: it tabulates the sharp-stage increments once over α from the
full model (a few seconds) and integrates the slow manifold in closed form, so that each
further life costs milliseconds:
"""
    ),
    code(
        """
from fdlab import reduced

t_fast, _ = reduced.lives([duty.params], [duty.schedule])
print(f"fdlab.reduced: failure at {t_fast[0] / HOUR:.3f} h "
      f"({100 * (t_fast[0] / duty.failure_time - 1):+.2f} % vs the full model)")
"""
    ),
    md(
        r"""
**Reading it.** 96.457 h, 0.05 % before the full model: with tabulated increments the
two-time-scale model is as accurate as the paper's figure can be read, which is what makes
thousands of Monte Carlo lives affordable.

## Two time scales, and why the simulator integrates segment by segment
"""
    ),
    code("course.time_scales(current=20.0, deterioration=0.0).as_dict()"),
    md(
        r"""
**Reading it.** Linearised at the quasi-steady state of a new drive, the mechanics have time
constants of **0.020 s** (the light roller) and **0.45 s** (the heavy wheel following it), while
the deterioration would use up the whole contact in $D_{max}/\dot D \approx 2.2\cdot10^6$ s
(606 h) at its present rate: a ratio of about $10^8$. An explicit fixed-step method must keep
$h$ below about $2\times0.020$ s to stay stable even when nothing happens, i.e. some $3\cdot10^7$
steps for a 300-h life. An implicit adaptive method (LSODA, BDF, Radau with the analytic Jacobian)
is stable at any step and takes steps of hours in the smooth stage — 550 steps for Fig. 8.

That same freedom is a trap. Integrate the duty cycle in **one** `solve_ivp` call:
"""
    ),
    code(
        """
one_call = course.single_call_failure_time(duty.schedule)
print(f"one solve_ivp call: failure at {one_call / HOUR:.3f} h; "
      f"segment-wise: {duty.failure_time_h:.3f} h")
"""
    ),
    md(
        r"""
**Reading it.** One call over the square wave reports failure at **300.003 h** — the step's life:
with steps of hours the solver never samples the 10-s off phases, so for it the current never
switches off. `fdlab.simulate` therefore splits the time axis at every breakpoint of the
schedule (`schedule.breakpoints`) and starts a fresh implicit integration on each segment, so every
switch is seen and every sharp stage resolved with small steps, while the smooth stages are
crossed with large ones: 69 segments and ≈ 0.15 s for the whole 96.5-h life.

## Recap

- Under a 20 A step the drive fails at 300.003 h (paper ≈ 300 h); under the square duty cycle
  $t_h = 10\,000$ s, $t_l = 10$ s at 96.505 h (paper 96.7 h, −0.2 %).
- $\eta = v_2/v_1$ is 0.9986 for a new contact and falls slowly, over hours, to 0.88 at failure.
- Each stop and restart deposits ≈ 13 units of $D$, more than a whole 10 000-s smooth phase:
  61 % of the duty cycle's wear happens in 0.15 % of its time.
- $\alpha(t) = \alpha(0)\exp(-mc\int\Delta v^2) > 0$: Fig. 11's negative α is a solver artifact.
- The slow-manifold quadrature reproduces the step life to $10^{-5}$ once the start-up's deposit is
  included (1.3 % off without it); adding a sharp-stage increment per cycle reproduces the duty
  cycle's life to 0.34 %.
- Time scales 0.02 s / 0.45 s against ~$10^6$ s: integrate implicitly, and segment by segment
  across the schedule's breakpoints, or the solver steps over the off phases (300 h instead of 96.5 h).

Next: [03 — Monte Carlo over random parameters and random usage](03-monte-carlo.ipynb).

## Exercises

[`../exercises/02-steady-state-and-life/`](../exercises/02-steady-state-and-life/): compute
the quasi-steady speeds and the quasi-steady life of this notebook's cross-check yourself
(without `fdlab.course`); they are checked against a closed form and the full simulation. Check
your solution with `fdlab check 02-steady-state-and-life` from the repository's root (add
`--hint` for a hint); the [index](00-index.ipynb) explains the whole student loop.
"""
    ),
]


if __name__ == "__main__":
    print(write(CELLS, NAME))

"""Generate notebooks/01-model-and-sharp-stage.ipynb (run from anywhere; see _common.py)."""

# ruff: noqa: E501  (markdown cells: long lines of LaTeX and links are fine)
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import INSTALL_CELL, code, md, write  # noqa: E402

NAME = "01-model-and-sharp-stage"

CELLS = [
    md(
        r"""
# 01 — The model and the sharp stage of a start-up

*fdlab notebook series* · [← 00 index](00-index.ipynb) · [02 life and duty cycle →](02-life-and-duty-cycle.ipynb)

A DC motor's roller (radius $r_1$) drives a bicycle wheel (radius $r_2$) through a friction
contact. The contact only transmits force through **slip**, and the energy dissipated by that
slip is what wears the surfaces. This notebook builds the model of Rodriguez, Martinez &
Bérenguer (ESREL 2016, eqs. 1–18) and looks at the first five seconds of a start-up, the
*sharp stage*, where most of the slip happens (the paper's Figs. 5, 6 and 7).
"""
    ),
    md(
        r"""
## Learning goals

After this notebook you can

1. write the three state equations of the drive (eqs. 4, 5, 14) and the wear law (eq. 15), and
   say which single term couples the mechanics to the deterioration;
2. name every power of Table 2 and check the **energy balance** of a simulated start-up;
3. explain the shape of the powers during a start-up (Fig. 5): why $P_\mathrm{motor}$ and
   $P_{B1}$ are large and close, and why $P_L > P_L^*$;
4. explain why the **peak contact loss** of a start-up is largest at an intermediate contact
   coefficient, $\alpha \approx 5.25$ N·s/m (Fig. 6), and estimate it with a matched-load argument;
5. read Fig. 7: the deterioration a single start-up deposits, and why more slip means more wear.

Prerequisites: Newton's law for rotation, a first ODE course; no prior notebook.
"""
    ),
    code(INSTALL_CELL),
    code(
        """
%matplotlib inline
import numpy as np

from fdlab import course, model, paper
from fdlab.params import PAPER
from fdlab.plots import paper as figs
from fdlab.plots import series as extra
"""
    ),
    md(
        r"""
## The idea: the model in a few lines (eqs. 1–18)

State $x = (\omega_1, \omega_2, D)$: roller speed, wheel speed [rad/s], deterioration [–];
input $u = I$, the motor current [A].

| what | equation | paper |
|---|---|---|
| slip speed | $\Delta v = v_1 - v_2 = r_1\omega_1 - r_2\omega_2$ | (1) |
| contact force, torques | $F_c = \alpha\,\Delta v$, $\;T_L = F_c r_1$, $\;T_L^* = F_c r_2$ | (1)–(3) |
| roller (motor) | $J_1\dot\omega_1 = K_m I - r_1\alpha\Delta v - B_1\omega_1$ | (4) |
| wheel | $J_2\dot\omega_2 = r_2\alpha\Delta v - B_2\omega_2$ | (5) |
| contact loss | $P_c = P_L - P_L^* = \alpha\,\Delta v^2$ | (8), (9) |
| efficiency | $\eta = P_L^*/P_L = v_2/v_1$ | (10), (11) |
| deterioration | $D = c\,E_c = c\int P_c\,dt$, so $\dot D = c\,\alpha\,\Delta v^2$ | (12)–(14) |
| wear law | $\alpha = b - m D$ | (15) |
| combined | $\dot D = -m\,d(t)\,D + b\,d(t)$ with $d(t) = c\,\Delta v^2$ | (16)–(18) |

The **only nonlinearity** is $\alpha(D)$: at a frozen $\alpha$ the mechanics are linear. Because
$\dot D \propto \alpha$, $D$ can only approach $D_{max} = b/m$ (eq. 21); the normalised
deterioration is $\bar D = D/D_{max}$ (eq. 22).

Multiplying (4) by $\omega_1$ and (5) by $\omega_2$ gives the power equations (6), (7) and the
terms of **Table 2**:

| symbol | term | meaning |
|---|---|---|
| $P_\mathrm{motor}$ | $K_m I \omega_1$ | electric power converted by the motor |
| $P_L$ | $T_L\omega_1$ | power the roller transfers to the contact |
| $P_L^*$ | $T_L^*\omega_2$ | power the wheel receives through the contact |
| $P_{B1}$ | $B_1\omega_1^2$ | viscous loss of the motor |
| $P_{B2}$ | $B_2\omega_2^2$ | viscous loss of the wheel |

Summing (6) and (7): $P_\mathrm{motor} = \frac{d}{dt}\big(\tfrac12 J_1\omega_1^2 + \tfrac12 J_2\omega_2^2\big) + P_{B1} + P_{B2} + P_c$
— the energy balance we check below. The parameters are Table 3 plus the wear law
($c = 1$, $m = 0.01$, $b = 10$):
"""
    ),
    code("PAPER.as_dict()"),
    md(
        r"""
**Reading it.** $D_{max} = b/m = 10/0.01 = 1000$: with $c = 1$ the drive can dissipate 1000 J
in its contact before $\alpha$ reaches zero. Note the mismatch of inertias: the wheel's
$J_2 = 0.2$ kg·m² is almost 600 times the roller's $J_1 = 3.47\cdot10^{-4}$ kg·m² — this is
what makes the start-up "sharp".

### The right-hand side and its Jacobian

`fdlab.model.rhs(state, current, params)` is eqs. (4), (5), (14) — the state form (31)–(33) —
and `fdlab.model.jacobian` its analytic $\partial f/\partial x$. Try a state in the middle of
a start-up: roller at 100 rad/s, wheel at 5 rad/s, new contact.
"""
    ),
    code(
        """
x = (100.0, 5.0, 0.0)  # ω1 [rad/s], ω2 [rad/s], D [–]
print("f(x, 20 A) =", model.rhs(x, 20.0, PAPER))
model.jacobian(x, PAPER).round(4)
"""
    ),
    md(
        r"""
**Reading it.** At this state the slip is $\Delta v = 0.0315\cdot100 - 0.35\cdot5 = 1.4$ m/s.
The roller *decelerates* ($\dot\omega_1 \approx -352$ rad/s²: the contact and its own damping
take more than the 0.955 N·m the motor gives), the wheel accelerates at ≈ 24.5 rad/s², and the
contact wears at $\dot D = c\alpha\Delta v^2 = 10\cdot1.4^2 = 19.6$ per second. In the Jacobian
the first column's $-46.9$ (roller) against the wheel's $-6.1$ already shows two very different
mechanical time scales; the third column ($\partial f/\partial D$, through $\partial\alpha/\partial D = -m$)
is the only coupling from wear back to motion.

## Fig. 5 — the powers of a start-up (α = 10 fixed)

Figs. 5–7 hold $\alpha$ fixed: `paper.sharp_stage(alpha)` uses a linear wear law with $b = \alpha$
and a vanishing slope $m$, so $D$ still integrates the contact energy but does not feed back.
A 20 A step from rest, 5 s:
"""
    ),
    code(
        """
sharp = {alpha: paper.sharp_stage(alpha) for alpha in paper.FIXED_ALPHAS}
figs.fig05_powers(sharp[10.0])
"""
    ),
    md(
        r"""
**Reading it.** $P_L$ peaks at ≈ 31.5 W after 0.14 s and $P_L^*$ at ≈ 20.2 W after 0.34 s;
both then fall to ≈ 0.32 W once the wheel has caught up with the roller (after 5 s the slip is
6.8 mm/s). $P_L \ge P_L^*$ throughout: the difference is the contact loss. $P_\mathrm{motor}$
climbs to 143 W and $P_{B1}$ follows it closely — at 5 s, 99.8 % of the motor's power goes into
its own viscous damping $B_1\omega_1^2$, as the paper remarks. $P_{B2}$ stays below 0.32 W since
$\omega_2 \approx 13.5$ rad/s is eleven times slower than $\omega_1 \approx 150$ rad/s.

### The energy balance

Integrate every term of Table 2 over the 5 s (the contact energy is read from $D$, eq. 13):
"""
    ),
    code(
        """
balance = course.energy_balance(sharp[10.0])
extra.energy_figure(balance)
"""
    ),
    md(
        r"""
**Reading it.** Of the 671.3 J of electric energy, 641.5 J (95.6 %) heat the motor's damping,
22.0 J are stored as kinetic energy (18 J of it in the wheel), 1.37 J go to the wheel's
damping and 6.34 J are dissipated in the contact — that is $D(5\,\mathrm{s}) = 6.34$ with $c = 1$.
The books close to a relative residual of a few $10^{-7}$ (trapezoidal quadrature of the saved
grid plus solver error): a strong check that the equations are coded consistently.

## Fig. 6 — contact loss $P_c(t)$ for $\alpha \in \{1, 5.25, 10, 100\}$

`paper.alpha_at_peak_loss()` searches the $\alpha$ whose start-up has the largest peak of $P_c$
(bounded scalar optimisation over $\log\alpha$):
"""
    ),
    code(
        """
alpha_star, peak_star = paper.alpha_at_peak_loss()
print(f"largest peak contact loss {peak_star:.2f} W at alpha = {alpha_star:.3f} N·s/m")
figs.fig06_contact_loss(sharp, alpha_star)
"""
    ),
    md(
        r"""
**Reading it.** The peaks are ≈ 13.8 W (α = 1, at 0.18 s), 23.8 W (α = 5.25, at 0.09 s),
21.9 W (α = 10, at 0.065 s) and 5.3 W (α = 100, at 0.013 s); the search puts the optimum at
α ≈ 5.28 N·s/m with 23.84 W, inside the paper's 5.25 ± 0.25 and under its 25 W axis. The larger
$\alpha$, the earlier and shorter the burst: a stiffer contact locks the surfaces sooner.

### Why is the peak largest near α ≈ 5.25?

$P_c = \alpha\,\Delta v^2$ is a product of a factor that grows with $\alpha$ and one that shrinks
with it. A **small** $\alpha$ transmits little force, so the wheel hardly moves and the slip is
large — but $\alpha$ multiplies it. A **large** $\alpha$ grips so well that the slip collapses
within milliseconds. In between lies a maximum.

A back-of-the-envelope estimate: during the first tenths of a second the heavy wheel is almost
at rest ($\omega_2 \approx 0$), so the roller settles towards $\omega_1 = K_m I/(B_1 + \alpha r_1^2)$
and the contact dissipates $P_c = \alpha r_1^2 (K_m I)^2/(B_1 + \alpha r_1^2)^2$. This is largest
when the contact's damping $\alpha r_1^2$ **matches** the motor's own $B_1$ — maximum power
transfer, as for a resistor matched to a source: $\alpha = B_1/r_1^2 \approx 6.4$ N·s/m. The
wheel does pick up speed during the burst and eats into the slip, more so for a stiffer contact,
which pulls the true optimum a little lower. The whole curve:
"""
    ),
    code(
        """
alphas = np.geomspace(1.0, 100.0, 25)
extra.peak_loss_figure(
    alphas, course.peak_loss_curve(alphas), alpha_star, course.matched_load_alpha()
)
"""
    ),
    md(
        r"""
**Reading it.** The curve is unimodal: it rises from 13.8 W at α = 1 to 23.8 W at α ≈ 5.3 and
falls to 5.3 W at α = 100. The matched-load estimate $B_1/r_1^2 = 6.41$ lands 21 % above the
optimum, and the peak it predicts for a wheel at rest, $(K_m I)^2/(4B_1) = 35.8$ W, is 50 % too
high — the wheel's motion matters, but the mechanism is the right one. A new contact
(α = 10) sits just past the optimum, so the *first* steps of wear (α falling towards 5) make
every start-up slightly more lossy.

## Fig. 7 — deterioration of a start-up ($c = 1$)
"""
    ),
    code(
        """
print({alpha: round(float(r.deterioration[-1]), 3) for alpha, r in sharp.items()})
figs.fig07_deterioration(sharp)
"""
    ),
    md(
        r"""
**Reading it.** After 5 s the start-up has deposited $D$ = 15.47 (α = 1), 9.21 (α = 5.25),
6.34 (α = 10) and 0.92 (α = 100) — the curve with the most slip wears most, though its peak power
was not the largest, because its burst lasts longest (the paper's axis reaches 15). For
α ≥ 5.25, 96–99.7 % of the 5-s value is reached within the first second (α = 1, with its slow
burst, 62 %): the sharp stage is where the contact energy is spent. For a new drive (α = 10) one
start-up uses 6.34/1000 = 0.63 % of $D_{max}$ — keep this number in mind for the duty cycle of notebook 02, which starts and stops every 10 000 s.

## Recap

- The drive is three ODEs (4), (5), (14); the wear law (15) is the only nonlinearity, and the
  slip $\Delta v$ is both the useful effect (force, eq. 1) and the cause of wear ($\dot D = c\alpha\Delta v^2$).
- During a 20 A start-up almost all of the motor's 143 W heats its own damping $B_1$; the
  contact sees a short burst (≈ 22 W for α = 10), and the energy balance closes to ~$10^{-7}$.
- The peak contact loss is largest at α ≈ 5.28 (paper: 5.25): small α transmits too little
  force, large α locks the surfaces; a matched-load estimate gives $B_1/r_1^2 \approx 6.4$.
- A start-up deposits 1–15 units of $D$ (out of $D_{max} = 1000$), almost all in its first second.

Next: [02 — a whole life under a step and under a duty cycle](02-life-and-duty-cycle.ipynb).

## Exercises

[`../exercises/01-rhs-and-powers/`](../exercises/01-rhs-and-powers/): write the right-hand
side (eqs. 4, 5, 14) and the Table 2 powers yourself; they are checked against fdlab's model
on random states, currents and parameter sets. Check your solution with
`fdlab check 01-rhs-and-powers` from the repository's root (add `--hint` for a hint); the
[index](00-index.ipynb) explains the whole student loop.
"""
    ),
]


if __name__ == "__main__":
    print(write(CELLS, NAME))

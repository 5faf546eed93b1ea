"""Generate notebooks/04-linear-analysis.ipynb (run from anywhere; see _common.py)."""

# ruff: noqa: E501  (markdown cells: long lines of LaTeX and links are fine)
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import INSTALL_CELL, code, md, write  # noqa: E402

NAME = "04-linear-analysis"

CELLS = [
    md(
        r"""
# 04 — Linear analysis along the wear path: operating points, poles, Bode, observability

*fdlab notebook series* · [← 03 Monte Carlo](03-monte-carlo.ipynb) · [00 index](00-index.ipynb) · [05 estimation →](05-estimation.ipynb)

One plant carried through every method, in the style of the *Control Tutorials for MATLAB and
Simulink*: the paper's drive at a constant current of 20 A, built as a real python-control
system. We find its operating points, linearize it, and watch how its dynamics change as the
contact wears and $\alpha$ falls from 10 to 0.1 N·s/m.
"""
    ),
    md(
        r"""
## Learning goals

After this notebook you can

1. build a nonlinear model as a `control.nlsys` with named signals and use python-control's
   `find_operating_point` and `linearize` on it — and avoid their traps;
2. explain why the drive has two stable mechanical poles and one **unstable** wear pole, and give
   the wear pole's value and meaning;
3. read Bode plots of $I \to \omega_2$, $I \to v_2$ and $I \to \Delta v$ along the wear path, and say
   why `bandwidth` returns `inf` for the slip;
4. measure how fast a linear model's error grows with the size of the input step;
5. decide from an observability Gramian and its Cramér–Rao bound how much data an estimator of
   $\bar D$ needs — at steady state and during a start-up.

Prerequisites: [01](01-model-and-sharp-stage.ipynb), [02](02-life-and-duty-cycle.ipynb); state space and
transfer functions.
"""
    ),
    code(INSTALL_CELL),
    code(
        """
%matplotlib inline
import numpy as np
import control as ct
from fdlab import linear, model
from fdlab import observability as obs
from fdlab.params import PAPER
from fdlab.plots import linear as figs

CURRENT = 20.0                      # the operating current of the whole notebook [A]
PATH = [0.0, 0.5, 0.9, 0.99]        # points on the wear path, D̄ [–]
"""
    ),
    md(
        r"""
## The plant and the specs

State $x = (\omega_1, \omega_2, D)$, input $u = I$ (eqs. 31–33):

$$J_1\dot\omega_1 = K_m I - r_1\alpha\Delta v - B_1\omega_1,\qquad
J_2\dot\omega_2 = r_2\alpha\Delta v - B_2\omega_2,\qquad
\dot D = c\,\alpha\,\Delta v^2,\qquad \alpha = b - mD,$$

with $\Delta v = r_1\omega_1 - r_2\omega_2$ (eqs. 1, 4, 5, 14, 15) and the parameters of Table 3.
For a fixed $D$ the mechanics are *linear*; the only nonlinearity is the wear.

**Specs — the numbers this notebook must deliver**, for the two studies that build on it:

| for | quantity | requirement |
|---|---|---|
| all | operating point $(\omega_1^*, \omega_2^*)$ | equal to the closed form to $10^{-9}$ |
| all | poles | equal to the eigenvalues of the analytic Jacobian to $10^{-5}$ (relative) |
| prognosis | wear pole at $\bar D = 0.9$ | sign and value to ±1 % |
| speed loop (07) | DC gain and bandwidth of $I \to v_2$ | over $\bar D \in [0, 0.9]$ |
| estimation (05) | best possible $\sigma(\bar D)$ from 1 kHz speed samples | ≤ 0.01 (1 % of the life): which data? |

The drive as a python-control object (`fdlab.linear.drive_system`, built on `fdlab.model.rhs`):
"""
    ),
    code(
        """
drive = linear.drive_system()
print(drive)
"""
    ),
    md(
        r"""
## 1 · Operating points along the wear path

The quasi-steady point at $(I, \bar D)$: $D$ frozen, $\dot\omega_1 = \dot\omega_2 = 0$. It is **not** an
equilibrium of the 3-state model — $\dot D = c\alpha\Delta v^{*2} > 0$ there — so we solve on the
2-state mechanical subsystem with $D$ as a parameter (`linear.mechanical_system`), with
`control.find_operating_point(..., return_result=True)` and a check of success, then compare
with the closed form `fdlab.model.steady_state`.

Three traps of python-control 0.10.2 that `fdlab.linear.operating_point` avoids: a failed search
returns `states=None` *without a warning*; the `*_indices` take integer positions, not names; on the
3-state model `state_indices=[2]` with `input_indices=[0]` but no `deriv_indices` raises a shape
error inside `scipy.optimize.root` (and the correct call still warns about a constraint count).
"""
    ),
    code(
        """
print(" D̄     α      ω1* [rad/s]  ω2* [rad/s]  Δv* [mm/s]  dD/dt [1/s]   |ω* − closed form|")
for dbar in PATH:
    op = linear.operating_point(CURRENT, dbar)
    w1, w2 = model.steady_state(CURRENT, op.alpha, PAPER)
    err = max(abs(op.omega_motor - w1), abs(op.omega_wheel - w2))
    print(f"{dbar:4.2f} {op.alpha:6.2f} {op.omega_motor:11.4f} {op.omega_wheel:12.4f} "
          f"{1e3 * op.slip_speed:11.3f} {op.deterioration_rate:12.3e} {err:12.1e}")
"""
    ),
    md(
        r"""
**Reading it.** `find_operating_point` agrees with the closed form to better than $10^{-12}$ rad/s
(spec met) in 13 function evaluations. The roller speed hardly moves (149.81 → 149.85 rad/s)
because the current fixes the motor torque; the wheel slows from 13.46 to 11.79 rad/s only at the
very end. The slip is what changes: 6.8 mm/s for a new contact, 13.5 at $\bar D = 0.5$, 67 at 0.9
and 593 mm/s at 0.99 — and with it the wear rate, which grows 77-fold (4.6e-4 → 3.5e-2 1/s).

## 2 · Linearization at $(20\ \mathrm{A}, \bar D = 0.5)$

`fdlab.linear.linearize_at` calls `control.linearize(..., copy_names=True)`, so the linear model keeps
the signal names. python-control differences one-sidedly with one absolute step for every state;
its $O(\varepsilon)$ error would spoil the tiny wear pole, so two calls ($\varepsilon$ and $\varepsilon/2$) are
combined by Richardson extrapolation, exact here because the model is at most quadratic in each state.
"""
    ),
    code(
        """
G = linear.linearize_at(CURRENT, 0.5)
print(G)
jac = linear.jacobian_at(CURRENT, 0.5)             # fdlab.model.jacobian, analytic
ev = np.sort(np.linalg.eigvals(jac).real)
print("poles     :", np.sort(G.poles().real))
print("rel. error:", np.abs(np.sort(G.poles().real) / ev - 1))
op = linear.operating_point(CURRENT, 0.5)
plain = ct.linearize(drive, op.states, [CURRENT])  # python-control alone, eps = 1e-6
coarse = ct.linearize(drive, op.states, [CURRENT], eps=1e-2)
for name, sys in (("default eps 1e-6", plain), ("eps 1e-2", coarse)):
    print(f"{name:17s} wear-pole error {abs(np.sort(sys.poles().real)[-1] / ev[-1] - 1):.1e}")
"""
    ),
    md(
        r"""
**Reading it.** $B = (K_m/J_1, 0, 0)^T = (137.6, 0, 0)^T$ (eq. 32) and $C$ picks
$\omega_1, \omega_2, v_2 = r_2\omega_2, \Delta v, \bar D$. The three poles, −34.04, −1.657 and
**+1.818·10⁻⁶ 1/s**, agree with the analytic Jacobian to about $10^{-10}$ (spec: $10^{-5}$). A single call
with python-control's default step misses the wear pole by 2.6·10⁻⁵ — already outside the spec — and
with $\varepsilon = 10^{-2}$ by 26 %: the wear pole is a small combination of the entries $\partial\dot D/\partial\omega$,
whose one-sided error is $\varepsilon\, r_2/(2\Delta v)$, large because the slip is so small.

## 3 · Pole migration as α falls
"""
    ),
    code(
        """
pm = linear.pole_migration(CURRENT, np.linspace(0.0, 0.99, 34))
figs.pole_migration_figure(pm)
"""
    ),
    code(
        """
table = linear.pole_migration(CURRENT, PATH)
print(" D̄    roller pole  wheel pole   wear pole   slow-manifold dḊ*/dD   τ_roller  τ_wheel  doubling")
for k, dbar in enumerate(PATH):
    (fast, slow), lam = table.mechanical[k], table.wear[k]
    red = linear.wear_pole_slow_manifold(CURRENT, dbar)
    tau = table.time_constants[k]
    print(f"{dbar:4.2f} {fast:11.3f} {slow:11.4f} {lam:12.3e} {red:14.3e} "
          f"{tau[0]:14.4f} s {tau[1]:6.3f} s {table.wear_doubling_time_h[k]:7.2f} h")
"""
    ),
    md(
        r"""
**Reading it.** All three poles are real. The **roller mode** slows from −50.8 to −18.6 1/s (time
constant 20 → 54 ms): as $\alpha$ falls the roller loses the wheel's load and tends to its own
$-B_1/J_1 = -18.3$ 1/s. The **wheel mode** slows from −2.22 to −0.075 1/s (0.45 → 13.3 s): the
wheel is coupled ever more loosely. The **wear pole is positive** on the whole path, from
4.6·10⁻⁷ 1/s (doubling time 421 h) to 4.34·10⁻⁵ at $\bar D = 0.9$ (4.4 h) and 2.4·10⁻³ at 0.99 (4.8 min).

Why positive? On the slow manifold $\Delta v^* = K_m I r_1 B_2/(B_1B_2 + \alpha S)$ with
$S = B_1 r_2^2 + B_2 r_1^2$, so $\dot D^* = c\,\alpha\,\Delta v^{*2} \propto \alpha/(B_1B_2+\alpha S)^2$ *falls*
with $\alpha$ for every $\alpha > B_1B_2/S = 0.014$ N·s/m. Wear lowers $\alpha$; less $\alpha$ means more slip;
more slip means more wear: $\partial\dot D^*/\partial D > 0$, a self-accelerating process. The
slow-manifold derivative (column 5, from the closed form, independent of python-control) matches the
eigenvalue to $3\cdot10^{-4}$ where the time scales separate ($\bar D \le 0.9$: spec ±1 % met) and drifts
only at 0.99, where the wear pole (2.4·10⁻³) approaches the wheel pole (−0.075). The 3-state model
is thus **unstable**, and its `dcgain()` is no physical steady state (it even gives the slip the wrong
sign): DC gains come from the mechanical plant.

## 4 · Time constants, DC gains and Bode along the wear path
"""
    ),
    code(
        """
omega = np.logspace(-3, 4, 300)
responses = {out: linear.frequency_responses(CURRENT, PATH, out, omega=omega)
             for out in linear.BODE_OUTPUTS}
figs.bode_figure(responses, [f"D̄ = {x:g}" for x in PATH])
"""
    ),
    code(
        """
print(" D̄    channel      DC gain     peak gain @ ω [rad/s]   ct.bandwidth   half-power band [rad/s]   settling [s]")
for dbar in (0.0, 0.5, 0.9):
    for out in linear.BODE_OUTPUTS:
        s = linear.channel_summary(CURRENT, dbar, out)
        lo, hi = s.half_power_band
        print(f"{dbar:4.2f} {out:12s} {s.dc_gain:10.4g} {s.peak_gain:10.4g} @ {s.peak_frequency:7.3g} "
              f"{s.bandwidth:12.4g}   {lo:8.3g} – {hi:8.3g} {s.step['SettlingTime']:12.2f}")
"""
    ),
    md(
        r"""
**Reading it.** $I \to \omega_2$ and $I \to v_2$ are low-pass with a DC gain that barely changes
(0.2356 → 0.2326 m/s per A from $\bar D = 0$ to 0.9) but a **bandwidth that falls fourfold**, 2.21 →
1.65 → 0.535 rad/s, and a 2 % settling time that grows from 1.8 to 7.3 s: a speed loop tuned on a new
contact (notebook 07) must keep its margins on a plant four times slower.

$I \to \Delta v$ is **band-pass-like**: a tiny DC gain (0.34 mm/s per A, the steady slip) but a peak
240 times higher (82 mm/s per A near 10 rad/s) — between the two mechanical modes the roller
accelerates while the wheel has not yet followed. `control.bandwidth` measures the −3 dB point
*below the DC gain*, which this gain never reaches on python-control's frequency grid, so it
returns **`inf`**; the meaningful figure is the half-power band around the peak, 2.0–55 rad/s for a
new contact, 0.51–22 rad/s at $\bar D = 0.9$. Likewise `step_info` on its automatic time grid stops at
4.2 s (at $\bar D = 0.5$), before the slip has decayed, and reports `NaN` settling; on an explicit grid of 40 wheel time
constants it gives 4.3 s ($\bar D = 0$) to 15 s (0.9). Its "overshoot" of ~20 000 % just says the peak
(74 mm/s per A at 64 ms) dwarfs the final value.

## 5 · Linear versus nonlinear: small current steps

From the quasi-steady point at $\bar D = 0.5$, steps $\delta I$ of 0.01 to 1 A; the nonlinear response is
`control.input_output_response` of the 3-state `nlsys` minus the unperturbed run (which removes the
slow wear drift), the linear one `control.forced_response` of $G$.
"""
    ),
    code(
        """
steps = linear.compare_small_steps(CURRENT, 0.5, steps=(0.01, 0.03, 0.1, 0.3, 1.0))
print("error exponents:", {o: round(steps.error_exponent(o), 3) for o in ("v2", "slip_speed", "dbar")})
figs.step_comparison_figure(steps)
"""
    ),
    md(
        r"""
**Reading it.** The error of the $\bar D$ channel grows exactly with the **square** of the step
(exponent 2.000: 2.4·10⁻⁹ at 0.01 A, 2.4·10⁻⁵ at 1 A). The cause is the term
$c\,\alpha\,\delta\Delta v^2$ of $\dot D$ that the linearization drops: the slip transient (≈ 0.1 m/s per A)
is large against the operating slip of 13.5 mm/s, so for a 1-A step the linear model predicts only a
third of the extra wear — its relative error is $2.2\,\delta I$ per ampere. The speeds, in contrast,
are linear to $10^{-5}$ (relative) even at 1 A: for a frozen contact the mechanics *are* linear,
and the wear feeds back on them only through the tiny change of $\alpha$. Linear models are fine for
speed control; wear must be computed with the nonlinear model.

## 6 · Observability: can $\bar D$ be told from $\omega_1$ and $\omega_2$?

$D$ enters the speed equations only through $\partial\dot\omega/\partial D \propto (dα/dD)\,\Delta v$: the
information about the wear is carried by the **slip**. First the local observability matrix
$[C; CA; CA^2]$ (`control.obsv`) with $C$ measuring $\omega_1, \omega_2$, scaled (speeds in sensor σ,
$D$ in units of 1 % of the life, time in units of the roller's time constant); then a
sensitivity-based observability Gramian over a window of 1 kHz samples with the estimation
study's noise (σ = 0.5 rad/s on $\omega_1$, 0.05 rad/s on $\omega_2$), whose inverse is the
**Cramér–Rao bound**: no unbiased estimator can do better.
"""
    ),
    code(
        """
grid = np.linspace(0.0, 0.95, 8)
steady = obs.observability_vs_dbar(CURRENT, grid, mode="steady")
start = obs.observability_vs_dbar(CURRENT, grid, mode="startup")
crb_steady = obs.crb_vs_dbar(CURRENT, grid, mode="steady")
crb_start = obs.crb_vs_dbar(CURRENT, grid, mode="startup")
print("rank:", {r.rank for r in steady + start},
      "| at rest with no current:", obs.local_observability((0.0, 0.0, 300.0)).rank)
figs.observability_figure(grid, steady, start, crb_steady, crb_start)
"""
    ),
    code(
        """
for window in (2.0, 10.0, 100.0):
    print(f"steady state, {window:5.0f} s: σ(D̄) ≥ {obs.steady_gramian(CURRENT, 0.0, window=window).sigma_dbar:.4f}")
for window in (0.1, 2.0):
    print(f"start-up,     {window:5.1f} s: σ(D̄) ≥ {obs.startup_gramian(CURRENT, 0.0, window=window).sigma_dbar:.5f}")
"""
    ),
    md(
        r"""
**Reading it.** The rank is 3 everywhere with current flowing — the wear is observable in principle —
and drops to 2 at rest without current (no slip, no information). But *how well* differs by orders
of magnitude. At steady state the scaled condition number is 1000 for a new contact (falling to 36
at $\bar D = 0.9$ as the slip grows); 50 ms into a start-up, with 1.5 m/s of slip, it is about 4 at
every $\bar D$. The Cramér–Rao bound says the same in estimation terms: **2 s at steady state give at
best σ(D̄) = 0.070** for a new contact — seven times the 1 % spec — and it takes about 100 s of
steady running to reach 0.008 (σ ∝ $1/\sqrt{T}$ once the start-up information is used up), while
**a 2-s start-up gives 8.8·10⁻⁴**, and its first 0.1 s already 2.8·10⁻³. As the contact wears,
both bounds improve (0.0008 at steady state for $\bar D = 0.95$). For the estimator of notebook 05
this means: the start-ups carry most of the information about the wear, so the filter must
sample them at the full rate, while long steady phases can be sub-sampled.

## Recap

- The drive is a `control.nlsys`; operating points from `find_operating_point` (with
  `return_result=True`, success checked) equal the closed form to $10^{-12}$ rad/s.
- Linearized (`control.linearize`, Richardson-corrected) at 20 A: two stable mechanical poles, the
  roller's −50.8 → −18.6 1/s and the wheel's −2.22 → −0.075 1/s, and a **positive wear pole**,
  4.6·10⁻⁷ → 4.34·10⁻⁵ (at $\bar D = 0.9$) → 2.4·10⁻³ 1/s: less α → more slip → more wear.
- $I \to v_2$: DC gain ≈ 0.235 m/s per A throughout, bandwidth 2.21 → 0.535 rad/s from $\bar D = 0$ to 0.9.
  $I \to \Delta v$ is band-pass (peak 240× the DC gain): `bandwidth` is `inf`, use the half-power band;
  `step_info` needs an explicit time vector.
- Linear-vs-nonlinear error on $\bar D$ grows as $\delta I^2$; the speeds are linear to $10^{-5}$.
- $\bar D$ is weakly observable at steady state (σ ≥ 0.07 from 2 s) and strongly during a start-up
  (σ ≥ 8.8·10⁻⁴): the information about the wear is in the slip transients.

Next: [05 — estimating α and D from noisy speeds](05-estimation.ipynb).

## Exercises

Practise with [`../exercises/`](../exercises/) (the linear-analysis exercise: poles along the wear
path). Check your work with `fdlab check` — the [index](00-index.ipynb) explains the student loop.
From the command line: `fdlab linearize --current 20 --dbar 0.9 --json`.
"""
    ),
]


if __name__ == "__main__":
    print(write(CELLS, NAME))

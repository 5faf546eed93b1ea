"""Generate notebooks/07-reliability-adaptive-control.ipynb (run from anywhere; see _common.py)."""

# ruff: noqa: E501  (markdown cells: long lines of LaTeX and links are fine)
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import INSTALL_CELL, code, md, write  # noqa: E402

NAME = "07-reliability-adaptive-control"

CELLS = [
    md(
        r"""
# 07 — Reliability-adaptive control: a PI speed loop that spares the contact

*fdlab notebook series* · [← 06 prognosis](06-prognosis.ipynb) · [00 index](00-index.ipynb)

The paper (Section 4) names *RUL-aware operation* as the next step and never builds it. Here we
build it: a PI loop on the wheel's cruise speed $v_2 = r_2\omega_2$ whose output is the motor
current, designed on the linear model, verified on the nonlinear one, and made
*reliability-adaptive*: it knows (or estimates) $\bar D$ and changes how it drives.
"""
    ),
    md(
        r"""
## Learning goals

After this notebook you can

1. design a PI on the linearized plant $I \to v_2$ with python-control (`margin`, `step_info`,
   `feedback`) and check its margins along the wear path;
2. show what integrator windup is and how back-calculation prevents it;
3. explain from the physics why **soft starts and coast-rate stops** multiply the life, and
   compute the lower bound on the wear of a manoeuvre;
4. simulate a closed loop over a 300-h life using the two time scales, and know how that
   shortcut is verified;
5. read a life-versus-distance Pareto plot and put the UKF's estimate of $\bar D$ in the loop.

Prerequisites: [02](02-life-and-duty-cycle.ipynb), [04](04-linear-analysis.ipynb), [05](05-estimation.ipynb).
"""
    ),
    md(
        r"""
## The idea in a few lines

Wear is contact energy (eqs. 12–14): $\dot D = c\,\alpha\,\Delta v^2 = c\,F_c^2/\alpha$ with the
contact force $F_c = \alpha\Delta v$ (eq. 1). On the wheel (eq. 5), $F_c = (J_2\dot\omega_2 + B_2\omega_2)/r_2$.

* **Sharp stages.** Changing the wheel speed by $\Delta\omega$ in a time $T$ needs a contact
  impulse $\approx J_2\Delta\omega/r_2$; by Cauchy–Schwarz its wear is at least
  $c\,(J_2\Delta\omega/r_2)^2/(\alpha T)$ — it falls like $1/T$. The open loop's 20 A step
  starts in ≈ 0.5 s and costs ≈ 6.4 in $D$; its stop (current off, the roller's damping $B_1$
  brakes the wheel through the contact) ≈ 6.3; the 9980 s of cruising in between only ≈ 4.7.
* **Stops.** With $F_c = 0$ the wheel still decelerates, at $B_2 v_2/J_2 \approx 0.04$ m/s²:
  a stop no faster than this *coast-down rate* costs no wear at all.
* **Smooth stage.** At fixed speed $F_c = B_2\omega_2/r_2$, so $\dot D = c(B_2\omega_2/r_2)^2/\alpha$
  grows as $\alpha$ falls: derating the speed as $\bar D$ rises trades distance for life.
"""
    ),
    code(INSTALL_CELL),
    code(
        """
%matplotlib inline
import numpy as np
from fdlab import closedloop as cl, controller as ctl, inputs
from fdlab.params import PAPER
from fdlab.plots import control as figs
from fdlab.simulate import simulate

USAGE = inputs.square(20.0, 10000.0, 10.0)     # Fig. 10: 20 A on 10000 s, off 10 s
V_REF = ctl.nominal_speed(20.0)                # the open loop's steady v2 when new [m/s]
print(f"speed reference: {V_REF:.4f} m/s")
"""
    ),
    md(
        r"""
**The fair reference.** The closed loop rides the same on/off cycle as the open loop and asks,
while on, for exactly the speed the open loop's 20 A gives a *new* drive. So at the start of
life both deliver the same distance per cycle; any later difference is the price (or gain) of
the adaptation.

## 1 · Design on the linear model

The plant $I \to v_2$ at frozen $D$ is `fdlab.linear.linearize_at(20, D̄, mechanical_only=True)`: two
real poles, ≈ −51 and −2.2 rad/s when new; the slow one moves to −0.54 at $\bar D = 0.9$. The
PI zero cancels the slow pole of the new drive ($t_i = 1/2.216$ s) and the gain puts the
crossover at 2 rad/s (why not faster: section 6). Sampled at 100 Hz (zero-order hold).
"""
    ),
    code(
        """
pi = ctl.design_pi(crossover=2.0, dt=0.01)
print(pi)
for m in ctl.loop_margins(pi, [0.0, 0.3, 0.6, 0.9, 0.95]):
    print(f"D̄ = {m['dbar']:.2f}: PM = {m['phase_margin_deg']:5.1f}°, GM = {m['gain_margin']:6.1f}, ωc = {m['crossover_rad_s']:.2f} rad/s")
print("step (new):", {k: round(v, 3) for k, v in ctl.reference_step_info(pi, 0.0).items() if k in ("RiseTime", "SettlingTime", "Overshoot")})
figs.design_figure(pi)
"""
    ),
    md(
        r"""
**Reading it.** Phase margin 87° new (spec ≥ 60°), 49° at $\bar D = 0.9$ (spec ≥ 45°): the
worn plant is slower (its slow pole leaves the PI zero behind), the crossover falls from 2.0 to
1.0 rad/s and the margin erodes; past $\bar D \approx 0.92$ it drops below 45°. With setpoint
weight $\beta = 0$ the reference enters only through the integral, so a reference step never
kicks the current (bumpless); the step settles in ≈ 2.7 s without overshoot.

## 2 · Windup, and what back-calculation prevents

A derating event: cruising at $v_{ref}$, the current limit drops from 25 A to 15 A for 30 s.
The loop saturates and the speed sags. Without anti-windup the integral keeps adding
$k_i\,e$ for 30 s.
"""
    ),
    code(
        """
demo = cl.windup_demo(pi)
for mode, r in demo.items():
    after = r.t >= 35
    over = (PAPER.r2 * r.omega_wheel[after].max() - V_REF) / V_REF
    print(f"{mode:17s}: max integral {r.integral.max():7.1f} A, overshoot after recovery {100 * over:5.1f} %")
figs.windup_figure(demo)
"""
    ),
    md(
        r"""
**Reading it.** Without anti-windup the integral reaches ≈ 335 A and, when the limit returns,
the current stays pinned at 25 A until it unwinds: the speed overshoots by 25 % for tens of
seconds. Conditional integration overshoots 3.8 %; back-calculation (tracking time $t_i/2$)
not at all, its integral never exceeds ≈ 38 A. The tests state the bound: < 1 % overshoot.

## 3 · Verification on the nonlinear model

The closed-loop simulator runs the sampled PI against the drive in every sharp stage: exact
zero-order-hold steps of the mechanics at frozen α (re-frozen every sample), with the wear of each
sample an exact quadratic integral. Replay the controller's current through the core simulator
(`solve_ivp` on eqs. 4, 5, 14) and compare — a soft start (0.1 m/s²) and a hard one, from D̄ = 0.3:
"""
    ),
    code(
        """
d0 = 300.0
for accel in (0.1, np.inf):
    st, rec, _ = cl.sharp_stage(cl.LoopState(deterioration=d0), pi, PAPER, target=V_REF, duration=60.0,
                                i_max=25.0, rate_up=accel, rate_down=1.0, record=True)
    replay = simulate(inputs.from_arrays(rec.t, rec.current, "previous"), PAPER, t_end=st.t,
                      initial_state=(0, 0, d0), rtol=1e-10, atol=(1e-9, 1e-10, 1e-9))
    print(f"accel {accel}: ΔD sampled loop {st.deterioration - d0:.5f}, solve_ivp replay {replay.deterioration[-1] - d0:.5f}")
"""
    ),
    md(
        r"""
**Reading it.** The two agree to ~1e-4 relative: the hard start (a reference step, current
limited to 25 A) costs ≈ 4.7 in D at this α, the soft one ≈ 0.27 — 18 times less, for a start
that takes 47 s instead of 2 s (0.1 % of a cycle's distance).

## 4 · Whole lives: open loop against the adaptive loop

Over a life the loop runs sampled in every start (until settled) and every off phase, and
*quasi-steady* in between: v2 sits on its reference, the current is the one that holds it
(`controller.steady_current`, the inverse of `model.steady_state`) capped by $I_{max}(\bar D)$, and
only D is integrated. A test checks this shortcut against fully sampled cycles (to 0.5 %).
"""
    ),
    code(
        """
open_loop = cl.open_loop_life(USAGE)
soft = cl.closed_loop_life(USAGE, pi, cl.SOFT_ONLY, label="soft stages only")
adaptive = cl.closed_loop_life(USAGE, pi, cl.DEFAULT_POLICY, label="adaptive (soft + derating)")
print(cl.DEFAULT_POLICY)
for r in (open_loop, soft, adaptive):
    print(f"{r.label:27s} life {r.life_h:6.1f} h ({r.life_h / open_loop.life_h:4.2f}×), "
          f"{r.distance_per_cycle_km:6.3f} km/cycle ({r.distance_per_cycle_km / open_loop.distance_per_cycle_km:.4f}), "
          f"{r.energy_kJ:6.0f} kJ, RMS error {r.rms_error_mps:.3f} m/s")
print(f"share of the wear made in sharp stages: soft {soft.sharp_wear_fraction:.2%}, adaptive {adaptive.sharp_wear_fraction:.2%}")
figs.life_comparison_figure(simulate(USAGE), soft, adaptive)
"""
    ),
    md(
        r"""
**Reading it.** The open loop fails at 96.5 h. Soft starts (0.1 m/s²) and coast-rate stops alone
give 302 h (3.13×) at 100.3 % of the open loop's distance per cycle (the open loop slows a little as α falls; the closed loop does not). The
default adaptive policy adds a 6 % speed derating at $\bar D = 1$ and a current limit derated by 30 %
from $\bar D = 0.5$: 315 h (3.26×) at 98.2 % of the distance. Only ≈ 0.5 % of the wear is now made
in sharp stages. Why *coast-rate* stops: a full stop inside the 10-s off phase needs a braking
impulse whose wear bound alone is ≈ 0.6 per cycle at α = 10; the test suite shows such a loop cannot
exceed ≈ 2.7×.

## 5 · The trade-off: life against distance per cycle
"""
    ),
    code(
        """
fronts = {
    "speed derating k_speed": cl.pareto(USAGE, pi, knob="k_speed", values=(0.0, 0.05, 0.1, 0.2)),
    "current derating k_current (I_max0 = 21 A)": cl.pareto(USAGE, pi, knob="k_current", values=(0.1, 0.2, 0.4),
                                                             base=cl.SOFT_ONLY.with_values(i_max0=21.0)),
}
for name, f in fronts.items():
    print(name, np.round(f["life_h"] / open_loop.life_h, 3), np.round(f["distance_per_cycle_km"] / open_loop.distance_per_cycle_km, 4))
figs.pareto_figure(fronts, open_loop)
"""
    ),
    md(
        r"""
**Reading it.** Each point is one life. The two derating families lie almost on one curve:
≈ 2 % more life for each 1 % of distance given up near the start of the curve, the slope of
$\dot D \propto v^2$ against distance $\propto v$. That is no accident: the smooth-stage life is
$\int \alpha\,dD/(K v^2)$ and the distance $\int \alpha\,dD/(K v)$ share the weight $\alpha\,dD$, so for
a given mean speed the best *smooth-stage* schedule is a constant speed, and mild derating laws
of any shape are first-order equivalent. Derating buys little compared with the soft stages, which
are free.

## 6 · The estimator in the loop — and the sensor noise

A real drive measures only the two speeds, with noise. First the noise: white noise on the
measured $v_2$ passes through $k_p$ into the current and makes the slip fluctuate, and since
$\dot D = c\alpha\Delta v^2$ is quadratic, a fluctuation $\delta$ adds $c\alpha\,E[\delta^2]$ to the mean wear.
`closedloop.noise_wear_rate` computes it from the sampled closed loop's stationary covariance
(discrete Lyapunov equation); a test checks it against a noisy sampled loop. It sets the crossover:

"""
    ),
    code(
        """
from fdlab import model
from fdlab.sensors import DEFAULT_SENSORS
sens = cl.averaged_sensors(DEFAULT_SENSORS, 0.01)       # 1-kHz encoder averaged over a 100-Hz sample
w1, w2 = model.steady_state(ctl.steady_current(V_REF, 10.0), 10.0, PAPER)
steady = PAPER.c * 10.0 * (PAPER.r1 * w1 - PAPER.r2 * w2) ** 2
for wc in (1.0, 2.0, 4.0, 8.0):
    k = ctl.design_pi(crossover=wc)
    extra = cl.noise_wear_rate(k, PAPER, 10.0, PAPER.r2 * sens.sigma_wheel)
    print(f"crossover {wc:3.0f} rad/s: kp = {k.kp:5.2f} A/(m/s), noise wear = {100 * extra / steady:5.1f} % of the steady wear (new drive)")

"""
    ),
    md(
        r"""
**Reading it.** The extra wear grows as $k_p^2$: ≈ 0.4 % of the steady wear at 1 rad/s, 1.5 % at
2 rad/s, 6 % at 4 rad/s, 26 % at 8 rad/s. A fast speed loop is a wear source in itself; 2 rad/s
keeps it at ≈ 1.5 % and still settles in under 3 s.

Now the estimator: the loop gets $\hat{\bar D}$ from the filterpy UKF of `fdlab.estimation` (unknown
wear law, state $\alpha$). After each start it runs over the first 2 s of encoder readings (the soft
start's acceleration makes the slip, hence α, visible, eq. 24), keeps its belief about α between
starts, and the derating uses $\hat{\bar D}$. The controller's speed measurement is noisy too, and
the smooth stages include the noise wear above.
"""
    ),
    code(
        """
est = cl.closed_loop_life(USAGE, pi, cl.DEFAULT_POLICY, feedback="estimated", seed=1)
gain = (est.life_h / open_loop.life_h - 1) / (adaptive.life_h / open_loop.life_h - 1)
err = est.history["dbar_feedback"] - est.history["dbar"]
print(f"estimated D̄: life {est.life_h:.1f} h ({est.life_h / open_loop.life_h:.3f}×), "
      f"distance ratio {est.distance_per_cycle_km / open_loop.distance_per_cycle_km:.4f}, "
      f"{100 * gain:.1f} % of the true-feedback gain; D̄̂ − D̄: mean {err[5:].mean():+.3f}, max |·| {np.abs(err[5:]).max():.3f}")
figs.estimator_figure(est)
"""
    ),
    md(
        r"""
**Reading it.** The estimate trails the truth by ≈ 0.05 (it is one cycle old, and the steady
slip carries little information early in life), which derates slightly less. The life is 310 h,
1.5 % below the true-feedback loop (which also has exact speeds) — 98 % of its gain — at 98.5 % of
the distance. Of the 4.6 h lost, ≈ 2.9 h are the sensor-noise wear (true $\bar D$ with the same
noisy encoders lives 312.1 h) and the rest the estimate's lag. The adaptation is robust to the
estimator because most of the gain comes from the soft stages, which need no $\bar D$ at all.

## 7 · The same study under random usage

Section 2.4's external randomness: every cycle draws $t_h \sim \mathrm{Exp}(10000\ \mathrm{s})$,
$t_l \sim \mathrm{Exp}(10\ \mathrm{s})$ (`fdlab.sampling.random_square`); open and closed loop see the same cycles.
"""
    ),
    code(
        """
study = cl.random_usage_study(pi, n_units=3, seed=2016)
for k, v in study.items():
    print(f"{k:16s}", np.round(v, 3))

from fdlab.sampling import random_square
unit = random_square(np.random.SeedSequence(2016).spawn(1)[0])   # the first unit above
front = cl.pareto(unit, pi, knob="k_speed", values=(0.0, 0.1, 0.2))
figs.pareto_figure({"speed derating k_speed, random usage": front}, cl.open_loop_life(unit))
"""
    ),
    md(
        r"""
**Reading it.** Under random usage the open loop lives a little longer (≈ 102–106 h for these three units)
while the adaptive loop's life barely depends on the usage (≈ 315 h): its wear is almost all
smooth-stage wear. The ratio is 2.98–3.09×, at 98.2 % of the distance: the random usage's open
loop is the stronger baseline (an off phase shorter than the ≈ 1-s stop leaves the wheel rolling,
so the next start is softer), and the 3× floor is met on average, not by every unit (over 10 units
the ratio runs from 2.8 to 4.2, mean 3.3). The Pareto front under random usage has the same shape
as under the paper's square wave.

## Recap

* Design on the linear plant: PI zero on the slow pole, 2 rad/s crossover, 87° → 49° phase margin
  over $\bar D \in [0, 0.9]$; back-calculation anti-windup; $\beta = 0$ for bumpless reference changes.
* The physics: wear $= c F_c^2/\alpha$; a manoeuvre's wear $\ge c(J_2\Delta\omega/r_2)^2/(\alpha T)$.
  Soft starts and coast-rate stops remove > 99 % of the sharp-stage wear: 3.1× the life for free.
* Derating the speed or current with $\bar D$ trades ≈ 2 % life per 1 % distance; all mild laws are
  about equal.
* The two-time-scale simulator (sampled sharp stages + quasi-steady smooth stages) makes a 300-h
  closed-loop life a 1-s computation; it is checked against solve_ivp replays and full sampling.
* Sensor noise through $k_p$ is a wear source (∝ $k_p^2$), which sets the crossover at 2 rad/s.
* With the UKF's $\hat{\bar D}$ and noisy encoders the loop keeps ≈ 98 % of the life gain.

Exercises: [`../exercises/07-pi-design/`](../exercises/07-pi-design/) and
[`../exercises/07-derating-for-life/`](../exercises/07-derating-for-life/); CLI:
`fdlab control --scenario paper-square --feedback estimated --json`.
"""
    ),
]


if __name__ == "__main__":
    print(write(CELLS, NAME))

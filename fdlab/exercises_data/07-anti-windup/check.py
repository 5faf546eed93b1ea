"""Checks of exercise 07 (anti-windup): the controller law against fdlab's PI controller on
random samples (inside and beyond the limits), the derating event against notebook 07's."""

import numpy as np

from fdlab.checker import api

MODES = ("none", "conditional", "back-calculation")
N_SAMPLES = 7500  # 5 s at 25 A, 30 s at 15 A, 40 s at 25 A, at 100 Hz
RECOVERY = 3500  # the first sample after the limit returns
_DEMOS = {}  # notebook 07's event per design: a class graded with one seed shares it


def probe(rng, ref):
    calls = []
    for mode in MODES:
        kp, ti = float(rng.uniform(50, 400)), float(rng.uniform(0.2, 2.0))
        tt = float(ti * rng.uniform(0.3, 1.0))
        for k in range(40):
            meas = float(rng.uniform(0.0, 4.0))
            ref_v = float(meas + rng.normal(0.0, 0.3))
            i_max = float(rng.uniform(10.0, 30.0))
            unsaturated = float(rng.uniform(-10.0, 40.0))  # beyond both limits too
            integral = unsaturated + kp * meas
            calls.append(
                api.Call(
                    f"step-{mode}-{k}",
                    "pi_step",
                    (integral, ref_v, meas, i_max, kp, ti, tt, mode),
                    meta=(kp, ti, tt, integral, ref_v, meas, i_max),
                )
            )
    pi = ref.design_pi(crossover=float(rng.uniform(1.5, 3.0)), dt=0.01)
    pi = pi.with_values(tt=float(pi.ti * rng.uniform(0.3, 0.7)))
    for mode in MODES:
        calls.append(
            api.Call(
                f"event-{mode}",
                "derating_event",
                (pi.kp, pi.ti, pi.tt, mode, api.params_token(ref.PAPER)),
                meta=pi,
            )
        )
    return calls


def evaluate(calls, results, ref):
    steps = {m: [c for c in calls if c.key.startswith(f"step-{m}-")] for m in MODES}
    pi = next(c.meta for c in calls if c.key.startswith("event-"))

    def step_law(mode):
        def test():
            for c in steps[mode]:
                kp, ti, tt, integral, ref_v, meas, i_max = c.meta
                ctrl = ref.PIController(kp, ti, dt=0.01, anti_windup=mode, tt=tt)
                want = np.array(ctrl.step(integral, ref_v, meas, i_max))
                got = api.as_array(results.value(c.key), (2,), "pi_step()")
                api.close(got, want, rtol=1e-9, atol=1e-9, what="(u, next integral)")
            return True

        return test

    def reference(mode):
        if pi not in _DEMOS:
            _DEMOS[pi] = ref.windup_demo(pi, params=ref.PAPER)
        demo = _DEMOS[pi]
        return demo.integral_peak(mode), demo.overshoot(mode), demo.v_nominal

    def event(mode, below=None):
        def test():
            out = results.value(f"event-{mode}")
            if not isinstance(out, dict) or not {"v2", "integral", "current"} <= set(out):
                raise api.Mismatch("derating_event() must return a dict: v2, integral, current")
            arrays = [api.as_array(out[k], (N_SAMPLES,), k) for k in ("v2", "integral", "current")]
            if not all(np.all(np.isfinite(a)) for a in arrays):
                raise api.Mismatch("the arrays hold NaN or infinity")
            v2, integral, _ = arrays
            v_cruise = ref.nominal_speed(20.0, params=ref.PAPER)
            api.close(v2[0], v_cruise, rtol=1e-6, what="the first measured speed (the cruise)")
            top, overshoot, v_ref = reference(mode)
            mine = v2[RECOVERY:].max() / v_ref - 1.0
            api.close(integral.max(), top, rtol=1e-3, what="the largest integral")
            api.close(mine, overshoot, rtol=0.0, atol=2e-3, what="the overshoot after recovery")
            if below is not None and not mine < below:
                return "the speed overshoots after the limit returns"
            return True

        return test

    return [
        api.check(
            "pi_step, no anti-windup: the sampled PI law (β = 0), rtol 1e-9",
            1,
            results,
            step_law("none"),
            "the plain PI step is off: u = clip(−kp·meas + integral, 0, i_max), and the "
            "integral grows by DT·kp/ti·(ref − meas)",
        ),
        api.check(
            "pi_step, conditional integration, rtol 1e-9",
            1,
            results,
            step_law("conditional"),
            "conditional integration is off: the integral stops only while v is beyond a "
            "limit and the error pushes it further beyond",
        ),
        api.check(
            "pi_step, back-calculation, rtol 1e-9",
            1,
            results,
            step_law("back-calculation"),
            "back-calculation is off: the integral also gets DT·(u − v)/tt, with v the "
            "unsaturated output",
        ),
        api.check(
            "derating event without anti-windup: largest integral (rtol 1e-3) and overshoot "
            "(±0.2 % of v_ref) as in notebook 07",
            1,
            results,
            event("none"),
            "the event without anti-windup differs from notebook 07's: check the bumpless "
            "start, the limits' timing and the order measure → pi_step → drive_sample",
        ),
        api.check(
            "derating event, conditional integration: as in notebook 07",
            1,
            results,
            event("conditional"),
            "the event with conditional integration differs from notebook 07's",
        ),
        api.check(
            "derating event, back-calculation: as in notebook 07, overshoot below 1 %",
            2,
            results,
            event("back-calculation", below=0.01),
            "the event with back-calculation differs from notebook 07's",
        ),
    ]

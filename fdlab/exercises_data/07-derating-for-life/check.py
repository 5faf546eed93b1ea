"""Checks of exercise 07b: the derated current is judged by the full nonlinear simulation:
the life must reach the target and exceed it by at most 3 %."""

import math

from fdlab.checker import api
from fdlab.checker.cases import random_params

SLACK = 0.03
_LIVES = {}  # simulated lives by their inputs: a class graded with one seed shares them


def probe(rng, ref):
    calls = []
    for k, target in enumerate((float(rng.uniform(350, 600)), float(rng.uniform(800, 2000)))):
        calls.append(
            api.Call(
                f"paper{k}",
                "derated_current",
                (target, api.params_token(ref.PAPER)),
                meta=(target, ref.PAPER),
            )
        )
    p = random_params(rng, spread=0.2)
    target = float(rng.uniform(400, 1500))
    calls.append(
        api.Call("other", "derated_current", (target, api.params_token(p)), meta=(target, p))
    )
    return calls


def evaluate(calls, results, ref):
    meta = {c.key: c.meta for c in calls}
    cache = {}

    def life_ratio(key):
        if key not in cache:
            current = float(api.as_array(results.value(key), (), "derated_current()"))
            if not (math.isfinite(current) and 0 < current <= 100):
                raise api.Mismatch("the current must be a number in (0, 100] A")
            target, p = meta[key]
            if (current, target, p) not in _LIVES:
                run = ref.simulate(ref.step(current), p, t_end=3 * target * 3600)
                _LIVES[current, target, p] = run.failure_time_h
            life = _LIVES[current, target, p]
            cache[key] = math.inf if life is None else life / target
        return cache[key]

    keys = [c.key for c in calls]

    def reaches():
        short = sum(life_ratio(k) < 1.0 for k in keys)
        return True if short == 0 else f"{short} of {len(keys)} designs fail before the target"

    def not_wasteful():
        if any(life_ratio(k) < 1.0 for k in keys):
            return "first reach the target"
        long = sum(life_ratio(k) > 1.0 + SLACK for k in keys)
        return True if long == 0 else f"{long} of {len(keys)} designs are derated too much"

    return [
        api.check(
            "the simulated life reaches the target",
            3,
            results,
            reaches,
            "the current is too high: the drive wears out before the target",
        ),
        api.check(
            f"the simulated life exceeds the target by at most {SLACK:.0%}",
            2,
            results,
            not_wasteful,
            "the current is lower than it needs to be: use the 1/I² scaling of the life",
        ),
    ]

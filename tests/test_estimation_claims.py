"""The estimation figures the README quotes, recomputed at the precision it quotes them.

``benchmarks/bench_estimation.py`` writes them to ``benchmarks/results/estimation.json``;
``tests/test_readme_figures.py`` checks the README against that file, these tests check the
file against the library (same scenarios, same seeds, 50 runs).
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

import pytest

from fdlab import estimation

FIGURES = json.loads(
    (Path(__file__).resolve().parent.parent / "benchmarks/results/estimation.json").read_text(
        encoding="utf-8"
    )
)["figures"]
SCENARIOS = {
    "startup": (estimation.STARTUP, 0),
    "startup_worn": (estimation.STARTUP_WORN, 0),
    "startup_fresh": (estimation.STARTUP, 1),
}
RUNS = 50


@functools.cache
def _summary(section: str, kind: str, form: str) -> dict[str, object]:
    scenario, seed = SCENARIOS[section]
    return estimation.startup_study(kind, form, RUNS, rng=seed, scenario=scenario).summary()


# (section, filter_formulation, key, the README's format)
QUOTED = [
    ("startup", "ukf_unknown", "nees_mean", ".2f"),
    ("startup", "ukf_unknown", "nees_in_band_fraction", ".2f"),
    ("startup", "ukf_unknown", "nis_in_band_fraction", ".2f"),
    ("startup", "ukf_unknown", "alpha_rmse", ".4f"),
    ("startup", "ekf_unknown", "nees_in_band_fraction", ".2f"),
    ("startup", "ekf_unknown", "nis_in_band_fraction", ".2f"),
    ("startup", "ekf_known", "nees_in_band_fraction", ".2f"),
    ("startup", "ukf_known", "nees_in_band_fraction", ".2f"),
    ("startup", "ukf_known", "alpha_rmse", ".4f"),
    ("startup_worn", "ekf_unknown", "nees_in_band_fraction", ".2f"),
    ("startup_worn", "ukf_unknown", "nees_in_band_fraction", ".2f"),
    ("startup_worn", "ukf_unknown", "nees_mean", ".2f"),
    ("startup_worn", "ekf_unknown", "nis_in_band_fraction", ".2f"),
    ("startup_worn", "ukf_unknown", "nis_in_band_fraction", ".2f"),
    ("startup_fresh", "ekf_unknown", "nees_in_band_fraction", ".2f"),
    ("startup_fresh", "ukf_unknown", "nees_in_band_fraction", ".2f"),
]


@pytest.mark.slow
@pytest.mark.parametrize("section, which, key, fmt", QUOTED)
def test_quoted_startup_figure(section, which, key, fmt):
    kind, form = which.split("_")
    got = _summary(section, kind, form)[key]
    assert format(got, fmt) == format(FIGURES[section][which][key], fmt)


@pytest.mark.slow
@pytest.mark.parametrize(
    "section, form",
    [
        ("startup", "unknown"),
        ("startup", "known"),
        ("startup_worn", "unknown"),
        ("startup_fresh", "unknown"),
    ],
)
def test_both_filters_pass_the_per_instant_band_test(section, form):
    # Bar-Shalom, Li & Kirubarajan: the ANEES and ANIS in their 95 % band at >= 90 % of
    # the instants after the burn-in; the unknown law's drift gain was chosen on the
    # start-up's seed 0 and is judged here on a fresh seed and on the worn start-up too
    for kind in estimation.FILTERS:
        s = _summary(section, kind, form)
        assert s["nees_in_band_fraction"] >= 0.9 and s["nis_in_band_fraction"] >= 0.9, (kind, s)


@pytest.mark.slow
def test_quoted_eq24_baseline():
    base = estimation.baseline_study(RUNS, rng=0).to_dict()
    assert format(base["alpha_rmse"], ".3f") == format(
        FIGURES["startup"]["eq24"]["alpha_rmse"], ".3f"
    )


@pytest.mark.slow
@pytest.mark.parametrize("form", ["known", "unknown"])
def test_quoted_whole_life_dbar_rmse(form):
    d = estimation.life_study("ekf", form, 1, rng=0).to_dict()
    quoted = FIGURES["life"][f"ekf_{form}"]
    assert format(d["dbar_rmse"], ".1e") == format(quoted["dbar_rmse"], ".1e")
    assert d["updates"] == quoted["updates"]
    assert format(d["life_h"], ".1f") == format(quoted["life_h"], ".1f")

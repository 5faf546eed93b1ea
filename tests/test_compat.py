"""Old import paths keep working for one release: they warn and give the new objects.

``EXPECTED`` maps every public name of fdlab 0.1's flat modules (their ``__all__``) to its
new home; ``docs/changelog.md`` is the same table for people. The old modules that became
subpackages (``fdlab.linear``, ``fdlab.estimation``, ``fdlab.paper``) still hold their old
names, without a warning.
"""

from __future__ import annotations

import ast
import importlib
import re
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

from fdlab import _compat

EXPECTED = {
    "fdlab.simulate.METHODS": "fdlab._choices.METHODS",
    "fdlab.simulate.DEFAULT_RTOL": "fdlab.simulation.DEFAULT_RTOL",
    "fdlab.simulate.DEFAULT_ATOL": "fdlab.simulation.DEFAULT_ATOL",
    "fdlab.simulate.DEFAULT_MAX_TIME": "fdlab.simulation.DEFAULT_MAX_TIME",
    "fdlab.simulate.SolverStats": "fdlab.simulation.SolverStats",
    "fdlab.simulate.SimulationResult": "fdlab.simulation.SimulationResult",
    "fdlab.simulate.simulate": "fdlab.simulation.simulate",
    "fdlab.simulate.check_threshold": "fdlab.simulation.check_threshold",
    "fdlab.simulate.check_state": "fdlab.simulation.check_state",
    "fdlab.course.EnergyBalance": "fdlab.analysis.EnergyBalance",
    "fdlab.course.energy_balance": "fdlab.analysis.energy_balance",
    "fdlab.course.matched_load_alpha": "fdlab.analysis.matched_load_alpha",
    "fdlab.course.peak_loss_curve": "fdlab.analysis.peak_loss_curve",
    "fdlab.course.quasi_steady_rate": "fdlab._compat.course_quasi_steady_rate",
    "fdlab.course.quasi_steady_life": "fdlab.analysis.quasi_steady_life",
    "fdlab.course.quasi_steady_trajectory": "fdlab.analysis.quasi_steady_trajectory",
    "fdlab.course.single_call_failure_time": "fdlab.analysis.single_call_failure_time",
    "fdlab.course.WearBudget": "fdlab.analysis.WearBudget",
    "fdlab.course.wear_budget": "fdlab.analysis.wear_budget",
    "fdlab.course.TimeScales": "fdlab.analysis.TimeScales",
    "fdlab.course.time_scales": "fdlab.analysis.time_scales",
    "fdlab.lockstep.SquareCycles": "fdlab.inputs.DutyCycle",
    "fdlab.lockstep.cycle_source": "fdlab._compat.lockstep_cycle_source",
    "fdlab.lockstep.supported": "fdlab.fleet.lives.supported",
    "fdlab.lockstep.lives": "fdlab.fleet.lives.full_lives",
    "fdlab.reduced.quasi_steady_rate": "fdlab._compat.reduced_quasi_steady_rate",
    "fdlab.reduced.phi": "fdlab.fleet.reduced.phi",
    "fdlab.reduced.smooth_time": "fdlab.fleet.reduced.smooth_time",
    "fdlab.reduced.alpha_after": "fdlab.fleet.reduced.alpha_after",
    "fdlab.reduced.SharpStageTable": "fdlab.fleet.reduced.SharpStageTable",
    "fdlab.reduced.sharp_stage_table": "fdlab.fleet.reduced.sharp_stage_table",
    "fdlab.reduced.lives": "fdlab.fleet.reduced.reduced_lives",
    "fdlab.observability.SAMPLE_RATE_HZ": "fdlab.estimation.sensors.DEFAULT_SENSORS.rate",
    "fdlab.observability.SIGMA_OMEGA_MOTOR": "fdlab.estimation.sensors.DEFAULT_SENSORS.sigma_motor",
    "fdlab.observability.SIGMA_OMEGA_WHEEL": "fdlab.estimation.sensors.DEFAULT_SENSORS.sigma_wheel",
    "fdlab.observability.MEASURED": "fdlab.linear.observability.MEASURED",
    "fdlab.observability.ObservabilityMatrix": "fdlab.linear.observability.ObservabilityMatrix",
    "fdlab.observability.local_observability": "fdlab.linear.observability.local_observability",
    "fdlab.observability.observability_vs_dbar": "fdlab.linear.observability.observability_vs_dbar",
    "fdlab.observability.Gramian": "fdlab.linear.observability.Gramian",
    "fdlab.observability.observability_gramian": "fdlab.linear.observability.observability_gramian",
    "fdlab.observability.steady_gramian": "fdlab.linear.observability.steady_gramian",
    "fdlab.observability.startup_gramian": "fdlab.linear.observability.startup_gramian",
    "fdlab.observability.crb_vs_dbar": "fdlab.linear.observability.crb_vs_dbar",
    "fdlab.sensors.EncoderSpec": "fdlab.estimation.sensors.EncoderSpec",
    "fdlab.sensors.DEFAULT_SENSORS": "fdlab.estimation.sensors.DEFAULT_SENSORS",
    "fdlab.sensors.Measurements": "fdlab.estimation.sensors.Measurements",
    "fdlab.sensors.sample_times": "fdlab.estimation.sensors.sample_times",
    "fdlab.sensors.measure": "fdlab.estimation.sensors.measure",
    "fdlab.sensors.corrupt": "fdlab.estimation.sensors.corrupt",
    "fdlab.discrete.FORMULATIONS": "fdlab._choices.FORMULATIONS",
    "fdlab.discrete.STATE_NAMES": "fdlab.estimation.process.STATE_NAMES",
    "fdlab.discrete.check_formulation": "fdlab.estimation.process.check_formulation",
    "fdlab.discrete.rhs": "fdlab.estimation.process.rhs",
    "fdlab.discrete.jacobian": "fdlab.estimation.process.jacobian",
    "fdlab.discrete.transition": "fdlab.estimation.process.transition",
    "fdlab.discrete.transition_jacobian": "fdlab.estimation.process.transition_jacobian",
    "fdlab.discrete.propagate": "fdlab.estimation.process.propagate",
    "fdlab.discrete.RK4_MAX_STEP": "fdlab.estimation.process.RK4_MAX_STEP",
    "fdlab.consistency.nees": "fdlab.estimation.consistency.nees",
    "fdlab.consistency.nis": "fdlab.estimation.consistency.nis",
    "fdlab.consistency.chi2_interval": "fdlab.estimation.consistency.chi2_interval",
    "fdlab.consistency.Consistency": "fdlab.estimation.consistency.Consistency",
    "fdlab.consistency.check_consistency": "fdlab.estimation.consistency.check_consistency",
    "fdlab.consistency.StartupStudy": "fdlab.estimation.startup.StartupStudy",
    "fdlab.consistency.startup_study": "fdlab.estimation.startup.startup_study",
    "fdlab.consistency.baseline_study": "fdlab.estimation.comparison.baseline_study",
    "fdlab.consistency.comparison_table": "fdlab.estimation.comparison.comparison_table",
    "fdlab.consistency.BURN_IN": "fdlab.estimation.startup.BURN_IN",
    "fdlab.consistency.format_table": "fdlab.estimation.comparison.format_table",
    "fdlab.tracking.StartupScenario": "fdlab.estimation.startup.StartupScenario",
    "fdlab.tracking.LifeScenario": "fdlab.estimation.life.LifeScenario",
    "fdlab.tracking.STARTUP": "fdlab.estimation.startup.STARTUP",
    "fdlab.tracking.LIFE": "fdlab.estimation.life.LIFE",
    "fdlab.tracking.TrackResult": "fdlab.estimation.track.TrackResult",
    "fdlab.tracking.startup_truth": "fdlab.estimation.startup.startup_truth",
    "fdlab.tracking.run_startup": "fdlab.estimation.startup.run_startup",
    "fdlab.tracking.run_life": "fdlab.estimation.life.run_life",
    "fdlab.tracking.truth_in_formulation": "fdlab.estimation.track.truth_in_formulation",
    "fdlab.sampling.MODES": "fdlab._choices.MODES",
    "fdlab.sampling.NONPOSITIVE_POLICIES": "fdlab._choices.NONPOSITIVE_POLICIES",
    "fdlab.sampling.RandomSquare": "fdlab.reliability.sampling.RandomSquare",
    "fdlab.sampling.random_square": "fdlab.reliability.sampling.random_square",
    "fdlab.sampling.internal_distributions": "fdlab.reliability.sampling.internal_distributions",
    "fdlab.sampling.Study": "fdlab.reliability.sampling.Study",
    "fdlab.sampling.paper_study": "fdlab.reliability.sampling.paper_study",
    "fdlab.montecarlo.MODELS": "fdlab._choices.MODELS",
    "fdlab.montecarlo.DEFAULT_GRID": "fdlab.reliability.montecarlo.DEFAULT_GRID",
    "fdlab.montecarlo.MonteCarloResult": "fdlab.reliability.montecarlo.MonteCarloResult",
    "fdlab.montecarlo.run_seed": "fdlab.reliability.montecarlo.run_seed",
    "fdlab.montecarlo.run_study": "fdlab.reliability.montecarlo.run_study",
    "fdlab.montecarlo.load": "fdlab.reliability.montecarlo.load",
    "fdlab.mcstats.failure_times_h": "fdlab.reliability.stats.failure_times_h",
    "fdlab.mcstats.summary": "fdlab.reliability.stats.summary",
    "fdlab.mcstats.Reliability": "fdlab.reliability.stats.Reliability",
    "fdlab.mcstats.reliability": "fdlab.reliability.stats.reliability",
    "fdlab.mcstats.NormalityReport": "fdlab.reliability.stats.NormalityReport",
    "fdlab.mcstats.normality": "fdlab.reliability.stats.normality",
    "fdlab.prognosis.USAGES": "fdlab._choices.USAGES",
    "fdlab.prognosis.Usage": "fdlab._compat.prognosis_usage",
    "fdlab.prognosis.FIG10_USAGE": "fdlab.inputs.FIG10",
    "fdlab.prognosis.RULPrediction": "fdlab.reliability.rul.RULPrediction",
    "fdlab.prognosis.predict_rul": "fdlab.reliability.rul.predict_rul",
    "fdlab.prognosis.rul_samples": "fdlab.reliability.rul.rul_samples",
    "fdlab.prognosis.contact_energy": "fdlab.reliability.rul.contact_energy",
    "fdlab.prognosis.WearLawEstimator": "fdlab.reliability.rul.WearLawEstimator",
    "fdlab.prognosis.alpha_lambda": "fdlab.reliability.metrics.alpha_lambda",
    "fdlab.prognosis.prognostic_horizon": "fdlab.reliability.metrics.prognostic_horizon",
    "fdlab.prognosis.relative_accuracy": "fdlab.reliability.metrics.relative_accuracy",
    "fdlab.rul.SCENARIOS": "fdlab._choices.RUL_SCENARIOS",
    "fdlab.rul.RULStudy": "fdlab.reliability.study.RULStudy",
    "fdlab.rul.unit_for": "fdlab.reliability.study.unit_for",
    "fdlab.rul.run_rul": "fdlab.reliability.study.run_rul",
    "fdlab.controller.ANTI_WINDUP": "fdlab._choices.ANTI_WINDUP",
    "fdlab.controller.PIController": "fdlab.loop.pi.PIController",
    "fdlab.controller.AdaptivePolicy": "fdlab.loop.policy.AdaptivePolicy",
    "fdlab.controller.OPEN_LOOP_LIKE": "fdlab.loop.policy.OPEN_LOOP_LIKE",
    "fdlab.controller.slew": "fdlab.loop.pi.slew",
    "fdlab.controller.nominal_speed": "fdlab.loop.policy.nominal_speed",
    "fdlab.controller.coast_deceleration": "fdlab.loop.policy.coast_deceleration",
    "fdlab.controller.steady_current": "fdlab.loop.policy.steady_current",
    "fdlab.controller.plant": "fdlab.loop.pi.plant",
    "fdlab.controller.design_pi": "fdlab.loop.pi.design_pi",
    "fdlab.controller.loop_margins": "fdlab.loop.pi.loop_margins",
    "fdlab.controller.reference_step_info": "fdlab.loop.pi.reference_step_info",
    "fdlab.controller.DEFAULT_DT": "fdlab.loop.pi.DEFAULT_DT",
    "fdlab.closedloop.FEEDBACKS": "fdlab._choices.FEEDBACKS",
    "fdlab.closedloop.LoopState": "fdlab.loop.stages.LoopState",
    "fdlab.closedloop.StageRecord": "fdlab.loop.stages.StageRecord",
    "fdlab.closedloop.LifeResult": "fdlab.loop.life.LifeResult",
    "fdlab.closedloop.sharp_stage": "fdlab.loop.stages.sharp_stage",
    "fdlab.closedloop.smooth_stage": "fdlab.loop.stages.smooth_stage",
    "fdlab.closedloop.closed_loop_life": "fdlab.loop.life.closed_loop_life",
    "fdlab.closedloop.open_loop_life": "fdlab.loop.life.open_loop_life",
    "fdlab.closedloop.averaged_sensors": "fdlab.loop.noise.averaged_sensors",
    "fdlab.closedloop.noise_wear_rate": "fdlab.loop.noise.noise_wear_rate",
    "fdlab.closedloop.ukf_feedback": "fdlab.loop.life.ukf_feedback",
    "fdlab.closedloop.DEFAULT_POLICY": "fdlab.loop.policy.DEFAULT_POLICY",
    "fdlab.closedloop.SOFT_ONLY": "fdlab.loop.policy.SOFT_ONLY",
    "fdlab.closedloop.windup_demo": "fdlab.loop.studies.windup_demo",
    "fdlab.closedloop.compare": "fdlab.loop.comparison.compare_lives",
    "fdlab.closedloop.comparison": "fdlab.loop.comparison.LoopComparison",
    "fdlab.closedloop.pareto": "fdlab.loop.studies.pareto",
    "fdlab.closedloop.random_usage_study": "fdlab.loop.studies.random_usage_study",
    "fdlab.mcpaper.FIGURES": "fdlab.paper.montecarlo.FIGURES",
    "fdlab.mcpaper.reference_run": "fdlab.paper.montecarlo.reference_run",
    "fdlab.mcpaper.paper_fan_study": "fdlab.paper.montecarlo.paper_fan_study",
    "fdlab.mcpaper.summary": "fdlab.reliability.stats.summary",
    "fdlab.mcpaper.delta_method_estimate": "fdlab.paper.montecarlo.delta_method_estimate",
    "fdlab.mcpaper.renewal_estimate": "fdlab.paper.montecarlo.renewal_estimate",
    "fdlab.plots.series.energy_figure": "fdlab.plots.analysis.energy_figure",
    "fdlab.plots.series.peak_loss_figure": "fdlab.plots.analysis.peak_loss_figure",
    "fdlab.plots.series.restart_figure": "fdlab.plots.analysis.restart_figure",
    "fdlab.plots.series.quasi_steady_figure": "fdlab.plots.analysis.quasi_steady_figure",
    "fdlab.linear.INPUT_NAME": "fdlab.linear.system.INPUT_NAME",
    "fdlab.linear.STATE_NAMES": "fdlab.linear.system.STATE_NAMES",
    "fdlab.linear.MECH_STATE_NAMES": "fdlab.linear.system.MECH_STATE_NAMES",
    "fdlab.linear.OUTPUT_NAMES": "fdlab.linear.system.OUTPUT_NAMES",
    "fdlab.linear.MECH_OUTPUT_NAMES": "fdlab.linear.system.MECH_OUTPUT_NAMES",
    "fdlab.linear.OperatingPointError": "fdlab.linear.system.OperatingPointError",
    "fdlab.linear.OperatingPoint": "fdlab.linear.system.OperatingPoint",
    "fdlab.linear.check_dbar": "fdlab.linear.system.check_dbar",
    "fdlab.linear.drive_system": "fdlab.linear.system.drive_system",
    "fdlab.linear.mechanical_system": "fdlab.linear.system.mechanical_system",
    "fdlab.linear.operating_point": "fdlab.linear.system.operating_point",
    "fdlab.linear.linearize_at": "fdlab.linear.system.linearize_at",
    "fdlab.linear.jacobian_at": "fdlab.linear.system.jacobian_at",
    "fdlab.linear.wear_pole_slow_manifold": "fdlab.linear.system.wear_pole_slow_manifold",
    "fdlab.linear.PoleMigration": "fdlab.linear.system.PoleMigration",
    "fdlab.linear.pole_migration": "fdlab.linear.system.pole_migration",
    "fdlab.linear.dc_gains": "fdlab.linear.system.dc_gains",
    "fdlab.linear.steady_state_slopes": "fdlab.linear.system.steady_state_slopes",
    "fdlab.linear.BODE_OUTPUTS": "fdlab.linear.response.BODE_OUTPUTS",
    "fdlab.linear.default_frequencies": "fdlab.linear.response.default_frequencies",
    "fdlab.linear.frequency_responses": "fdlab.linear.response.frequency_responses",
    "fdlab.linear.ChannelSummary": "fdlab.linear.response.ChannelSummary",
    "fdlab.linear.channel_summary": "fdlab.linear.response.channel_summary",
    "fdlab.linear.StepComparison": "fdlab.linear.response.StepComparison",
    "fdlab.linear.compare_small_steps": "fdlab.linear.response.compare_small_steps",
    "fdlab.estimation.FILTERS": "fdlab._choices.FILTERS",
    "fdlab.estimation.FilterConfig": "fdlab.estimation.filters.FilterConfig",
    "fdlab.estimation.Estimate": "fdlab.estimation.filters.Estimate",
    "fdlab.estimation.DriveEstimator": "fdlab.estimation.filters.DriveEstimator",
    "fdlab.estimation.make_prior": "fdlab.estimation.filters.make_prior",
    "fdlab.estimation.check_covariance": "fdlab.estimation.filters.check_covariance",
    "fdlab.estimation.direct_alpha": "fdlab.estimation.baseline.direct_alpha",
    "fdlab.paper.Claim": "fdlab.paper.claims.Claim",
    "fdlab.paper.CLAIMS": "fdlab.paper.claims.CLAIMS",
    "fdlab.paper.FIXED_ALPHAS": "fdlab.paper.claims.FIXED_ALPHAS",
    "fdlab.paper.fixed_alpha_params": "fdlab.paper.claims.fixed_alpha_params",
    "fdlab.paper.sharp_stage": "fdlab.paper.claims.sharp_stage",
    "fdlab.paper.peak_contact_loss": "fdlab.paper.claims.peak_contact_loss",
    "fdlab.paper.alpha_at_peak_loss": "fdlab.paper.claims.alpha_at_peak_loss",
    "fdlab.paper.step_life": "fdlab.paper.claims.step_life",
    "fdlab.paper.square_life": "fdlab.paper.claims.square_life",
    "fdlab.paper.figure_numbers": "fdlab.paper.claims.figure_numbers",
    "fdlab.paper.monte_carlo_figure": "fdlab.paper.report.monte_carlo_figure",
    "fdlab.paper.reproduce": "fdlab.paper.report.reproduce",
    "fdlab.paper.write_report": "fdlab.paper.report.write_report",
    "fdlab.paper.MC_RUNS": "fdlab.paper.report.MC_RUNS",
}
"""Old dotted name → the new dotted name of the same object."""

PACKAGES = ("fdlab.linear", "fdlab.estimation", "fdlab.paper")
"""Old modules that are now subpackages re-exporting the old names (no warning)."""


def _obj(dotted: str) -> object:
    """The object at a dotted path: the longest importable module, then attributes."""
    parts = dotted.split(".")
    for k in range(len(parts) - 1, 0, -1):
        try:
            obj: object = importlib.import_module(".".join(parts[:k]))
        except ModuleNotFoundError:
            continue
        for attr in parts[k:]:
            obj = getattr(obj, attr)
        return obj
    raise AssertionError(dotted)


def _fresh_import(name: str):
    for key in [k for k in sys.modules if k == name or k.startswith(name + ".")]:
        del sys.modules[key]
    return importlib.import_module(name)


@pytest.mark.parametrize("old", sorted(_compat.TABLE))
def test_old_module_warns_once_and_names_its_new_home(old):
    new_module = _compat.TABLE[old][0]
    with pytest.warns(DeprecationWarning, match=new_module.replace(".", r"\.")) as record:
        _fresh_import(old)
    assert len(record) == 1
    assert record[0].filename == __file__  # the warning points at the importing line


@pytest.mark.parametrize("old_name", sorted(EXPECTED))
def test_old_name_resolves_to_the_new_object(old_name):
    old_module, _, name = old_name.rpartition(".")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        module = importlib.import_module(old_module)
    assert getattr(module, name) is _obj(EXPECTED[old_name])


def test_every_old_module_is_covered():
    old_modules = {k.rpartition(".")[0] for k in EXPECTED}
    assert old_modules - set(PACKAGES) == set(_compat.TABLE)


def test_old_simulate_import_keeps_fd_simulate_the_function():
    import fdlab as fd

    with pytest.warns(DeprecationWarning):
        _fresh_import("fdlab.simulate")
    from fdlab.simulate import SimulationResult, simulate

    assert simulate is fd.simulate and callable(fd.simulate)
    assert SimulationResult is fd.SimulationResult


def test_attribute_access_on_fdlab_imports_the_old_module():
    import fdlab as fd

    sys.modules.pop("fdlab.course", None)
    fd.__dict__.pop("course", None)
    with pytest.warns(DeprecationWarning, match="fdlab.analysis"):
        course = fd.course
    assert course.energy_balance is fd.analysis.energy_balance


def test_unknown_old_name_raises_attribute_error_naming_the_new_home():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        module = importlib.import_module("fdlab.closedloop")
    with pytest.raises(AttributeError, match="fdlab.loop"):
        module.no_such_name  # noqa: B018
    assert "closed_loop_life" in dir(module)


def test_replaced_names_behave_as_before():
    import numpy as np

    import fdlab as fd

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        course = importlib.import_module("fdlab.course")
        reduced = importlib.import_module("fdlab.reduced")
        lockstep = importlib.import_module("fdlab.lockstep")
        prognosis = importlib.import_module("fdlab.prognosis")
    d = np.array([0.0, 400.0])
    rate = fd.model.quasi_steady_wear_rate(20.0, fd.PAPER.alpha(d), fd.PAPER)
    np.testing.assert_array_equal(course.quasi_steady_rate(d, 20.0), rate)
    assert reduced.quasi_steady_rate(10.0, 20.0, fd.PAPER) == rate[0]
    amplitude, source = lockstep.cycle_source(fd.inputs.square(20.0, 100.0, 5.0))
    assert amplitude == 20.0 and source == fd.inputs.DutyCycle(20.0, 100.0, 5.0)
    assert lockstep.cycle_source(fd.inputs.ramp(20.0, 1.0)) is None
    assert prognosis.Usage("stochastic") == fd.inputs.ExponentialSquare(20.0, 10000.0, 10.0)
    assert prognosis.Usage() == fd.inputs.FIG10


def test_packages_keep_the_old_names_without_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for old_name, new_name in EXPECTED.items():
            if old_name.rpartition(".")[0] in PACKAGES:
                assert _obj(old_name) is _obj(new_name)


# --- nothing of the repository itself uses an old path ---------------------------------
ROOT = Path(__file__).resolve().parent.parent
OWN = {"fdlab/_compat.py", "fdlab/__init__.py", "tests/test_compat.py", "docs/changelog.md"}
"""The files that name the old paths on purpose: the table, its hook, its test, the changelog."""
_OLD = "|".join(re.escape(old[6:]) for old in _compat.TABLE if old[6:] not in _compat.SHADOWED)
OLD_TEXT = re.compile(rf"\bfdlab\.(?:{_OLD})\b(?![\w(])")
"""An old module path in text (``fdlab.simulate`` alone is the function, not the module)."""
CODE_BLOCK = re.compile(r"```(?:\{code-cell\}[^\n]*|python)\n(.*?)```", re.S)


def _sources() -> list[Path]:
    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True)
    files = [f for f in out.stdout.split() if f not in OWN]
    return [ROOT / f for f in files if f.endswith((".py", ".pyi", ".md", ".rst", ".toml"))]


def _imported(tree: ast.AST, package: str) -> set[str]:
    """Every module an ``import`` names, and every ``module.name`` a ``from`` imports."""
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = package.split(".")[: len(package.split(".")) - node.level + 1]
            module = (".".join([*base, node.module or ""]) if node.level else node.module) or ""
            module = module.rstrip(".")
            found.add(module)  # `from fdlab import simulate`: the function, not the module
            shadowed = _compat.SHADOWED if module == "fdlab" else set()
            found |= {f"{module}.{a.name}" for a in node.names if a.name not in shadowed}
    return found


def _code(path: Path, text: str) -> list[tuple[str, str]]:
    """``(source, package)`` of the Python in a file: itself, or a page's code cells."""
    if path.suffix == ".py":
        rel = path.relative_to(ROOT).with_suffix("")
        package = ".".join(rel.parts[:-1]) if rel.parts[0] == "fdlab" else ""
        return [(text, package)]
    cells = (m.group(1) for m in CODE_BLOCK.finditer(text))
    return [
        ("\n".join(ln for ln in c.splitlines() if not ln.startswith(("%", ":"))), "") for c in cells
    ]


def test_no_file_of_the_repository_uses_an_old_module_path():
    """Code, course, docs, benchmarks and exercises import and name the new paths only."""
    bad = []
    for path in _sources():
        text = path.read_text(encoding="utf-8")
        rel = path.relative_to(ROOT)
        bad += [f"{rel}: {m.group(0)}" for m in OLD_TEXT.finditer(text)]
        if path.suffix in (".py", ".md"):
            for source, package in _code(path, text):
                old = {m for m in _imported(ast.parse(source), package) if m in _compat.TABLE}
                bad += [f"{rel}: imports {m}" for m in sorted(old)]
    assert not bad, bad

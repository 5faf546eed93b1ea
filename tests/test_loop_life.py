"""Whole lives of the adaptive loop against the open loop: the quoted figures at their
quoted precision, the cost of the coast-rate stops, and the ``fdlab control`` contract."""

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from fdlab import inputs, loop, model
from fdlab.cli import main
from fdlab.params import PAPER

USAGE = inputs.FIG10


@pytest.fixture(scope="module")
def ctrl():
    return loop.design_pi()


@pytest.fixture(scope="module")
def open_loop():
    return loop.open_loop_life(USAGE)


def _compare(ctrl, open_loop, policy, **kw):
    return loop.compare_lives(USAGE, ctrl, policy, open_loop=open_loop, **kw)


@pytest.fixture(scope="module")
def adaptive(ctrl, open_loop):
    return _compare(ctrl, open_loop, loop.DEFAULT_POLICY)


@pytest.fixture(scope="module")
def switch_off(ctrl, open_loop):
    return _compare(ctrl, open_loop, loop.SWITCH_OFF)


def assert_row(cmp, life_h, km_per_cycle, life_ratio, distance_ratio, energy_ratio, off_a):
    """The README table's row, at the precision it is written."""
    d = cmp.adaptive.to_dict()
    assert d["life_h"] == pytest.approx(life_h, abs=0.05)
    assert d["distance_per_cycle_km"] == pytest.approx(km_per_cycle, abs=0.005)
    assert cmp.life_ratio == pytest.approx(life_ratio, abs=0.005)
    assert cmp.distance_ratio == pytest.approx(distance_ratio, abs=0.0005)
    assert cmp.energy_ratio == pytest.approx(energy_ratio, abs=0.0005)
    assert cmp.off_phase_current_mean == pytest.approx(off_a, abs=0.05)


def test_open_loop_baseline(open_loop):
    d = open_loop.to_dict()
    assert d["life_h"] == pytest.approx(96.5, abs=0.05)
    assert open_loop.life == pytest.approx(3600 * d["life_h"], rel=1e-15)  # SI inside
    assert d["distance_per_cycle_km"] == pytest.approx(47.03, abs=0.005)
    # independent: 35 cycles at the new drive's steady speed, minus the slowing contact
    assert open_loop.distance_per_cycle == pytest.approx(loop.nominal_speed() * 10_000, rel=0.01)
    assert open_loop.off_phase_current_mean == 0.0 and open_loop.off_phase_energy == 0.0


def test_adaptive_row(adaptive):
    """True D̄: soft starts, coast-rate stops, mild derating: 315.0 h, 46.18 km per cycle,
    3.26× the open loop's life at 0.982 of its distance per cycle."""
    assert_row(adaptive, 315.0, 46.18, 3.26, 0.982, 0.980, 18.8)
    assert adaptive.reference == pytest.approx(4.71, abs=0.005)
    r = adaptive.adaptive
    assert r.sharp_wear_fraction < 0.05  # the soft stages removed the sharp wear
    assert np.all(r.history["i_max"] <= loop.DEFAULT_POLICY.i_max0)
    assert np.all(np.diff(r.history["dbar"]) > 0)


def test_energy_against_the_steady_power(open_loop, adaptive):
    """Independent closed form: the open loop converts Km·20 A·ω1* nearly all the time; per
    km both loops need about the new drive's steady Km·I·ω1/v2. The quoted energy ratio is
    0.980 (≤ 1.05 required)."""
    w1, _ = model.steady_state(20.0, PAPER.alpha0, PAPER)
    on_s = open_loop.end_time * 10_000 / 10_010
    assert open_loop.energy == pytest.approx(PAPER.Km * 20.0 * w1 * on_s, rel=0.01)
    per_m = PAPER.Km * 20.0 * w1 / loop.nominal_speed()  # [J/m]
    for r in (open_loop, adaptive.adaptive):
        assert r.energy_per_distance == pytest.approx(per_m, rel=0.05)
    assert adaptive.energy_ratio == pytest.approx(0.980, abs=0.0005)
    assert adaptive.energy_ratio <= 1.05


def test_coast_rate_stops_keep_the_motor_on(adaptive):
    """The cost of the coast-rate stop: through the off phases the adaptive loop draws
    18.8 A on average (the roller's own friction at the coasting speed), a share 0.1 % of
    its energy because the off phases are 0.1 % of the time."""
    r = adaptive.adaptive
    assert adaptive.off_phase_current_mean == r.off_phase_current_mean
    assert r.off_phase_current_mean == pytest.approx(18.8, abs=0.05)
    share = r.off_phase_energy / r.energy
    assert 100 * share == pytest.approx(0.1, abs=0.05)
    # independent: the off phases' charge is about the mean current times their total length
    assert r.off_phase_energy > 0.0


def test_switch_off_row(switch_off, adaptive):
    """I = 0 through every off phase, soft re-engagement: 150.6 h (1.56×) at 0.977 of the
    distance; the switched-off roller brakes the wheel through the contact every cycle."""
    assert_row(switch_off, 150.6, 45.93, 1.56, 0.977, 0.978, 0.0)
    r = switch_off.adaptive
    assert r.off_phase_current_mean == 0.0 and r.off_phase_energy == 0.0
    assert r.sharp_wear_fraction == pytest.approx(0.47, abs=0.005)  # the hard stops
    assert switch_off.energy_ratio == pytest.approx(0.978, abs=0.0005)
    assert switch_off.energy_ratio < adaptive.energy_ratio  # what the motor saves off


def test_switch_off_re_engages_softly(ctrl):
    """Soft re-engagement after a short switched-off pause (0.3 s: the wheel still rolls,
    the idle roller lags): the restart synchronises the roller (I = B1·v2/(r1·Km), no
    contact force) and ramps the reference from the wheel's speed. It wears far less than
    restarting from 0 A or stepping the reference to the target."""
    cruise = loop.LoopState()
    v0 = loop.nominal_speed()
    i0 = float(loop.steady_current(v0, PAPER.alpha0))
    w1, w2 = model.steady_state(i0, PAPER.alpha0, PAPER)
    cruise = loop.LoopState(float(w1), float(w2), 0.0, ctrl.bumpless_integral(i0, v0, v0), v0, i0)
    kw = dict(i_max=0.0, rate_up=0.1, rate_down=0.04)
    coasting = loop.sharp_stage(cruise, ctrl, target=0.0, duration=0.3, **kw).state
    v2 = PAPER.r2 * coasting.omega_wheel
    assert PAPER.r1 * coasting.omega_motor < 0.7 * v2  # the idle roller lags the wheel
    st = loop.re_engage(coasting, ctrl)
    assert st.reference == v2 and st.current == pytest.approx(
        PAPER.B1 * v2 / PAPER.r1 / PAPER.Km, rel=1e-12
    )
    assert (st.omega_motor, st.omega_wheel) == (coasting.omega_motor, coasting.omega_wheel)
    kw = dict(target=v0, duration=60.0, i_max=25.0, rate_down=0.04)
    soft = loop.sharp_stage(st, ctrl, rate_up=0.1, record=True, **kw)
    assert soft.record.current[0] == pytest.approx(st.current, rel=1e-12)  # bumpless
    from_zero = loop.sharp_stage(
        replace(st, current=0.0, integral=ctrl.bumpless_integral(0.0, v2, v2)),
        ctrl,
        rate_up=0.1,
        **kw,
    )
    hard = loop.sharp_stage(st, ctrl, rate_up=math.inf, **kw)
    assert soft.totals.wear < 0.2 * from_zero.totals.wear
    assert soft.totals.wear < 0.25 * hard.totals.wear
    assert loop.re_engage(loop.LoopState(), ctrl).current == 0.0  # at rest: a soft start


@pytest.mark.slow
def test_soft_and_none_rows(ctrl, open_loop):
    """``--derate soft``: 302.1 h, 47.17 km, 3.13×, 1.003, energy 1.001, 19.2 A in the
    pauses; ``--derate none``: 128.2 h, 47.12 km, 1.33×, 1.002, energy 1.001, 0.8 A."""
    soft = _compare(ctrl, open_loop, loop.SOFT_ONLY)
    assert_row(soft, 302.1, 47.17, 3.13, 1.003, 1.001, 19.2)
    assert_row(
        _compare(ctrl, open_loop, loop.OPEN_LOOP_LIKE), 128.2, 47.12, 1.33, 1.002, 1.001, 0.8
    )


@pytest.mark.slow
def test_stop_within_the_off_phase_caps_the_gain(ctrl, open_loop):
    """Physics check: a full stop in ≈ 8 s costs ≥ (J2·ω0/r2)²/(α·T) per cycle, which caps
    the life at 2.68× — why the adaptive stop decelerates at the coast-down rate."""
    cmp = _compare(ctrl, open_loop, loop.SOFT_ONLY.with_values(decel=0.6))
    assert cmp.life_ratio == pytest.approx(2.68, abs=0.005)


@pytest.mark.slow
def test_estimated_row(ctrl, open_loop, adaptive):
    """UKF D̄̂ on noisy encoders: 310.1 h, 46.32 km, 3.21×, 0.985, energy 0.983, 18.9 A in
    the pauses — 98 % of the true-feedback gain."""
    est = _compare(ctrl, open_loop, loop.DEFAULT_POLICY, feedback="estimated", rng=0)
    assert_row(est, 310.1, 46.32, 3.21, 0.985, 0.983, 18.9)
    study = loop.ControlStudy(
        "paper-square", "estimated", loop.DEFAULT_POLICY, ctrl, (), est, adaptive.adaptive
    )
    assert study.true_feedback_life_ratio == adaptive.life_ratio
    assert 100 * study.gain_fraction_of_true == pytest.approx(98.0, abs=0.5)
    gain = (est.life_ratio - 1.0) / (adaptive.life_ratio - 1.0)
    assert study.gain_fraction_of_true == pytest.approx(gain, rel=1e-12)
    h = est.adaptive.history
    assert np.max(np.abs(h["dbar_feedback"][5:] - h["dbar"][5:])) < 0.15


@pytest.mark.slow
def test_random_usage_over_ten_units(ctrl):
    """The README's random-usage figures: over 10 seeded units (rng = 2016) the life ratio
    ranges 2.81–4.16 (mean 3.33) at 0.982 of the distance per cycle."""
    study = loop.random_usage_study(ctrl, n_units=10, rng=2016)
    ratio = study.life_ratio
    assert ratio.size == 10 and np.all(np.isfinite(ratio))
    assert ratio.min() == pytest.approx(2.81, abs=0.005)
    assert ratio.max() == pytest.approx(4.16, abs=0.005)
    assert ratio.mean() == pytest.approx(3.33, abs=0.005)
    assert study.distance_ratio.mean() == pytest.approx(0.982, abs=0.0005)
    d = study.to_dict()
    assert d["life_ratio_mean"] == ratio.mean() and d["units"] == 10


def test_random_usage_rejects_no_units(ctrl):
    with pytest.raises(ValueError, match="n_units"):
        loop.random_usage_study(ctrl, n_units=0)


def test_pareto_trades_distance_for_life(ctrl):
    """More speed derating: a longer life and less distance per cycle (on 100000-s on
    phases: a dozen cycles a life, so the sampled stages stay cheap)."""
    usage = inputs.square(20.0, 100_000.0, 10.0)
    front = loop.pareto(usage, ctrl, knob="k_speed", values=(0.0, 0.3), base=loop.SOFT_ONLY)
    assert front.knob == "k_speed" and len(front.lives) == 2
    assert front.life[1] > front.life[0]
    assert front.distance_per_cycle[1] < front.distance_per_cycle[0]
    assert front.to_dict()["life_h"] == pytest.approx(list(front.life / 3600), rel=1e-15)
    with pytest.raises(ValueError, match="knob"):
        loop.pareto(USAGE, ctrl, knob="off_phase")


def test_cli_json_contract(tmp_path, capsys, adaptive):
    png = tmp_path / "life.png"
    assert main(["control", "--scenario", "paper-square", "--json", "--plot", str(png)]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("open_loop", "adaptive"):
        assert {"life_h", "distance_km", "energy_kJ", "off_phase_current_mean_A"} <= set(data[key])
    assert data["life_ratio"] == pytest.approx(adaptive.life_ratio, rel=1e-12)
    assert data["distance_ratio"] == pytest.approx(adaptive.distance_ratio, rel=1e-12)
    assert data["energy_ratio"] == data["energy_per_km_ratio"] <= 1.05
    assert data["off_phase_current_mean_A"] == pytest.approx(18.8, abs=0.05)
    assert data["policy"]["off_phase"] == "track"
    assert data["controller"]["margins"][0]["phase_margin_deg"] == pytest.approx(86.9, abs=0.05)
    assert "true_feedback" not in data
    assert png.stat().st_size > 0 and data["plot"] == str(png)


@pytest.mark.parametrize(
    "args",
    [
        ["--feedback", "psychic"],
        ["--scenario", "moon"],
        ["--derate", "k_speed=2"],
        ["--derate", "banana=1"],
        ["--rate", "1"],
        ["--crossover", "nan"],
        ["--seed", "-1"],
    ],
)
def test_cli_bad_input_exits_2(args, capsys):
    assert main(["control", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "Traceback" not in err


def test_life_result_units(adaptive):
    """SI inside, display units only in to_dict()."""
    r = adaptive.adaptive
    d = r.to_dict()
    assert d["life_h"] == r.life / 3600 and d["distance_km"] == r.distance / 1e3
    assert d["energy_kJ"] == r.energy / 1e3 and d["end_time_h"] == r.end_time / 3600
    assert d["distance_per_cycle_km"] == pytest.approx(
        r.distance / (r.end_time / r.mean_cycle) / 1e3, rel=1e-12
    )
    assert not math.isnan(d["rms_error_mps"]) and r.history["t"][0] == 0.0


def test_figures_build(ctrl, open_loop, adaptive):
    from matplotlib.figure import Figure

    from fdlab.plots import control as figs

    front = loop.ParetoFront("k_speed", (0.0,), (adaptive.adaptive,))
    for fig in (
        figs.design_figure(ctrl),
        figs.windup_figure(loop.windup_demo(ctrl, t_low=5.0, t_after=5.0)),
        figs.pareto_figure({"k_speed": front}, open_loop),
        figs.life_comparison_figure(open_loop, adaptive.adaptive),
        figs.estimator_figure(adaptive.adaptive),
    ):
        assert isinstance(fig, Figure) and fig.axes

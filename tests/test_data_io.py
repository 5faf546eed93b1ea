"""Drive logs: CSV/Parquet round trips, the logger's sampling, the sensor model, segments."""

from __future__ import annotations

import math

import numpy as np
import pytest
from data_logs import short_log

from fdlab import inputs
from fdlab.data import segments
from fdlab.data.io import EXAMPLE_LOG, example_log, parquet_available, read_log, write_log
from fdlab.data.schema import COLUMNS, DriveLog, LogError
from fdlab.data.synth import LogSampling, sample_instants, synthesize_log
from fdlab.estimation.sensors import EncoderSpec
from fdlab.params import PAPER

QUIET = EncoderSpec(sigma_motor=0.0, sigma_wheel=0.0)


def test_csv_round_trip_keeps_the_readings(tmp_path):
    log = short_log(0).log
    path = write_log(log, tmp_path / "a.csv", comment="made by a test\nsecond line")
    back = read_log(path)
    assert back.columns == COLUMNS
    assert back.n == log.n
    np.testing.assert_allclose(back.t, log.t, rtol=1e-12, atol=1e-9)  # 12 significant digits
    np.testing.assert_allclose(back.omega_motor, log.omega_motor, rtol=1e-8, atol=1e-8)
    np.testing.assert_allclose(back.current, log.current, rtol=1e-8)
    again = write_log(back, tmp_path / "b.csv")
    assert again.read_text() == path.read_text().split("\n", 2)[2]  # comments aside: identical


@pytest.mark.skipif(not parquet_available(), reason="pyarrow is not installed (Parquet optional)")
def test_parquet_round_trip_is_exact(tmp_path):
    log = short_log(0).log
    back = read_log(write_log(log, tmp_path / "a.parquet"))
    for name, col in log.table().items():
        np.testing.assert_array_equal(back.table()[name], col)


@pytest.mark.parametrize("drop", ["omega_motor", "omega_wheel"])
def test_either_speed_column_may_be_absent(tmp_path, drop):
    log = short_log(0).log
    kwargs = {
        "t": log.t,
        "current": log.current,
        "omega_motor": log.omega_motor,
        "omega_wheel": log.omega_wheel,
        drop: None,
    }
    back = read_log(write_log(DriveLog(**kwargs), tmp_path / "one.csv"))
    assert getattr(back, drop) is None
    assert np.isnan(back.speeds()[:, 0 if drop == "omega_motor" else 1]).all()


def test_example_log_is_small_and_valid():
    assert EXAMPLE_LOG.stat().st_size <= 2 * 1024 * 1024
    log = example_log()
    assert log.columns == COLUMNS
    assert 12 * 3600 - 10.0 <= log.duration < 12 * 3600  # last 0.1-Hz row before 12 h


def test_sample_instants_follow_the_switches():
    sched = inputs.square(20.0, 100.0, 10.0)
    t, switch = sample_instants(sched, 330.0, LogSampling(burst_s=2.0, base_rate=1.0))
    np.testing.assert_array_equal(t[switch], [0.0, 100.0, 110.0, 210.0, 220.0, 320.0])
    burst = t[(t >= 100.0) & (t < 102.0)]
    np.testing.assert_allclose(np.diff(burst), 1e-3, rtol=1e-9)
    assert burst.size == 2000
    base = t[(t >= 2.0) & (t < 100.0)]
    np.testing.assert_allclose(np.diff(base), 1.0)
    assert np.all(np.diff(t) > 0)


def test_noise_free_log_is_the_simulated_truth():
    s = synthesize_log(inputs.square(20.0, 50.0, 10.0), t_end=130.0, sensors=QUIET, rng=0)
    np.testing.assert_array_equal(s.log.omega_motor, s.states[:, 0])
    np.testing.assert_array_equal(s.log.omega_wheel, s.states[:, 1])
    # current held from each row: on rows exactly at the switch instants
    assert s.log.current[np.searchsorted(s.log.t, 50.0)] == 0.0
    assert s.log.current[np.searchsorted(s.log.t, 60.0)] == 20.0


def test_sensor_model_spikes_and_losses():
    sched = inputs.square(20.0, 50.0, 10.0)
    s = synthesize_log(
        sched,
        t_end=130.0,
        sensors=QUIET,
        rng=3,
        sampling=LogSampling(outliers=0.05, outlier_sigmas=20.0, dropout=0.2),
    )
    spike = np.abs(s.log.speeds() - s.states[:, :2])
    # a reading is exact or off by exactly one spike (20 × the 1e-3 rad/s floor of σ)
    assert set(np.round(spike[spike > 0], 12)) == {0.02}
    assert np.all((spike > 0).sum(axis=1) <= 1)
    full, switch = sample_instants(sched, 130.0)
    assert set(full[switch]) <= set(s.log.t)  # the logger never loses a switch row
    lost = 1.0 - s.log.n / full.size
    assert lost == pytest.approx(0.2, abs=4 * math.sqrt(0.2 * 0.8 / full.size))


def test_quantised_readings():
    spec = EncoderSpec(sigma_motor=0.0, sigma_wheel=0.0, quantum_motor=0.25, quantum_wheel=0.01)
    s = synthesize_log(inputs.step(20.0), t_end=3.0, sensors=spec, rng=0)
    for col, q in ((s.log.omega_motor, 0.25), (s.log.omega_wheel, 0.01)):
        np.testing.assert_allclose(col / q, np.round(col / q), atol=1e-9)
    np.testing.assert_allclose(s.log.omega_motor, s.states[:, 0], atol=0.125 + 1e-12)


def test_same_seed_same_log():
    a = synthesize_log(
        inputs.square(20.0, 50.0, 10.0),
        t_end=70.0,
        rng=11,
        sampling=LogSampling(dropout=0.1, outliers=0.01),
    )
    b = synthesize_log(
        inputs.square(20.0, 50.0, 10.0),
        t_end=70.0,
        rng=11,
        sampling=LogSampling(dropout=0.1, outliers=0.01),
    )
    for name, col in a.log.table().items():
        np.testing.assert_array_equal(b.log.table()[name], col)


def test_noise_level_is_measured_from_the_bursts():
    s = short_log(0)
    s1, s2 = segments.noise_sigma(s.log)
    # ~40,000 burst rows: the MAD estimate's relative sd is ≈ 0.4 %; 3 % is > 5 sd
    assert s1 == pytest.approx(0.5, rel=0.03)
    assert s2 == pytest.approx(0.05, rel=0.03)


def test_phases_measure_the_duty_cycle():
    s = short_log(0)
    ph = segments.phases(s.log)
    assert ph.amplitude == 20.0
    assert ph.first_off == 0.0
    np.testing.assert_allclose(ph.t_high, 300.0)
    np.testing.assert_allclose(ph.t_low[:-1], 10.0)


def test_a_current_that_is_not_on_off_is_rejected():
    t = np.arange(40) * 1e-3
    cur = np.full(40, 20.0)
    cur[17] = 12.0
    with pytest.raises(LogError, match="row 18, column current_A: 12.0 A is neither off"):
        segments.phases(DriveLog(t, cur, np.zeros(40)))
    with pytest.raises(LogError, match="never on"):
        segments.phases(DriveLog(t, np.zeros(40), np.zeros(40)))


def test_synthesize_validates_its_sampling():
    with pytest.raises(ValueError, match="dropout must be in"):
        LogSampling(dropout=1.0)
    with pytest.raises(ValueError, match="at least one encoder"):
        LogSampling(motor=False, wheel=False)
    with pytest.raises(ValueError, match="burst_rate"):
        LogSampling(burst_rate=math.nan)
    assert PAPER.alpha0 == 10.0

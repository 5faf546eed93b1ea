import numpy as np
import pytest

from fdlab.estimation.sensors import DEFAULT_SENSORS, EncoderSpec, corrupt, measure, sample_times


def test_defaults_are_the_issue_values():
    s = DEFAULT_SENSORS
    assert (s.rate, s.sigma_motor, s.sigma_wheel, s.sigma_current) == (1000.0, 0.5, 0.05, 0.0)
    assert s.dt == pytest.approx(1e-3)


@pytest.mark.parametrize(
    "kw, word",
    [
        ({"rate": 0}, "rate"),
        ({"rate": -5}, "rate"),
        ({"sigma_motor": -1}, "sigma_motor"),
        ({"quantum_wheel": float("nan")}, "quantum_wheel"),
        ({"sigma_current": "x"}, "sigma_current"),
    ],
)
def test_bad_spec_is_a_clear_error(kw, word):
    with pytest.raises(ValueError, match=word):
        EncoderSpec(**kw)


def test_noise_statistics_match_the_spec():
    spec = EncoderSpec(sigma_motor=0.5, sigma_wheel=0.05)
    rng = np.random.default_rng(1)
    truth = np.tile([150.0, 13.0], (40000, 1))
    z = corrupt(truth, spec, rng)
    err = z - truth
    assert np.abs(err.mean(axis=0)).max() < 0.01
    assert err.std(axis=0) == pytest.approx([0.5, 0.05], rel=0.02)


def test_quantisation_gives_multiples_of_the_step_and_its_variance():
    q = 0.2
    spec = EncoderSpec(sigma_motor=0.0, sigma_wheel=0.0, quantum_motor=q, quantum_wheel=q)
    rng = np.random.default_rng(2)
    truth = rng.uniform(0, 100, size=(20000, 2))
    z = corrupt(truth, spec, rng)
    assert np.allclose(np.round(z / q) * q, z)
    # deterministic rounding of a uniform signal: error variance q²/12, as R says
    assert np.var(z - truth, axis=0) == pytest.approx([q * q / 12] * 2, rel=0.05)
    assert np.diag(spec.R) == pytest.approx([q * q / 12] * 2)


def test_same_seed_same_readings_and_shape_checks():
    t = sample_times(0.0, 0.01)
    truth = np.ones((t.size, 2))
    a = measure(t, truth, np.full(t.size, 20.0), DEFAULT_SENSORS, np.random.default_rng(5))
    b = measure(t, truth, np.full(t.size, 20.0), DEFAULT_SENSORS, np.random.default_rng(5))
    assert np.array_equal(a.z, b.z)
    with pytest.raises(ValueError, match="omega"):
        corrupt(np.ones((3, 3)), DEFAULT_SENSORS, np.random.default_rng(0))
    with pytest.raises(ValueError, match="lengths"):
        measure(t, truth, np.ones(3), DEFAULT_SENSORS, np.random.default_rng(0))


def test_sample_times_grid():
    t = sample_times(2.0, 3.0, EncoderSpec(rate=500))
    assert t.size == 500 and t[0] == pytest.approx(2.002) and t[-1] == pytest.approx(3.0)


def test_noisy_current_is_unbiased_and_non_negative():
    spec = EncoderSpec(sigma_current=0.2)
    t = sample_times(0.0, 20.0)
    m = measure(t, np.zeros((t.size, 2)), np.full(t.size, 20.0), spec, np.random.default_rng(3))
    assert m.current.mean() == pytest.approx(20.0, abs=0.01)
    assert m.current.std() == pytest.approx(0.2, rel=0.05)
    m0 = measure(t, np.zeros((t.size, 2)), np.zeros(t.size), spec, np.random.default_rng(3))
    assert m0.current.min() >= 0.0

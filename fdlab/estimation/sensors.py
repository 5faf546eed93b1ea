"""Simulated speed encoders for ω1 and ω2 and the (known) motor current.

A realistic drive measures only the two speeds, not D (the paper's ``C = I3`` of eq. 33
is an idealisation). :class:`EncoderSpec` describes the sensors (sample rate, Gaussian
noise, optional quantisation, optional current-sensor noise); :func:`measure` samples a
simulated trajectory and :func:`sample_times` gives the sampling grid. All randomness
comes from the ``rng`` argument.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["EncoderSpec", "DEFAULT_SENSORS", "Measurements", "sample_times", "measure", "corrupt"]

Array = NDArray[np.float64]


def _nonneg(name: str, value: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number in [0, inf), got {value!r}") from None
    if not (math.isfinite(v) and v >= 0.0):
        raise ValueError(f"{name} must be finite and in [0, inf), got {value!r}")
    return v


@dataclass(frozen=True)
class EncoderSpec:
    """Speed sensors of the drive.

    Parameters
    ----------
    rate : float
        Sample rate of both encoders [Hz]; > 0. Default 1 kHz.
    sigma_motor : float
        Standard deviation of the Gaussian noise on ω1 [rad/s]; ≥ 0. Default 0.5.
    sigma_wheel : float
        Standard deviation of the Gaussian noise on ω2 [rad/s]; ≥ 0. Default 0.05.
    quantum_motor, quantum_wheel : float
        Quantisation step of the reading [rad/s]; 0 = none (default). A quantiser of step
        q adds a uniform error of variance ``q²/12``, which :attr:`R` includes.
    sigma_current : float
        Noise on the current reading the estimator receives [A]; ≥ 0. Default 0 (known).
    """

    rate: float = 1000.0
    sigma_motor: float = 0.5
    sigma_wheel: float = 0.05
    quantum_motor: float = 0.0
    quantum_wheel: float = 0.0
    sigma_current: float = 0.0

    def __post_init__(self) -> None:
        rate = _nonneg("rate", self.rate)
        if rate == 0.0:
            raise ValueError("rate must be in (0, inf) Hz, got 0")
        object.__setattr__(self, "rate", rate)
        for name in (
            "sigma_motor",
            "sigma_wheel",
            "quantum_motor",
            "quantum_wheel",
            "sigma_current",
        ):
            object.__setattr__(self, name, _nonneg(name, getattr(self, name)))

    def to_dict(self) -> dict[str, float]:
        """Return the specification as plain values (``rate_Hz`` [Hz], the sigmas [rad/s], [A])."""
        return {
            "rate_Hz": self.rate,
            "sigma_motor": self.sigma_motor,
            "sigma_wheel": self.sigma_wheel,
            "quantum_motor": self.quantum_motor,
            "quantum_wheel": self.quantum_wheel,
            "sigma_current": self.sigma_current,
        }

    @property
    def dt(self) -> float:
        """Sample interval [s]."""
        return 1.0 / self.rate

    @property
    def R(self) -> Array:
        """Measurement-noise covariance of ``(ω1, ω2)`` [(rad/s)²], quantisation included."""
        return np.diag(
            [
                self.sigma_motor**2 + self.quantum_motor**2 / 12.0,
                self.sigma_wheel**2 + self.quantum_wheel**2 / 12.0,
            ]
        )


DEFAULT_SENSORS = EncoderSpec()
"""1 kHz, σ(ω1) = 0.5 rad/s, σ(ω2) = 0.05 rad/s, no quantisation, current known."""


@dataclass(frozen=True)
class Measurements:
    """Sampled sensor readings.

    Attributes
    ----------
    t : ndarray (n,)
        Sample instants [s].
    z : ndarray (n, 2)
        Measured ``(ω1, ω2)`` [rad/s].
    current : ndarray (n,)
        Current reading the estimator uses on ``[t_k, t_{k+1})`` [A].
    """

    t: Array
    z: Array
    current: Array


def sample_times(t_start: float, t_stop: float, spec: EncoderSpec = DEFAULT_SENSORS) -> Array:
    """Sample instants ``t_start + k/rate`` in ``(t_start, t_stop]`` [s].

    Parameters
    ----------
    t_start, t_stop : float
        The interval [s].
    spec : EncoderSpec
        The sensors (their rate).

    Returns
    -------
    ndarray
        The instants [s].
    """
    n = int(math.floor((t_stop - t_start) * spec.rate + 1e-9))
    return t_start + np.arange(1, n + 1) / spec.rate


def corrupt(
    omega: ArrayLike,
    spec: EncoderSpec = DEFAULT_SENSORS,
    rng: int | np.random.Generator | np.random.SeedSequence | None = None,
) -> Array:
    """Noisy, optionally quantised readings of true speeds.

    Parameters
    ----------
    omega : array_like, shape (n, 2)
        True ``(ω1, ω2)`` [rad/s].
    spec : EncoderSpec
        The sensors.
    rng : int, Generator, SeedSequence or None
        Randomness (:func:`numpy.random.default_rng`).

    Returns
    -------
    ndarray, shape (n, 2)
        The readings [rad/s].
    """
    rng = np.random.default_rng(rng)
    w = np.asarray(omega, dtype=float)
    if w.ndim != 2 or w.shape[1] != 2:
        raise ValueError(f"omega must have shape (n, 2), got {w.shape}")
    z = w + rng.standard_normal(w.shape) * np.array([spec.sigma_motor, spec.sigma_wheel])
    for col, q in enumerate((spec.quantum_motor, spec.quantum_wheel)):
        if q > 0.0:
            z[:, col] = np.round(z[:, col] / q) * q
    return z


def measure(
    t: ArrayLike,
    omega: ArrayLike,
    current: ArrayLike,
    spec: EncoderSpec = DEFAULT_SENSORS,
    rng: int | np.random.Generator | np.random.SeedSequence | None = None,
) -> Measurements:
    """Sensor readings of a true trajectory sampled at ``t``.

    Parameters
    ----------
    t : array_like (n,)
        Sample instants [s] (e.g. from :func:`sample_times`).
    omega : array_like (n, 2)
        True ``(ω1, ω2)`` at ``t`` [rad/s].
    current : array_like (n,)
        True current held on ``[t_k, t_{k+1})`` [A].
    spec : EncoderSpec
        The sensors.
    rng : int, Generator, SeedSequence or None
        Randomness (:func:`numpy.random.default_rng`); the speeds' noise is drawn first.

    Returns
    -------
    Measurements
        Instants, readings and the current the estimator receives.
    """
    rng = np.random.default_rng(rng)
    t = np.asarray(t, dtype=float)
    z = corrupt(omega, spec, rng)
    cur = np.asarray(current, dtype=float).copy()
    if cur.shape != t.shape or z.shape[0] != t.size:
        raise ValueError(
            f"t, omega and current lengths disagree: {t.shape}, {z.shape}, {cur.shape}"
        )
    if spec.sigma_current > 0.0:
        cur = np.maximum(cur + spec.sigma_current * rng.standard_normal(cur.shape), 0.0)
    return Measurements(t, z, cur)

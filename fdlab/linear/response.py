"""Frequency and step responses of the linearized drive, and linear against nonlinear.

Built on :mod:`fdlab.linear.system` (the python-control front end):

* :func:`frequency_responses` and :func:`channel_summary`: Bode data, DC gain, peak,
  bandwidth, half-power band and step figures of the channels I → ω2, v2, Δv of the
  mechanical plant (eqs. 4–5) along the wear path;
* :func:`compare_small_steps`: responses to small current steps of the 3-state
  linearization against the nonlinear model (eqs. 4, 5, 14, 15).

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control as ct
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._docs import linear_doc as _doc
from ..params import PAPER, DriveParams, InputError, check_positive
from .system import (
    INPUT_NAME,
    MECH_OUTPUT_NAMES,
    OUTPUT_NAMES,
    drive_system,
    linearize_at,
    operating_point,
)

__all__ = [
    "BODE_OUTPUTS",
    "default_frequencies",
    "frequency_responses",
    "ChannelSummary",
    "channel_summary",
    "StepComparison",
    "compare_small_steps",
]

Array = NDArray[np.float64]


BODE_OUTPUTS = ("omega_wheel", "v2", "slip_speed")
"""The channels I → ω2, I → v2, I → Δv studied along the wear path."""


def default_frequencies() -> Array:
    """1e-2 … 1e4 rad/s, 400 points: covers both mechanical modes at every D̄."""
    return np.logspace(-2, 4, 400)


@_doc
def frequency_responses(
    current: float,
    dbars: ArrayLike,
    output: str = "v2",
    params: DriveParams = PAPER,
    omega: ArrayLike | None = None,
) -> list[ct.FrequencyResponseData]:
    """python-control frequency responses of I → ``output`` (mechanical plant) per D̄.

    Each item is a :class:`control.FrequencyResponseData` named ``dbar_<value>`` (e.g.
    ``dbar_0_50``; python-control forbids dots in names), ready for
    ``control.bode_plot(responses, label=[...])``.

    Parameters
    ----------
    {current}
    dbars : array_like
        D̄ of each response [–].
    {output params}
    omega : array_like, optional
        Frequencies [rad/s]; default :func:`default_frequencies`.

    Returns
    -------
    list of control.FrequencyResponseData
    """
    if output not in MECH_OUTPUT_NAMES:
        raise InputError(f"output must be one of {MECH_OUTPUT_NAMES}, got {output!r}")
    w = default_frequencies() if omega is None else np.asarray(omega, dtype=float)
    out = []
    for x in np.atleast_1d(np.asarray(dbars, dtype=float)):
        g = linearize_at(current, float(x), params, mechanical_only=True)[output, INPUT_NAME]
        out.append(ct.frequency_response(ct.ss(g, name=f"dbar_{x:.2f}".replace(".", "_")), w))
    return out


@dataclass(frozen=True)
class ChannelSummary:
    """Frequency- and time-domain figures of one channel I → output (mechanical plant).

    Attributes
    ----------
    output : str
        The channel's output.
    dc_gain : float
        [output unit/A]; equals the slope of the quasi-steady state in I.
    peak_gain, peak_frequency : float
        max |G(jω)| [unit/A] and where [rad/s].
    bandwidth : float
        :func:`control.bandwidth` (−3 dB below the DC gain) [rad/s]; ``inf`` for the
        band-pass-like I → Δv, whose gain never falls 3 dB below its (tiny) DC value on
        python-control's default grid.
    half_power_band : (float, float)
        Where the gain is 3 dB below its *peak* [rad/s] (lower is NaN for a low-pass
        channel): the meaningful band of a band-pass channel.
    step : dict
        :func:`control.step_info` on an explicit time grid of 40 slow-mode time constants
        (the automatic grid stops before I → Δv settles and reports NaN settling time).
    """

    output: str
    dc_gain: float
    peak_gain: float
    peak_frequency: float
    bandwidth: float
    half_power_band: tuple[float, float]
    step: dict[str, float]

    @property
    def band_pass(self) -> bool:
        """True when the peak gain exceeds the DC gain by more than 3 dB."""
        return self.peak_gain > abs(self.dc_gain) * 10 ** (3 / 20)

    def as_dict(self) -> dict[str, object]:
        """Return every field and :attr:`band_pass`, for JSON output."""
        d = dict(self.__dict__)
        d["band_pass"] = self.band_pass
        return d


@_doc
def channel_summary(
    current: float, dbar: float, output: str = "v2", params: DriveParams = PAPER
) -> ChannelSummary:
    """DC gain, peak, bandwidth, half-power band and step figures of I → ``output``.

    Parameters
    ----------
    {current dbar output params}

    Returns
    -------
    ChannelSummary
    """
    from scipy.optimize import brentq

    if output not in MECH_OUTPUT_NAMES:
        raise InputError(f"output must be one of {MECH_OUTPUT_NAMES}, got {output!r}")
    plant = linearize_at(current, dbar, params, mechanical_only=True)
    g = plant[output, INPUT_NAME]
    dc = float(np.real(g.dcgain()))
    w = np.logspace(-4, 6, 2001)
    mag = np.asarray(g.frequency_response(w).magnitude).reshape(-1)
    k = int(np.argmax(mag))
    peak, w_peak = float(mag[k]), float(w[k])
    level = peak / math.sqrt(2.0)

    def gain(x: float) -> float:
        return float(np.abs(g(1j * x))) - level

    lo = math.nan
    below = np.nonzero(mag[:k] < level)[0]
    if below.size:
        j = int(below[-1])
        lo = brentq(gain, w[j], w[j + 1])
    above = np.nonzero(mag[k:] < level)[0]
    hi = brentq(gain, w[k + above[0] - 1], w[k + above[0]]) if above.size else math.inf
    slow = float(np.min(np.abs(plant.poles().real)))
    t = np.linspace(0.0, 40.0 / slow, 20001)
    info = {key: float(v) for key, v in ct.step_info(g, timepts=t).items()}
    return ChannelSummary(
        output=output,
        dc_gain=dc,
        peak_gain=peak,
        peak_frequency=w_peak,
        bandwidth=float(ct.bandwidth(g)),
        half_power_band=(float(lo), float(hi)),
        step=info,
    )


# --- linear versus nonlinear -----------------------------------------------------------------
@_doc
@dataclass(frozen=True)
class StepComparison:
    """Responses to small current steps δI from a quasi-steady point: linear vs nonlinear.

    Attributes
    ----------
    current : float
        Operating current [A].
    {dbar_operating}
    steps : ndarray, shape (k,)
        δI [A].
    t : ndarray, shape (n,)
        [s].
    outputs : tuple of str
        ``OUTPUT_NAMES``.
    linear : ndarray, shape (k, 5, n)
        δy of the 3-state linearization (:func:`control.forced_response`) [units of each
        output].
    nonlinear : ndarray, shape (k, 5, n)
        ``y(I* + δI) − y(I*)`` of :func:`drive_system` (:func:`control.input_output_response`,
        Radau, rtol 1e-11) [units of each output]: subtracting the unperturbed run
        removes the slow wear drift.
    """

    current: float
    dbar: float
    steps: Array
    t: Array
    outputs: tuple[str, ...]
    linear: Array
    nonlinear: Array

    @property
    def max_error(self) -> Array:
        """``max_t |δy_nonlinear − δy_linear|`` per step and output, shape (k, 5)."""
        return np.max(np.abs(self.nonlinear - self.linear), axis=2)

    @property
    def relative_error(self) -> Array:
        """:attr:`max_error` over ``max_t |δy_linear|``, shape (k, 5)."""
        return self.max_error / np.max(np.abs(self.linear), axis=2)

    def error_exponent(self, output: str = "dbar") -> float:
        """Slope of log(max error) against log(δI): 2 when the error grows with δI².

        Parameters
        ----------
        output : str
            One of :attr:`outputs`.
        """
        j = self.outputs.index(output)
        return float(np.polyfit(np.log(self.steps), np.log(self.max_error[:, j]), 1)[0])


@_doc
def compare_small_steps(
    current: float,
    dbar: float,
    steps: ArrayLike = (0.01, 0.03, 0.1, 0.3),
    params: DriveParams = PAPER,
    *,
    t_end: float = 5.0,
    n_points: int = 1001,
) -> StepComparison:
    """Linear and nonlinear responses to current steps δI [A] from the point (I, D̄).

    The mechanics are exactly linear for frozen D, so the nonlinearity shows through the
    wear: ``Ḋ = c·α·(Δv* + δΔv)²`` has a term ``c·α·δΔv²`` the linearization drops, and
    δΔv peaks at ~0.1 m/s per A against Δv* ≈ 7–14 mm/s. The D̄ error therefore grows as
    δI² (exponent 2); the speeds inherit it through α, far below 1e-5 relative.

    Parameters
    ----------
    current : float
        Operating current I [A].
    {dbar_operating}
    steps : array_like
        At least two current steps δI [A], > 0.
    {params}
    t_end : float
        Length of the responses [s].
    n_points : int
        Points of the time grid.

    Returns
    -------
    StepComparison
    """
    s = np.atleast_1d(np.asarray(steps, dtype=float))
    if s.size < 2 or np.any(s <= 0) or np.any(~np.isfinite(s)):
        raise InputError(f"steps must be ≥ 2 finite currents > 0 A, got {steps!r}")
    check_positive("t_end", t_end)
    op = operating_point(current, dbar, params)
    sys = drive_system(params)
    lin_sys = linearize_at(current, dbar, params)
    t = np.linspace(0.0, t_end, int(n_points))
    kw = {"solve_ivp_method": "Radau", "solve_ivp_kwargs": {"rtol": 1e-11, "atol": 1e-12}}
    base = ct.input_output_response(sys, t, np.full_like(t, op.current), op.states, **kw)
    lin = np.empty((s.size, len(OUTPUT_NAMES), t.size))
    nl = np.empty_like(lin)
    for k, d in enumerate(s):
        pert = ct.input_output_response(sys, t, np.full_like(t, op.current + d), op.states, **kw)
        nl[k] = pert.outputs - base.outputs
        lin[k] = ct.forced_response(lin_sys, t, np.full_like(t, d)).outputs
    return StepComparison(
        current=op.current,
        dbar=op.dbar,
        steps=s,
        t=t,
        outputs=OUTPUT_NAMES,
        linear=lin,
        nonlinear=nl,
    )

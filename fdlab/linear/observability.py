"""Can the wear be told from the two measured speeds? Observability of D from (ω1, ω2).

Two measures, from coarse to quantitative:

1. **Local observability matrix** ``O = [C; C·A; C·A²]`` of the 3-state linearization
   (:func:`control.obsv`) with ``C`` picking ω1 and ω2, at a steady state or at an
   instant of a start-up. D enters the speed equations only through ``∂ω̇/∂D ∝ dα/dD·Δv``
   (eqs. 4–5 with 15), so the D column of ``A`` is proportional to the slip speed: at the
   quasi-steady point (Δv ≈ 7–14 mm/s) D is weakly observable, during a start-up (Δv up
   to ≈ 1.5 m/s) strongly. The matrix is scaled before its condition number means
   anything: speeds and outputs in sensor standard deviations, D in units of a
   resolution of interest (ΔD̄ = 0.01, 1 % of the life), time in units of the fastest
   mechanical time constant. A singular value below 1 then reads "a 1 % change of D̄
   moves the measured speeds by less than one noise σ per time unit".
2. **Sensitivity-based (empirical) observability Gramian** over a sampling window,
   ``W = Σ_k S_kᵀ R⁻¹ S_k`` with ``S_k = ∂y(t_k)/∂θ``, ``θ = (ω1(0), ω2(0), D̄(0))`` and the
   sensor noise ``R = diag(σ1², σ2²)`` of the encoders the filters use
   (:data:`fdlab.estimation.DEFAULT_SENSORS`: 1 kHz, σ1 = 0.5 rad/s, σ2 = 0.05 rad/s). The
   sensitivities come from the variational equation
   ``Φ̇ = J(x(t))·Φ`` along the *nonlinear* trajectory (:func:`fdlab.model.jacobian`);
   W is then the Fisher information of θ and ``W⁻¹`` the Cramér–Rao bound: no unbiased
   estimator of D̄ from that window can have a smaller variance than ``[W⁻¹]_D̄D̄``.

At 20 A on the paper's drive the bound from 2 s of steady running is wider by more than an
order of magnitude than from a 2-s start-up, and it narrows as the contact wears; the
scaled condition number of O is large (> 300) at steady state for a new contact and below
10 shortly into a start-up at every D̄.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import control as ct
import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from .. import model
from .._choices import OBSERVABILITY_MODES
from .._docs import linear_doc as _doc
from ..estimation.sensors import DEFAULT_SENSORS, EncoderSpec
from ..inputs import check_current
from ..params import PAPER, DriveParams, InputError, check_positive
from .system import check_dbar, operating_point

__all__ = [
    "MEASURED",
    "ObservabilityMatrix",
    "local_observability",
    "observability_vs_dbar",
    "Gramian",
    "observability_gramian",
    "steady_gramian",
    "startup_gramian",
    "crb_vs_dbar",
]

Array = NDArray[np.float64]

MEASURED = ("omega_motor", "omega_wheel")
"""What a realistic sensor measures (the paper's C = I3 is not realistic)."""

_C = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def _sigma(sensors: EncoderSpec) -> tuple[float, float]:
    """Noise σ of the measured ω1, ω2 [rad/s], quantisation included (√ of diag R)."""
    return (
        math.hypot(sensors.sigma_motor, sensors.quantum_motor / math.sqrt(12.0)),
        math.hypot(sensors.sigma_wheel, sensors.quantum_wheel / math.sqrt(12.0)),
    )


@dataclass(frozen=True)
class ObservabilityMatrix:
    """Scaled local observability matrix and its figures.

    Attributes
    ----------
    matrix : ndarray, shape (6, 3)
        ``[Ĉ; Ĉ·Â; Ĉ·Â²]`` in scaled units (see :func:`local_observability`).
    singular_values : ndarray, shape (3,)
        Descending [–] (scaled units).
    rank : int
        Numerical rank (singular values above ``3·eps·σ_max``).
    condition : float
        ``σ_max/σ_min`` [–] (inf if rank-deficient).
    slip_speed : float
        Δv at the state [m/s] (the D column of A is proportional to it).
    """

    matrix: Array
    singular_values: Array
    rank: int
    condition: float
    slip_speed: float


def local_observability(
    state: ArrayLike,
    params: DriveParams = PAPER,
    *,
    sensors: EncoderSpec = DEFAULT_SENSORS,
    dbar_resolution: float = 0.01,
    time_scale: float | None = None,
) -> ObservabilityMatrix:
    """Observability of (ω1, ω2, D) from (ω1, ω2) for the linearization at ``state``.

    Parameters
    ----------
    state : array_like, shape (3,)
        (ω1 [rad/s], ω2 [rad/s], D [–]); any state (steady or transient): ``A`` is
        :func:`fdlab.model.jacobian` there (the current does not enter ``A``).
    params : DriveParams
    sensors : EncoderSpec
        The encoders; their noise σ of ω1, ω2 [rad/s] (quantisation included) is the unit
        of the scaled speeds and outputs.
    dbar_resolution : float
        The unit of the scaled D, as a fraction of Dmax [–] (default 0.01).
    time_scale : float, optional
        Time unit [s] of the scaled ``Â = τ·S⁻¹·A·S``; default ``1/|λ_fast|`` (the fastest
        mechanical mode), which makes ‖Â‖ ≈ 1.

    Notes
    -----
    Scaling ``x = S·x̂`` with ``S = diag(σ1, σ2, ΔD̄·Dmax)`` (a unit of ω̂ is one sensor σ,
    a unit of D̂ is ΔD̄ of the life) and ``ŷ = N⁻¹·y`` with ``N = diag(σ1, σ2)``. The
    numerical rank does not depend on the scaling; the condition number does, which is
    why the scaling is stated. At rest with no current (Δv = 0) the rank drops to 2.
    """
    x = np.asarray(state, dtype=float)
    sigma = _sigma(sensors)
    a = model.jacobian(x, params)
    s = np.diag(
        [sigma[0], sigma[1], check_positive("dbar_resolution", dbar_resolution) * params.d_max]
    )
    tau = (
        1.0 / float(np.max(np.abs(np.linalg.eigvals(a[:2, :2]))))
        if time_scale is None
        else check_positive("time_scale", time_scale)
    )
    a_s = tau * np.linalg.solve(s, a @ s)
    c_s = np.diag(1.0 / np.asarray(sigma, dtype=float)) @ _C @ s
    o = np.asarray(ct.obsv(a_s, c_s))
    sv = np.linalg.svd(o, compute_uv=False)
    tol = 3 * np.finfo(float).eps * sv[0]
    rank = int(np.sum(sv > tol))
    cond = float(sv[0] / sv[-1]) if rank == 3 else math.inf
    return ObservabilityMatrix(
        matrix=o,
        singular_values=sv,
        rank=rank,
        condition=cond,
        slip_speed=float(model.slip_speed(x[0], x[1], params)),
    )


def _startup_state(current: float, d: float, t: float, params: DriveParams) -> Array:
    """State at time t of a start-up from rest with frozen-in D (the nonlinear model)."""
    f, jac = model.make_rhs(params, current, 0.0, 0.0)
    sol = solve_ivp(
        f, (0.0, t), [0.0, 0.0, d], method="Radau", jac=jac, rtol=1e-10, atol=[1e-10, 1e-10, 1e-10]
    )
    return sol.y[:, -1]


@_doc
def observability_vs_dbar(
    current: float,
    dbars: ArrayLike,
    params: DriveParams = PAPER,
    *,
    mode: str = "steady",
    t_startup: float = 0.05,
) -> list[ObservabilityMatrix]:
    """:func:`local_observability` along the wear path.

    Parameters
    ----------
    {current dbars params}
    mode : {"steady", "startup"}
        ``"steady"``: at the quasi-steady point (I, D̄). ``"startup"``: at ``t_startup``
        seconds after switching I on from rest (default 50 ms, near the slip peak).
    t_startup : float
        Instant of the start-up to linearize at [s].

    Returns
    -------
    list of ObservabilityMatrix
    """
    if mode not in OBSERVABILITY_MODES:
        raise InputError(f"mode must be one of {OBSERVABILITY_MODES}, got {mode!r}")
    i = check_current("current", current)
    out = []
    for x in np.atleast_1d(np.asarray(dbars, dtype=float)):
        if mode == "steady":
            state = operating_point(i, float(x), params).states
        else:
            state = _startup_state(
                i,
                params.deterioration_at(check_dbar("dbar", x)),
                check_positive("t_startup", t_startup),
                params,
            )
        out.append(local_observability(state, params))
    return out


@dataclass(frozen=True)
class Gramian:
    """Sensitivity-based observability Gramian (Fisher information) over a window.

    Attributes
    ----------
    information : ndarray, shape (3, 3)
        ``W = Σ_k S_kᵀ R⁻¹ S_k`` for ``θ = (ω1(0) [rad/s], ω2(0) [rad/s], D̄(0) [–])``.
    t : ndarray, shape (n,)
        Sample instants [s] (``k/rate``, k = 1 … n).
    sensitivities : ndarray, shape (n, 2, 3)
        ``∂(ω1, ω2)(t_k)/∂θ`` [rad/s per unit of θ].
    trajectory : ndarray, shape (n, 3)
        The nominal states at the samples [rad/s, rad/s, –].
    sigma : (float, float)
        Sensor noise [rad/s].
    """

    information: Array
    t: Array
    sensitivities: Array
    trajectory: Array
    sigma: tuple[float, float]

    @property
    def crb(self) -> Array:
        """Cramér–Rao bound ``W⁻¹`` on the covariance of θ̂ (3, 3)."""
        return np.asarray(np.linalg.inv(self.information), dtype=np.float64)

    @property
    def sigma_dbar(self) -> float:
        """Lower bound on the standard deviation of D̄̂ with ω1(0), ω2(0) also unknown."""
        return float(math.sqrt(self.crb[2, 2]))

    @property
    def sigma_dbar_known_speeds(self) -> float:
        """The same bound if the initial speeds were known exactly: ``1/√W_D̄D̄``."""
        return float(1.0 / math.sqrt(self.information[2, 2]))

    @property
    def condition(self) -> float:
        """Condition number of W in σ-scaled speeds and D̄ units."""
        s = np.diag([self.sigma[0], self.sigma[1], 1.0])
        return float(np.linalg.cond(s @ self.information @ s))


@_doc
def observability_gramian(
    initial_state: ArrayLike,
    current: float,
    params: DriveParams = PAPER,
    *,
    window: float = 2.0,
    sensors: EncoderSpec = DEFAULT_SENSORS,
) -> Gramian:
    """Fisher information of ``θ = (ω1(0), ω2(0), D̄(0))`` from sampled (ω1, ω2).

    Parameters
    ----------
    initial_state : array_like, shape (3,)
        (ω1 [rad/s], ω2 [rad/s], D [–]) at the start of the window.
    current : float
        Constant current over the window [A].
    {params}
    window : float
        Length [s]; samples at ``k/rate`` for k = 1 … ``round(window·rate)``.
    sensors : EncoderSpec
        The encoders: sampling rate [Hz] and white measurement noise on ω1, ω2 [rad/s]
        (independent samples, quantisation included).

    Notes
    -----
    The variational equation ``Φ̇ = J(x)·Φ``, ``Φ(0) = I``, is integrated along the nonlinear
    trajectory with the analytic Jacobian; ``S_k = C·Φ(t_k)·diag(1, 1, Dmax)``.

    Returns
    -------
    Gramian
    """
    i = check_current("current", current)
    window = check_positive("window", window)
    rate = sensors.rate
    sigma = _sigma(sensors)
    n = int(round(window * rate))
    if n < 3:
        raise InputError(f"window·rate must give ≥ 3 samples, got {n}")
    x0 = np.asarray(initial_state, dtype=float)
    f, jac = model.make_rhs(params, i, 0.0, 0.0)

    def aug(t: float, z: Array) -> Array:
        x = z[:3]
        phi = z[3:].reshape(3, 3)
        return np.concatenate([f(t, x), (jac(t, x) @ phi).ravel()])

    t = np.arange(1, n + 1) / rate
    z0 = np.concatenate([x0, np.eye(3).ravel()])
    sol = solve_ivp(aug, (0.0, t[-1]), z0, method="LSODA", t_eval=t, rtol=1e-10, atol=1e-12)
    if not sol.success:  # pragma: no cover - defensive
        raise RuntimeError(f"variational equation failed: {sol.message}")
    phi = sol.y[3:].T.reshape(n, 3, 3)
    sens = np.einsum("ij,njk->nik", _C, phi) * np.array([1.0, 1.0, params.d_max])
    r_inv = np.diag(1.0 / np.asarray(sigma, dtype=float) ** 2)
    info = np.einsum("nji,jk,nkl->il", sens, r_inv, sens)
    return Gramian(
        information=info,
        t=t,
        sensitivities=sens,
        trajectory=sol.y[:3].T,
        sigma=(float(sigma[0]), float(sigma[1])),
    )


@_doc
def steady_gramian(current: float, dbar: float, params: DriveParams = PAPER, **kw: Any) -> Gramian:
    """:func:`observability_gramian` starting at the quasi-steady point (I, D̄).

    {gramian_at}
    """
    return observability_gramian(
        operating_point(current, dbar, params).states, current, params, **kw
    )


@_doc
def startup_gramian(current: float, dbar: float, params: DriveParams = PAPER, **kw: Any) -> Gramian:
    """:func:`observability_gramian` of a start-up: I switched on from rest at D̄.

    {gramian_at}
    """
    d = params.deterioration_at(check_dbar("dbar", dbar))
    return observability_gramian((0.0, 0.0, d), current, params, **kw)


@_doc
def crb_vs_dbar(
    current: float,
    dbars: ArrayLike,
    params: DriveParams = PAPER,
    *,
    mode: str = "steady",
    window: float = 2.0,
) -> Array:
    """Cramér–Rao σ(D̄) (speeds unknown too) along the wear path.

    Parameters
    ----------
    {current dbars params}
    mode : {"steady", "startup"}
        Start each window at the quasi-steady point or at rest (a start-up).
    window : float
        Length of each window [s].

    Returns
    -------
    ndarray, shape (n,)
        σ(D̄) [–].
    """
    if mode not in OBSERVABILITY_MODES:
        raise InputError(f"mode must be one of {OBSERVABILITY_MODES}, got {mode!r}")
    fn = steady_gramian if mode == "steady" else startup_gramian
    return np.array(
        [fn(current, float(x), params, window=window).sigma_dbar for x in np.atleast_1d(dbars)]
    )

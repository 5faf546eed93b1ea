"""Parameters of the roller-on-tire drive (Table 3) and the wear law α(D) (eq. 15).

Everything is SI; the deterioration D (eq. 13, ``D = c·Ec``) is dimensionless. Values are
validated on construction: a bad value raises :class:`InputError` (a ``ValueError``)
naming the field, the value and the allowed range.

The wear law is pluggable: anything that satisfies :class:`WearLaw` (a monotone
decreasing map from deterioration ``D`` on ``[0, d_max]`` onto contact coefficient
``α`` on ``[0, α(0)]``) can be passed as ``DriveParams(wear=...)``; the simulator only
calls ``alpha``, ``dalpha_dD`` and ``d_max``.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._errors import InputError

__all__ = [
    "InputError",
    "WearLaw",
    "LinearWear",
    "ExponentialWear",
    "DriveParams",
    "PAPER",
    "DRIVE_FIELDS",
    "WEAR_FIELDS",
    "SETTABLE_FIELDS",
    "check_positive",
    "dbar_from_alpha",
    "alpha_from_dbar",
]


def _out(x: NDArray[np.float64]) -> NDArray[np.float64] | float:
    """Return a Python float for 0-d results, the array otherwise."""
    return float(x) if np.ndim(x) == 0 else x


def check_positive(name: str, value: float) -> float:
    """Return ``value`` as a float if it is finite and > 0, else raise :class:`InputError`.

    Parameters
    ----------
    name : str
        The field's name, for the message.
    value : float
        The value to check [any unit].

    Returns
    -------
    float
        ``value``.

    Examples
    --------
    >>> check_positive("J1", 2)
    2.0
    >>> check_positive("J1", -1)
    Traceback (most recent call last):
    ...
    fdlab._errors.InputError: J1 must be finite and in (0, inf), got -1
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number in (0, inf), got {value!r}") from None
    if not math.isfinite(v) or v <= 0.0:
        raise InputError(f"{name} must be finite and in (0, inf), got {value!r}")
    return v


@runtime_checkable
class WearLaw(Protocol):
    """Interface of a wear law: contact coefficient α as a function of deterioration D.

    A wear law must be monotone decreasing with ``alpha(0) = alpha0 > 0`` and
    ``alpha(d_max) = 0``. ``alpha`` and ``dalpha_dD`` accept floats or arrays and must
    be valid for D in ``[0, d_max]`` (callers clip D to that range).
    """

    @property
    def alpha0(self) -> float:
        """α(0), the contact coefficient of a new drive [N·s/m]."""
        ...

    @property
    def d_max(self) -> float:
        """Deterioration at which α reaches 0, i.e. total failure [–]."""
        ...

    def alpha(self, deterioration: ArrayLike) -> NDArray[np.float64] | float:
        """Contact coefficient α(D) [N·s/m].

        Parameters
        ----------
        deterioration : array_like
            D in ``[0, d_max]`` [–].
        """
        ...

    def dalpha_dD(self, deterioration: ArrayLike) -> NDArray[np.float64] | float:
        """Slope dα/dD [N·s/m per unit of D] (≤ 0).

        Parameters
        ----------
        deterioration : array_like
            D in ``[0, d_max]`` [–].
        """
        ...

    def deterioration(self, alpha: ArrayLike) -> NDArray[np.float64] | float:
        """Inverse law D(α) [–] (eq. 23 for the linear law).

        Parameters
        ----------
        alpha : array_like
            Contact coefficient in ``[0, alpha0]`` [N·s/m].
        """
        ...


@dataclass(frozen=True)
class LinearWear:
    """The paper's linear wear law ``α = b − m·D`` (eq. 15).

    Parameters
    ----------
    b : float
        α(0), contact coefficient of a new drive [N·s/m]; > 0. Paper: 10.
    m : float
        Slope of α with respect to D [N·s/m per unit of D]; > 0. Paper: 0.01.

    Examples
    --------
    >>> law = LinearWear(b=10.0, m=0.01)
    >>> law.d_max, law.alpha(250.0), law.deterioration(7.5)
    (1000.0, 7.5, 250.0)
    """

    b: float = 10.0
    m: float = 0.01

    def __post_init__(self) -> None:
        object.__setattr__(self, "b", check_positive("b", self.b))
        object.__setattr__(self, "m", check_positive("m", self.m))

    @property
    def alpha0(self) -> float:
        """α(0) = b [N·s/m]."""
        return self.b

    @property
    def d_max(self) -> float:
        """Maximum deterioration ``Dmax = b/m`` [–] (eq. 21)."""
        return self.b / self.m

    def alpha(self, deterioration: ArrayLike) -> NDArray[np.float64] | float:
        """``α = b − m·D`` [N·s/m] (eq. 15).

        Parameters
        ----------
        deterioration : array_like
            D [–].
        """
        return _out(self.b - self.m * np.asarray(deterioration, dtype=float))

    def dalpha_dD(self, deterioration: ArrayLike) -> NDArray[np.float64] | float:
        """``dα/dD = −m`` [N·s/m per unit of D], shaped like ``deterioration``.

        Parameters
        ----------
        deterioration : array_like
            D [–] (only its shape is used).
        """
        return _out(np.full(np.shape(deterioration), -self.m))

    def deterioration(self, alpha: ArrayLike) -> NDArray[np.float64] | float:
        """``D = (α(0) − α)/m`` [–] (eq. 23).

        Parameters
        ----------
        alpha : array_like
            Contact coefficient [N·s/m].
        """
        return _out((self.b - np.asarray(alpha, dtype=float)) / self.m)


@dataclass(frozen=True)
class ExponentialWear:
    """A convex wear law: the contact degrades fast at first, then slowly.

    ``α(D) = b·(exp(−k·D/Dmax) − exp(−k)) / (1 − exp(−k))``, so ``α(0) = b`` and
    ``α(Dmax) = 0``; ``k → 0`` recovers the linear law with ``m = b/Dmax``.

    Parameters
    ----------
    b : float
        α(0) [N·s/m]; > 0.
    d_max : float
        Deterioration at total failure [–]; > 0.
    k : float
        Shape [–]; > 0. Larger k: faster early loss of α.

    Examples
    --------
    >>> law = ExponentialWear(b=10.0, d_max=1000.0, k=2.0)
    >>> float(law.alpha(0.0)), float(law.alpha(1000.0))
    (10.0, 0.0)
    """

    b: float = 10.0
    d_max: float = 1000.0
    k: float = 2.0

    def __post_init__(self) -> None:
        for name in ("b", "d_max", "k"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))

    @property
    def alpha0(self) -> float:
        """α(0) = b [N·s/m]."""
        return self.b

    def _scale(self) -> float:
        return self.b / (1.0 - math.exp(-self.k))

    def alpha(self, deterioration: ArrayLike) -> NDArray[np.float64] | float:
        """Contact coefficient α(D) [N·s/m].

        Parameters
        ----------
        deterioration : array_like
            D [–].
        """
        x = np.asarray(deterioration, dtype=float) / self.d_max
        return _out(self._scale() * (np.exp(-self.k * x) - math.exp(-self.k)))

    def dalpha_dD(self, deterioration: ArrayLike) -> NDArray[np.float64] | float:
        """Slope dα/dD [N·s/m per unit of D] (< 0).

        Parameters
        ----------
        deterioration : array_like
            D [–].
        """
        x = np.asarray(deterioration, dtype=float) / self.d_max
        return _out(-self._scale() * self.k / self.d_max * np.exp(-self.k * x))

    def deterioration(self, alpha: ArrayLike) -> NDArray[np.float64] | float:
        """Inverse law D(α) [–].

        Parameters
        ----------
        alpha : array_like
            Contact coefficient in ``[0, b]`` [N·s/m].
        """
        a = np.asarray(alpha, dtype=float)
        return _out(-self.d_max / self.k * np.log(a / self._scale() + math.exp(-self.k)))


def dbar_from_alpha(alpha: ArrayLike, alpha0: ArrayLike) -> NDArray[np.float64] | float:
    """Normalised deterioration from the contact coefficient, ``D̄ = (α(0) − α)/α(0)`` (eq. 26).

    Exact for the linear law (eqs. 15, 22); the estimators' reading of α̂ when the wear
    law is unknown.

    Parameters
    ----------
    alpha : array_like
        Contact coefficient α [N·s/m].
    alpha0 : array_like
        α(0) of a new drive [N·s/m] (``b`` of the linear law).

    Returns
    -------
    float or ndarray
        D̄ [–].
    """
    a0 = np.asarray(alpha0, dtype=float)
    return _out((a0 - np.asarray(alpha, dtype=float)) / a0)


def alpha_from_dbar(dbar: ArrayLike, alpha0: ArrayLike) -> NDArray[np.float64] | float:
    """Contact coefficient from the normalised deterioration, ``α = α(0)·(1 − D̄)`` (eq. 26).

    Parameters
    ----------
    dbar : array_like
        D̄ [–].
    alpha0 : array_like
        α(0) of a new drive [N·s/m].

    Returns
    -------
    float or ndarray
        α [N·s/m].
    """
    return _out(np.asarray(alpha0, dtype=float) * (1.0 - np.asarray(dbar, dtype=float)))


DRIVE_FIELDS = ("B1", "B2", "J1", "J2", "r1", "r2", "Km", "c")
WEAR_FIELDS = ("m", "b")
SETTABLE_FIELDS = DRIVE_FIELDS + WEAR_FIELDS


@dataclass(frozen=True)
class DriveParams:
    """Table 3 of the paper plus the deterioration factor c and the wear law.

    Parameters
    ----------
    B1 : float
        Motor viscous damping [kg·m²/s]; > 0.
    B2 : float
        Wheel viscous damping [kg·m²/s]; > 0.
    J1 : float
        Motor (roller) inertia [kg·m²]; > 0.
    J2 : float
        Wheel inertia [kg·m²]; > 0.
    r1 : float
        Roller radius [m]; > 0.
    r2 : float
        Wheel radius [m]; > 0.
    Km : float
        Motor constant [V·s/rad = N·m/A]; > 0.
    c : float
        Deterioration per joule of contact energy (eq. 13) [1/J]; > 0.
    wear : WearLaw
        α(D); default the paper's ``LinearWear(b=10, m=0.01)``.

    Examples
    --------
    >>> p = DriveParams()
    >>> p.d_max
    1000.0
    >>> DriveParams().with_values(m=0.02).d_max
    500.0
    """

    B1: float = 6.36e-3
    B2: float = 1.76e-3
    J1: float = 3.47e-4
    J2: float = 0.2
    r1: float = 0.0315
    r2: float = 0.35
    Km: float = 0.0477465
    c: float = 1.0
    wear: WearLaw = field(default_factory=LinearWear)

    def __post_init__(self) -> None:
        for name in DRIVE_FIELDS:
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        if not isinstance(self.wear, WearLaw):
            raise InputError(
                f"wear must implement fdlab.params.WearLaw (alpha0, d_max, alpha, dalpha_dD, "
                f"deterioration), got {type(self.wear).__name__}"
            )

    # --- derived quantities -------------------------------------------------
    @property
    def alpha0(self) -> float:
        """α(0) = b [N·s/m]."""
        return float(self.wear.alpha0)

    @property
    def d_max(self) -> float:
        """Maximum deterioration Dmax [–] (eq. 21; ``b/m`` for the linear law)."""
        return float(self.wear.d_max)

    def alpha(self, deterioration: ArrayLike) -> NDArray[np.float64] | float:
        """Contact coefficient α(D) [N·s/m] (eq. 15), D clipped to [0, Dmax], α ≥ 0.

        The floor at 0 only removes round-off (``b − m·(b/m)`` can be −4e-15).

        Parameters
        ----------
        deterioration : array_like
            D [–]; values outside ``[0, Dmax]`` count as the nearest end.
        """
        return _out(np.maximum(self.wear.alpha(np.clip(deterioration, 0.0, self.d_max)), 0.0))

    def deterioration(self, alpha: ArrayLike) -> NDArray[np.float64] | float:
        """D(α) [–] (eq. 23).

        Parameters
        ----------
        alpha : array_like
            Contact coefficient [N·s/m].
        """
        return self.wear.deterioration(alpha)

    def dbar(self, deterioration: ArrayLike) -> NDArray[np.float64] | float:
        """Normalised deterioration D̄ = D/Dmax [–] (eq. 22).

        Parameters
        ----------
        deterioration : array_like
            D [–].
        """
        return _out(np.asarray(deterioration, dtype=float) / self.d_max)

    def deterioration_at(self, dbar: float) -> float:
        """D [–] for a normalised deterioration D̄.

        Parameters
        ----------
        dbar : float
            D̄ in ``[0, 1]`` [–].
        """
        if not (math.isfinite(dbar) and 0.0 <= dbar <= 1.0):
            raise InputError(f"dbar must be in [0, 1], got {dbar!r}")
        return dbar * self.d_max

    def with_values(self, **values: float) -> DriveParams:
        """Return a copy with some fields changed; ``m`` and ``b`` go to a linear wear law.

        Parameters
        ----------
        **values : float
            New values of fields of :data:`SETTABLE_FIELDS`, in their units.

        Raises
        ------
        ValueError
            For an unknown name (the message lists the valid ones) or a bad value.
        """
        unknown = sorted(set(values) - set(SETTABLE_FIELDS))
        if unknown:
            raise InputError(
                f"unknown parameter {unknown[0]!r}; valid names: {', '.join(SETTABLE_FIELDS)}"
            )
        drive = {k: v for k, v in values.items() if k in DRIVE_FIELDS}
        wear_vals = {k: v for k, v in values.items() if k in WEAR_FIELDS}
        wear = self.wear
        if wear_vals:
            if not isinstance(wear, LinearWear):
                raise InputError(
                    f"m and b belong to the linear wear law; this drive uses "
                    f"{type(wear).__name__}: replace its wear law instead"
                )
            wear = replace(wear, **wear_vals)
        return replace(self, wear=wear, **drive)

    def as_dict(self) -> dict[str, float | str]:
        """Return every field (wear-law fields included) as a flat dict, for JSON output."""
        out: dict[str, float | str] = {name: getattr(self, name) for name in DRIVE_FIELDS}
        out["wear_law"] = type(self.wear).__name__
        if hasattr(self.wear, "__dataclass_fields__"):
            for f in fields(self.wear):  # type: ignore[arg-type]
                out[f.name] = getattr(self.wear, f.name)
        out["d_max"] = self.d_max
        return out


PAPER = DriveParams()
"""The paper's parameter set (Table 3, c = 1, m = 0.01, b = 10)."""

"""What every on/off usage whose cycles are given (not drawn) shares: one ``cycles``.

A :class:`fdlab.inputs.CycleSource` is read cycle by cycle through
``cycles(k0, k1, rng, units)``. The fixed duty cycle (:class:`fdlab.inputs.DutyCycle`),
a seeded random square (:class:`fdlab.reliability.RandomSquare`) and the on/off phases
of a drive log (:mod:`fdlab.data.identify`) all *give* their cycles: the same on every
row, whatever ``rng``. They derive from :class:`GivenCycles` and only say what cycles
``k0 .. k1-1`` are (:meth:`GivenCycles.durations`); the validation of the indices and
the rows are here, once.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ._errors import InputError

__all__ = ["GivenCycles", "cycle_shape"]

Array = NDArray[np.float64]


def cycle_shape(k0: int, k1: int, units: int | None) -> tuple[int, ...]:
    """Shape of the durations of cycles ``k0 .. k1-1``: ``(k1 - k0,)`` or ``(units, k1 - k0)``.

    Parameters
    ----------
    k0, k1 : int
        First and one-past-last cycle index, ``0 <= k0 <= k1``.
    units : int, optional
        Number of rows (units).
    """
    if not 0 <= k0 <= k1:
        raise InputError(f"need 0 <= k0 <= k1, got {k0!r}, {k1!r}")
    return (k1 - k0,) if units is None else (int(units), k1 - k0)


class GivenCycles:
    """Base of a usage whose cycles are given: :meth:`cycles` from :meth:`durations`."""

    def durations(self, k0: int, k1: int) -> tuple[Array, Array]:
        """On and off durations ``(th, tl)`` [s] of cycles ``k0 .. k1-1``, shape ``(k1 - k0,)``.

        Parameters
        ----------
        k0, k1 : int
            First and one-past-last cycle index, ``0 <= k0 <= k1`` (already checked).
        """
        raise NotImplementedError

    def cycles(
        self,
        k0: int,
        k1: int,
        rng: np.random.Generator | None = None,  # noqa: ARG002 - the CycleSource signature
        units: int | None = None,
    ) -> tuple[Array, Array]:
        """On and off durations ``(th, tl)`` [s] of cycles ``k0 .. k1-1``.

        The :class:`fdlab.inputs.CycleSource` signature: shape ``(k1 - k0,)``, or
        ``(units, k1 - k0)`` with ``units`` (the same cycles on every row).

        Parameters
        ----------
        k0, k1 : int
            First and one-past-last cycle index, ``0 <= k0 <= k1``.
        rng : numpy.random.Generator, optional
            Not used: the cycles are given.
        units : int, optional
            Number of rows (units).
        """
        shape = cycle_shape(k0, k1, units)
        th, tl = self.durations(k0, k1)
        return np.broadcast_to(th, shape).copy(), np.broadcast_to(tl, shape).copy()

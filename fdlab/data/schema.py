"""The drive-log format: columns, units and the validated in-memory log.

A drive log is a table with one row per sample and these columns (SI units, named with
their unit so a file explains itself):

=====================  ========  ==========================================================
column                 unit      meaning
=====================  ========  ==========================================================
``t_s``                s         sample instant; strictly increasing, any spacing
``current_A``          A         motor current from this row until the next (held), ≥ 0
``omega_motor_rad_s``  rad/s     roller (motor) encoder ω1; optional
``omega_wheel_rad_s``  rad/s     wheel encoder ω2; optional
=====================  ========  ==========================================================

At least one speed column must be present (the other sensor alone is a valid log).
Sampling may be irregular: a logger typically records 1-kHz bursts after every switch of
the current, 1 Hz in between, and loses samples (gaps). A logger that triggers on a
switch records the switch instant itself, so ``current_A`` held from each row to the next
(zero-order hold) reproduces the drive's current exactly; a switch between two rows is
seen at the next row.

Speeds may be slightly negative (sensor noise around rest); the current may not (the
model assumes no motion reversal). Every violation raises :class:`LogError`, a
:class:`ValueError` whose one-line message names the row (1-based, data rows) and the
column.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "TIME",
    "CURRENT",
    "OMEGA_MOTOR",
    "OMEGA_WHEEL",
    "COLUMNS",
    "SPEED_COLUMNS",
    "REQUIRED_COLUMNS",
    "LogError",
    "DriveLog",
    "check_columns",
    "fail",
    "from_columns",
]

Array = NDArray[np.float64]

TIME = "t_s"
CURRENT = "current_A"
OMEGA_MOTOR = "omega_motor_rad_s"
OMEGA_WHEEL = "omega_wheel_rad_s"
COLUMNS = (TIME, CURRENT, OMEGA_MOTOR, OMEGA_WHEEL)
"""Every column a log may hold, in the order the writer uses."""
SPEED_COLUMNS = (OMEGA_MOTOR, OMEGA_WHEEL)
REQUIRED_COLUMNS = (TIME, CURRENT)


class LogError(ValueError):
    """A malformed drive log; the message is one line naming the row and the column."""


def _where(row: int | None, column: str | None, line_offset: int | None = None) -> str:
    parts = []
    if row is not None:
        parts.append(f"row {row}" + ("" if line_offset is None else f" (line {row + line_offset})"))
    if column is not None:
        parts.append(f"column {column}")
    return (", ".join(parts) + ": ") if parts else ""


def fail(
    message: str,
    *,
    row: int | None = None,
    column: str | None = None,
    line_offset: int | None = None,
) -> LogError:
    """Build the :class:`LogError` ``"row R (line L), column C: message"``.

    Parameters
    ----------
    message : str
        What is wrong (and what is allowed).
    row : int, optional
        Data row, counted from 1.
    column : str, optional
        Column name.
    line_offset : int, optional
        Lines before the first data row in the file: adds the file's line number.

    Returns
    -------
    LogError
        The error, to raise.

    Examples
    --------
    >>> str(fail("must be finite", row=3, column="t", line_offset=1))
    'row 3 (line 4), column t: must be finite'
    """
    return LogError(_where(row, column, line_offset) + message)


def check_columns(names: list[str] | tuple[str, ...]) -> tuple[str, ...]:
    """Validate a header: known names, no duplicate, time, current and one speed at least.

    Parameters
    ----------
    names : list or tuple of str
        The header's column names.

    Returns
    -------
    tuple of str
        The names, stripped.

    Raises
    ------
    LogError
        Naming the offending column and the allowed names.
    """
    names = tuple(str(n).strip() for n in names)
    seen: set[str] = set()
    for k, name in enumerate(names, start=1):
        if name not in COLUMNS:
            raise fail(
                f"unknown column (header field {k}); allowed: {', '.join(COLUMNS)}",
                column=repr(name),
            )
        if name in seen:
            raise fail("appears twice in the header", column=name)
        seen.add(name)
    for name in REQUIRED_COLUMNS:
        if name not in seen:
            raise fail(f"missing; a log needs {', '.join(REQUIRED_COLUMNS)}", column=name)
    if not seen.intersection(SPEED_COLUMNS):
        raise fail(
            f"missing; a log needs at least one of {', '.join(SPEED_COLUMNS)}",
            column=" or ".join(SPEED_COLUMNS),
        )
    return names


def _first_bad(mask: NDArray[np.bool_]) -> int | None:
    idx = np.flatnonzero(mask)
    return int(idx[0]) if idx.size else None


@dataclass(frozen=True, eq=False)
class DriveLog:
    """A validated drive log (arrays are read-only copies).

    Parameters
    ----------
    t : array_like (n,)
        Sample instants [s], finite and strictly increasing.
    current : array_like (n,)
        Motor current held from each row to the next [A], finite and ≥ 0.
    omega_motor, omega_wheel : array_like (n,) or None
        Encoder speeds ω1, ω2 [rad/s], finite; at least one of them.
    source : str
        Where the log came from (a path, or a description), for messages only.
    line_offset : int or None
        Lines of the file before its first data row, so messages give the file line too.

    Raises
    ------
    LogError
        On the first violation, naming the row (1-based) and the column.
    """

    t: Array
    current: Array
    omega_motor: Array | None = None
    omega_wheel: Array | None = None
    source: str = field(default="<memory>", compare=False)
    line_offset: int | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        lo = self.line_offset
        cols = {TIME: self.t, CURRENT: self.current}
        if self.omega_motor is not None:
            cols[OMEGA_MOTOR] = self.omega_motor
        if self.omega_wheel is not None:
            cols[OMEGA_WHEEL] = self.omega_wheel
        check_columns(tuple(cols))
        n = None
        for name, values in cols.items():
            a = np.array(values, dtype=float, copy=True).reshape(-1)
            if n is None:
                n = a.size
                if n == 0:
                    raise fail("the log has no data rows")
            elif a.size != n:
                raise fail(f"has {a.size} values but {TIME} has {n}", column=name)
            bad = _first_bad(~np.isfinite(a))
            if bad is not None:
                raise fail(
                    f"{float(a[bad])!r} is not a finite number",
                    row=bad + 1,
                    column=name,
                    line_offset=lo,
                )
            a.setflags(write=False)
            object.__setattr__(
                self,
                {
                    TIME: "t",
                    CURRENT: "current",
                    OMEGA_MOTOR: "omega_motor",
                    OMEGA_WHEEL: "omega_wheel",
                }[name],
                a,
            )
        bad = _first_bad(np.diff(self.t) <= 0.0)
        if bad is not None:
            raise fail(
                f"time {float(self.t[bad + 1])!r} s is not after the previous row's "
                f"{float(self.t[bad])!r} s (time must increase strictly)",
                row=bad + 2,
                column=TIME,
                line_offset=lo,
            )
        bad = _first_bad(self.current < 0.0)
        if bad is not None:
            raise fail(
                f"current {float(self.current[bad])!r} A is negative; it must be in [0, inf) A "
                "(the model assumes no motion reversal)",
                row=bad + 1,
                column=CURRENT,
                line_offset=lo,
            )

    # --- views --------------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of rows."""
        return int(self.t.size)

    @property
    def columns(self) -> tuple[str, ...]:
        """The columns this log holds, in :data:`COLUMNS` order."""
        out = [TIME, CURRENT]
        if self.omega_motor is not None:
            out.append(OMEGA_MOTOR)
        if self.omega_wheel is not None:
            out.append(OMEGA_WHEEL)
        return tuple(out)

    @property
    def duration(self) -> float:
        """Time from the first to the last row [s]."""
        return float(self.t[-1] - self.t[0])

    def speeds(self) -> Array:
        """``(ω1, ω2)`` as an (n, 2) array [rad/s]; NaN in a column the log lacks."""
        nan = np.full(self.n, math.nan)
        w1 = nan if self.omega_motor is None else self.omega_motor
        w2 = nan if self.omega_wheel is None else self.omega_wheel
        return np.column_stack([w1, w2])

    def table(self) -> dict[str, Array]:
        """Column name → values, for writers."""
        out = {TIME: self.t, CURRENT: self.current}
        if self.omega_motor is not None:
            out[OMEGA_MOTOR] = self.omega_motor
        if self.omega_wheel is not None:
            out[OMEGA_WHEEL] = self.omega_wheel
        return out

    def window(self, t_start: float, t_stop: float) -> DriveLog:
        """Return the rows with ``t_start <= t <= t_stop`` as a new log.

        Parameters
        ----------
        t_start, t_stop : float
            The window [s], both ends included.
        """
        keep = (self.t >= t_start) & (self.t <= t_stop)
        return DriveLog(
            self.t[keep],
            self.current[keep],
            None if self.omega_motor is None else self.omega_motor[keep],
            None if self.omega_wheel is None else self.omega_wheel[keep],
            source=self.source,
        )


def from_columns(
    columns: Mapping[str, Array], source: str = "<memory>", line_offset: int | None = None
) -> DriveLog:
    """Build a :class:`DriveLog` from a column-name → values mapping (header validated first).

    Parameters
    ----------
    columns : mapping of str to ndarray
        Column name → values, in the column's unit (:data:`COLUMNS`) [s, A, rad/s].
    source : str
        Where the log came from, for messages.
    line_offset : int, optional
        Lines before the first data row in the file (for line numbers in messages).

    Returns
    -------
    DriveLog
        The validated log.
    """
    check_columns(tuple(columns))
    return DriveLog(
        t=columns[TIME],
        current=columns[CURRENT],
        omega_motor=columns.get(OMEGA_MOTOR),
        omega_wheel=columns.get(OMEGA_WHEEL),
        source=source,
        line_offset=line_offset,
    )

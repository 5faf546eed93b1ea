"""Reading and writing drive logs: CSV always, Parquet when pyarrow is installed.

CSV layout (what :func:`write_log` produces and :func:`read_log` expects)::

    # fdlab drive log                      <- optional comment lines, before the header only
    t_s,current_A,omega_motor_rad_s,omega_wheel_rad_s
    0,20,0.31,-0.02
    0.001,20,2.93,0.04
    ...

Columns are named by :mod:`fdlab.data.schema`; either speed column may be left out.
Every defect (an empty or truncated file, a file that is not a log, a bad header, a field
that is not a number, non-finite values, time not increasing, a negative current) raises
:class:`~fdlab.data.schema.LogError` with one line naming the row, its file line and the
column.
"""

from __future__ import annotations

import csv
import io
import os
from pathlib import Path

import numpy as np

from .schema import COLUMNS, DriveLog, LogError, check_columns, fail, from_columns

__all__ = [
    "FORMATS",
    "EXAMPLE_LOG",
    "example_log",
    "read_log",
    "write_log",
    "parquet_available",
    "log_format",
]

FORMATS = ("csv", "parquet")
_PARQUET_MAGIC = b"PAR1"
_MAX_HEADER_BYTES = 4096
EXAMPLE_LOG = Path(__file__).with_name("example") / "drive_log.csv"
"""A small shipped log (1.1 MB, 12 h of a square duty cycle; see example/README.md)."""


def parquet_available() -> bool:
    """Tell whether pyarrow (needed for Parquet) can be imported."""
    try:
        import pyarrow.parquet  # noqa: F401
    except ImportError:
        return False
    return True


def log_format(path: str | os.PathLike[str]) -> str:
    """``"parquet"`` for ``.parquet``/``.pq`` names or Parquet content, else ``"csv"``.

    Parameters
    ----------
    path : str or path-like
        The log file (its content is read only when the name does not tell).

    Returns
    -------
    str
        ``"parquet"`` or ``"csv"``.

    Examples
    --------
    >>> log_format("unit7.parquet"), log_format("does-not-exist.csv")
    ('parquet', 'csv')
    """
    p = Path(path)
    if p.suffix.lower() in (".parquet", ".pq"):
        return "parquet"
    try:
        with open(p, "rb") as fh:
            if fh.read(4) == _PARQUET_MAGIC:
                return "parquet"
    except OSError:
        pass
    return "csv"


def _text(path: Path) -> str:
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise LogError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise LogError(f"{path}: is a directory, not a drive log") from None
    except OSError as exc:
        raise LogError(f"{path}: cannot be read ({exc.strerror})") from None
    if b"\x00" in raw[:_MAX_HEADER_BYTES]:
        raise LogError(f"{path}: not a drive log (binary content; expected CSV text)")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise LogError(
            f"{path}: not a drive log (not UTF-8 text at byte {exc.start}; expected CSV)"
        ) from None


def _header(lines: list[str], path: Path) -> int:
    """Index of the header line (after leading comments and blank lines)."""
    for k, line in enumerate(lines):
        s = line.strip()
        if s and not s.startswith("#"):
            return k
    raise LogError(f"{path}: empty file: no header and no data rows")


def _not_a_log(path: Path, names: list[str]) -> LogError:
    shown = ",".join(names)[:60]
    return LogError(
        f"{path}: not a drive log: line 1 of the table must be a header naming "
        f"{', '.join(COLUMNS[:2])} and a speed column, got {shown!r}"
    )


def _scan(body: list[str], n_fields: int, names: tuple[str, ...], offset: int) -> None:
    """Find the first malformed row of a CSV body and raise its one-line error."""
    last = len(body)
    for k, fields in enumerate(csv.reader(body), start=1):
        if not fields or all(not f.strip() for f in fields):
            if k == last:
                continue
            raise fail("empty row inside the table", row=k, line_offset=offset)
        if len(fields) != n_fields:
            truncated = k == last and len(fields) < n_fields
            what = (
                f"truncated: {len(fields)} of {n_fields} fields (the file ends mid-row)"
                if truncated
                else f"has {len(fields)} fields, the header has {n_fields}"
            )
            raise fail(what, row=k, line_offset=offset)
        for name, text in zip(names, fields, strict=True):
            try:
                float(text)
            except ValueError:
                raise fail(
                    f"{text.strip()!r} is not a number", row=k, column=name, line_offset=offset
                ) from None
    raise LogError("malformed table")  # pragma: no cover - loadtxt and the scan disagree


def _read_csv(path: Path) -> DriveLog:
    text = _text(path)
    lines = text.splitlines()
    h = _header(lines, path)
    names = [n.strip() for n in next(csv.reader([lines[h]]))]
    if not set(names).intersection(COLUMNS):
        raise _not_a_log(path, names)
    try:
        cols = check_columns(names)
    except LogError as exc:
        raise LogError(f"{path}: {exc}") from None
    body = lines[h + 1 :]
    while body and not body[-1].strip():
        body.pop()
    if not body:
        raise LogError(f"{path}: the log has a header but no data rows")
    offset = h + 1  # data row k is file line k + offset
    try:
        data = np.loadtxt(io.StringIO("\n".join(body)), delimiter=",", dtype=float, ndmin=2)
        if data.shape[1] != len(cols):
            raise ValueError
    except ValueError:
        try:
            _scan(body, len(cols), cols, offset)
        except LogError as exc:
            raise LogError(f"{path}: {exc}") from None
        raise
    try:
        return from_columns(
            {name: data[:, j] for j, name in enumerate(cols)}, str(path), line_offset=offset
        )
    except LogError as exc:
        raise LogError(f"{path}: {exc}") from None


def _read_parquet(path: Path) -> DriveLog:
    if not parquet_available():
        raise LogError(f"{path}: reading Parquet needs pyarrow (pip install pyarrow)")
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        table = pq.read_table(path)
    except (pa.ArrowInvalid, OSError) as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise LogError(
            f"{path}: not a readable Parquet log (truncated or corrupt: {first})"
        ) from None
    names = list(table.column_names)
    if not set(names).intersection(COLUMNS):
        raise _not_a_log(path, names)
    try:
        check_columns(names)
        cols = {}
        for name in names:
            col = table.column(name)
            if col.null_count:
                row = int(np.flatnonzero(np.asarray(col.is_null()))[0]) + 1
                raise fail("empty (null) value", row=row, column=name)
            try:
                cols[name] = np.asarray(col.to_numpy(), dtype=float)
            except (TypeError, ValueError):
                raise fail(f"has type {col.type}, not numbers", column=name) from None
        return from_columns(cols, str(path))
    except LogError as exc:
        raise LogError(f"{path}: {exc}") from None


def read_log(path: str | os.PathLike[str]) -> DriveLog:
    """Read and validate a drive log (CSV, or Parquet by extension or content).

    Parameters
    ----------
    path : path-like
        The file.

    Returns
    -------
    DriveLog

    Raises
    ------
    LogError
        One line naming the file, the row (and file line) and the column.
    """
    p = Path(path)
    return _read_parquet(p) if log_format(p) == "parquet" else _read_csv(p)


def example_log() -> DriveLog:
    """Read and validate the shipped example log (:data:`EXAMPLE_LOG`)."""
    return read_log(EXAMPLE_LOG)


def write_log(log: DriveLog, path: str | os.PathLike[str], *, comment: str | None = None) -> Path:
    """Write ``log`` as CSV or Parquet (``.parquet``).

    CSV keeps 12 significant digits of time (1 µs at 10⁶ s) and 9 of the readings.

    Parameters
    ----------
    log : DriveLog
    path : path-like
        ``*.parquet`` / ``*.pq`` writes Parquet (needs pyarrow), anything else CSV.
    comment : str, optional
        CSV only: comment lines (``# ...``) written before the header.

    Returns
    -------
    pathlib.Path
    """
    p = Path(path)
    table = log.table()
    if p.suffix.lower() in (".parquet", ".pq"):
        if not parquet_available():
            raise ValueError("writing Parquet needs pyarrow (pip install pyarrow)")
        import pyarrow as pa
        import pyarrow.parquet as pq

        pq.write_table(pa.table({k: np.asarray(v) for k, v in table.items()}), p)
        return p
    data = np.column_stack(list(table.values()))
    with open(p, "w", encoding="utf-8", newline="\n") as fh:
        for line in (comment or "").splitlines():
            fh.write(f"# {line}\n")
        fh.write(",".join(table) + "\n")
        np.savetxt(fh, data, delimiter=",", fmt=["%.12g"] + ["%.9g"] * (data.shape[1] - 1))
    return p

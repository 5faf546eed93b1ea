r"""Numbers quoted in prose, checked against the values a computation gives.

A course notebook's readings quote computed figures ("the drive fails at 300.003 h"). Beside
each reading sits a short cell that calls :func:`check_quoted` with the computed values and the
numbers exactly as the text writes them; the call raises when a value, rounded to the precision
the text writes, is not the number written. A model change that makes the text wrong then
fails the notebook's execution instead of leaving stale prose.

Precision is the one written: ``"300.003"`` pins three decimals, ``"0.50"`` two, ``"2.2e6"``
and ``"2.2\cdot10^6"`` two significant digits, and an integer's trailing zeros are not
significant (``"550"`` is 5.5e2, ``"10 000"`` is 1e4; ``"69"`` is exact). Rounding is half-even
on the value's shortest decimal representation.
"""

from __future__ import annotations

import re
from decimal import ROUND_HALF_EVEN, Decimal, InvalidOperation

__all__ = ["check_quoted", "format_as_written", "parse_written"]

_SPACES = re.compile(r"[ \u00a0\u2009\u202f]|\\,")
_SUPERSCRIPT = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺", "0123456789-+")
_SUPERSCRIPT_TAIL = re.compile(r"10([⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺]+)$")
_POWER = re.compile(r"^(?P<mant>[^\\·×]*?)(?:\\cdot|\\times|·|×)?10\^\{?(?P<exp>[+-]?\d+)\}?$")
_PLAIN = re.compile(r"^[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?$")


def parse_written(written: str) -> Decimal:
    r"""Parse the number a text writes, with the precision it writes.

    Parameters
    ----------
    written : str
        A number as printed in prose: ``"300.003"``, ``"−0.05"`` (Unicode minus), ``"10 000"``
        (spaces, thin spaces or LaTeX ``\,`` between digit groups), ``"2.1e-4"``,
        ``"2.2\cdot10^6"``, ``"3·10^7"``, ``"10^{-5}"``, ``"1.818·10⁻⁶"``.

    Returns
    -------
    Decimal
        The number; its exponent is the precision the text writes (an integer's trailing
        zeros removed, so ``"550"`` gives ``Decimal("5.5E+2")``).

    Raises
    ------
    ValueError
        If ``written`` is not a number in one of these forms.
    """
    if not isinstance(written, str):
        raise ValueError(f"written must be the number as a string, got {type(written).__name__}")
    text = _SPACES.sub("", written.strip()).replace("\u2212", "-")
    text = _SUPERSCRIPT_TAIL.sub(lambda m: "10^{" + m.group(1).translate(_SUPERSCRIPT) + "}", text)
    power = _POWER.match(text)
    if power and power.group("mant") in ("", "+", "-"):
        text = f"{power.group('mant')}1e{power.group('exp')}"
    elif power:
        text = f"{power.group('mant')}e{power.group('exp')}"
    if not _PLAIN.match(text):
        raise ValueError(f"written must be a number such as '300.003' or '2.2e6', got {written!r}")
    try:
        number = Decimal(text)
    except InvalidOperation:  # pragma: no cover - the pattern above admits only numbers
        raise ValueError(f"written must be a number, got {written!r}") from None
    mantissa = text.lower().split("e")[0]
    if "." not in mantissa and number != 0:
        number = number.normalize()  # trailing zeros of an integer are not significant
    return number


def _rounded(value: float, like: Decimal) -> Decimal:
    exponent = like.as_tuple().exponent
    assert isinstance(exponent, int)
    return Decimal(repr(float(value))).quantize(Decimal(1).scaleb(exponent), ROUND_HALF_EVEN)


def format_as_written(value: float, written: str) -> str:
    """``value`` rounded to the precision of ``written`` (what the text should say).

    Parameters
    ----------
    value : float
        The computed value, in the unit the text uses.
    written : str
        The number as the text writes it (see :func:`parse_written`).

    Returns
    -------
    str
        The rounded value in plain decimal or scientific notation, e.g. ``"300.104"``,
        ``"2.3E+6"``.
    """
    return str(_rounded(_finite(value), parse_written(written)))


def _finite(value: object) -> float:
    if isinstance(value, str | bytes):
        raise ValueError(f"value must be a real number, not the string {value!r}")
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"value must be a real number, got {value!r}") from None
    if number != number or number in (float("inf"), float("-inf")):
        raise ValueError(f"value must be finite, got {number}")
    return number


def check_quoted(*pairs: tuple[float, str]) -> None:
    r"""Check that each computed value is the number the text writes, at its precision.

    Parameters
    ----------
    *pairs : tuple of (float, str)
        ``(computed value, number as written in the text)``; the value in the text's unit
        (multiply a fraction by 100 for a percentage, divide seconds by 3600 for hours).

    Raises
    ------
    AssertionError
        Listing every value that does not round to the number written, with what the text
        should say instead.
    ValueError
        If a pair is malformed (a written number that does not parse, a non-finite value).

    Examples
    --------
    >>> check_quoted((300.0031, "300.003"), (2.19e6, "2.2\\cdot10^6"), (548, "550"))
    """
    wrong = []
    for pair in pairs:
        if not (isinstance(pair, tuple) and len(pair) == 2):
            raise ValueError(f"each pair must be (value, written), got {pair!r}")
        value, written = _finite(pair[0]), pair[1]
        if _rounded(value, parse_written(written)) != parse_written(written):
            wrong.append(
                f"the text says {written}, the computation gives {value!r} "
                f"(write {format_as_written(value, written)})"
            )
    if wrong:
        raise AssertionError("; ".join(wrong))

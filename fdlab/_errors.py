"""The one exception type of bad input, and the rule the command line applies to errors.

Standard library only, so that :mod:`fdlab.cli` can catch :class:`InputError` without
importing numpy. Every validation in fdlab raises :class:`InputError` (a ``ValueError``, so
``except ValueError`` keeps working): a negative inertia, a NaN, an unknown name, a
folder that cannot be written. Anything else that goes wrong is a bug of fdlab or of a
library it calls, and must keep its traceback.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["InputError", "is_input_error"]

_PACKAGE = Path(__file__).resolve().parent


class InputError(ValueError):
    """Bad input: a one-line message naming the field and the allowed range.

    The command line prints it as ``fdlab <command>: error: <message>`` and exits with
    code 2 (no traceback).

    Examples
    --------
    >>> err = InputError("J1 must be finite and in (0, inf), got -1")
    >>> isinstance(err, ValueError)
    True
    """


def is_input_error(exc: BaseException) -> bool:
    """Whether the command line should report ``exc`` as bad input (one line, exit 2).

    The rule: an :class:`InputError` is bad input. So, for now, is a plain ``ValueError``
    raised by fdlab's own code (the innermost frame of its traceback is a file of the
    fdlab package), since some modules still validate with a plain ``ValueError``. A
    ``ValueError`` raised inside numpy, scipy, python-control, filterpy or the standard
    library is an internal error (e.g. arrays of the wrong shape reaching numpy) and is
    not bad input: the command line lets its traceback through.

    Parameters
    ----------
    exc : BaseException
        The exception a command raised.

    Returns
    -------
    bool
        True for bad input.

    Examples
    --------
    >>> is_input_error(InputError("dbar must be in [0, 0.999], got 2.0"))
    True
    >>> is_input_error(TypeError("unsupported operand"))
    False
    """
    if isinstance(exc, InputError):
        return True
    if not isinstance(exc, ValueError) or exc.__traceback__ is None:
        return False
    tb = exc.__traceback__
    while tb.tb_next is not None:
        tb = tb.tb_next
    origin = Path(tb.tb_frame.f_code.co_filename).resolve()
    return origin.is_relative_to(_PACKAGE)

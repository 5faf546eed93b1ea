"""Docstring text that several functions share: one description, many signatures.

Functions that take the same arguments with the same meaning (the state of the drive, a
controller and its plant, a start-up scenario) describe them once: a line ``{name}`` alone
in a docstring stands for the block ``name`` given to :func:`fill_doc`, indented as the
line is. ``inspect.getdoc``, ``help()``, numpydoc and the documentation site see the filled
text. Standard library only.
"""

from __future__ import annotations

import re
import textwrap
from collections.abc import Callable
from typing import TypeVar

__all__ = [
    "fill_doc",
    "PARAMETERS",
    "ENTRIES",
    "doc",
    "LINEAR_ENTRIES",
    "linear_doc",
    "LOOP_ENTRIES",
    "loop_doc",
]

_T = TypeVar("_T")
_SLOT = re.compile(r"^(?P<indent>[ \t]*)\{(?P<names>\w+(?: \w+)*)\}[ \t]*$", re.MULTILINE)


def fill_doc(**blocks: str | tuple[str, ...]) -> Callable[[_T], _T]:
    """Replace each line ``{name}`` of the decorated object's docstring by ``blocks[name]``.

    A line ``{a b c}`` stands for the blocks ``a``, ``b`` and ``c`` one after the other
    (e.g. three parameters that several functions take in that order).

    Parameters
    ----------
    **blocks : str or tuple of str
        The shared text per slot name (dedented; re-indented to the slot's indentation); a
        tuple is its parts one after the other (e.g. a section header and entries).

    Returns
    -------
    callable
        A decorator that fills the docstring in place and returns the object unchanged.

    Raises
    ------
    KeyError
        A slot has no block (at import time, so that a typo cannot reach the docs).

    Examples
    --------
    >>> shared = '''
    ... x : float
    ...     Abscissa [m].
    ... '''
    >>> @fill_doc(x=shared)
    ... def f(x):
    ...     '''Double ``x``.
    ...
    ...     Parameters
    ...     ----------
    ...     {x}
    ...     '''
    >>> print(f.__doc__.splitlines()[4])
        x : float
    """
    texts = {
        name: "\n".join(
            textwrap.dedent(part).strip("\n") for part in ((t,) if isinstance(t, str) else t)
        )
        for name, t in blocks.items()
    }

    def slot(match: re.Match[str]) -> str:
        names = match["names"].split()
        for name in names:
            if name not in texts:
                raise KeyError(f"docstring slot {{{name}}} has no block (known: {sorted(texts)})")
        return textwrap.indent("\n".join(texts[n] for n in names), match["indent"])

    def decorate(obj: _T) -> _T:
        doc = obj.__doc__
        if doc:  # None under python -OO
            obj.__doc__ = _SLOT.sub(slot, doc)
        return obj

    return decorate


# entries shared by the top-level modules (analysis, experiments) and the figures
ENTRIES = {
    "params": """
        params : DriveParams
            Table 3 and the wear law.
    """,
    "which": """
        which : {"nees", "nis"}
            The normalised square.
    """,
    "probability": """
        probability : float
            Probability of the band [–].
    """,
    "sample_instants": """
        t : ndarray, shape (n,)
            Sample instants [s].
    """,
    "instants": """
        t : array_like, shape (n,)
            Instants [s].
    """,
    "eol": """
        eol : float
            True end of life [s].
    """,
    "study": """
        study : StartupStudy
            The Monte Carlo study.
    """,
    "result": """
        result : SimulationResult
            The trajectory.
    """,
    "schedule": """
        schedule : Schedule
            The current I(t) [A].
    """,
    "t_end": """
        t_end : float
            End of the integration [s], > 0.
    """,
    "threshold": """
        threshold : float
            Failure at D̄ = threshold (eq. 22) [–], in (0, 1).
    """,
}

PARAMETERS = "Parameters\n----------"

doc = fill_doc(
    **ENTRIES,
    # whole sections: the arguments of the consistency bands of fdlab.experiments.FilterRuns
    which_section=(PARAMETERS, ENTRIES["which"]),
    band_section=(PARAMETERS, ENTRIES["which"], ENTRIES["probability"]),
)


# fdlab.linear: a line ``{current dbar params}`` stands for those entries
LINEAR_ENTRIES = {
    "params": """
        params : DriveParams
            Table 3 and the wear law.
    """,
    "current": """
        current : float
            Motor current I [A].
    """,
    "current_on": """
        current : float
            Motor current I [A], ≥ 0.
    """,
    "current_short": """
        current : float
            I [A].
    """,
    "dbar_range": """
        dbar : float
            Normalised deterioration D̄ [–] in [0, 0.999].
    """,
    "dbar": """
        dbar : float
            D̄ [–].
    """,
    "dbar_operating": """
        dbar : float
            Operating D̄ [–].
    """,
    "dbars": """
        dbars : array_like
            D̄ of each point [–].
    """,
    "output": """
        output : {"omega_motor", "omega_wheel", "v2", "slip_speed"}
            The channel's output.
    """,
    "name": """
        name : str
            The system's python-control name.
    """,
}

# the arguments and result of the Gramians at one (I, D̄)
_GRAMIAN_AT = (
    PARAMETERS,
    LINEAR_ENTRIES["current"],
    LINEAR_ENTRIES["dbar"],
    LINEAR_ENTRIES["params"],
    """
    **kw
        ``window`` and ``sensors`` of :func:`observability_gramian`.

    Returns
    -------
    Gramian
    """,
)


linear_doc = fill_doc(**LINEAR_ENTRIES, gramian_at=_GRAMIAN_AT)

# fdlab.loop: a line ``{ctrl dbar params}`` stands for those entries
LOOP_ENTRIES = {
    "params": """
        params : DriveParams
            The drive (Table 3).
    """,
    "ctrl": """
        ctrl : PIController
            The controller.
    """,
    "speed_ctrl": """
        ctrl : PIController
            The speed controller.
    """,
    "usage": """
        usage : Schedule
            An on/off current (see :func:`fdlab.loop.closed_loop_life`).
    """,
    "policy": """
        policy : AdaptivePolicy
            The adaptation.
    """,
    "feedback": """
        feedback : {"true", "estimated"}
            The D̄ the adaptation uses.
    """,
    "dt": """
        dt : float
            Controller sample interval [s].
    """,
    "dbar": """
        dbar : float
            Normalised deterioration D̄ [–] of the plant.
    """,
    "dbar_clipped": """
        dbar : float
            Normalised deterioration D̄ [–] (clipped to [0, 1]).
    """,
    "threshold": """
        threshold : float
            Failure at D̄ ≥ threshold [–].
    """,
    "scenario": """
        scenario : {"paper-square", "external"}
            The usage (:func:`control_usage`).
    """,
    "d_fail": """
        d_fail : float
            Deterioration at failure [–]; the stage stops there.
    """,
    "event_currents": """
        i_low, i_high : float
            Current limits during and around the event [A].
    """,
    "windup_mode": """
        mode : {"back-calculation", "conditional", "none"}
            The anti-windup mode, a key of ``records``.
    """,
}

loop_doc = fill_doc(**LOOP_ENTRIES)

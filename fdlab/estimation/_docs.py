"""Parameter descriptions several estimation functions share, written once.

:data:`shared_parameters` (:func:`fdlab._docs.fill_doc` over :data:`BLOCKS`) replaces a
``{name}`` line of a docstring by the block of that name, so the numpydoc text that
numpydoc, Sphinx and ``help`` read is whole.
"""

from __future__ import annotations

from .._docs import fill_doc

BLOCKS = {
    "sample_parameters": """
        states : array_like, shape (3,) or (n, 3)
            State(s) at ``t_k``: ``(ω1, ω2, D)`` [rad/s, rad/s, –] or ``(ω1, ω2, α)`` [rad/s,
            rad/s, N·s/m] (see :func:`rhs`).
        current : float
            Motor current held on ``[t_k, t_k + dt)`` [A].
        dt : float
            Sample interval [s].
        formulation : {"known", "unknown"}
            Meaning of the third state.
        params : DriveParams
            Drive and wear law.
        substeps : int, optional
            RK4 sub-steps; default ``ceil(dt / RK4_MAX_STEP)``.
    """,
    "filter_parameters": """
        kind : {"ekf", "ukf"}
            The filter.
        formulation : {"known", "unknown"}
            Its formulation.
    """,
}

shared_parameters = fill_doc(**BLOCKS)
"""Decorator filling the ``{sample_parameters}`` and ``{filter_parameters}`` lines."""

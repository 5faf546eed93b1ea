"""The paper (Rodriguez, Martinez & Bérenguer, ESREL 2016): scenarios, claims, reproduction.

* :mod:`~fdlab.paper.claims` — the deterministic scenarios of Figs. 5–11 and the claims;
* :mod:`~fdlab.paper.montecarlo` — Figs. 12–13 and independent estimates of their moments;
* :mod:`~fdlab.paper.report` — :func:`reproduce`: figures, ``numbers.json``, ``report.md``.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)

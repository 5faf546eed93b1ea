"""Reliability: random units and usage, Monte Carlo lives, failure statistics, RUL.

* :mod:`~fdlab.reliability.sampling` — what varies between units (Section 2.4);
* :mod:`~fdlab.reliability.montecarlo` — the executor-agnostic Monte Carlo runner;
* :mod:`~fdlab.reliability.stats` — failure-time statistics and reliability curves;
* :mod:`~fdlab.reliability.rul` — RUL distributions and the wear-law estimator;
* :mod:`~fdlab.reliability.metrics` — α-λ accuracy, prognostic horizon, relative accuracy;
* :mod:`~fdlab.reliability.study` — :func:`run_rul`, RUL along a tracked life.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)

"""The drive as a python-control system: linearization, responses, observability.

* :mod:`~fdlab.linear.system` — :func:`drive_system`, operating points, :func:`linearize_at`,
  pole migration along the wear path;
* :mod:`~fdlab.linear.response` — frequency and step summaries, linear against nonlinear;
* :mod:`~fdlab.linear.observability` — local observability of D from the two speeds,
  Gramians and the Cramér–Rao bound.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)

"""Many lives at once: the vectorised full model and the two-time-scale reduced model.

* :mod:`~fdlab.fleet.lives` — :func:`full_lives`: the full model (eqs. 4, 5, 14, 15)
  for a fleet of units with exact exponential steps at frozen α;
* :mod:`~fdlab.fleet.reduced` — :func:`reduced_lives`: quasi-steady wear plus tabulated
  sharp-stage increments, in closed form per cycle;
* :mod:`~fdlab.fleet.batch` — :func:`reduced_fleet`: the reduced model for millions of
  lives of a study, drawn and integrated in chunks (failure times only);
* :mod:`~fdlab.fleet.propagator` — the one exact frozen-α propagator both rest on (the
  full model's steps, the sharp-stage table's slow mode, the sampled closed loop).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)

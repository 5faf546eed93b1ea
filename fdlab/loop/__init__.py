"""The reliability-adaptive PI speed loop (not python-control's ``control``).

* :mod:`~fdlab.loop.pi` — :class:`PIController` and its design on the linear plant;
* :mod:`~fdlab.loop.policy` — :class:`AdaptivePolicy` and every preset;
* :mod:`~fdlab.loop.stages` — the engine: sampled sharp stages, quasi-steady smooth stages;
* :mod:`~fdlab.loop.life` — closed- and open-loop lives, estimator feedback;
* :mod:`~fdlab.loop.studies` — windup, comparison, Pareto front, random usage.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)

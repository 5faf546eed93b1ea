"""The reliability-adaptive PI speed loop (not python-control's ``control``).

* :mod:`~fdlab.loop.pi` — :class:`PIController` and its design on the linear plant;
* :mod:`~fdlab.loop.policy` — :class:`AdaptivePolicy` and every preset (:data:`PRESETS`);
* :mod:`~fdlab.loop.noise` — the encoders as the loop reads them, the wear their noise adds;
* :mod:`~fdlab.loop.stages` — the engine: sampled sharp stages, quasi-steady smooth stages;
* :mod:`~fdlab.loop.life` — closed- and open-loop lives (:class:`LifeResult`), estimator
  feedback;
* :mod:`~fdlab.loop.comparison` — open against closed loop, and what ``fdlab control``
  computes (:func:`control_study`);
* :mod:`~fdlab.loop.studies` — windup, Pareto front, random usage.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)

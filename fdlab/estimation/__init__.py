"""Estimating α, D and D̄ from the encoder speeds (filterpy EKF/UKF and the eq. 24 baseline).

* :mod:`~fdlab.estimation.sensors` — the encoders (:class:`EncoderSpec`, :data:`DEFAULT_SENSORS`);
* :mod:`~fdlab.estimation.process` — the process model: sampled transition, exact Jacobian;
* :mod:`~fdlab.estimation.filters` — :class:`FilterConfig`, :class:`DriveEstimator`;
* :mod:`~fdlab.estimation.baseline` — the paper's least squares (:func:`direct_alpha`);
* :mod:`~fdlab.estimation.consistency` — NEES, NIS and their χ² bounds;
* :mod:`~fdlab.estimation.track` — :class:`TrackResult`, what a filtered run records;
* :mod:`~fdlab.estimation.startup` — the start-up scenario and its Monte Carlo study;
* :mod:`~fdlab.estimation.life` — whole-life tracking under a duty cycle.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)

"""Bring your own data: drive logs in and out, identification, smoothing and RUL of a unit.

Modules: :mod:`~fdlab.data.schema` (columns, :class:`DriveLog`, validation),
:mod:`~fdlab.data.io` (CSV/Parquet reading and writing), :mod:`~fdlab.data.synth` (logs
from any scenario through the sensor model), :mod:`~fdlab.data.segments` (switches,
start-up windows, noise level), :mod:`~fdlab.data.identify` (the wear law the speeds can
identify), :mod:`~fdlab.data.smoothing` (filter + RTS smoother over a whole log),
:mod:`~fdlab.data.prognosis` (RUL of the logged unit), :mod:`~fdlab.data.mechanics`
(the wheel inertia from the coast-downs).

Every name loads on first use (``lazy_loader``; the names are listed in ``__init__.pyi``),
so ``fd.data.read_log`` costs only what it touches.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)

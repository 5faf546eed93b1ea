"""Bring your own data: drive logs in and out, identification, smoothing and RUL of a unit.

Modules: :mod:`~fdlab.data.schema` (columns, :class:`DriveLog`, validation),
:mod:`~fdlab.data.io` (CSV/Parquet reading and writing), :mod:`~fdlab.data.synth` (logs
from any scenario through the sensor model), :mod:`~fdlab.data.segments` (switches,
start-up windows, noise level), :mod:`~fdlab.data.identify` (the wear law the speeds can
identify), :mod:`~fdlab.data.smoothing` (filter + RTS smoother over a whole log),
:mod:`~fdlab.data.prognosis` (RUL of the logged unit), :mod:`~fdlab.data.mechanics`
(the wheel inertia from the coast-downs).

Submodules load on first attribute access, so ``import fdlab.data`` is cheap.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "DriveLog": "schema",
    "LogError": "schema",
    "COLUMNS": "schema",
    "read_log": "io",
    "write_log": "io",
    "synthesize_log": "synth",
    "LogSampling": "synth",
    "SyntheticLog": "synth",
    "fit_log": "identify",
    "WearLawFit": "identify",
    "smooth_log": "smoothing",
    "SmoothedHistory": "smoothing",
    "log_rul": "prognosis",
    "LogRUL": "prognosis",
    "coast_down": "mechanics",
    "CoastDown": "mechanics",
}
_SUBMODULES = (
    "schema",
    "io",
    "synth",
    "segments",
    "identify",
    "smoothing",
    "prognosis",
    "mechanics",
)

__all__ = sorted(_EXPORTS) + list(_SUBMODULES)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(f"{__name__}.{_EXPORTS[name]}"), name)
    if name in _SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return __all__

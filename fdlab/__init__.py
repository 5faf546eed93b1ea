"""fdlab: deterioration of friction-drive contact surfaces (ESREL 2016 roller-on-tire model).

``import fdlab as fd`` is cheap: every name is loaded on first use (``lazy_loader``; the
names are listed in ``__init__.pyi``). The core is flat — ``fd.simulate(schedule,
fd.PAPER)``, ``fd.DriveParams``, ``fd.inputs.square``, ``fd.model.rhs`` — and the studies
live in domain subpackages: ``fd.fleet`` (many lives at once), ``fd.linear``
(python-control), ``fd.estimation`` (filters), ``fd.reliability`` (Monte Carlo, RUL),
``fd.loop`` (reliability-adaptive control), ``fd.paper`` (the paper's figures and claims),
``fd.data`` (drive logs in and out, identification, RUL of a logged unit), ``fd.analysis``
(energy balance, time scales, quasi-steady life), ``fd.prose`` (numbers quoted in a text,
checked against the computation) and ``fd.plots``.

References
----------
Rodriguez, Martinez & Bérenguer, "Deterioration modelling of contact surfaces for a
friction drive system", ESREL 2016.
"""

from __future__ import annotations

import sys
import types

import lazy_loader as _lazy

from . import _compat

_lazy_getattr, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)


def __getattr__(name: str) -> object:
    if name == "__version__":
        from importlib.metadata import PackageNotFoundError, version

        try:
            value = version("fdlab")
        except PackageNotFoundError:  # pragma: no cover - running from an uninstalled tree
            value = "0+unknown"
        globals()["__version__"] = value
        return value
    try:
        return _lazy_getattr(name)
    except AttributeError:
        if name not in _compat.TOP_LEVEL:
            raise
    import importlib  # an old module path, e.g. fdlab.course: import it (it warns)

    return importlib.import_module(f"{__name__}.{name}")


class _Package(types.ModuleType):
    """Keeps ``fdlab.simulate`` the function when the old module path is imported."""

    def __setattr__(self, name: str, value: object) -> None:
        if name in _compat.SHADOWED and isinstance(value, types.ModuleType):
            return  # the import system binding the deprecated module fdlab.simulate
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
_compat.install()

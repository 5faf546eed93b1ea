"""Old module paths, kept working for one release: one table, one import hook.

The flat modules of fdlab 0.1 moved into domain subpackages. Importing an old path
(``import fdlab.closedloop``, ``from fdlab.lockstep import lives``) still works: a
meta-path finder (appended last, so it only sees names no real module has) builds a small
proxy module that emits one :class:`DeprecationWarning` naming the new path and resolves
every attribute to the new object (``fdlab.closedloop.closed_loop_life is
fdlab.loop.closed_loop_life``). Names that were renamed or replaced are listed per module.

``fdlab.simulate`` is now the simulator *function*; ``from fdlab.simulate import
simulate`` keeps working through the proxy, but ``import fdlab.simulate`` no longer
gives a module at ``fdlab.simulate`` (see docs/changelog.md).

Standard library only: this module is imported by ``import fdlab``.
"""

from __future__ import annotations

import importlib
import sys
import types
import warnings
from importlib.machinery import ModuleSpec
from typing import TYPE_CHECKING, cast

if TYPE_CHECKING:  # pragma: no cover - annotations only (this module stays stdlib-only)
    from importlib.abc import Loader
    from types import FrameType

    import numpy as np
    from numpy.typing import ArrayLike, NDArray

    from ._choices import UsageKind
    from .inputs import CycleSource
    from .params import DriveParams

__all__ = [
    "TABLE",
    "TOP_LEVEL",
    "SHADOWED",
    "install",
    "resolve",
    "course_quasi_steady_rate",
    "reduced_quasi_steady_rate",
    "lockstep_cycle_source",
    "prognosis_usage",
]

TABLE: dict[str, tuple[str, dict[str, str]]] = {
    "fdlab.simulate": ("fdlab.simulation", {}),
    "fdlab.course": (
        "fdlab.analysis",
        {"quasi_steady_rate": "fdlab._compat:course_quasi_steady_rate"},
    ),
    "fdlab.lockstep": (
        "fdlab.fleet.lives",
        {
            "lives": "fdlab.fleet.lives:full_lives",
            "SquareCycles": "fdlab.inputs:DutyCycle",
            "cycle_source": "fdlab._compat:lockstep_cycle_source",
        },
    ),
    "fdlab.reduced": (
        "fdlab.fleet.reduced",
        {
            "lives": "fdlab.fleet.reduced:reduced_lives",
            "quasi_steady_rate": "fdlab._compat:reduced_quasi_steady_rate",
        },
    ),
    "fdlab.observability": (
        "fdlab.linear.observability",
        {
            "SAMPLE_RATE_HZ": "fdlab.estimation.sensors:DEFAULT_SENSORS.rate",
            "SIGMA_OMEGA_MOTOR": "fdlab.estimation.sensors:DEFAULT_SENSORS.sigma_motor",
            "SIGMA_OMEGA_WHEEL": "fdlab.estimation.sensors:DEFAULT_SENSORS.sigma_wheel",
        },
    ),
    "fdlab.sensors": ("fdlab.estimation.sensors", {}),
    "fdlab.discrete": ("fdlab.estimation.process", {}),
    "fdlab.consistency": ("fdlab.estimation", {}),
    "fdlab.tracking": ("fdlab.estimation", {}),
    "fdlab.sampling": ("fdlab.reliability.sampling", {}),
    "fdlab.montecarlo": ("fdlab.reliability.montecarlo", {}),
    "fdlab.mcstats": ("fdlab.reliability.stats", {}),
    "fdlab.prognosis": (
        "fdlab.reliability",
        {
            "Usage": "fdlab._compat:prognosis_usage",
            "FIG10_USAGE": "fdlab.inputs:FIG10",
            "USAGES": "fdlab._choices:USAGES",
        },
    ),
    "fdlab.rul": ("fdlab.reliability.study", {}),
    "fdlab.controller": ("fdlab.loop", {}),
    "fdlab.closedloop": (
        "fdlab.loop",
        {
            "compare": "fdlab.loop.comparison:compare_lives",
            "comparison": "fdlab.loop.comparison:LoopComparison",
        },
    ),
    "fdlab.mcpaper": ("fdlab.paper", {"summary": "fdlab.reliability.stats:summary"}),
    "fdlab.plots.series": ("fdlab.plots.analysis", {}),
}
"""Old module → (new module or subpackage, {old name: "module:new.name"} for names that
were renamed or replaced; the adapters below stand in for the few whose call changed)."""

TOP_LEVEL = frozenset(old.split(".")[1] for old in TABLE if old.count(".") == 1)
"""Old module names directly under ``fdlab`` (``fdlab.course`` …)."""
SHADOWED = frozenset({"simulate"})
"""Old module names that are now other public objects of ``fdlab``."""


def resolve(old_module: str, name: str) -> object:
    """Return the new object behind ``old_module.name`` (AttributeError if there is none)."""
    new_module, renamed = TABLE[old_module]
    target = renamed.get(name)
    if target is not None:
        module, _, path = target.partition(":")
        obj: object = importlib.import_module(module)
        for attr in path.split("."):
            obj = getattr(obj, attr)
        return obj
    try:
        return getattr(importlib.import_module(new_module), name)
    except AttributeError:
        raise AttributeError(
            f"module {old_module!r} (deprecated, now {new_module!r}) has no attribute {name!r}"
        ) from None


class _OldModule(types.ModuleType):
    """A deprecated module path: every attribute comes from its new home."""

    def __getattr__(self, name: str) -> object:
        if name == "__all__":  # `from old import *`: what the new home exports
            return self.__dir__()
        if name.startswith("__"):
            raise AttributeError(name)
        return resolve(self.__name__, name)

    def __dir__(self) -> list[str]:
        new_module, renamed = TABLE[self.__name__]
        names = getattr(importlib.import_module(new_module), "__all__", [])
        return sorted(set(names) | set(renamed))


_OWN_FRAMES = frozenset(
    {__file__, importlib.__file__, __file__.replace("_compat.py", "__init__.py")}
)
"""Files between the import statement and the warning (this hook, importlib, fdlab)."""


def _caller_stacklevel() -> int:
    """``stacklevel`` that points the warning at the code doing the import.

    Counts like :func:`warnings.warn`, which skips the import system's own frames.
    """
    frame: FrameType | None = sys._getframe(2)  # the caller of exec_module
    level = 2
    while frame is not None:
        name = frame.f_code.co_filename
        internal = "importlib" in name and "_bootstrap" in name
        if not internal:
            if name not in _OWN_FRAMES:
                return level
            level += 1
        frame = frame.f_back
    return 2  # pragma: no cover


class _Finder:
    """Meta-path finder and loader for the paths in :data:`TABLE`."""

    def find_spec(
        self, fullname: str, _path: object = None, _target: object = None
    ) -> ModuleSpec | None:
        return ModuleSpec(fullname, cast("Loader", self)) if fullname in TABLE else None

    def create_module(self, spec: ModuleSpec) -> types.ModuleType:
        new_module, _ = TABLE[spec.name]
        return _OldModule(spec.name, f"Deprecated alias of {new_module}.")

    def exec_module(self, module: types.ModuleType) -> None:
        new_module, renamed = TABLE[module.__name__]
        note = "".join(f"; {old} is now {new.replace(':', '.')}" for old, new in renamed.items())
        warnings.warn(
            f"{module.__name__} is deprecated and will be removed in the next release; "
            f"import from {new_module} (or use `import fdlab as fd`){note}",
            DeprecationWarning,
            stacklevel=_caller_stacklevel(),
        )


_FINDER = _Finder()


def install() -> None:
    """Append the finder to ``sys.meta_path`` (once)."""
    if _FINDER not in sys.meta_path:
        sys.meta_path.append(_FINDER)


# --- stand-ins for the old names whose call changed (deprecated with their module) -----
def course_quasi_steady_rate(
    deterioration: ArrayLike, current: float, params: DriveParams | None = None
) -> NDArray[np.float64] | float:
    """``fdlab.course.quasi_steady_rate(D, I, params)``: the slow-manifold rate at α(D) [1/s].

    Now ``fdlab.model.quasi_steady_wear_rate(I, params.alpha(D), params)``.
    """
    import numpy as np

    from .inputs import check_current
    from .model import quasi_steady_wear_rate
    from .params import PAPER

    p = PAPER if params is None else params
    out = np.asarray(
        quasi_steady_wear_rate(check_current("current", current), p.alpha(deterioration), p)
    )
    return float(out) if out.ndim == 0 else out


def reduced_quasi_steady_rate(
    alpha: ArrayLike, current: ArrayLike, params: DriveParams
) -> NDArray[np.float64]:
    """Stand in for ``fdlab.reduced.quasi_steady_rate(α, I, params)``.

    Now ``fdlab.model.quasi_steady_wear_rate(I, α, params)`` (current first).
    """
    from .model import quasi_steady_wear_rate

    return quasi_steady_wear_rate(current, alpha, params)


def lockstep_cycle_source(schedule: object) -> tuple[float, CycleSource] | None:
    """Stand in for ``fdlab.lockstep.cycle_source(s)`` → ``(amplitude, source)``.

    Now ``fdlab.inputs.as_cycle_source(s)``, which returns the source (it has ``amplitude``).
    """
    from .inputs import as_cycle_source

    src = as_cycle_source(schedule)
    return None if src is None else (float(src.amplitude), src)


def prognosis_usage(
    kind: UsageKind = "square",
    amplitude: float = 20.0,
    t_high: float = 10000.0,
    t_low: float = 10.0,
) -> CycleSource:
    """``fdlab.prognosis.Usage(kind, ...)``: now ``fdlab.inputs.usage(kind, ...)``."""
    from .inputs import usage

    return usage(kind, amplitude, t_high, t_low)

"""Interactive explorers for the course: sliders over a figure builder, with a static fallback.

An explorer takes a figure builder ``draw(**values) -> Figure`` (a tested fdlab function) and
one :class:`Slider` per argument. Where ipywidgets can run (Jupyter, Colab) it shows the
sliders and redraws the figure when one moves; elsewhere (a headless execution in CI, the
documentation site, ``FDLAB_WIDGETS=0``) it returns the figure drawn at the sliders'
starting values, so the page still shows a picture.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["Slider", "widgets_enabled", "explore"]


@dataclass(frozen=True)
class Slider:
    """A numeric control from ``low`` to ``high`` in steps of ``step``, starting at ``value``.

    Parameters
    ----------
    low, high : float
        The range [the unit of the argument it drives] (``low < high``).
    step : float
        The slider's increment [the argument's unit] (``0 < step <= high - low``).
    value : float
        The starting value [the argument's unit], in ``[low, high]``; the static fallback
        draws this one.
    label : str, optional
        What the slider shows; default: the argument's name.
    """

    low: float
    high: float
    step: float
    value: float
    label: str | None = None

    def __post_init__(self) -> None:
        for name in ("low", "high", "step", "value"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"Slider.{name} must be finite, got {getattr(self, name)!r}")
        if not self.low < self.high:
            raise ValueError(f"Slider needs low < high, got {self.low!r} and {self.high!r}")
        if not 0.0 < self.step <= self.high - self.low:
            raise ValueError(
                f"Slider.step must be in (0, {self.high - self.low!r}], got {self.step!r}"
            )
        if not self.low <= self.value <= self.high:
            raise ValueError(
                f"Slider.value must be in [{self.low!r}, {self.high!r}], got {self.value!r}"
            )


def widgets_enabled() -> bool:
    """Whether :func:`explore` shows sliders: ipywidgets importable and ``FDLAB_WIDGETS != "0"``.

    Returns
    -------
    bool
        ``False`` where only a static figure makes sense (set ``FDLAB_WIDGETS=0``, as the
        documentation build does, or no ipywidgets installed).
    """
    if os.environ.get("FDLAB_WIDGETS", "1").strip() == "0":
        return False
    try:
        import ipywidgets  # noqa: F401
    except ImportError:
        return False
    return True


def explore(draw: Callable[..., Figure], /, **sliders: Slider) -> Figure | Any:
    """Sliders over ``draw``, or ``draw`` at the starting values where widgets can't run.

    Parameters
    ----------
    draw : callable
        A figure builder taking one keyword argument per slider and returning a matplotlib
        ``Figure``.
    **sliders : Slider
        One control per argument of ``draw``.

    Returns
    -------
    matplotlib.figure.Figure or ipywidgets.VBox
        The static figure at the starting values when :func:`widgets_enabled` is false;
        otherwise the widget (sliders above the redrawn figure), which Jupyter displays.
    """
    if not sliders:
        raise ValueError("explore needs at least one Slider")
    for name, slider in sliders.items():
        if not isinstance(slider, Slider):
            raise ValueError(f"explore: {name} must be a Slider, got {type(slider).__name__}")
    start = {name: s.value for name, s in sliders.items()}
    if not widgets_enabled():
        return draw(**start)

    import ipywidgets as w
    from IPython.display import display

    controls = {
        name: w.FloatSlider(
            value=s.value,
            min=s.low,
            max=s.high,
            step=s.step,
            description=s.label or name,
            continuous_update=False,
            style={"description_width": "initial"},
        )
        for name, s in sliders.items()
    }

    def redraw(**values: float) -> None:
        display(draw(**values))

    out = w.interactive_output(redraw, controls)  # draws once now, again on every change
    return w.VBox([*controls.values(), out])

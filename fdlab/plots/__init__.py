"""Figure builders: each takes results and returns a matplotlib ``Figure``.

One module per study (``core`` for the deterministic paper figures; the studies add
theirs). Nothing here calls ``plt.show()``; figures are made with the object API so
they work under any backend (``MPLBACKEND=Agg`` in CI).
"""

from .core import life_figure, new_figure

__all__ = ["life_figure", "new_figure"]

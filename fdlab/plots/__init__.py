"""Figure builders: each takes results and returns a matplotlib ``Figure``.

One module per study. Nothing here calls ``plt.show()``; figures are made with the object
API so they work under any backend (``MPLBACKEND=Agg`` in CI). Nothing outside this
package imports matplotlib.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)

"""Sub-commands of the ``fdlab`` CLI, one module each (see :mod:`fdlab.cli`)."""

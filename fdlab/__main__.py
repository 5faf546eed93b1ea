"""``python -m fdlab``: the command line (:mod:`fdlab.cli`)."""

import sys

from .cli import main

sys.exit(main())

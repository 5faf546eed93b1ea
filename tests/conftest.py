"""Shared test configuration.

Hypothesis always runs derandomized (the ``fdlab`` profile, loaded for every run, local or
CI): the examples are drawn from a seed fixed by each test's source, so a run is
repeatable and a failure seen once is seen again. To explore fresh examples on purpose,
run with ``--hypothesis-profile explore``; the example database is off in both profiles,
so a pass never depends on what an earlier run found.
"""

from __future__ import annotations

from hypothesis import settings

settings.register_profile("fdlab", derandomize=True, database=None, print_blob=True)
settings.register_profile("explore", derandomize=False, database=None, print_blob=True)
settings.load_profile("fdlab")

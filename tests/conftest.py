"""Shared test configuration.

Hypothesis always runs derandomized (the ``fdlab`` profile, loaded for every run, local or
CI): the examples are drawn from a seed fixed by each test's source, so a run is
repeatable and a failure seen once is seen again. To explore fresh examples on purpose,
run with ``--hypothesis-profile explore``; the example database is off in both profiles,
so a pass never depends on what an earlier run found.

The suite runs on two workers (pytest-xdist, ``-n 2 --dist loadgroup`` in pyproject.toml).
Two groups each stay on one worker: the documentation build (one build, shared by its
tests, executes every notebook) and the checker's tests (hostile submissions, some of them
unisolated, with the integrity guard restoring the package after each: one at a time, as
they were written).
"""

from __future__ import annotations

import pytest
from hypothesis import settings

_GROUPS = {"test_docs.py": "docs", "test_checker_": "checker"}


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Keep each group's tests on one xdist worker (no effect without xdist)."""
    for item in items:
        name = item.path.name
        for prefix, group in _GROUPS.items():
            if name.startswith(prefix):
                item.add_marker(pytest.mark.xdist_group(group))


settings.register_profile("fdlab", derandomize=True, database=None, print_blob=True)
settings.register_profile("explore", derandomize=False, database=None, print_blob=True)
settings.load_profile("fdlab")

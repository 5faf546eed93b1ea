"""Shared test configuration.

Under CI (``CI=true``) hypothesis runs derandomized, so a CI run is repeatable; locally it
explores new examples on every run (and keeps failures in ``.hypothesis/``).
"""

import os

from hypothesis import settings

settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

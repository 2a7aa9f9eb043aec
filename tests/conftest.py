"""Test-suite settings: nothing is written into the checkout. pytest's cache provider is off
(pyproject.toml); hypothesis keeps no example database and its home directory (other
caches) in a temporary directory; examples are derandomised, so every run of the suite
tries the same inputs (CI is reproducible; `make fuzz` and the benchmarks do the exploring)."""

import tempfile

from hypothesis import settings
from hypothesis.configuration import set_hypothesis_home_dir

set_hypothesis_home_dir(tempfile.mkdtemp(prefix="geoslew-hypothesis-"))
settings.register_profile("geoslew", database=None, derandomize=True)
settings.load_profile("geoslew")

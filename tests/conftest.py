"""Test-suite settings: nothing is written into the checkout. pytest's cache provider is off
(pyproject.toml); hypothesis keeps its example database in memory and its home directory
(other caches) in a temporary directory."""

import tempfile

from hypothesis import settings
from hypothesis.configuration import set_hypothesis_home_dir
from hypothesis.database import InMemoryExampleDatabase

set_hypothesis_home_dir(tempfile.mkdtemp(prefix="geoslew-hypothesis-"))
settings.register_profile("geoslew", database=InMemoryExampleDatabase())
settings.load_profile("geoslew")

"""geoslew Python harness: environment, plant, reference implementation and CLI."""

__version__ = "0.1.0"

# GEOSLEW_EXT_PATH: extra directories searched first for the compiled extensions
# (_geoslew_f/_s/_d), e.g. the gcov builds of `make coverage` (tools/coverage.py).
import os as _os

__path__[:0] = [p for p in _os.environ.get("GEOSLEW_EXT_PATH", "").split(_os.pathsep) if p]

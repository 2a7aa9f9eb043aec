"""geoslew Python harness: environment, plant, reference implementation and CLI."""

__version__ = "0.1.0"

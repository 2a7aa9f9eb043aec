"""Thesis manoeuvres, vehicles and published results (`thesis_cases.json`).

The file is a copy of `shared/data/thesis_cases.json` shipped inside the package so an
installed harness needs nothing outside it; `tests/test_cases_data.py` checks the copy
against the shared original whenever that is present.
"""

from __future__ import annotations

import json
from functools import lru_cache
from importlib import resources
from typing import Any


@lru_cache(maxsize=1)
def load_cases() -> dict[str, Any]:
    with resources.files("pyharness.data").joinpath("thesis_cases.json").open("r") as fh:
        return json.load(fh)

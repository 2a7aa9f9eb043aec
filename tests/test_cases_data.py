import json
from pathlib import Path

import pytest

from pyharness.cases import load_cases

SHARED = Path(__file__).resolve().parents[2] / "shared" / "data" / "thesis_cases.json"


def test_packaged_copy_matches_shared_original():
    if not SHARED.exists():
        pytest.skip("shared/ is not beside this checkout")
    assert load_cases() == json.loads(SHARED.read_text())


def test_cases_have_the_natural_motion_set():
    cases = load_cases()["natural_motion"]["cases"]
    assert {"NM-A", "NM-B", "NM-C", "NM-D", "NM-E"} <= set(cases)

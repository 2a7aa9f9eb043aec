import json
from pathlib import Path

from pyharness.cases import load_cases

SHARED = Path(__file__).resolve().parents[2] / "shared" / "data" / "thesis_cases.json"


def test_packaged_copy_matches_shared_original():
    """CI lays shared/ beside the clone; a checkout without it has only the packaged copy,
    which the other tests check."""
    if SHARED.exists():
        assert load_cases() == json.loads(SHARED.read_text())
    else:
        assert load_cases()["vehicles"]["nanosat_A_axisymmetric"]["J_kgm2"] == [0.0109, 0.05, 0.05]


def test_cases_have_the_natural_motion_set():
    cases = load_cases()["natural_motion"]["cases"]
    assert {"NM-A", "NM-B", "NM-C", "NM-D", "NM-E"} <= set(cases)

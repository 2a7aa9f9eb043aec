"""tools/coverage_exceptions.md is the one list of coverage exceptions: every gcovr
exclusion marker in csrc/ names an entry there (COV-<n>), and every entry is used."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MARKER = re.compile(r"GCOVR_EXCL_(?:LINE|BR_LINE|START|STOP|BR_START|BR_STOP)\b(?:\s+(COV-\d+))?")


def test_every_marker_has_an_entry_and_every_entry_a_marker():
    listed = set(re.findall(r"^\| (COV-\d+) \|", (ROOT / "tools" / "coverage_exceptions.md").read_text(), re.M))
    used: dict[str, list[str]] = {}
    for p in sorted((ROOT / "csrc").glob("*.[ch]")):
        for n, line in enumerate(p.read_text().splitlines(), 1):
            for m in MARKER.finditer(line):
                assert m.group(1), f"{p.name}:{n}: gcovr marker without a COV-<n> id from tools/coverage_exceptions.md"
                used.setdefault(m.group(1), []).append(f"{p.name}:{n}")
    assert set(used) <= listed, f"markers without an entry: {sorted(set(used) - listed)}"
    assert listed <= set(used), f"entries without a marker: {sorted(listed - set(used))}"


def test_no_gcovr_markers_outside_csrc_c_and_h():
    # the gate measures csrc/ only; a marker elsewhere would be a silent no-op
    for p in (ROOT / "include").rglob("*.h"):
        assert "GCOVR_EXCL" not in p.read_text(), p

"""The flight image fits the issue-6 flash budget (issue 10): tools/target/flight_main.c with
the flight module gs_fsw and only what it links (tools/target/image.mk: link-time optimisation,
--gc-sections, GS_PLAN_FLIGHT), its flash (vector table, code, constants, the initialised data's
load image) read from the linker map, at most 32 KiB on each core. A size check, not a timing
test; `make image` builds the map (a missing one fails, it is not skipped)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from elftools.elf.elffile import ELFFile

from pyharness import pil

ROOT = Path(__file__).resolve().parents[1]
FLASH_BUDGET = 32 * 1024
#: output sections that occupy flash: placed there, or (.data) loaded from it
FLASH_SECTIONS = (".isr_vector", ".text", ".ARM.extab", ".ARM.exidx", ".data")
_SECTION = re.compile(r"^(\.[A-Za-z_.]+)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)", re.M)
_SECTION_SPLIT = re.compile(r"^(\.[A-Za-z_.]+)\n\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)", re.M)


def flash_bytes(map_text: str) -> dict[str, int]:
    """Sizes of the flash-resident output sections of a GNU ld map (a section whose name is too
    long for its column has its address and size on the next line)."""
    sizes: dict[str, int] = {}
    for rx in (_SECTION, _SECTION_SPLIT):
        for name, _addr, size in rx.findall(map_text):
            if name in FLASH_SECTIONS:
                sizes[name] = int(size, 16)
    return sizes


def _map(core: str) -> str:
    path = ROOT / "build" / f"flight-{core}" / "flight.map"
    if not path.is_file():
        pytest.fail(f"{path.relative_to(ROOT)} missing: run `make image`")
    return path.read_text()


@pytest.mark.parametrize("core", pil.CORES)
def test_flight_image_within_the_flash_budget(core):
    text = _map(core)
    sizes = flash_bytes(text)
    assert {".isr_vector", ".text", ".data"} <= set(sizes), sizes
    assert sum(sizes.values()) <= FLASH_BUDGET, sizes
    # the flight image holds the flight module, its planner and what they link, not the PIL
    # dispatcher or the modules the flight module does not call (asymmetric body, SE(2) robot);
    # with link-time optimisation a function may carry a .constprop/.isra suffix
    with open(ROOT / "build" / f"flight-{core}" / "flight.elf", "rb") as fh:
        names = {s.name.split(".")[0] for s in ELFFile(fh).get_section_by_name(".symtab").iter_symbols() if s.name}
    assert "gs_target_dispatch" not in names and not any(n.startswith(("gs_asym", "gs_se2", "gsa_")) for n in names)
    assert "driver_action" in names and "job_action" in names and "fsw_control" in names

def test_map_parser_counts_split_lines():
    text = (".isr_vector     0x08000000       0x40\n.text           0x08000040     0x1000\n"
            ".ARM.exidx\n                0x08001040        0x8\n"
            ".data           0x20000000       0x10 load address 0x08001048\n.bss            0x20000010      0x100\n")
    assert flash_bytes(text) == {".isr_vector": 0x40, ".text": 0x1000, ".ARM.exidx": 8, ".data": 0x10}

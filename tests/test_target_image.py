"""The bare-metal images: vector table, FPU use per core, no heap, stack analysis."""

from __future__ import annotations

import re
import struct
import subprocess

import pytest
from elftools.elf.elffile import ELFFile

from pyharness import pil
from tests._pil_common import require


def _disasm(core: str) -> str:
    return subprocess.run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", str(require(core))],
                          check=True, capture_output=True, text=True).stdout


def _symbols(core: str) -> dict[str, int]:
    with open(require(core), "rb") as fh:
        ef = ELFFile(fh)
        return {s.name: s["st_value"] for s in ef.get_section_by_name(".symtab").iter_symbols() if s.name}


@pytest.mark.parametrize("core", pil.CORES)
def test_vector_table(core):
    sym = _symbols(core)
    with open(require(core), "rb") as fh:
        ef = ELFFile(fh)
        sec = ef.get_section_by_name(".isr_vector")
        assert sec["sh_addr"] == pil.FLASH_BASE
        words = struct.unpack("<16I", sec.data()[:64])
    assert words[0] == sym["_estack"] == pil.RAM_BASE + pil.RAM_SIZE
    assert words[1] == sym["Reset_Handler"] | 1 or words[1] == sym["Reset_Handler"]
    assert words[1] & 1, "thumb bit on the reset vector"
    for i in (2, 3, 4, 5, 6, 11, 12, 14, 15):
        assert words[i] & ~1 == sym["gs_fault_handler"] & ~1, f"vector {i}"
    assert sym["_ebss"] <= sym["_sstack"]
    assert "gs_mailbox" in sym and pil.RAM_BASE <= sym["gs_mailbox"] < sym["_sstack"]


def _mnemonics(core: str) -> set[str]:
    rx = re.compile(r"^\s*[0-9a-f]+:\s+([a-z][\w.]*)", re.M)
    return {m.split(".")[0] for m in rx.findall(_disasm(core))}


def test_fpu_only_on_m4f():
    m3, m4 = _mnemonics("cortex-m3"), _mnemonics("cortex-m4f")
    fpu = {m for m in m3 if m.startswith("v")}
    assert not fpu, f"FPU instructions in the soft-float image: {fpu}"
    assert {"vadd", "vmul", "vdiv", "vsqrt"} <= m4, "the hard-float image should use the FPU"
    assert "__aeabi_fmul" in _symbols("cortex-m3") and "__aeabi_fmul" not in _symbols("cortex-m4f")


@pytest.mark.parametrize("core", pil.CORES)
def test_no_heap_no_syscalls(core):
    sym = _symbols(core)
    for bad in ("malloc", "free", "_sbrk", "_write", "_read", "printf", "__malloc_av_"):
        assert bad not in sym, f"{bad} linked into the image"
    for flight in ("gs_fsw_step", "gs_track_step", "gs_plan_natural", "gs_plan_spin",
                   "gs_coning_stepper_next", "gs_natural_eval", "gs_spin_eval"):
        assert flight in sym


@pytest.mark.parametrize("core", pil.CORES)
def test_sizes_and_stack_report(core):
    sz = pil.image_sizes(core)
    assert sz["stack_region"] == 8192
    assert 0 < sz["text"] and sz["flash"] <= pil.FLASH_SIZE
    rep = pil.stack_report(core)
    assert rep["problems"] == [], rep["problems"]
    for e in ("gs_natural_eval", "gs_coning_stepper_next", "gs_spin_eval", "gs_plan_natural",
              "gs_plan_spin", "gs_track_step", "gs_fsw_step", "gs_fsw_init", "gs_fsw_command"):
        assert rep["entries"][e]["stack_bytes"] > 0
        assert rep["entries"][e]["path"][0] == e
    assert rep["stack_max"] >= max(e["stack_bytes"] for e in rep["entries"].values())
    assert rep["stack_max"] < sz["stack_region"]
    # every geoslew C function has a gcc -fstack-usage frame, and the disassembly's
    # prologue reading agrees with it (or is smaller when gcc counts padding)
    frames = rep["frames"]
    for name in ("gs_fsw_step", "gs_plan_natural", "gs_track_step", "gs_coning_stepper_next"):
        assert "su" in frames[name], name
        assert frames[name]["asm"] <= frames[name]["su"] + 8, (name, frames[name])

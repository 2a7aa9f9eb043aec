"""The flight images (issue 10): tools/target/flight_main.c with the flight module gs_fsw and only
what it links (tools/target/image.mk: link-time optimisation, --gc-sections, GS_PLAN_FLIGHT), their
flash (vector table, code, constants, the initialised data's load image) read from the linker map.
The minimal image (build/flight-<core>/: the flight-module features GS_FSW_ASYM, GS_FSW_EIGEN, GS_FSW_OPTIMAL
and GS_FSW_QF_RATE_LIMIT off in its geoslew/config.h) fits the issue-6 budget of 32 KiB on each core; the full image
(build/flight-full-<core>/, every feature on) fits FULL_FLASH_BUDGET, and its size and the
features' cost are recorded (pytest's record_property; README "Flight image"). Size checks, not
timing tests; `make image` builds the maps (a missing one fails, it is not skipped)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from elftools.elf.elffile import ELFFile

from pyharness import pil

ROOT = Path(__file__).resolve().parents[1]
FLASH_BUDGET = 32 * 1024
#: the full flight image's budget (every flight-module feature): measured 50,068 B on Cortex-M3
#: and 56,672 B on Cortex-M4F (README "Flight image"); 64 KiB, the next flash size up of the
#: usual Cortex-M parts, leaves 8.9 KiB on M4F for what the features still grow
FULL_FLASH_BUDGET = 64 * 1024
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


def _map(core: str, image: str = "flight") -> str:
    path = ROOT / "build" / f"{image}-{core}" / "flight.map"
    if not path.is_file():
        pytest.fail(f"{path.relative_to(ROOT)} missing: run `make image`")
    return path.read_text()


def _symbols(core: str, image: str = "flight") -> set[str]:
    """Symbol names of the image (with link-time optimisation a function may carry a
    .constprop/.isra suffix: cut)."""
    with open(ROOT / "build" / f"{image}-{core}" / "flight.elf", "rb") as fh:
        return {s.name.split(".")[0] for s in ELFFile(fh).get_section_by_name(".symtab").iter_symbols() if s.name}


def _config(core: str) -> str:
    path = ROOT / "build" / f"flight-{core}" / "cfg" / "include" / "geoslew" / "config.h"
    if not path.is_file():
        pytest.fail(f"{path.relative_to(ROOT)} missing: run `make image`")
    return path.read_text()


@pytest.mark.parametrize("core", pil.CORES)
def test_flight_image_within_the_flash_budget(core):
    text = _map(core)
    sizes = flash_bytes(text)
    assert {".isr_vector", ".text", ".data"} <= set(sizes), sizes
    assert sum(sizes.values()) <= FLASH_BUDGET, sizes
    # built with the flight-module features off, recorded in its generated configuration
    cfg = _config(core)
    assert "#define GS_CONFIG_FSW_ASYM 0" in cfg and "#define GS_CONFIG_FSW_EIGEN 0" in cfg
    assert "#define GS_CONFIG_FSW_OPTIMAL 0" in cfg and "#define GS_CONFIG_FSW_QF_RATE_LIMIT 0" in cfg
    # the minimal image holds the flight module, its planner and what they link, not the PIL
    # dispatcher or what the compiled-out features and the flight module never call
    # (asymmetric family and its elliptic functions, eigen-axis controller, SE(2) robot, the
    # saturation-aware QF's rate-limited set-point)
    names = _symbols(core)
    assert "gs_target_dispatch" not in names and "qf_rate_limit" not in names
    assert not any("asym" in n or "eigen" in n or n.startswith(("gsa_", "gs_ell", "ell_", "gs_se2", "gs_burn"))
                   for n in names)
    assert "driver_action" in names and "job_action" in names and "fsw_control" in names


@pytest.mark.parametrize("core", pil.CORES)
def test_full_flight_image_within_its_budget(core, record_property):
    """Every feature on: the asymmetric natural family (its resumable planner and closed form)
    and the eigen-axis controller are linked; its flash and the features' cost recorded."""
    sizes = flash_bytes(_map(core, "flight-full"))
    assert {".isr_vector", ".text", ".data"} <= set(sizes), sizes
    full = sum(sizes.values())
    minimal = sum(flash_bytes(_map(core)).values())
    record_property(f"flash_full_{core}_bytes", full)
    record_property(f"flash_minimal_{core}_bytes", minimal)
    print(f"{core}: full flight image {full} B, minimal {minimal} B, features {full - minimal} B")
    assert minimal < full <= FULL_FLASH_BUDGET, (minimal, sizes)
    names = _symbols(core, "flight-full")
    assert "gs_target_dispatch" not in names and not any(n.startswith("gs_se2") for n in names)
    # (link-time optimisation inlines some into the flight module's adapters: begin_asym, eigen_ref)
    assert any(n.startswith("gsa_") for n in names) and "begin_asym" in names and "eigen_ref" in names
    assert "gs_burn_design" in names   # the optimal execution's burns (GS_FSW_OPTIMAL)
    assert "qf_rate_limit" in names    # the saturation-aware QF to a spin state (GS_FSW_QF_RATE_LIMIT)
    assert "driver_action" in names and "job_action" in names and "fsw_control" in names

def test_map_parser_counts_split_lines():
    text = (".isr_vector     0x08000000       0x40\n.text           0x08000040     0x1000\n"
            ".ARM.exidx\n                0x08001040        0x8\n"
            ".data           0x20000000       0x10 load address 0x08001048\n.bss            0x20000010      0x100\n")
    assert flash_bytes(text) == {".isr_vector": 0x40, ".text": 0x1000, ".ARM.exidx": 8, ".data": 0x10}


PROBE = r"""
#include <stdio.h>
#include "geoslew/plan.h"
int main(void) {
    gs_plan_natural_req_t r = {0};
    gs_plan_natural_out_t o;
    gs_plan_spin_req_t s = {0};
    gs_plan_spin_out_t so;
    int st;
    r.J1 = 0.0109f; r.Js = 0.05f; r.q_i[0] = 1.0f; r.q_f[0] = 0.5f; r.q_f[1] = 0.5f; r.q_f[2] = 0.5f; r.q_f[3] = 0.5f;
    r.T = 100.0f; r.w_max = 0.05f; r.cone.kind = 0;
    st = gs_plan_natural(&r, &o);
    printf("%d %.9g %.9g %.9g\n", st, (double)o.w0[0], (double)o.w0[1], (double)o.w0[2]);
    r.cone.kind = 1; r.cone.boresight_B[0] = 1.0f; r.cone.axis_R[2] = 1.0f; r.cone.half_angle = 0.3f;
    printf("%d\n", (int)gs_plan_natural(&r, &o));
    s.J[0] = 0.0109f; s.J[1] = 0.05f; s.J[2] = 0.05f; s.v = 5.236e-3f; s.q_i[0] = 1.0f; s.q_f[0] = 1.0f;
    s.target = 1; s.axis_R[1] = 1.0f; s.T = 150.0f; s.w_max = 0.05f;
    st = gs_plan_spin(&s, &so);
    printf("%d %.9g %.9g %.9g %.9g\n", st, (double)so.v, (double)so.zeta, (double)so.psi, (double)so.beta);
    s.target = 0; s.q_f[0] = 0.5f; s.q_f[1] = 0.5f; s.q_f[2] = 0.5f; s.q_f[3] = 0.5f; s.v_free = 1;
    printf("%d\n", (int)gs_plan_spin(&s, &so));
    return 0;
}
"""


def test_flight_planner_configuration_plans_as_the_library_and_refuses_the_rest(tmp_path):
    """GS_PLAN_FLIGHT (the flight image's planner) built for the host float configuration: a
    natural plan and a sail-family plan as the library's (FLOAT build), a cone request and a
    free-v request GS_ERR_CONFIG."""
    import subprocess

    from pyharness.flight import FLOAT

    inc = ROOT / "build" / "host" / "include"
    if not (inc / "geoslew" / "config.h").is_file():
        pytest.fail("build/host/include/geoslew/config.h missing: run `make host`")
    src = tmp_path / "probe.c"
    src.write_text(PROBE)
    exe = tmp_path / "probe"
    subprocess.run(["cc", "-std=c11", "-O1", "-DGS_PLAN_FLIGHT", f"-I{inc}", f"-I{ROOT / 'include'}", f"-I{ROOT / 'csrc'}",
                    str(src), *(str(ROOT / "csrc" / f"{m}.c") for m in ("plan", "coning", "coning_setup", "spin", "natural", "quat", "gsmath")), "-lm", "-o", str(exe)], check=True)
    lines = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout.split("\n")
    config = int(FLOAT.lib.GS_ERR_CONFIG)
    nat = lines[0].split()
    ref = FLOAT.plan_natural(0.0109, 0.05, (1, 0, 0, 0), (0.5, 0.5, 0.5, 0.5), 100.0, 0.05)
    assert int(nat[0]) == 0 and np.allclose([float(x) for x in nat[1:]], ref["w0"], rtol=1e-5, atol=1e-9)
    assert int(lines[1]) == config
    sp = lines[2].split()
    ref = FLOAT.plan_spin((0.0109, 0.05, 0.05), 5.236e-3, (1, 0, 0, 0), 150.0, 0.05, axis=(0.0, 1.0, 0.0))
    assert int(sp[0]) == 0
    assert np.allclose([float(x) for x in sp[1:]], [ref["v"], ref["zeta"], ref["psi"], ref["beta"]], rtol=1e-4, atol=1e-7)
    assert int(lines[3]) == config

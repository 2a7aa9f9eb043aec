"""NM-A processor-in-the-loop: the flight module running as Cortex-M3 and Cortex-M4F code
under emulation against the Python plant, matching the host (cffi, float32) run.

Full setting: 10 Hz control, 2 RK4 substeps, full environment, T = 120 s (1,200 flight
steps per core). The emulated cores fly their flight configuration: the default planning
budget and reserve (12 s), the host run the same, so every run tracks the same reference."""

from __future__ import annotations

import numpy as np
import pytest

from pyharness import closed_loop, pil
from pyharness.flight import PLAN_RESERVE_S
from tests._pil_common import require

RESERVE = PLAN_RESERVE_S["natural"]
FLIGHT = {"plan_budget": 0}   # gs_fsw_cfg_t default: GS_FSW_PLAN_BUDGET_DEFAULT of the build


@pytest.fixture(scope="module")
def host_run():
    return closed_loop.run(closed_loop.scenario("NM-A"), "natural", keep_record=False, plan_reserve_s=RESERVE,
                           fsw_overrides=FLIGHT)


@pytest.mark.parametrize("core", pil.CORES)
def test_nma_pil_matches_host(core, host_run):
    require(core)
    b = pil.PilBinding(core)
    r = closed_loop.run(closed_loop.scenario("NM-A"), "natural", binding=b, keep_record=True, plan_reserve_s=RESERVE)
    h = host_run
    qh, qr = np.array(h.final_q), np.array(r.final_q)
    angle = 2.0 * np.arccos(min(1.0, abs(float(qh @ qr)) / (np.linalg.norm(qh) * np.linalg.norm(qr))))
    assert angle <= 1e-5, f"final attitudes differ by {angle:.3g} rad"
    assert abs(r.accumulated_torque_Nms - h.accumulated_torque_Nms) <= 1e-3 * h.accumulated_torque_Nms
    assert r.status == h.status   # (the stored gains were tuned for the reference as commanded, no reserve)
    assert r.fallback == h.fallback == "none"
    assert r.fsw_faults == 0
    stats = b.last_fsw.stats
    assert len(stats) == round(120.0 / 0.1)
    # planning out of the control step: the PLAN phase lasts the reserve, the plan is done
    # within it, and no step while planning is far above a tracking step
    assert r.plan_phase_s == pytest.approx(RESERVE) and r.plan_status == 0 and r.plan_cycles > 1
    phases = r.fsw_log["phase"]
    plan_steps = [s.instructions for s, p in zip(stats, phases) if p == 5]
    track_steps = [s.instructions for s, p in zip(stats, phases) if p != 5]
    assert max(plan_steps) < 4 * max(track_steps)


def test_nma_cortex_m3_matches_the_soft_host_build_to_the_bit():
    """Cortex-M3 runs the integer kernels (GS_FIXED_KERNELS); the host SOFT build compiles
    the same kernels, and libgcc's soft-float helpers round as IEEE does, so the two runs
    agree to the last bit over 1,200 steps (measured: 0 rad, 0 N m s), where M3 vs the libm
    FLOAT build differs by float rounding (1.3e-7 rad)."""
    require("cortex-m3")
    from pyharness.flight import SOFT

    sc = closed_loop.scenario("NM-A")
    h = closed_loop.run(sc, "natural", binding=SOFT, keep_record=False, plan_reserve_s=RESERVE, fsw_overrides=FLIGHT)
    r = closed_loop.run(sc, "natural", binding=pil.PilBinding("cortex-m3"), keep_record=False, plan_reserve_s=RESERVE)
    assert np.max(np.abs(np.array(r.final_q) - np.array(h.final_q))) <= 1e-9
    assert abs(r.accumulated_torque_Nms - h.accumulated_torque_Nms) <= 1e-9 * h.accumulated_torque_Nms

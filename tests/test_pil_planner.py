"""The resumable planner on the emulated Cortex-M3 and M4F images (tools/target/main.c):
issue 10's hang case returns a status within the documented cap, and a sail-family plan
(SR-E/1, axis target) finishes within its work cap and 5e6 instructions on Cortex-M4F."""

from __future__ import annotations

import numpy as np

from pyharness.flight import FLOAT
from tests._pil_common import require, target  # noqa: F401  (fixture)

ID = [1.0, 0.0, 0.0, 0.0]
# instructions per work unit documented in plan.h (GS_PLAN_UNIT_INSN_M4F / _M3)
UNIT_INSN = {"cortex-m4f": FLOAT.lib.GS_PLAN_UNIT_INSN_M4F, "cortex-m3": FLOAT.lib.GS_PLAN_UNIT_INSN_M3}


def test_hang_case_returns_within_the_cap(target):
    """J1 = Js = 1, q_i = q_f = identity, T = 1e10 s, w_max = 10: it hung arm-gcc -O2 builds."""
    st = target.call("GS_TGT_PLAN_NATURAL", {"u.plan_natural.req": {
        "J1": 1.0, "Js": 1.0, "q_i": ID, "q_f": ID, "T": 1e10, "w_max": 10.0, "cone": {"kind": 0}}})
    assert st == FLOAT.lib.GS_ERR_RANGE
    assert target.last.instructions <= FLOAT.lib.GS_PLAN_CAP_NATURAL * UNIT_INSN[target.core]
    assert target.planner_begin_natural(1.0, 1.0, ID, ID, 1e10, 10.0) == FLOAT.lib.GS_ERR_RANGE
    st, _ = target.planner_resume(1)
    assert st == FLOAT.lib.GS_ERR_NOT_INIT
    assert target.last.instructions < 2000


def _quat_x_axis(q):
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return [1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)]


def test_sail_family_plan_within_cap(target):
    J = [188650.0, 94325.0, 94325.0]
    q0, qf = [1.0, 0.0, 0.0, 0.0], [0.5, 0.5, 0.5, 0.5]          # SR-E, first (v, T)
    assert target.planner_begin_spin(J, 0.0209, q0, 8000.0, 0.05, axis=_quat_x_axis(qf)) == 0
    r = target.planner_run(256)
    assert r["status"] == 0
    assert r["work_used"] <= r["work_cap"] == FLOAT.lib.GS_PLAN_CAP_FAMILY
    assert r["total_instructions"] <= r["work_used"] * UNIT_INSN[target.core]
    if target.core == "cortex-m4f":
        assert r["total_instructions"] <= 5_000_000
    print(target.core, r)


def test_cone_plan_every_action_within_its_units(target):
    """Every resume(1) call of a cone plan (the thesis's moon-cone case, natural motion, nanosat
    A, as `geoslew bench` plan_modes runs it) costs at most its units x GS_PLAN_UNIT_INSN_*:
    the cone check's margin and acceptance, one unit with the last golden-section step, cost
    up to 7,049 instructions here on Cortex-M3 (7,645 over the bench's natural_cone set)."""
    from pyharness.flight import Cone
    from pyharness.plan_bench import moon_cone_request

    m = moon_cone_request()
    assert target.planner_begin_natural(0.0109, 0.05, m["q_i"], m["q_f"], m["T"], 0.05,
                                        cone=Cone(**m["cone"])) == 0
    r = target.planner_run(1)
    assert r["status"] == 0
    assert r["worst_instructions_per_unit"] <= UNIT_INSN[target.core]
    assert r["worst_call_instructions"] <= FLOAT.lib.GS_PLAN_STEP_UNITS_MAX * UNIT_INSN[target.core]
    assert r["total_instructions"] <= r["work_used"] * UNIT_INSN[target.core]
    print(target.core, r)

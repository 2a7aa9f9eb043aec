"""GS_ERR_WORK_CAP is reached and reported (issue 10): the hard work cap of a mode ends a plan
with its status on every host build (float, soft, double), in the one-shot wrapper and the
resumable planner, and the flight module falls back with it as the reason."""

from __future__ import annotations

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, GeoslewError, SOFT

BINDINGS = pytest.mark.parametrize("b", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
Q0 = (1.0, 0.0, 0.0, 0.0)
QF = tuple(np.array([0.3, 0.5, -0.4, 0.7]) / np.linalg.norm([0.3, 0.5, -0.4, 0.7]))
#: a triaxial body with J3 = J1 + J2: the v-free cost lower bound vanishes on every (n, m) pair,
#: so no pair can be skipped and a long, fast manoeuvre (T w_max = 100 rad) exceeds GS_PLAN_CAP_VFREE
J_VFREE = (1.0, 1.0, 2.0)
#: a sail-family request (axis target) of ~400 s at up to 0.7 rad/s: more branches can beat the
#: best plan than GS_PLAN_CAP_FAMILY allows
J_SAIL = (2.1736, 2.4757, 2.9125)
AXIS = tuple(np.array([0.3, 0.8, -0.5]) / np.linalg.norm([0.3, 0.8, -0.5]))


@BINDINGS
def test_vfree_plan_reaches_its_cap(b):
    with pytest.raises(GeoslewError) as exc:
        b.plan_spin(J_VFREE, None, Q0, 100.0, 1.0, q_f=QF)
    assert exc.value.name == "GS_ERR_WORK_CAP"
    p = b.planner_spin(J_VFREE, None, Q0, 100.0, 1.0, q_f=QF)
    p.run(997)
    assert p.resume(1) == "GS_ERR_WORK_CAP"
    pr = p.progress()
    cap = int(b.lib.GS_PLAN_CAP_VFREE)
    # an action that could cross the cap is not started
    assert pr["work_cap"] == cap and cap - int(b.lib.GS_PLAN_STEP_UNITS_MAX) < pr["work_used"] <= cap
    assert pr["stage"] == 6
    before = pr["work_used"]
    assert p.resume(1000) == "GS_ERR_WORK_CAP" and p.progress()["work_used"] == before   # final: no more work
    with pytest.raises(GeoslewError) as exc:
        p.result()
    assert exc.value.name == "GS_ERR_WORK_CAP"


@BINDINGS
def test_sail_family_plan_reaches_its_cap(b):
    with pytest.raises(GeoslewError) as exc:
        b.plan_spin(J_SAIL, 0.02, Q0, 406.7, 0.7266, axis=AXIS)
    assert exc.value.name == "GS_ERR_WORK_CAP"
    p = b.planner_spin(J_SAIL, 0.02, Q0, 406.7, 0.7266, axis=AXIS)
    p.run(4096)
    pr = p.progress()
    assert p.resume(1) == "GS_ERR_WORK_CAP"
    assert pr["work_cap"] == int(b.lib.GS_PLAN_CAP_FAMILY) and pr["work_used"] <= pr["work_cap"]


@BINDINGS
def test_flight_module_falls_back_with_the_work_cap_as_reason(b):
    """The same kind of sail plan commanded to the flight module (axis target): planning runs
    its 4096-unit sub-steps until the cap, then GS_FSW_FALLBACK_PLAN with plan_status
    GS_ERR_WORK_CAP, and quaternion feedback; every step GS_OK and finite."""
    f = b.fsw(J=J_SAIL, w_max=0.7, plan_budget=4096, u_max=1.0, h_max=10.0)
    f.command("spin", Q0, 420.0, spin_v=0.02, axis=np.array(AXIS), plan_reserve=10.0)
    rows = []
    for k in range(6):
        st, o = f.step(100 * k, Q0, (0.0, 0.0, 0.0))
        assert st == 0 and np.all(np.isfinite(list(o.torque)))
        rows.append((int(o.phase), int(o.fallback), int(o.plan_status), int(o.plan_work), int(o.plan_cap)))
    assert rows[0][0] == 5 and rows[2][2] == int(b.lib.GS_PENDING)
    fell = [r for r in rows if r[1] != 0]
    assert fell, rows
    phase, fallback, status, work, cap = fell[0]
    assert phase == 1 and fallback == int(b.lib.GS_FSW_FALLBACK_PLAN)
    assert b.status_name(status) == "GS_ERR_WORK_CAP"
    assert cap == int(b.lib.GS_PLAN_CAP_FAMILY) and work <= cap

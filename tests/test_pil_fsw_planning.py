"""Planning out of the control step on the emulated cores (issue 10): the hang input of
finding 1 through the flight step ends with a status in bounded steps, each within the
while-planning instruction targets, the whole within the planner's documented cap; and a
natural-motion plan with the default budget keeps every step within them."""

from __future__ import annotations

import pytest

from pyharness import pil
from pyharness.commands.bench import WHILE_PLANNING_TARGETS
from pyharness.flight import FLOAT
from tests._pil_common import require


def _steps_while_planning(f, q=(1, 0, 0, 0), w=(0, 0, 0), max_steps=5000):
    """Step at 10 Hz while the plan is in progress; returns the step CallStats and the last out."""
    pending = int(FLOAT.lib.GS_PENDING)
    for k in range(max_steps):
        st, o = f.step(100 * k, q, w)
        assert st == 0
        if int(o.plan_status) != pending or int(o.phase) != 5:
            return f.stats, o
    raise AssertionError("planning did not end")


@pytest.mark.parametrize("core", pil.CORES)
def test_finding1_hang_input_through_the_flight_step(core):
    """J = [1, 1, 1e-4] is accepted by gs_fsw_init; a spin command with T = 1e6 s and
    spin_v = 9 made gs_plan_spin loop over the int32 range on ARM. Now every step stays
    within the while-planning target and the plan ends with a status."""
    require(core)
    t = pil.Target(core)
    t.run("nop", "GS_TGT_NOP")
    overhead = t.last.instructions
    f = pil.PilFsw(t, J=(1.0, 1.0, 1e-4), w_max=10.0)
    f.command("spin", (1, 0, 0, 0), 1e6, spin_v=9.0, plan_reserve=600.0)
    stats, o = _steps_while_planning(f)
    worst = max(s.instructions for s in stats) - overhead
    assert worst <= WHILE_PLANNING_TARGETS[core], worst
    unit = int(FLOAT.lib.GS_PLAN_UNIT_INSN_M3 if core == "cortex-m3" else FLOAT.lib.GS_PLAN_UNIT_INSN_M4F)
    assert sum(s.instructions for s in stats) <= len(stats) * WHILE_PLANNING_TARGETS[core] + o.plan_cap * unit
    assert o.plan_status != 0 or o.phase == 2      # a status: the planner's error, or a plan to fly
    if o.plan_status != 0:
        assert o.phase == 1 and o.fallback == 1


@pytest.mark.parametrize("core", pil.CORES)
def test_natural_plan_with_the_default_budget_keeps_every_step_within_target(core):
    require(core)
    t = pil.Target(core)
    t.run("nop", "GS_TGT_NOP")
    overhead = t.last.instructions
    f = pil.PilFsw(t, J=(0.0109, 0.05, 0.05), w_max=0.06)
    f.command("natural", (0.5, 0.5, 0.5, 0.5), 120.0)
    stats, o = _steps_while_planning(f)
    assert o.plan_status == 0 and o.plan_work > 0 and len(stats) > 10
    worst = max(s.instructions for s in stats) - overhead
    assert worst <= WHILE_PLANNING_TARGETS[core], worst


#: issue 14: a cheap representative subset of the sail planning modes of `geoslew bench`
#: (`make bench-sails` runs every SR case): SR-B/2 (sail A, whose orbit-frame control step is
#: the heaviest: its sail-family BEGIN sub-step is the worst M3 step of every SR case, 14,670
#: of 15,000), SR-D/2 (the whole-turn family: a full-attitude target about body x) and SR-F/2
#: (the h_n scan), in the sail family, full-attitude spin, pure spin and spin target
SAIL_PIL_CASES = ["SR-B/2", "SR-D/2", "SR-F/2"]
SAIL_PIL_MODES = ("sail_family", "spin_attitude", "purespin", "spintarget")


@pytest.mark.parametrize("core", pil.CORES)
def test_sail_planning_modes_keep_every_step_within_target(core):
    """The flight step while a sail plan is in progress, in the closed loop of the flight
    configuration (pyharness.commands.bench.bench_while_planning): every step of every mode
    within WHILE_PLANNING_TARGETS (3,000 M4F / 15,000 M3 instructions), every plan GS_OK, the
    full-attitude plan in a bounded number of steps within GS_PLAN_CAP_SPIN."""
    from pyharness.commands.bench import PLANNING_MODES, bench_while_planning

    require(core)
    t = pil.Target(core)
    t.run("nop", "GS_TGT_NOP")
    overhead = (t.last.instructions, t.last.cycles_est)
    res = bench_while_planning(core, t, overhead, SAIL_PIL_CASES, {m: PLANNING_MODES[m] for m in SAIL_PIL_MODES})
    assert set(res) == set(SAIL_PIL_MODES)
    for mode, r in res.items():
        assert r["instructions"] <= WHILE_PLANNING_TARGETS[core], (mode, r["worst_case"], r["instructions"])
        for name, row in r["cases"].items():
            assert row["plan_status"] == "GS_OK", (mode, name, row)
    for name, row in res["spin_attitude"]["cases"].items():
        assert 0 < row["plan_work_units"] <= int(FLOAT.lib.GS_PLAN_CAP_SPIN)
        assert row["steps"] <= row["plan_work_units"] + 8, (name, row)   # an action a step at least

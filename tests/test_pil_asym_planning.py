"""NM-F (spacecraft B, the asymmetric family) processor-in-the-loop on both emulated cores
(issue 10 / 13): the staged asymmetric planning (the set-up's and the sample's Carlson RJ a
few duplication steps a step, docs/derivations.md §16) keeps every flight step while the
plan is in progress within the documented caps (README issue 13: 15,000 instructions on
Cortex-M3, 3,000 on Cortex-M4F, net of the mailbox round trip), the plan finishes inside
the reserve (PLAN_RESERVE_ASYM_S) and the manoeuvre flown meets its final constraints with
no fallback. Instruction counts are deterministic (the emulator counts them); about 10 s a
core."""

from __future__ import annotations

import pytest

pytest.importorskip("unicorn")

from pyharness import closed_loop, pil  # noqa: E402
from pyharness.commands.bench import WHILE_PLANNING_TARGETS, _PhaseBinding, _planning_steps  # noqa: E402


@pytest.mark.parametrize("core", pil.CORES)
def test_nmf_asymmetric_plan_within_the_step_caps_and_meets_constraints(core):
    t = pil.Target(core)
    t.run("nop", "GS_TGT_NOP")
    overhead = t.last.instructions
    b = _PhaseBinding(core, target=t)
    r = closed_loop.run(closed_loop.scenario("NM-F"), "natural", binding=b, keep_record=False)
    fsw = b.last_fsw
    idx = _planning_steps(fsw.rows)
    worst = max(fsw.stats[k].instructions - overhead for k in idx)
    assert worst <= WHILE_PLANNING_TARGETS[core], (core, worst)
    assert fsw.rows[idx[-1]][1] == 0          # the plan's last sub-step ended GS_OK
    assert r.plan_status == 0 and r.fallback == "none", (r.plan_status, r.fallback)
    assert r.meets_constraints, (r.final_q_error_max, r.final_rate_rad_s)

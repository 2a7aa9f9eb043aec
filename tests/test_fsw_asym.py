"""Flight module with an asymmetric planning inertia (issue 13, fsw.h GS_FSW_AXI_TOL): the
natural controller plans with gs_asym_planner_t in its PLAN phase under the per-step budget
and flies the closed form of asym.h; a body axisymmetric about x keeps the axisymmetric
family. The reference the module flies is checked against the independent double reference
(pyharness/reference/asym.py). Every test runs on the three host builds and takes seconds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, FSW_AXI_TOL, SOFT
from pyharness.reference.asym import AsymMotion

J_B = (0.0109, 0.0504, 0.0506)       # spacecraft B (nanosat_B_asymmetric)
Q0 = (math.cos(0.2), 0.0, math.sin(0.2), 0.0)
QF = (0.5, 0.5, 0.5, 0.5)
BINDINGS = pytest.mark.parametrize("b", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
PLAN, TRACK, HOLD = 5, 2, 3


def _caps(b):
    lib = b.lib
    return int(lib.GS_PLAN_ASYM_CAP) * int(lib.GS_PLAN_ASYM_UNIT_STAGES) * int(lib.GS_PLAN_ASYM_STAGE_UNITS) + 2 * int(lib.GS_PLAN_CAP_NATURAL)


@BINDINGS
def test_asymmetric_body_plans_and_flies_the_asymmetric_family(b):
    """Planned in the PLAN phase with budget 8 per step (no step spends more than 8 + the
    seed planner's overshoot), then the reference is the asymmetric closed form: it matches
    the double reference from the same w(0) and start attitude, and arrives at q_f."""
    f = b.fsw(J=J_B, plan_budget=8, w_max=0.05, max_missed=100)
    T, R, tau = 120.0, 20.0, 20.0   # R: the staged RJ pieces (docs/derivations.md §16) take ~2x the stages
    f.command("natural", QF, T, plan_reserve=R)
    lib = b.lib
    last, t_ms, rows = 0, 0, []
    while t_ms < 1000 * R:
        st, o = f.step(t_ms, Q0, (0.0, 0.0, 0.0))
        assert st == 0 and o.phase == PLAN
        assert o.plan_work - last <= 8 + int(lib.GS_PLAN_STEP_UNITS_MAX) and o.plan_cap in (0, _caps(b))
        last = o.plan_work
        t_ms += 100
    assert o.plan_status == 0 and o.fallback == 0 and o.plan_stage == 6 and o.plan_cap == _caps(b)
    # TRACK: direct samples of the asymmetric reference from R to T - tau (10 s apart)
    st, o = f.step(t_ms, Q0, (0.0, 0.0, 0.0))
    assert st == 0 and o.phase == TRACK
    w0, q_start = np.array(list(o.w_d), dtype=float), np.array(list(o.q_d), dtype=float)
    assert np.linalg.norm(w0) > 1e-3 and np.allclose(q_start, Q0, atol=1e-6)
    ref = AsymMotion(J_B, w0, q_start)
    tol = 1e-10 if b is DOUBLE else 2e-5
    for t_ms in range(int(1000 * R) + 10_000, int(1000 * (T - tau)), 10_000):
        st, o = f.step(t_ms, Q0, (0.0, 0.0, 0.0))
        assert st == 0 and o.phase == TRACK
        q, w = ref.eval(t_ms / 1000.0 - R)
        q = q.reshape(4) * (1.0 if float(q.reshape(4) @ np.array(list(o.q_d))) >= 0 else -1.0)
        assert np.allclose(list(o.q_d), q, atol=tol) and np.allclose(list(o.w_d), w.reshape(3), atol=tol)
    # the arrival: the reference at T - tau - R reaches q_f (GS_FSW_PLAN_MISS_TOL)
    q_end, _ = ref.eval(T - tau - R)
    assert abs(float(q_end.reshape(4) @ np.array(QF))) > math.cos(0.5 * (1e-7 if b is DOUBLE else 1e-4))
    st, o = f.step(int(1000 * (T - tau)) + 100, Q0, (0.0, 0.0, 0.0))
    assert st == 0 and o.phase == HOLD


@BINDINGS
def test_axisymmetric_body_keeps_the_axisymmetric_planner(b):
    """J2 = J3 within GS_FSW_AXI_TOL: the existing planner (its cap), not the asymmetric one;
    just above it the asymmetric planner."""
    lib = b.lib
    tol = 1e-8 if b is DOUBLE else FSW_AXI_TOL   # fsw.h GS_FSW_AXI_TOL
    for dj, asym in ((0.0, False), (0.5 * tol, False), (4.0 * tol, True)):
        J = (0.0109, 0.05 * (1.0 - dj), 0.05)
        f = b.fsw(J=J, plan_budget=4, w_max=0.05)
        f.command("natural", QF, 120.0, plan_reserve=5.0)
        st, o = f.step(0, Q0, (0.0, 0.0, 0.0))
        st, o = f.step(100, Q0, (0.0, 0.0, 0.0))
        st, o = f.step(200, Q0, (0.0, 0.0, 0.0))   # the planner's begin is a sub-step of its own
        assert st == 0 and o.phase == PLAN
        assert o.plan_cap == (_caps(b) if asym else int(lib.GS_PLAN_CAP_NATURAL)), (dj, asym)


@BINDINGS
def test_asymmetric_plan_in_the_command_step(b):
    """plan_reserve 0 with the full budget (software in the loop): planned in the command
    step, tracked at once; a budget too small for the whole plan is not ready (PLAN_TIME)."""
    f = b.fsw(J=J_B, plan_budget=4096, w_max=0.05)
    f.command("natural", QF, 120.0, plan_reserve=0.0)
    st, o = f.step(0, Q0, (0.0, 0.0, 0.0))
    assert st == 0 and o.phase == TRACK and o.plan_status == 0 and o.plan_cap == _caps(b)
    f = b.fsw(J=J_B, plan_budget=16, w_max=0.05)
    f.command("natural", QF, 120.0, plan_reserve=0.0)
    st, o = f.step(0, Q0, (0.0, 0.0, 0.0))
    assert st == 0 and o.phase == 1 and o.fallback == 5


@BINDINGS
def test_asymmetric_reference_is_set_up_a_stage_per_plan_step(b):
    """The flown reference's set-up (asym.c gsa_init_begin / gsa_init_next, with its Fourier
    or Hermite table) is spread over PLAN steps after the planner's last resume: several steps
    GS_PENDING with no planner cycle, then GS_OK and no fallback (one RJ-sized stage a step;
    in one step only when planning in the command step)."""
    f = b.fsw(J=J_B, plan_budget=4096, w_max=0.05)
    f.command("natural", QF, 120.0, plan_reserve=10.0)
    pending = int(b.lib.GS_PENDING)
    t_ms, cycles, ref_steps, o = 0, [], 0, None
    while t_ms < 10_000:
        st, o = f.step(t_ms, Q0, (0.0, 0.0, 0.0))
        assert st == 0 and o.phase == PLAN
        if cycles and o.plan_cycles == cycles[-1] and o.plan_cycles > 0 and o.plan_status == pending:
            ref_steps += 1
        cycles.append(o.plan_cycles)
        if o.plan_status != pending:
            break
        t_ms += 100
    assert o.plan_status == 0 and o.fallback == 0
    assert max(cycles) == 1        # the whole plan in one resume (budget 4096)
    assert ref_steps >= 5, ref_steps

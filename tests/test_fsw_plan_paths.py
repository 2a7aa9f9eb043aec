"""Flight module planning phase (csrc/fsw_plan.c): the paths the coverage gate (issue 10)
found untested, each asserting a status, a fallback reason or the flown reference against
an independent value, on the float, soft (GS_SOFT_KERNELS) and double builds.

- the fallback target of an axis command whose body x starts anti-parallel to the axis (a
  half turn about a reference axis perpendicular to body x, both choices of that axis);
- the pure spin takes the short way when q_f is given with the opposite sign, and a pure
  spin too fast for the rate range is a plan failure (GS_ERR_RANGE), not a reference;
- the hold of the PLAN phase: a plan-frame rate beyond GS_RATE_MAX (orbital frame) or a
  reserve longer than the hold's phase range is a plan failure;
- the asymmetric family's reference kinds: a rest plan and a rotation about a principal
  axis fly the pure spin, a body symmetric about another axis the axisymmetric closed form;
- the spin reference's peak-torque bounds (eq 5.43): each of the three bounds alone
  exceeding the limit is GS_FSW_FALLBACK_LIMITS.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT
from pyharness.reference.asym import AsymMotion
from pyharness.reference.quat import conj, exp as qexp, log as qlog, mul, rotate

BINDINGS = pytest.mark.parametrize("b", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
J_A = (0.0109, 0.05, 0.05)
QF = (0.5, 0.5, 0.5, 0.5)
QF_PHASE, TRACK, PLAN = 1, 2, 5
FB_NONE, FB_PLAN, FB_LIMITS, FB_PLAN_TIME = 0, 1, 2, 5


def _tol(b, single=2e-6, double=1e-12):
    return double if b is DOUBLE else single


def _budget(b) -> int:
    return int(b.lib.GS_FSW_PLAN_BUDGET_MAX)


def _fly_until_not_plan(f, q, w=(0.0, 0.0, 0.0), n=400):
    for k in range(n):
        st, o = f.step(100 * k, q, w)
        assert st == 0
        if o.phase != PLAN:
            return k, o
    raise AssertionError("still planning")


@BINDINGS
@pytest.mark.parametrize("q0", [(1.0, 0.0, 0.0, 0.0),
                                (math.cos(0.05), 0.0, math.sin(0.05), 0.0),
                                (math.cos(0.05), 0.0, 0.0, math.sin(0.05))],
                         ids=["identity", "about-y", "about-z"])
def test_axis_command_anti_parallel_falls_back_to_a_half_turn(b, q0):
    """Axis = -(body x at the command): the fallback target (QF on a plan not ready in the
    command step) is q_c turned by pi about a reference axis perpendicular to body x, so
    that body x points along the axis; body x tilted towards z or towards y picks the other
    perpendicular axis (fsw_plan.c axis_goal)."""
    q0 = np.array(q0)
    x = rotate(q0, np.array([1.0, 0.0, 0.0]))
    f = b.fsw(J=J_A)
    f.command("spin", QF, 200.0, spin_v=5.236e-3, axis=-x, plan_reserve=0.0)
    st, o = f.step(0, q0, (0.0, 0.0, 0.0))      # plan not done in one resume: PLAN_TIME
    assert st == 0 and o.phase == QF_PHASE and o.fallback == FB_PLAN_TIME
    qd = np.array(list(o.q_d))
    assert abs(np.linalg.norm(qd) - 1.0) < 1e-6
    np.testing.assert_allclose(rotate(qd, np.array([1.0, 0.0, 0.0])), -x, atol=_tol(b, 1e-6))
    r = mul(qd, conj(q0))                      # the turn in reference axes
    assert abs(r[0]) < _tol(b, 1e-6)              # a half turn
    assert abs(float(np.dot(r[1:], x))) < _tol(b, 1e-6)   # about an axis perpendicular to body x


@BINDINGS
def test_purespin_takes_the_short_way_for_a_negated_target(b):
    """q_f and -q_f are one attitude: the pure spin's rate is the short way's,
    |a| T_a = 2 acos(1/2) for QF from the identity, whichever sign the command gives."""
    R, T = 0.5, 120.0
    for qf in (QF, tuple(-x for x in QF)):
        f = b.fsw(J=J_A)
        f.command("purespin", qf, T, plan_reserve=R)
        k, o = _fly_until_not_plan(f, (1.0, 0.0, 0.0, 0.0))
        assert o.phase == TRACK and o.fallback == FB_NONE
        want = qlog(np.array(QF)) / (T - 20.0 - R)
        np.testing.assert_allclose(list(o.w_d), want, rtol=_tol(b, 1e-5))


@BINDINGS
def test_purespin_beyond_the_rate_range_is_a_plan_failure(b):
    """A 2 rad turn about body x in T_a = 0.15 s: the pure spin's rate 13.3 rad/s is beyond
    GS_RATE_MAX, so its motion is refused (GS_ERR_RANGE, fallback PLAN); in T_a = 0.3 s
    (6.7 rad/s) the reference is built and refused by the actuator limits instead."""
    qf = (math.cos(1.0), math.sin(1.0), 0.0, 0.0)
    for T, fb, status in ((20.15, FB_PLAN, "GS_ERR_RANGE"), (20.3, FB_LIMITS, "GS_OK")):
        f = b.fsw(J=J_A)
        f.command("purespin", qf, T, plan_reserve=0.0)
        st, o = f.step(0, (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        assert st == 0 and o.phase == QF_PHASE and o.fallback == fb
        assert b.status_name(o.plan_status) == status


@BINDINGS
def test_hold_beyond_the_rate_range_is_a_plan_failure(b):
    """Orbital frame: a body rate of 9 rad/s against an orbit-frame rate of -9 rad/s is a
    plan-frame rate of 18 rad/s, beyond GS_RATE_MAX: the PLAN phase's hold cannot be set up."""
    f = b.fsw(J=J_A, orbital_frame=1, w_max=10.0)
    f.command("natural", QF, 120.0, plan_reserve=1.0)
    st, o = f.step(0, (1.0, 0.0, 0.0, 0.0), (9.0, 0.0, 0.0), q_oi=(1.0, 0.0, 0.0, 0.0), w_oi_I=(-9.0, 0.0, 0.0))
    assert st == 0 and o.phase == QF_PHASE and o.fallback == FB_PLAN
    assert b.status_name(o.plan_status) == "GS_ERR_RANGE"


@BINDINGS
def test_reserve_beyond_the_hold_phase_range_is_a_plan_failure(b):
    """The hold at 10 rad/s keeps its phase within GS_PHASE_MAX only up to
    t_max = 2 GS_PHASE_MAX / 10 s: a longer reserve is GS_ERR_TIME before any planning, a
    shorter one plans."""
    phase_max = 1.0e6 if b is DOUBLE else 1024.0          # types.h GS_PHASE_MAX
    t_max = 2.0 * phase_max / 10.0
    for R, fb in ((1.5 * t_max, FB_PLAN), (0.5 * t_max, None)):
        f = b.fsw(J=J_A, w_max=10.0)
        f.command("natural", QF, 4.0 * t_max, plan_reserve=R)
        st, o = f.step(0, (1.0, 0.0, 0.0, 0.0), (10.0, 0.0, 0.0))
        assert st == 0
        if fb is None:
            assert o.phase == PLAN and o.fallback == FB_NONE
        else:
            assert o.phase == QF_PHASE and o.fallback == fb and b.status_name(o.plan_status) == "GS_ERR_TIME"


J_B = (0.0109, 0.0504, 0.0506)
Q0 = (math.cos(0.2), 0.0, math.sin(0.2), 0.0)


@BINDINGS
@pytest.mark.parametrize("case", ["rest", "x-turn", "symmetric-z"])
def test_asymmetric_family_flies_each_reference_kind(b, case):
    """The natural controller on a body not axisymmetric about x plans the asymmetric
    family; its reference is a pure spin for a rest plan (w0 = 0) and for a turn about the
    principal x axis (w0 along x), and the axisymmetric closed form for a body symmetric
    about z: each matches the independent double reference from the flown w0 and arrives."""
    q0, qf, J = {"rest": (Q0, Q0, J_B),
                 "x-turn": ((1.0, 0.0, 0.0, 0.0), (math.cos(0.5), math.sin(0.5), 0.0, 0.0), J_B),
                 "symmetric-z": (Q0, QF, (0.05, 0.05, 0.0109))}[case]
    T, R, tau = 120.0, 1.0, 20.0
    f = b.fsw(J=J, w_max=0.05, max_missed=100, plan_budget=_budget(b))
    f.command("natural", qf, T, plan_reserve=R)
    k, o = _fly_until_not_plan(f, q0)
    assert o.phase == TRACK and o.fallback == FB_NONE and o.plan_status == 0
    w0 = np.array(list(o.w_d))
    if case == "rest":
        assert np.all(w0 == 0.0)
    elif case == "x-turn":
        np.testing.assert_allclose(w0, [1.0 / (T - tau - R), 0.0, 0.0], rtol=_tol(b, 1e-5), atol=1e-15)
    # the flown reference against the double reference started at the first TRACK sample
    t1 = 0.1 * k - R
    ref = AsymMotion(J, w0, np.array(list(o.q_d)))
    tol = 1e-9 if b is DOUBLE else 5e-5
    for t_ms in range(100 * k + 10_000, int(1000 * (T - tau)), 10_000):
        st, o = f.step(t_ms, q0, (0.0, 0.0, 0.0))
        assert st == 0 and o.phase == TRACK
        q, w = ref.eval(t_ms / 1000.0 - R - t1)
        q = q.reshape(4) * (1.0 if float(q.reshape(4) @ np.array(list(o.q_d))) >= 0 else -1.0)
        np.testing.assert_allclose(list(o.q_d), q, atol=tol)
        np.testing.assert_allclose(list(o.w_d), w.reshape(3), atol=tol)
    q_end, _ = ref.eval(T - tau - R - t1)
    assert abs(float(q_end.reshape(4) @ np.array(qf))) > math.cos(0.5 * 1e-3)


def _spin_torque_bounds(b, J, v, T_a, w_max):
    """eq 5.43's three peak-torque bounds of the plan the module makes (same request)."""
    p = b.plan_spin(J, v, (1.0, 0.0, 0.0, 0.0), T_a, w_max, q_f=QF, cost="effort")
    z, al, vv = p["zeta"], p["v"] + p["psi"], p["v"]
    n = [0.5 * abs(J[2] - J[1]) * z * z, abs(z * (J[1] * al + (J[0] - J[2]) * vv)),
         abs(z * (J[2] * al + (J[0] - J[1]) * vv))]
    w0 = (vv, z * math.sin(p["beta"]), z * math.cos(p["beta"]))
    return n, w0


def _momentum_ok(J, w0, T_a, u_max, du_max, spinup_frac=0.5):
    """fsw_plan.c within_limits from rest with h_max not binding: the spin-up time."""
    h_up = max(J[i] * abs(w0[i]) for i in range(3))
    return h_up <= u_max * (spinup_frac * T_a - u_max / du_max)


@BINDINGS
@pytest.mark.parametrize("J", [(0.0109, 0.04, 0.05), (0.0109, 0.05, 0.04)], ids=["J2<J3", "J2>J3"])
def test_spin_reference_torque_bounds_each_trigger_the_limits_fallback(b, J):
    """The spin reference is refused (GS_FSW_FALLBACK_LIMITS) when any of its eq 5.43 peak
    torques n1 = |J3 - J2| zeta^2 / 2, n2, n3 exceeds half of u_max, even when the
    momentum and spin-up checks pass; u_max is set between the bounds so that each of them is
    the first to exceed it (J2 < J3: n3 is the largest, J2 > J3: n2)."""
    v, T, tau, R, w_max = 0.05, 200.0, 20.0, 1.0, 0.2
    T_a = T - tau - R
    n, w0 = _spin_torque_bounds(b, J, v, T_a, w_max)
    mid = sorted(n)
    assert mid[0] == n[0]                                    # n1 the smallest here
    cases = [(1.0 * n[0], False),                            # n1 > u_max / 2
             (1.5 * mid[1], False),                          # n1 ok, the middle one exceeds
             (1.5 * mid[2], False),                          # only the largest exceeds
             (3.0 * mid[2], True)]                           # all within
    for u_max, want_ok in cases:
        assert all(x <= 0.5 * u_max for x in n) == want_ok
        f = b.fsw(J=J, w_max=w_max, u_max=u_max, du_max=1.0, h_max=1.0, plan_budget=_budget(b))
        f.command("spin", QF, T, spin_v=v, plan_reserve=R)
        k, o = _fly_until_not_plan(f, (1.0, 0.0, 0.0, 0.0))
        assert o.plan_status == 0
        if u_max > n[0]:
            assert _momentum_ok(J, w0, T_a, u_max, 1.0)            # the torque bound decides
        if want_ok:
            assert o.phase == TRACK and o.fallback == FB_NONE
        else:
            assert o.phase == QF_PHASE and o.fallback == FB_LIMITS


def _arrival_of_flown_reference(f, b, J, q0, qf, T, R, tau, t0_ms):
    """Fly the PLAN phase from t0_ms to TRACK; the flown reference (from its first TRACK
    sample) against the double reference, and its arrival at qf within 1e-3 rad."""
    k = 0
    while True:
        st, o = f.step(t0_ms + 100 * k, q0, (0.0, 0.0, 0.0))
        assert st == 0
        if o.phase != PLAN:
            break
        k += 1
        assert k < 400
    assert o.phase == TRACK and o.fallback == FB_NONE and o.plan_status == 0
    t1 = 0.1 * k - R
    ref = AsymMotion(J, np.array(list(o.w_d)), np.array(list(o.q_d)))
    st, o = f.step(t0_ms + 100 * k + 10_000, q0, (0.0, 0.0, 0.0))
    q, _ = ref.eval(10.0)
    q, qd = q.reshape(4), np.array(list(o.q_d))
    np.testing.assert_allclose(qd, q if float(q @ qd) >= 0 else -q, atol=1e-9 if b is DOUBLE else 5e-5)
    q_end, _ = ref.eval(T - tau - R - t1)
    return abs(float(q_end.reshape(4) @ np.array(qf)))


@BINDINGS
@pytest.mark.parametrize("when", ["during-set-up", "after-flight"])
def test_asymmetric_reference_set_up_restarts_for_a_new_command(b, when):
    """The asymmetric reference is set up a stage per step after the plan (fsw_plan.c
    finish_asym); a new command either in the middle of that set-up or after the first
    reference was set up (its stage then "done") starts the set-up anew from the new plan:
    the second reference arrives at the second target, not at the first (the staged
    set-up's "not begun" mark is distinct from both a stage due and "done")."""
    J, T, R, tau = J_B, 120.0, 10.0, 20.0
    qf2 = (math.cos(0.4), 0.0, 0.0, math.sin(0.4))
    f = b.fsw(J=J, w_max=0.05, max_missed=100, plan_budget=_budget(b))
    f.command("natural", QF, T, plan_reserve=R)
    k = 0
    while True:                                    # until the planner is done ...
        st, o = f.step(100 * k, Q0, (0.0, 0.0, 0.0))
        k += 1
        assert st == 0 and o.phase == PLAN and k < 100
        if o.plan_stage == 6:
            break
    st, o = f.step(100 * k, Q0, (0.0, 0.0, 0.0))   # ... and one stage of the set-up done
    k += 1
    assert st == 0 and o.phase == PLAN and b.status_name(o.plan_status) == "GS_PENDING"
    if when == "after-flight":
        while o.phase == PLAN:
            st, o = f.step(100 * k, Q0, (0.0, 0.0, 0.0))
            k += 1
        assert o.phase == TRACK and o.fallback == FB_NONE
    f.command("natural", qf2, T, plan_reserve=R)
    assert _arrival_of_flown_reference(f, b, J, Q0, qf2, T, R, tau, 100 * k) > math.cos(0.5 * 1e-3)


FB_PLAN_MISS = 4


@BINDINGS
def test_spin_plan_within_the_planner_tolerance_but_beyond_the_module_one_falls_back(b):
    """A spin plan to a target 0.54 rad about an axis 1e-4 rad off body x: the float planner
    meets its own GS_PLAN_ANGLE_TOL (1e-3 rad) with a miss of a few 1e-4 rad (the plan the
    module asks for, planned again here: T_a = T - tau - reserve), beyond the module's
    GS_FSW_PLAN_MISS_TOL = 1e-4 rad, so the module falls back (GS_FSW_FALLBACK_PLAN_MISS,
    plan status GS_OK) to the direct q_f law. The double planner's miss is at rounding level
    (GS_FSW_PLAN_MISS_TOL = 1e-7 rad there): it tracks the plan."""
    qf = np.array([0.9637133737812202, 0.266939169388456, 2.156574481098931e-06, 1.141786688507301e-04])
    qf = tuple(qf / np.linalg.norm(qf))
    J, T, v, w_max = (0.0109, 0.05, 0.05), 102.5, 0.004, 0.1
    p = b.plan_spin(J, v, (1.0, 0.0, 0.0, 0.0), T - 20.0 - 16.0, w_max, q_f=qf)
    miss = p["angle_error_rad"]
    assert miss <= 1e-3
    f = b.fsw(J=J, w_max=w_max, max_missed=100, plan_budget=_budget(b))
    f.command("spin", qf, T, spin_v=v)
    k, o = _fly_until_not_plan(f, (1.0, 0.0, 0.0, 0.0))
    assert b.status_name(o.plan_status) == "GS_OK"
    if b is DOUBLE:
        assert miss <= 1e-7 and o.phase == TRACK and o.fallback == FB_NONE
    else:
        assert miss > 1e-4 and o.phase == QF_PHASE and o.fallback == FB_PLAN_MISS


@BINDINGS
@pytest.mark.parametrize("T, reserve, fallback, status", [(200.0, 0.01, FB_PLAN_TIME, "GS_ERR_TIME"),
                                                          (30.0, 10.0, FB_PLAN, "GS_ERR_TIME")],
                         ids=["reserve-under-a-cycle", "no-time-left"])
def test_axis_goal_latched_on_a_fall_back_before_the_start_sub_step(b, T, reserve, fallback, status):
    """The axis goal is latched in the START sub-step (gsf_plan_goal), not in the command
    step; a fall-back before it (a reserve below dt/4: PLAN_TIME in the command step; a
    reserve that leaves no time: the set-up fails) still flies QF to q_c turned the shortest
    way onto the axis, not to the command's unused q_f."""
    q0 = np.array([math.cos(0.3), 0.0, 0.0, math.sin(0.3)])
    axis = np.array([0.0, 0.6, 0.8])
    f = b.fsw(J=J_A)
    f.command("spin", QF, T, spin_v=5.236e-3, axis=axis, plan_reserve=reserve)
    st, o = f.step(0, q0, (0.0, 0.0, 0.0))
    assert st == 0 and o.phase == QF_PHASE and o.fallback == fallback
    assert b.status_name(o.plan_status) == status
    qd = np.array(list(o.q_d))
    np.testing.assert_allclose(rotate(qd, np.array([1.0, 0.0, 0.0])), axis, atol=_tol(b, 1e-6))
    x = rotate(q0, np.array([1.0, 0.0, 0.0]))
    r = mul(qd, conj(q0))                      # the shortest turn: about x cross axis
    n = np.cross(x, axis) / np.linalg.norm(np.cross(x, axis))
    np.testing.assert_allclose(r[1:] / np.linalg.norm(r[1:]), n, atol=_tol(b, 1e-5))

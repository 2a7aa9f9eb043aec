"""Flight module (gs_fsw_*): planning out of the control step (fsw.h "Planning out of the
control step"), the plan adapters' checks and fallbacks, and the regression inputs of
issue 10 (findings 1, 4 and 8 through the flight step; the pure-spin reference; the
stepper-failure fallback). Every test runs on the three host builds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT
from pyharness.reference.quat import conj, exp as qexp, log as qlog, mul, rotate

J_A = (0.0109, 0.05, 0.05)
QF = (0.5, 0.5, 0.5, 0.5)
BINDINGS = pytest.mark.parametrize("b", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
PLAN, TRACK, HOLD, QF_PHASE, SPIN = 5, 2, 3, 1, 4


def _tol(b, single=2e-6, double=1e-12):
    return double if b is DOUBLE else single


def _finite(o):
    return all(math.isfinite(x) for x in [*o.torque, *o.dipole, *o.q_d, *o.w_d, o.angle_err, o.w_err, o.t_man])


def _fly(f, n, q=(1, 0, 0, 0), w=(0, 0, 0), t0=0, step_ms=100, **kw):
    """n steps with a constant measurement; the outputs as a list of plain dicts."""
    rows = []
    for k in range(n):
        st, o = f.step(t0 + step_ms * k, q, w, **kw)
        rows.append({"st": st, "phase": o.phase, "fallback": o.fallback, "plan_status": o.plan_status,
                     "work": o.plan_work, "cap": o.plan_cap, "stage": o.plan_stage, "cycles": o.plan_cycles,
                     "q_d": list(o.q_d), "w_d": list(o.w_d), "torque": list(o.torque), "finite": _finite(o)})
    return rows


@BINDINGS
def test_plan_phase_holds_the_start_attitude_then_tracks_on_time(b):
    """Timeline: PLAN (holding the command-time attitude at rest) for exactly plan_reserve,
    work and cap reported while planning, then the planned reference from plan_reserve to
    T - tau, then the hold; the reference arrives at q_f at T - tau."""
    f = b.fsw(J=J_A, plan_budget=8, w_max=0.05)
    q0 = (math.cos(0.2), 0.0, math.sin(0.2), 0.0)
    f.command("natural", QF, 120.0, plan_reserve=3.0)
    rows = _fly(f, 1001, q=q0)
    phases = [r["phase"] for r in rows]
    assert phases[:30] == [PLAN] * 30 and phases[30] == TRACK and phases[999] == TRACK and phases[1000] == HOLD
    assert all(r["st"] == 0 and r["finite"] for r in rows)
    for r in rows[:30]:   # the hold: the start attitude, at rest, no torque needed
        assert np.allclose(r["q_d"], q0, atol=_tol(b)) and r["w_d"] == [0.0, 0.0, 0.0]
        assert np.allclose(r["torque"], 0.0, atol=1e-12)
    work = [r["work"] for r in rows]
    assert work[0] == 0 and work[-1] > 0 and all(a <= c for a, c in zip(work, work[1:]))
    assert rows[-1]["cap"] > 0 and rows[-1]["work"] <= rows[-1]["cap"]
    assert rows[-1]["stage"] == 6 and rows[-1]["cycles"] >= 1 and rows[-1]["plan_status"] == 0
    # the reference arrives at q_f at T - tau: the last tracking sample is dt before it
    qd = np.array(rows[999]["q_d"])
    assert abs(abs(float(qd @ np.array(QF)))) > math.cos(0.5 * 0.02)


@BINDINGS
def test_budget_bounds_the_work_of_every_step(b):
    """No step spends more than cfg.plan_budget + GS_PLAN_STEP_UNITS_MAX - 1 work units."""
    budget = 3
    f = b.fsw(J=J_A, plan_budget=budget, w_max=0.05)
    f.command("spin", QF, 200.0, spin_v=5.236e-3, plan_reserve=60.0)
    rows = _fly(f, 620)
    work = [r["work"] for r in rows]
    over = int(b.lib.GS_PLAN_STEP_UNITS_MAX) - 1
    assert max(np.diff(work)) <= budget + over
    assert rows[-1]["phase"] == TRACK and rows[-1]["plan_status"] == 0
    assert rows[-1]["cycles"] >= math.ceil(work[-1] / (budget + over))


@BINDINGS
def test_plan_not_ready_by_the_reserve_falls_back(b):
    """A reserve of one cycle cannot hold a plan: GS_FSW_FALLBACK_PLAN_TIME, QF to q_f."""
    f = b.fsw(J=J_A, plan_budget=1)
    f.command("natural", QF, 120.0, plan_reserve=0.1)
    rows = _fly(f, 3)
    assert rows[0]["phase"] == PLAN
    assert rows[1]["phase"] == QF_PHASE and rows[1]["fallback"] == 5
    assert np.allclose(rows[2]["q_d"], QF, atol=1e-6) and rows[2]["w_d"] == [0.0, 0.0, 0.0]


@BINDINGS
def test_reserve_leaving_no_time_is_a_plan_failure(b):
    f = b.fsw(J=J_A)
    f.command("natural", QF, 30.0, plan_reserve=10.0)     # T - tau - reserve = 0
    rows = _fly(f, 2)
    assert rows[0]["phase"] == QF_PHASE and rows[0]["fallback"] == 1
    assert b.status_name(rows[0]["plan_status"]) == "GS_ERR_TIME"


@BINDINGS
def test_gains_follow_the_phase(b):
    """PLAN flies the tracking gains, QF the QF gains: the unsaturated torque is the PD law
    with the phase's gains (eq 4.80) on the same error."""
    J = np.array(J_A)
    q = np.array([math.cos(0.001), math.sin(0.001), 0.0, 0.0])
    w = np.array([1e-5, -2e-5, 0.0])
    cfg = dict(J=J_A, k_w_qf=0.3, k_q_qf=0.05, k_w_track=1.2, k_q_track=0.6, du_max=1e3)
    for controller, kw, kq, qd in (("natural", 1.2, 0.6, (1, 0, 0, 0)), ("qf", 0.3, 0.05, (1, 0, 0, 0))):
        f = b.fsw(**cfg)
        f.command(controller, qd if controller == "qf" else QF, 120.0, plan_reserve=5.0)
        st, o = f.step(0, (1, 0, 0, 0), (0, 0, 0))       # latches: the hold is identity at rest
        st, o = f.step(100, q, w)
        qe = mul(conj(np.array(qd, float)), q)
        u = -kw * J * w - kq * J * np.sign(qe[0]) * qe[1:]
        assert o.phase == (PLAN if controller == "natural" else QF_PHASE)
        assert np.allclose(list(o.torque), u, rtol=1e-5, atol=1e-12)


@BINDINGS
def test_purespin_reference_is_the_constant_rate_eigenaxis_motion(b):
    """plan_purespin_ref (Lemma 7): q_d(t) = q_i (x) exp((t - R) a), a = log(q_i* (x) q_f) / T_a,
    T_a = T - tau - R, w_d = a; built in the PLAN phase (no planner work), arriving at q_f."""
    q_i = np.array([math.cos(0.3), 0.0, 0.0, math.sin(0.3)])
    R = 0.5
    f = b.fsw(J=J_A)
    f.command("purespin", QF, 120.0, plan_reserve=R)
    Q = mul(conj(q_i), np.array(QF))
    Q = Q if Q[0] >= 0 else -Q
    a = qlog(Q) / (100.0 - R)
    for k in range(1000):
        st, o = f.step(100 * k, q_i, (0, 0, 0))
        assert st == 0 and o.plan_work == 0 and o.fallback == 0
        if k < 5:
            assert o.phase == PLAN and np.allclose(list(o.q_d), q_i, atol=_tol(b))
            continue
        assert o.phase == TRACK
        if k in (5, 6, 250, 999):
            want = mul(q_i, qexp((0.1 * k - R) * a))
            want = want if float(want @ np.array(list(o.q_d))) >= 0 else -want
            assert np.allclose(list(o.q_d), want, atol=_tol(b, 5e-6)), k
            assert np.allclose(list(o.w_d), a, rtol=_tol(b, 1e-5)), k    # constant body rate
    end = mul(q_i, qexp((100.0 - R) * a))
    assert abs(float(end @ np.array(QF))) == pytest.approx(1.0, abs=1e-12)
    st, o = f.step(100 * 1000, q_i, (0, 0, 0))
    assert o.phase == HOLD and np.allclose(list(o.q_d), QF, atol=1e-6)


@BINDINGS
def test_stepper_failure_falls_back_with_its_status(b):
    """The reference stepper counts samples, not time: stamps 0.08 % early pass the timing
    check without a resync, so its grid runs ahead of the clock. A hold whose phase limit
    (t_max = 2 GS_PHASE_MAX / |w_c|) is just past the reserve then fails to sample before the
    PLAN phase ends: fsw_control falls back (GS_FSW_FALLBACK_PLAN) with the stepper's status."""
    phase_max = 1.0e6 if b is DOUBLE else 1024.0
    t_ref = 20_000.0 if b is not DOUBLE else 250_000.0
    w_c = 2.0 * phase_max / (t_ref + 1.0)           # t_max (coning.h) just past the reserve
    # the plan leaves the hold's rate w_c (8 rad/s in double): since issue 14 the feasibility
    # check counts that change of body rate as wheel momentum, so the actuators must carry it
    # for the plan to be accepted and the stepper path to be reached
    big = {"u_max": 1.0, "du_max": 100.0, "h_max": 1.0} if b is DOUBLE else {}
    f = b.fsw(J=J_A, dt=10.0, **big)
    f.command("natural", QF, t_ref + 20.0 + 100.0, plan_reserve=t_ref)
    q, w = (1, 0, 0, 0), (w_c, 0.0, 0.0)
    last = None
    for k in range(int(t_ref / 9.992) + 10):
        st, o = f.step(9992 * k, q, w)
        assert st == 0 and _finite(o)
        if o.phase != PLAN:
            last = o
            break
    assert last is not None and last.phase == QF_PHASE and last.fallback == 1
    assert b.status_name(last.plan_status) == "GS_ERR_TIME"
    assert last.t_man > 0.99 * t_ref and last.plan_work > 0     # held (and planned) until the stepper ran out


@BINDINGS
def test_finding4_huge_orbit_rate_is_a_sensor_fault_not_a_good_step(b):
    """Issue 10 finding 4: w_oi_I = [FLT_MAX, 0, 0] with orbital_frame = 1 gave GS_OK with
    w_err = +Inf. Now GS_ERR_SENSOR with the finite safe output."""
    f = b.fsw(J=J_A, orbital_frame=1)
    f.command("qf", (1, 0, 0, 0), 100.0)
    big = float(np.finfo(np.float32).max)
    st, o = f.step(0, (1, 0, 0, 0), (0, 0, 0), q_oi=(1, 0, 0, 0), w_oi_I=(big, 0.0, 0.0))
    assert b.status_name(st) == "GS_ERR_SENSOR" and _finite(o)
    st, o = f.step(100, (1, 0, 0, 0), (0, 0, 0), q_oi=(1, 0, 0, 0), w_oi_I=(1e-3, 0.0, 0.0))
    assert st == 0 and _finite(o)


@BINDINGS
def test_finding4_rate_reference_beyond_the_rate_bound_is_rejected(b):
    """A pure spin end at 9 rad/s plus an orbit rate of 5 rad/s about the same axis needs a
    rate reference of 14 rad/s: GS_ERR_RANGE with the safe output, never a GS_OK with a
    rate the tracking law was not validated for."""
    f = b.fsw(J=J_A, orbital_frame=1, w_max=10.0)
    f.command("purespin", (1, 0, 0, 0), 30.0, spin_v=9.0, end="spin")
    st, o = f.step(0, (1, 0, 0, 0), (0, 0, 0), q_oi=(1, 0, 0, 0), w_oi_I=(0.0, 0.0, 0.0))
    saw = []
    for k in range(1, 400):
        st, o = f.step(100 * k, (1, 0, 0, 0), (9.0, 0, 0), q_oi=(1, 0, 0, 0), w_oi_I=(5.0, 0.0, 0.0))
        assert _finite(o)
        saw.append(b.status_name(st))
    assert "GS_ERR_RANGE" in saw
    assert all(s in ("GS_OK", "GS_ERR_RANGE") for s in saw)


@BINDINGS
def test_finding8_spin_end_phase_after_days(b):
    """Issue 10 finding 8: the spin-end phase reduction converts th / 4 pi to int32 only after
    a float range check. After 48 days at 9 rad/s (th = 3.8e7 rad) the reference stays a
    unit quaternion about body x at the spin rate."""
    f = b.fsw(J=J_A, w_max=10.0)
    f.command("purespin", (1, 0, 0, 0), 30.0, spin_v=9.0, end="spin")
    rows = _fly(f, 120)                                        # into the spin end (T - tau = 10 s)
    assert rows[-1]["phase"] == SPIN
    t_late = 4_200_000_000
    for t in (2_100_000_000, t_late):                          # too-long gaps: resync
        st, o = f.step(t, (1, 0, 0, 0), (9.0, 0, 0))
        assert b.status_name(st) == "GS_ERR_DT" and _finite(o)
    st, o = f.step(t_late + 100, (1, 0, 0, 0), (9.0, 0, 0))
    assert st == 0 and o.phase == SPIN and _finite(o)
    qd = np.array(list(o.q_d))
    assert abs(np.linalg.norm(qd) - 1.0) < 1e-6 and abs(qd[2]) < 1e-6 and abs(qd[3]) < 1e-6
    assert list(o.w_d)[0] == pytest.approx(9.0)


@BINDINGS
def test_finding1_slender_spin_command_ends_with_a_status(b):
    """Issue 10 finding 1 through the flight step: J = [1, 1, 1e-4] (accepted by init), a spin
    command with T = 1e6 s and spin_v = 9 hung the planner on ARM. The flight module now
    ends planning with a status within the cap, in bounded steps, every output finite."""
    f = b.fsw(J=(1.0, 1.0, 1e-4), w_max=10.0, plan_budget=8)
    f.command("spin", (1, 0, 0, 0), 1e6, spin_v=9.0, plan_reserve=600.0)
    for k in range(6000):
        st, o = f.step(100 * k, (1, 0, 0, 0), (0, 0, 0))
        assert st == 0 and _finite(o)
        assert o.plan_work <= max(o.plan_cap, 0) or o.plan_cap == 0
        if o.phase != PLAN:
            break
    assert o.phase != PLAN
    if o.fallback != 0:
        assert o.phase == QF_PHASE and o.plan_status != 0


@BINDINGS
def test_axis_target_points_body_x_and_holds_the_plans_arrival(b):
    """Sail family (GS_FSW_TARGET_AXIS): only the direction of body x is commanded; the module
    holds the attitude its plan reaches, whose body x is along the axis."""
    axis = rotate(np.array(QF), np.array([1.0, 0.0, 0.0]))
    f = b.fsw(J=J_A, w_max=0.05, plan_budget=256)
    f.command("spin", QF, 150.0, spin_v=5.236e-3, axis=axis, plan_reserve=30.0)
    rows = _fly(f, 1400)
    assert rows[-1]["phase"] == HOLD and rows[-1]["fallback"] == 0, rows[-1]
    qd = np.array(rows[-1]["q_d"])
    x = rotate(qd, np.array([1.0, 0.0, 0.0]))
    assert math.acos(min(1.0, float(x @ axis))) < 2e-4
    # during the fallback-free PLAN phase the goal was not needed; an axis QF fallback
    # (zero reserve) turns the command-time attitude the shortest way onto the axis
    g = b.fsw(J=J_A, w_max=0.2)
    g.command("spin", QF, 150.0, spin_v=5.236e-3, axis=axis, plan_reserve=0.1)
    rows = _fly(g, 3)
    assert rows[1]["fallback"] == 5
    qd = np.array(rows[2]["q_d"])
    assert math.acos(min(1.0, float(rotate(qd, np.array([1.0, 0, 0])) @ axis))) < 1e-5


def test_command_validation_of_the_new_fields():
    from pyharness.flight import GeoslewError

    f = FLOAT.fsw(J=J_A)
    for kw, status in ((dict(controller="natural", q_f=QF, T=100.0, axis=(1, 0, 0)), "GS_ERR_CONFIG"),
                       (dict(controller="spin", q_f=QF, T=100.0, spin_v=0.01, axis=(0, 0, 0)), "GS_ERR_ZERO_NORM"),
                       (dict(controller="spin", q_f=QF, T=100.0, spin_v=0.01, axis=(float("nan"), 0, 0)),
                        "GS_ERR_NONFINITE"),
                       (dict(controller="natural", q_f=QF, T=100.0, plan_reserve=-1.0), "GS_ERR_RANGE"),
                       (dict(controller="natural", q_f=QF, T=100.0, plan_reserve=100.0), "GS_ERR_RANGE"),
                       (dict(controller="natural", q_f=QF, T=100.0, plan_reserve=float("inf")), "GS_ERR_NONFINITE")):
        with pytest.raises(GeoslewError) as e:
            f.command(**kw)
        assert e.value.name == status
    with pytest.raises(GeoslewError) as e:
        FLOAT.fsw(J=J_A, plan_budget=int(FLOAT.lib.GS_FSW_PLAN_BUDGET_MAX) + 1)
    assert e.value.name == "GS_ERR_RANGE"

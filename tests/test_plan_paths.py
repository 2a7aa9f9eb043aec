"""Planner paths (csrc/plan.c) the coverage gate (issue 10) found untested, each asserting the
status and the plan against independent values, on the float, soft (GS_SOFT_KERNELS) and
double builds:

- the rest plan (q_f = q_i): no root of h_n is counted, the plan is w0 = 0 and reports one
  root (plan.h: roots_found >= 1 on GS_OK);
- the forward model of roots on high logarithm branches (half-angle phases beyond
  PLAN_PHASE_FAST = 200 rad take the reduced product form, plan_attitude_at_T): a spherical
  body with rot_max ~ 500 rad polishes every branch's root, and still plans the short way;
- axis targets near the rate bound and nearly opposite body x (family lower bounds beyond
  the bound, golden-section points outside it), checked by independent quaternion algebra;
- least-effort plans whose effort overflows have no feasible member;
- a planner changed by its caller (gs_planner_t is caller memory, no input gives undefined
  behaviour): an unknown job step is dropped, and a refining pass that admits no root is
  followed by the pass that refines every root, with the same plan.
(Bad requests of these paths: tests/_bad_inputs_plan.py.)
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT, Cone, GeoslewError
from pyharness.reference import quat as rq
from pyharness.reference import spin as rspin

BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
ALL = pytest.mark.parametrize("build", list(BUILDS))
ID = (1.0, 0.0, 0.0, 0.0)
TOL = {"float": 1e-3, "soft": 1e-3, "double": 1e-9}   # GS_PLAN_ANGLE_TOL


@ALL
def test_rest_plan_reports_one_root(build):
    b = BUILDS[build]
    q = (math.cos(0.3), 0.0, math.sin(0.3), 0.0)
    r = b.plan_natural(0.0109, 0.05, q, q, 100.0, 0.05)
    assert r["roots_found"] == 1 and r["branch"] == 0
    assert np.all(r["w0"] == 0.0) and r["energy_J"] == 0.0 and r["angle_error_rad"] <= TOL[build]
    np.testing.assert_allclose(abs(float(np.dot(r["q_T"], q))), 1.0, atol=1e-6)


@ALL
def test_spherical_body_polishes_high_branches_and_plans_the_short_way(build):
    """J1 = Js: natural motion is a constant body rate, q(t) = q_i exp(t w0), one root per
    branch n (|u| = theta + 2 pi n); with T w_max = 500 rad every branch up to |n| = 79 is
    refined, the high ones through the reduced product form, and the least-energy plan is the
    principal logarithm's, w0 = log(q_i* q_f) / T (independent double reference)."""
    b = BUILDS[build]
    qf = np.array([0.5, 0.5, 0.5, 0.5])
    T = 100.0
    r = b.plan_natural(1.0, 1.0, ID, qf, T, 5.0)
    want = rq.log(qf) / T
    np.testing.assert_allclose(r["w0"], want, rtol=1e-5 if build != "double" else 1e-10)
    assert r["branch"] == 0 and r["angle_error_rad"] <= TOL[build]
    assert r["roots_found"] >= 100                       # a root on (nearly) every branch
    np.testing.assert_allclose(r["energy_J"], 0.5 * float(want @ want), rtol=1e-5)


def _body_x_at_T(r, T):
    """Body x at T of the reported spin plan, from the independent double quaternion
    algebra: q(T) = exp(T a) exp(T (v + psi) e_x), a = [-psi, zeta sin beta, zeta cos beta]."""
    a = np.array([-r["psi"], r["zeta"] * math.sin(r["beta"]), r["zeta"] * math.cos(r["beta"])])
    q = rq.mul(rq.exp(T * a), rq.exp(np.array([T * (r["v"] + r["psi"]), 0.0, 0.0])))
    return rq.rotate(q, np.array([1.0, 0.0, 0.0]))


# axis targets: nearly opposite body x (most branches' lower bound beyond the rate bound),
# and three with w_max within 0.3 % of the least feasible one (the family's feasible chi
# range is narrow, so its golden-section points fall outside the bound)
FAMILY_CASES = [((-0.9, 0.43, 0.0), 0.02, 0.05), ((-1.0, 0.05, 0.0), 0.01, 0.05),
                ((0.0, 1.0, 0.2), 0.02, 0.0255), ((0.3, -0.2, 0.9), 0.04, 0.042),
                ((0.0, 0.0, 1.0), 0.01, 0.01866)]


@ALL
@pytest.mark.parametrize("case", FAMILY_CASES, ids=[f"axis{i}" for i in range(len(FAMILY_CASES))])
@pytest.mark.parametrize("cost", ["F2", "effort"])
def test_axis_target_plans_point_body_x_within_the_bound(build, case, cost):
    b = BUILDS[build]
    ax, v, w_max = case
    T = 100.0
    r = b.plan_spin((0.0109, 0.05, 0.05), v, ID, T, w_max, axis=ax, cost=cost)
    axn = np.array(ax) / np.linalg.norm(ax)
    x = _body_x_at_T(r, T)
    miss = math.atan2(np.linalg.norm(np.cross(x, axn)), float(x @ axn))
    assert r["angle_error_rad"] <= TOL[build] and miss <= max(TOL[build], 1e-7)
    assert math.hypot(r["v"], r["zeta"]) <= w_max * (1 + 1e-6) and r["v"] == pytest.approx(v, rel=1e-6)


@ALL
def test_least_effort_plan_with_an_overflowing_start_rate_has_no_feasible_member(build):
    """A start rate so large (finite) that |J (w(0) - w_start)| overflows: no candidate has a
    finite effort, so no plan (a status, never a GS_OK with a non-finite effort); the same
    request with w_start = 0 plans."""
    b = BUILDS[build]
    big = 1e200 if build == "double" else 1e30
    for kw in (dict(axis=(-0.9, 0.43, 0.0)), dict(q_f=(0.5, 0.5, 0.5, 0.5))):
        with pytest.raises(GeoslewError) as e:
            b.plan_spin((0.0109, 0.05, 0.05), 0.02, ID, 100.0, 0.05, cost="effort", w_start=(big, 0.0, 0.0), **kw)
        assert e.value.name in ("GS_ERR_RATE_LIMIT", "GS_ERR_NO_FEASIBLE_PLAN")
        r = b.plan_spin((0.0109, 0.05, 0.05), 0.02, ID, 100.0, 0.05, cost="effort", **kw)
        assert math.isfinite(r["effort_Nms"]) and r["angle_error_rad"] <= TOL[build]


# -- a planner changed by its caller (gs_planner_t is caller memory; plan.h: fields private) --
def _layout(b):
    """Byte offsets of the driver and job inside gs_planner_t, from the sizes and alignments
    the compiler reports (plan.h: magic, status, stage, work_used, work_cap, pb, drv, job,
    nat_out, spin_out), checked against the size of the whole struct."""
    f = b.ffi

    def up(n, t):
        a = f.alignof(t)
        return (n + a - 1) // a * a

    off = {"pb": up(20, "gs_plan_problem_t")}
    off["drv"] = up(off["pb"] + f.sizeof("gs_plan_problem_t"), "gs_plan_driver_t")
    off["job"] = up(off["drv"] + f.sizeof("gs_plan_driver_t"), "gs_plan_job_t")
    n = up(off["job"] + f.sizeof("gs_plan_job_t"), "gs_plan_natural_out_t") + f.sizeof("gs_plan_natural_out_t")
    n = up(n, "gs_plan_spin_out_t") + f.sizeof("gs_plan_spin_out_t")
    assert up(n, "gs_planner_t") == f.sizeof("gs_planner_t"), "gs_planner_t layout changed (plan.h)"
    return off


def _i32(b, p, off, value=None):
    buf = b.ffi.buffer(p.ptr)
    if value is not None:
        buf[off:off + 4] = np.array([value], dtype=np.int32).tobytes()
    return int(np.frombuffer(bytes(buf[off:off + 4]), dtype=np.int32)[0])


def _real(b, p, off, value=None):
    n = np.dtype(b.dtype).itemsize
    buf = b.ffi.buffer(p.ptr)
    if value is not None:
        buf[off:off + n] = np.array([value], dtype=b.dtype).tobytes()
    return float(np.frombuffer(bytes(buf[off:off + n]), dtype=b.dtype)[0])


NAT = (0.0109, 0.05, ID, (0.5, 0.5, 0.5, 0.5), 100.0, 0.05)


@ALL
def test_planner_with_an_unknown_job_step_drops_it_and_plans_the_same(build):
    """A job step the pipeline never sets (here 99 in the idle job of a begun plan) is
    dropped in one action (1 unit): the plan finishes with the same result."""
    b = BUILDS[build]
    want = b.plan_natural(*NAT)
    ref = b.planner_natural(*NAT)
    ref.run(1 << 20)
    p = b.planner_natural(*NAT)
    job = _layout(b)["job"]
    assert _i32(b, p, job) == 0                       # J_IDLE after begin
    _i32(b, p, job, 99)
    assert p.resume(1) == "GS_PENDING" and _i32(b, p, job) == 0 and p.progress()["work_used"] == 1
    p.run(1 << 20)
    r = p.result()
    np.testing.assert_array_equal(r["w0"], want["w0"])
    assert p.progress()["work_used"] == ref.progress()["work_used"] + 1


@ALL
def test_scan_whose_estimate_misleads_refines_everything(build):
    """If the cost threshold of the refining pass admits no root (the root estimates misled),
    the scan runs again refining every root (pass 2, plan.c D_AXIAL) and plans the same
    least-energy root; emulated by lowering the threshold the counting pass set."""
    b = BUILDS[build]
    want = b.plan_natural(*NAT)
    p = b.planner_natural(*NAT)
    drv = _layout(b)["drv"]
    n = np.dtype(b.dtype).itemsize
    thr = drv + ((12 + n - 1) // n) * n                # step, ret, pass (int32), threshold
    for _ in range(1 << 20):
        assert p.resume(1) == "GS_PENDING"
        if p.progress()["stage"] == 3:                 # GS_PLAN_STAGE_REFINE: pass 0 done
            break
    assert _i32(b, p, drv + 8) == 1                    # pass 1 ...
    t = _real(b, p, thr)
    assert 0.0 < t < 1e30 and math.isfinite(t)         # ... with its threshold 1.1 est_min
    _real(b, p, thr, -1.0)                             # no estimate is below it
    p.run(1 << 20)
    r = p.result()
    assert _i32(b, p, drv + 8) == 2                    # the pass that refines everything ran
    np.testing.assert_allclose(r["w0"], want["w0"], rtol=1e-6, atol=1e-12)
    assert r["energy_J"] == pytest.approx(want["energy_J"], rel=1e-6)


@ALL
def test_fast_spin_takes_the_reduced_form_for_the_spin_phase_only(build):
    """A fast spin (v T = 500 rad) about a light body x (J1 = 0.2): the polish's spin
    half-phase (v + psi) T / 2 ~ 250 rad is beyond PLAN_PHASE_FAST = 200 rad while the
    transverse one |a| T / 2 is a few rad, so the forward model takes the reduced product form
    on the spin phase alone. The plan reaches q_f (independent double quaternion algebra:
    q(T) = exp(T a) exp(T (v + psi) e_x)) within the rate bound."""
    b = BUILDS[build]
    qf = np.array([math.cos(0.4), 0.0, math.sin(0.4), 0.0])
    v, T, w_max = 5.0, 100.0, 5.05
    r = b.plan_spin((0.2, 1.0, 1.2), v, ID, T, w_max, q_f=qf)
    assert r["v"] == v and math.hypot(r["v"], r["zeta"]) <= w_max * (1 + 1e-6)
    assert 0.5 * T * abs(r["v"] + r["psi"]) > 200.0                  # the spin phase: reduced form
    assert 0.5 * T * math.hypot(r["psi"], r["zeta"]) < 200.0         # the transverse one: not
    a = np.array([-r["psi"], r["zeta"] * math.sin(r["beta"]), r["zeta"] * math.cos(r["beta"])])
    q = rq.mul(rq.exp(T * a), rq.exp(np.array([T * (r["v"] + r["psi"]), 0.0, 0.0])))
    e = rq.mul(rq.conj(qf), q)
    err = 2.0 * math.atan2(float(np.linalg.norm(e[1:])), abs(float(e[0])))
    # float builds: the reported rates rounded to float (~6e-8 relative) over phases of 250 rad
    assert err <= (TOL[build] + 250.0 * 1e-7 if build != "double" else 1e-9)
    assert r["angle_error_rad"] <= TOL[build]


@ALL
def test_spin_plan_near_a_rotation_about_body_x_tries_the_whole_turn_family(build):
    """A target 1 rad about an axis 0.03 rad off body x (Dmin < PLAN_AXIAL_DMIN, yet not a
    rotation about body x): the h_n scan runs, the axial roots are skipped (1 + b1 = 0 for spin
    plans) and the whole-turn family is tried after them; the plan reaches q_f (independent
    double quaternion algebra) within the rate bound with the same F2 on every build."""
    b = BUILDS[build]
    ax = np.array([1.0, 0.03, 0.015])
    qf = rq.exp(ax / np.linalg.norm(ax))
    T, w_max = 100.0, 0.05
    r = b.plan_spin((1.0, 1.2, 1.5), 0.01, ID, T, w_max, q_f=qf)
    assert math.hypot(r["v"], r["zeta"]) <= w_max * (1 + 1e-6) and r["angle_error_rad"] <= TOL[build]
    a = np.array([-r["psi"], r["zeta"] * math.sin(r["beta"]), r["zeta"] * math.cos(r["beta"])])
    q = rq.mul(rq.exp(T * a), rq.exp(np.array([T * (r["v"] + r["psi"]), 0.0, 0.0])))
    e = rq.mul(rq.conj(qf), q)
    assert 2.0 * math.atan2(float(np.linalg.norm(e[1:])), abs(float(e[0]))) <= TOL[build]
    # F2 of the reported member, from the independent closed form (reference/spin.py)
    want = rspin.F2((1.0, 1.2, 1.5), r["v"], r["zeta"], r["psi"], r["beta"], T)
    np.testing.assert_allclose(r["F2"], want, rtol=1e-3 if build != "double" else 1e-8)


# axis targets of short plans on a body with a light spin axis (J1 near J2 + J3) spinning at
# 57-71 % of w_max = GS_RATE_MAX: the least-cost family member needs |psi| = |a_x| beyond
# GS_RATE_MAX (psi_max = w_max + v J1 / min(J2, J3) ~ 2 GS_RATE_MAX), a motion the forward
# model does not set up; the family search ranks such members last (plan_flyable) and plans
# the best one it can fly (before, the final check refused the plan: GS_ERR_NO_CONVERGENCE)
UNFLOWN_CASES = [((1.9, 1.0, 1.16), 5.74, 1.27, (0.5, 0.45, -0.74), "F2"),
                 ((1.67, 1.0, 1.0), 7.06, 0.28, (0.41, -0.2, 0.89), "effort")]


def _assert_flown_axis_plan(build, r, T, axis, w_max):
    """The plan keeps |psi| <= GS_RATE_MAX (its motion sets up), the rate bound, and points
    body x at the axis (independent double quaternion algebra)."""
    assert abs(r["psi"]) <= 10.0 and math.hypot(r["v"], r["zeta"]) <= w_max * (1 + 1e-6)
    u = np.array(axis) / np.linalg.norm(axis)
    bx = _body_x_at_T(r, T)
    assert math.atan2(float(np.linalg.norm(np.cross(bx, u))), float(bx @ u)) <= TOL[build] + 1e-5
    assert r["angle_error_rad"] <= TOL[build]


@ALL
@pytest.mark.parametrize("case", UNFLOWN_CASES, ids=["F2", "effort"])
def test_least_cost_member_beyond_rate_max_is_skipped_for_a_flyable_one(build, case):
    b = BUILDS[build]
    J, v, T, axis, cost = case
    r = b.plan_spin(J, v, ID, T, 10.0, axis=axis, cost=cost)
    _assert_flown_axis_plan(build, r, T, axis, 10.0)
    # the spin F2 of the reported member, from the independent closed form (reference/spin.py)
    want = rspin.F2(J, r["v"], r["zeta"], r["psi"], r["beta"], T)
    np.testing.assert_allclose(r["F2"], want, rtol=1e-3 if build != "double" else 1e-8)


@ALL
def test_keep_in_cone_never_left_gives_the_same_flyable_member(build):
    """The first case above with a keep-in cone (boresight body x within 3 rad of reference
    x) that this plan's paths do not leave: the same member as without the cone (the
    members beyond GS_RATE_MAX never reach the cone check), pointing body x at the axis
    within the rate bound and GS_RATE_MAX."""
    b = BUILDS[build]
    J, v, T, axis, cost = UNFLOWN_CASES[0]
    cone = Cone("keep-in", (1.0, 0.0, 0.0), (1.0, 0.0, 0.0), 3.0)
    r = b.plan_spin(J, v, ID, T, 10.0, axis=axis, cost=cost, cone=cone)
    _assert_flown_axis_plan(build, r, T, axis, 10.0)
    r0 = b.plan_spin(J, v, ID, T, 10.0, axis=axis, cost=cost)
    assert (r["v"], r["zeta"], r["psi"], r["beta"], r["F2"]) == (r0["v"], r0["zeta"], r0["psi"], r0["beta"], r0["F2"])
    assert r["cone_margin_rad"] > 0.0


# an axis target (float: the spin phase T |v + psi| of the members near the torque-free one
# is beyond 2 GS_PHASE_MAX = 2048 rad; double: GS_PHASE_MAX is 1e6) on which the family
# search before plan_flyable offered such a member and the final check refused it
# (GS_ERR_NO_CONVERGENCE from the product form's t_max)
PHASE_CASE = ((0.20273208137425874, 1.0, 1.0821547295798672), 9.868512069066032, 210.0,
              (-1.4853751842635452, 0.3006851142946058, -0.10607225344775092))


@ALL
def test_member_beyond_the_phase_limit_is_not_offered(build):
    """Double plans it (T max(|a|, |v + psi|) about 2072 rad, allowed there); the float builds
    cannot fly any member whose phase exceeds 2 GS_PHASE_MAX and search on until the work cap
    (GS_ERR_WORK_CAP, outputs untouched) instead of offering one to the final check."""
    b = BUILDS[build]
    J, v, T, axis = PHASE_CASE
    if build == "double":
        r = b.plan_spin(J, v, ID, T, 10.0, axis=axis)
        a = np.array([-r["psi"], r["zeta"] * math.sin(r["beta"]), r["zeta"] * math.cos(r["beta"])])
        assert T * max(float(np.linalg.norm(a)), abs(r["v"] + r["psi"])) > 2048.0
        _assert_flown_axis_plan(build, r, T, axis, 10.0)
        return
    req = b._spin_req(J, v, ID, T, 10.0, axis=axis)
    out = b.ffi.new("gs_plan_spin_out_t *")
    out.v, out.psi, out.F2, out.roots_found = 7.0, 7.0, 7.0, 77
    assert b.status_name(b.lib.gs_plan_spin(req, out)) == "GS_ERR_WORK_CAP"
    assert (out.v, out.psi, out.F2, out.roots_found) == (7.0, 7.0, 7.0, 77)

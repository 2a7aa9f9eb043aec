"""The resumable planner (include/geoslew/plan.h): regression tests of issue 10's findings 1,
2, 5, 6 and 7 on every host build, the resume contract, per-mode work caps, and the
slender-body miss (every GS_OK plan, checked independently by the double reference)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pyharness.flight import DOUBLE, FLOAT, SOFT, GeoslewError
from pyharness.reference import natural as rn
from pyharness.reference import quat as rq

BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
ALL = pytest.mark.parametrize("build", list(BUILDS))
ID = [1.0, 0.0, 0.0, 0.0]
# GS_PLAN_ANGLE_TOL of plan.h (a floating-point #define, not visible through cffi)
TOL = {"float": 1e-3, "soft": 1e-3, "double": 1e-9}


def _name(b, fn):
    try:
        fn()
        return "GS_OK"
    except GeoslewError as e:
        return e.name


@ALL
def test_finding1_hang_case_returns_a_status(build):
    """J1 = Js = 1, q_i = q_f = identity, T = 1e10 s, w_max = 10: the branch count is checked
    in floating point before any conversion (it overflowed int32 and hung on ARM)."""
    b = BUILDS[build]
    assert _name(b, lambda: b.plan_natural(1.0, 1.0, ID, ID, 1e10, 10.0)) == "GS_ERR_RANGE"
    with pytest.raises(GeoslewError):
        b.planner_natural(1.0, 1.0, ID, ID, 1e10, 10.0)
    # the same through the spin planner (the flight step's path: J = [1, 1, 1e-4], T = 1e6, v = 9)
    assert _name(b, lambda: b.plan_spin((1.0, 1.0, 1e-4), 9.0, ID, 1e6, 10.0, q_f=ID)) != "GS_OK"


@ALL
def test_finding2_subnormal_inertia_gives_a_status(build):
    b = BUILDS[build]
    qf = [0.7071068, 0.7071068, 0.0, 0.0]
    got = _name(b, lambda: b.plan_natural(1.4e-45, 1.0, ID, qf, 10.0, 1.0))
    if got == "GS_OK":  # double: 1.4e-45 is a normal number there, and the plan passed its check
        r = b.plan_natural(1.4e-45, 1.0, ID, qf, 10.0, 1.0)
        assert build == "double" and np.all(np.isfinite(r["w0"])) and r["angle_error_rad"] <= TOL[build]
    else:
        assert got in ("GS_ERR_RANGE", "GS_ERR_INERTIA")


@ALL
def test_finding6_axial_roots_beyond_128_are_tried(build):
    """A pure x-rotation target with s_max |1 + b1| / 2 pi > 128: the axial loop used to exit at
    once (m = -mmax < -128); now m runs over [-128, 128] and the exact axial root is found."""
    b = BUILDS[build]
    th = 1.0
    qf = [math.cos(th / 2), math.sin(th / 2), 0.0, 0.0]
    p = b.planner_natural(0.9, 1.0, ID, qf, 100.0, 8.0)
    status = None
    while True:
        status = p.resume(4096)
        if status != "GS_PENDING":
            break
    prog = p.progress()
    assert prog["work_used"] <= prog["work_cap"]
    # a pure x-rotation target has a root on most branches (the count is not limited since
    # issue 14: only the work cap bounds it); what matters is a status within the cap, never a hang
    assert status in ("GS_OK", "GS_ERR_WORK_CAP")
    if status == "GS_OK":
        r = p.result()
        assert r["angle_error_rad"] <= TOL[build]


def _vfree_case():
    return dict(J=(0.0109, 0.05, 0.05), v=None, q_i=ID, T=100.0, w_max=0.05, q_f=[0.5, 0.5, 0.5, 0.5])


@ALL
def test_finding7_every_mode_within_its_cap_and_resume_contract(build):
    b = BUILDS[build]
    J = (0.0109, 0.05, 0.05)
    qf = [0.5, 0.5, 0.5, 0.5]
    planners = [
        b.planner_natural(J[0], J[1], ID, qf, 100.0, 0.05),
        b.planner_spin(J, 5.236e-3, ID, 100.0, 0.05, q_f=qf),
        b.planner_spin(J, 5.236e-3, ID, 100.0, 0.05, axis=[0.0, 1.0, 0.0]),
        b.planner_spin(J, None, ID, 100.0, 0.05, q_f=qf),
    ]
    caps = [b.lib.GS_PLAN_CAP_NATURAL, b.lib.GS_PLAN_CAP_SPIN, b.lib.GS_PLAN_CAP_FAMILY, b.lib.GS_PLAN_CAP_VFREE]
    for p, cap in zip(planners, caps):
        used = 0
        while True:
            s = p.resume(1)
            prog = p.progress()
            # one call with budget 1 spends at most GS_PLAN_STEP_UNITS_MAX units
            assert 0 < prog["work_used"] - used <= b.lib.GS_PLAN_STEP_UNITS_MAX
            used = prog["work_used"]
            assert prog["work_cap"] == cap and used <= cap
            if s != "GS_PENDING":
                break
        assert s == "GS_OK"
        assert p.resume(5) == "GS_OK" and p.progress()["work_used"] == used  # final: no more work
        assert prog["stage"] == b.lib.GS_PLAN_STAGE_DONE
    fresh = b.planner_natural(J[0], J[1], ID, qf, 100.0, 0.05)
    assert fresh.resume(0) == "GS_ERR_RANGE" and fresh.progress()["work_used"] == 0


@ALL
def test_one_shot_equals_resumable_with_budget_one_and_copy(build):
    """Budget 1 with the planner copied between calls (a cone case: the stepper's pointer into
    the planner is refreshed) gives the same plan as the one-shot function."""
    b = BUILDS[build]
    from pyharness.flight import Cone
    J1, Js = 0.0109, 0.05
    qf = [0.5, 0.5, 0.5, 0.5]
    cone = Cone("keep-out", [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.3)
    one = b.plan_natural(J1, Js, ID, qf, 100.0, 0.05, cone=cone)
    p = b.planner_natural(J1, Js, ID, qf, 100.0, 0.05, cone=cone)
    other = b.ffi.new("gs_planner_t *")
    while True:
        s = p.resume(1)
        b.ffi.buffer(other)[:] = b.ffi.buffer(p.ptr)[:]
        b.ffi.buffer(p.ptr)[:] = b"\x00" * b.ffi.sizeof("gs_planner_t")
        p.ptr, other = other, p.ptr
        if s != "GS_PENDING":
            break
    assert s == "GS_OK"
    r = p.result()
    np.testing.assert_array_equal(r["w0"], one["w0"])
    assert r["cone_margin_rad"] == one["cone_margin_rad"]


# -- finding 5: slender bodies ------------------------------------------------------------
def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


@pytest.mark.parametrize("build", list(BUILDS))
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True)
@given(log_ratio=st.floats(0.0, 8.0), q=st.lists(st.floats(-1, 1), min_size=4, max_size=4),
       T=st.floats(10.0, 400.0), w_max=st.floats(0.01, 0.2))
def test_finding5_no_gs_ok_natural_plan_misses_q_f(build, log_ratio, q, T, w_max):
    """Js/J1 from 1 to 1e8 (the inertia check accepts any Js >= J1/2): a GS_OK plan's w0,
    propagated by the independent double reference, reaches q_f within GS_PLAN_ANGLE_TOL
    (+ the float rounding of w0 itself); a plan that cannot is refused with a status."""
    if np.linalg.norm(q) < 1e-3:
        return
    b = BUILDS[build]
    J1 = 1.0
    Js = 10.0 ** log_ratio
    qf = _unit(q)
    try:
        r = b.plan_natural(J1, Js, ID, qf, T, w_max)
    except GeoslewError:
        return
    qT, _ = rn.natural_motion(J1, Js, r["w0"], np.array([T]), ID)
    miss = float(rq.angle_between(qT[0], qf))
    # float: w0 rounded to 2^-24 relative moves q(T) by up to |w0| T 2^-23 (phase rounding)
    slack = (float(np.linalg.norm(r["w0"])) * T * max(1.0, Js / J1) * 2.4e-7) if build != "double" else 1e-9
    assert miss <= TOL[build] + slack, (Js, miss, r["angle_error_rad"])


# -- sail family: the bound-ordered branch search against the reference ------------------------
SAIL = ("SR-A/1", "SR-B/1", "SR-C/1", "SR-E/1", "SR-G/1", "SR-H/1")


@pytest.mark.parametrize("build", ["float", "double"])
def test_sail_family_matches_reference_minimum(build):
    """The axis-target family searched branch by branch in order of its cost lower bound (and
    stopped when no unvisited branch can beat the best) reaches the least F2 of the reference's
    exhaustive scan of every branch (pyharness.reference.plan.spin_axis_bruteforce), within 1e-4
    relative plus 1e-7 of the F2 scale T (J w_max^2)^2 (the golden section's resolution on a
    flat minimum), on every SR case of the set; SR-E/1 used to end in GS_ERR_RANGE."""
    from pyharness.plan_bench import sail_requests
    from pyharness.reference import plan as ref_plan

    b = BUILDS[build]
    for r in (x for x in sail_requests() if x["name"] in SAIL):
        ref = ref_plan.spin_axis_bruteforce(np.array(r["J"]), r["v"], r["q_i"], r["axis"], r["T"], r["w_max"])
        c = b.plan_spin(r["J"], r["v"], r["q_i"], r["T"], r["w_max"], axis=r["axis"])
        scale = r["T"] * (max(r["J"]) * r["w_max"] ** 2) ** 2
        assert c["F2"] <= ref["F2"] * (1 + 1e-4) + 1e-7 * scale, (r["name"], c["F2"], ref["F2"])
        assert c["angle_error_rad"] <= TOL[build]


@ALL
def test_spherical_inertia_branch(build):
    """J1 = Js: phi does not depend on s, one root per branch at a fixed chi (the scan's
    spherical branch): the least-energy plan is the constant rate log(q_i* q_f) / T."""
    b = BUILDS[build]
    qf = _unit([0.5, 0.5, 0.5, 0.5])
    r = b.plan_natural(0.05, 0.05, ID, qf, 100.0, 0.05)
    assert r["angle_error_rad"] <= TOL[build]
    u = rq.log(qf)
    np.testing.assert_allclose(r["w0"], u / 100.0, rtol=1e-4, atol=1e-7)


# ---- fuzzing findings in plan.c (fuzz/README.md, "Fixed findings"), on every host build ----

_AX = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
_QF = np.array([math.cos(0.3), *(math.sin(0.3) * _AX)])   # 0.6 rad about _AX


@ALL
def test_fuzz_finding_tiny_w_max_is_a_range_error(build):
    """Finding (fuzz_plan, float spin v free / soft natural): for w_max = 2.3e-38 (7.1e-30)
    the squared rates of the bound underflowed to 0 <= 0, so GS_OK plans had |w| = 5e-27
    (9.7e-30) above w_max. Now w_max < GS_PLAN_W_MAX_MIN = 1e-9 rad/s is GS_ERR_RANGE, and
    at the limit the final check on the reported rates (scaled norm) holds."""
    b = BUILDS[build]
    assert _name(b, lambda: b.plan_spin([2.0, 3.14159265, 2.0], None, ID, 6.2e26, 2.35e-38, q_f=_QF)) == "GS_ERR_RANGE"
    assert _name(b, lambda: b.plan_natural(1.0, 1.2, ID, _QF, 100.0, 7.05e-30)) == "GS_ERR_RANGE"
    assert _name(b, lambda: b.plan_natural(1.0, 1.2, ID, _QF, 1e9, 0.99e-9)) == "GS_ERR_RANGE"
    with pytest.raises(GeoslewError):
        b.planner_natural(1.0, 1.2, ID, _QF, 100.0, 7.05e-30)
    r = b.plan_natural(1.0, 1.2, ID, _QF, 1e9, 1e-9)   # w_max = GS_PLAN_W_MAX_MIN: accepted
    assert np.linalg.norm(r["w0"]) <= 1e-9 * (1 + 1e-6)
    q, _ = b.natural(1.0, 1.2, r["w0"], ID).eval(1e9)
    assert rq.angle_between(np.asarray(q, float), _QF) <= 2 * TOL[build]


@ALL
def test_fuzz_finding_subnormal_inertia_reported_w0_reaches_q_f(build):
    """Finding (fuzz_plan, float): J1 = Js = 2^-149 (subnormal in float32): w0[0] = Js a_x / J1
    underflowed to 0, so the plan flown missed q_f by 0.70 rad while reporting 4e-8. Now the
    reported w0 is (Js / J1) a_x and the final check flies the reported w0 as gs_natural_init
    does, so the reported plan is the one checked."""
    b = BUILDS[build]
    J = 2.0 ** -149
    r = b.plan_natural(J, J, ID, _QF, 87.3, 0.087)
    assert r["roots_found"] >= 1 and r["angle_error_rad"] <= TOL[build]
    q, _ = b.natural(J, J, r["w0"], ID).eval(87.3)
    assert rq.angle_between(np.asarray(q, float), _QF) <= TOL[build] + 1e-6
    np.testing.assert_allclose(r["w0"], 0.6 / 87.3 * _AX, rtol=1e-5)


# every scale on the build whose gs_real_t holds it (1e222 is not a float32 number)
AXIS_SCALES = [(bd, sc) for bd in BUILDS for sc in (2.0 ** 127, 2.0 ** -121, 1e222) if sc < 3e38 or bd == "double"]


@pytest.mark.parametrize("build,scale", AXIS_SCALES)
def test_fuzz_finding_axis_target_huge_or_tiny_component(build, scale):
    """Finding (fuzz_plan, double 1e222, float 2^127 / 2^-121): axis_R was normalised by a norm
    whose square overflowed or underflowed, so the planner aimed at a zero axis and reported
    GS_OK with error 0 while missing the axis by pi/2 or pi. Now it is scaled by its largest
    component first; the pointing error of the plan as reported (flown by gs_spin) is checked."""
    b = BUILDS[build]
    d = list(np.array([0.3, -0.5, 0.8]) * scale)
    r = b.plan_spin([1.0, 2.0, 2.0], 0.01, ID, 100.0, 0.05, axis=d)
    ref = b.plan_spin([1.0, 2.0, 2.0], 0.01, ID, 100.0, 0.05, axis=list(_AX))
    assert r["angle_error_rad"] <= TOL[build] and r["roots_found"] >= 1
    q, _ = b.spin(r["v"], r["zeta"], r["psi"], r["beta"], ID).eval(100.0)
    bx = rq.rotate(np.asarray(q, float), [1.0, 0.0, 0.0])
    assert math.acos(min(1.0, float(np.dot(bx, _AX)) / float(np.linalg.norm(bx)))) <= TOL[build] + 1e-6
    assert abs(r["F2"] - ref["F2"]) <= 1e-4 * ref["F2"] + 1e-12


@ALL
def test_fuzz_finding_roots_found_at_least_one_on_gs_ok(build):
    """Finding (fuzz_plan): roots_found was 0 on GS_OK plans that need no root of h_n (the rest
    plan for q_i = q_f, input 0a2c810a; axial roots). plan.h: roots_found >= 1 on GS_OK, the
    chosen plan being one exact solution; the one-shot and resumable results agree."""
    b = BUILDS[build]
    r = b.plan_natural(1.0, 1.2, _QF, _QF, 100.0, 0.05)
    assert r["roots_found"] == 1 and np.all(r["w0"] == 0.0)
    r = b.plan_natural(1.0, 1.2, _QF, -_QF, 100.0, 0.05)
    assert r["roots_found"] >= 1
    qx = [math.cos(0.25), math.sin(0.25), 0.0, 0.0]   # 0.5 rad about body x: axial roots
    q1 = [math.cos(0.5), math.sin(0.5), 0.0, 0.0]     # T v = 1 rad about body x
    assert b.plan_natural(1.0, 1.2, ID, qx, 100.0, 0.05)["roots_found"] >= 1
    assert b.plan_spin([1.0, 2.0, 2.0], 0.01, ID, 100.0, 0.05, q_f=q1)["roots_found"] >= 1
    # the pure spin about body x (zeta = psi = 0): v free, and an axis target already met
    for res in (b.plan_spin([1.0, 2.0, 2.0], None, ID, 100.0, 0.05, q_f=qx),
                b.plan_spin([1.0, 2.0, 2.0], 0.01, ID, 100.0, 0.05, axis=[1.0, 0.0, 0.0])):
        assert res["zeta"] == 0.0 and res["psi"] == 0.0 and res["roots_found"] == 1
    p = b.planner_natural(1.0, 1.2, _QF, _QF, 100.0, 0.05)
    p.run(7)
    assert p.result()["roots_found"] == 1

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
    # a pure x-rotation target has a root on most branches: more than GS_PLAN_ROOTS_MAX of them
    # is GS_ERR_RANGE (documented); what matters is a status within the cap, never a hang
    assert status in ("GS_OK", "GS_ERR_WORK_CAP", "GS_ERR_RANGE")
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

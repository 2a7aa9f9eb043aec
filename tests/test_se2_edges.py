"""SE(2) edge cases (issue 10's coverage of csrc/se2.c): headings given many turns away,
the degenerate parameters of the costate form and the elastica, a motion's outputs
overflowing at a tiny T, a solution whose M/(2H) disagrees with its m', the planner's
rarer stages. Each asserts a status, untouched outputs or a property against the
reference, on the float, soft and double builds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT, Se2
from pyharness.reference import se2 as ref

BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
ALL = pytest.mark.parametrize("build", ["float", "soft", "double"])
# float32 closed forms: 2e-4 absolute on paths of size ~3 (tests/test_se2.py)
TOL = {"float": 2e-4, "soft": 2e-4, "double": 1e-9}
SENTINEL = -12345.0


def _state(b):
    st = b.ffi.new("gs_se2_state_t *")
    st.X = st.Y = st.theta = st.v = st.omega = SENTINEL
    return st


def _untouched(st) -> bool:
    return all(float(getattr(st, k)) == SENTINEL for k in ("X", "Y", "theta", "v", "omega"))


def _refsol(d):
    return ref.Solution(d["H"], d["M"], d["c"], d["regime"], d["branch"], d["cost"], mp=d["mp"],
                        ang=d["nhalf"] * math.pi + d["r"], scale=d["scale"], flip=(d["sv"], d["sr"]))


# ---------------------------------------------------------------- headings many turns away
@ALL
@pytest.mark.parametrize("turns", [158, -158])
def test_planner_heading_many_turns_away_is_the_wrapped_heading(build, turns):
    """A request heading of ~1e3 rad (in range: |theta| <= 1e3) plans as its wrapped heading;
    the planner's wrap once stopped after 64 turns and reported GS_ERR_NO_CONVERGENCE."""
    X, Y, th = 0.4, 2.0, 1.0
    far = th + 2.0 * math.pi * turns
    r = Se2(BUILDS[build]).plan(X, Y, far)
    assert r["status"] == "GS_OK"
    # float: the request's heading itself rounds to float32 (|far| ~ 1e3: 3e-5 rad)
    th_w = math.remainder(float(np.float32(far)) if build != "double" else far, 2.0 * math.pi)
    e = ref.path(_refsol(r["seg"][0]), [1.0])
    assert abs(e["X"][0] - X) < 50 * TOL[build] and abs(e["Y"][0] - Y) < 50 * TOL[build]
    assert abs(math.remainder(e["theta"][0] - th_w, 2.0 * math.pi)) < 50 * TOL[build]
    near = Se2(BUILDS[build]).plan(X, Y, th_w)
    assert r["cost"] == pytest.approx(near["cost"], rel=1e-3 if build != "double" else 1e-9)


@ALL
@pytest.mark.parametrize("X, Y", [(0.3, 2.0), (2.0, 0.1)])
def test_planner_heading_zero_matches_reference(build, X, Y):
    """theta = 0: the first oscillating branch is absent (its end amplitude is 0); the least
    cost is the reference's, which is singular at 0 itself: the mean of theta = +-1e-6
    (the cost is smooth in theta, its curvature term is below 1e-11 there)."""
    r = Se2(BUILDS[build]).plan(X, Y, 0.0)
    assert r["status"] == "GS_OK"
    best = 0.5 * (ref.plan_free(X, Y, 1e-6, n_grid=200)[0].cost + ref.plan_free(X, Y, -1e-6, n_grid=200)[0].cost)
    assert r["cost"] == pytest.approx(best, rel=1e-5 if build != "double" else 1e-9)


@ALL
@pytest.mark.parametrize("theta", [-math.pi, math.pi])
def test_planner_half_turn_is_unreachable_as_in_the_reference(build, theta):
    """theta = +-pi (the wrap's boundary: -pi is taken as pi) with X, Y > 0: outside the
    thesis family's reachable set, as the reference search finds."""
    assert ref.plan_free(0.3, 2.0, theta, n_grid=200) == []
    assert Se2(BUILDS[build]).plan(0.3, 2.0, theta)["status"] == "GS_ERR_NO_FEASIBLE_PLAN"


# ---------------------------------------------------------------- degenerate parameters
def _costate_status(b, l0, c, T=1.0):
    mo = b.ffi.new("gs_se2_motion_t *")
    l = b.ffi.new(f"{b.ctype}[3]", [float(x) for x in l0])
    return b.status_name(int(b.lib.gs_se2_motion_init_costate(mo, l, float(c), float(T)))), mo


@ALL
def test_costate_circulating_with_m_prime_below_the_floor_is_a_range_error(build):
    """l1^2 + l2^2 < l1^2 + l3^2/c only by the rounding of the sum (l2^2 and l3^2/c straddle
    half an ulp of l1^2 = 1): circulating with m' = (l3^2/c - l2^2)/2H below GS_SE2_MP_MIN."""
    b = BUILDS[build]
    dt = np.float64 if build == "double" else np.float32
    half = dt(2.0) ** (-53 if build == "double" else -24)
    d = dt(1e-15) if build == "double" else dt(1e-3)
    l0 = [dt(1.0), np.sqrt(half * (dt(1.0) - d)), np.sqrt(half * (dt(1.0) + d))]
    M = l0[0] * l0[0] + l0[1] * l0[1]
    twoH = l0[0] * l0[0] + l0[2] * l0[2] / dt(1.0)
    mp = (l0[2] * l0[2] - l0[1] * l0[1]) / twoH
    assert M < twoH and 0.0 < mp < (1e-30 if build == "double" else 1e-9)   # the case meant (GS_SE2_MP_MIN)
    assert _costate_status(b, l0, 1.0)[0] == "GS_ERR_RANGE"


@ALL
def test_costate_motion_beyond_the_period_count_is_a_range_error(build):
    """l0 = (1e6, 1e6, 0), c = 1e-6 (all in range): the rate sqrt(M/c) = 1.4e9 takes the
    amplitude past GS_ELL_JACOBI_J_MAX periods by tau = T; the state there is refused, the
    output untouched; early samples are the reference's."""
    b = BUILDS[build]
    st, mo = _costate_status(b, (1e6, 1e6, 0.0), 1e-6)
    assert st == "GS_OK"
    out = _state(b)
    assert b.status_name(int(b.lib.gs_se2_motion_eval(mo, 1.0, out))) == "GS_ERR_RANGE"
    assert _untouched(out)
    tau = 2.0e-9
    assert b.status_name(int(b.lib.gs_se2_motion_eval(mo, tau, out))) == "GS_OK"
    e = ref.extremal(np.array([1e6, 1e6, 0.0]), 1e-6, [tau])
    # the position's scale is sqrt(c) = 1e-3; float: u0 + rate tau rounds at ~1e-7 relative
    assert abs(float(out.X) - e["X"][0]) < 1e-3 * (1e-3 if build == "double" else 1.0)
    assert abs(float(out.theta) - e["theta"][0]) < (1e-6 if build == "double" else 1e-2)


@ALL
def test_motion_speed_overflowing_at_a_tiny_T_is_refused(build):
    """T = two of the smallest subnormals: v = vsc sn(u) / T overflows at tau = T/2 (sn != 0);
    GS_ERR_NONFINITE and the state untouched (the position is finite and unchanged by T)."""
    b = BUILDS[build]
    tiny = 1e-320 if build == "double" else float(np.float32(2.8e-45))
    H, M, c = 2.8901153228387, 5.7796000485425, 0.16337764031905
    mo = b.ffi.new("gs_se2_motion_t *")
    assert b.lib.gs_se2_motion_init(mo, H, M, c, tiny) == b.lib.GS_OK
    out = _state(b)
    assert b.status_name(int(b.lib.gs_se2_motion_eval(mo, 0.5 * tiny, out))) == "GS_ERR_NONFINITE"
    assert _untouched(out)


def _sol(b, **kw):
    s = b.ffi.new("gs_se2_sol_t *")
    d = dict(family=0, regime=0, mp=1e-5, nhalf=2, r=0.5, scale=1.0, H=1.0, M=2.0 * (1.0 - 1e-5), c=1.0,
             sv=1, sr=1, branch=0, cost=1.0)
    d.update(kw)
    for k, v in d.items():
        setattr(s, k, v)
    return s


@ALL
@pytest.mark.parametrize("M", [2.0 * (1.0 + 5e-5), 2.0 * (1.0 - 1e-5) * 1.01])
def test_solution_with_M_over_2H_off_its_m_prime_uses_1_minus_m_prime(build, M):
    """gs_se2_motion_from_sol takes m = M/(2H) only where it agrees with 1 - m' (to 1e-4) and
    is at most 1: M/(2H) = 1 + 5e-5 (above 1) and 1.01 (1 - m') both give the path of the
    consistent solution (X, Y, theta depend on M only through m)."""
    b = BUILDS[build]
    tau = np.linspace(0.0, 1.0, 5)
    s = Se2(b)
    base = dict(H=1.0, M=2.0 * (1.0 - 1e-5), c=1.0, cost=1.0, mp=1e-5, r=0.5, scale=1.0, regime="circulating",
                branch=0, nhalf=2, sv=1, sr=1)
    want = s.sol_path(base, tau, 1.0)
    got = s.sol_path(dict(base, M=M), tau, 1.0)
    for k in ("X", "Y", "theta"):
        assert np.max(np.abs(got[k] - want[k])) <= TOL[build] * 1e-2, k
    e = ref.path(_refsol(base), tau)
    for k in ("X", "Y", "theta"):
        assert np.max(np.abs(got[k] - e[k])) <= TOL[build] * (1.0 + np.max(np.abs(e[k]))), k


# ---------------------------------------------------------------- planner: rarer stages
@ALL
def test_planner_far_target_rejects_roots_out_of_range_and_keeps_the_least_cost(build):
    """X/Y = 17 at 400 m, heading ~0: roots near the scan's z floor give solutions whose scale
    exceeds the checked range (refused); the plan is the reference's least cost."""
    tgt = (396.5766141279164, 23.08255537947476, 1e-07)
    r = Se2(BUILDS[build]).plan(*tgt)
    assert r["status"] == "GS_OK"
    best = ref.plan_free(*tgt, n_grid=200)[0]
    assert r["cost"] == pytest.approx(best.cost, rel=1e-4 if build != "double" else 1e-7)


OBST_CASES = {
    # two segments; some first segments reach the waypoint but collide, the next one is tried
    "retry": ((-1.9192895196162834, -3.337239685311939, 0.9459132652394593),
              [(-1.2591046677769024, -2.249927272522076, 0.3914174575197135),
               (-1.1143729576919492, -2.2769857005835483, 0.22726729968455084)]),
    # two segments; waypoint candidates inside the second obstacle are skipped
    "skip": ((1.2486502243697513, 3.2643483911502646, 0.840113947345289),
             [(0.6768009658215177, 1.591532183472867, 0.373508118602096),
              (0.43853578877302, 0.8023421642782287, 0.4830999716074776)]),
}


@ALL
@pytest.mark.parametrize("case", sorted(OBST_CASES))
def test_planner_two_segment_plans_are_collision_free(build, case):
    from test_se2 import _compose
    tgt, ob = OBST_CASES[case]
    r = Se2(BUILDS[build]).plan(*tgt, obstacles=ob)
    assert r["status"] == "GS_OK" and r["n_seg"] == 2 and r["collision_free"]
    X, Y, th = _compose(r, np.linspace(0.0, 1.0, 2001))
    assert ref.path_clearance(X, Y, ob) > 0
    assert abs(X[-1] - tgt[0]) < 50 * TOL[build] and abs(Y[-1] - tgt[1]) < 50 * TOL[build]
    assert abs(math.remainder(th[-1] - tgt[2], 2 * math.pi)) < 50 * TOL[build]
    # dearer than the direct path, which collides
    free = Se2(BUILDS[build]).plan(*tgt)
    p = ref.path(_refsol(free["seg"][0]), np.linspace(0.0, 1.0, 2001))
    assert ref.path_clearance(p["X"], p["Y"], ob) < 0 and r["cost"] > free["cost"]


@ALL
def test_fixed_weight_plan_reaches_the_target(build):
    """c fixed (the whole family, Newton shooting on the costate) on every build: the
    solution's costate integrated by the reference reaches the target."""
    tgt, c = (-5.842461678643642, -1.5661137481224296, -2.5149838566263867), 2.687963257790985
    r = Se2(BUILDS[build]).plan(*tgt, c=c)
    assert r["status"] == "GS_OK"
    s = r["seg"][0]
    assert s["family"] == 1
    e = ref.truth(s["l0"], c, [1.0])
    tol = 1e-8 if build == "double" else 1e-3
    assert abs(e["X"][0] - tgt[0]) < tol and abs(e["Y"][0] - tgt[1]) < tol
    assert abs(math.remainder(e["theta"][0] - tgt[2], 2 * math.pi)) < tol


@ALL
def test_fixed_weight_plan_blocked_by_an_obstacle_has_no_waypoint_fallback(build):
    """c fixed with an obstacle on the solution's path: no two-segment fallback for a fixed
    weight, GS_ERR_NO_FEASIBLE_PLAN; the unobstructed solution does cross the obstacle."""
    tgt, c = (-0.27328545569435503, -0.36433287772608514, -1.9021151637205056), 0.13780037823864538
    ob = [(-0.13664272784717751, -0.18216643886304257, 0.1)]
    assert Se2(BUILDS[build]).plan(*tgt, c=c, obstacles=ob)["status"] == "GS_ERR_NO_FEASIBLE_PLAN"
    r = Se2(BUILDS[build]).plan(*tgt, c=c)
    assert r["status"] == "GS_OK"
    e = ref.truth(r["seg"][0]["l0"], c, np.linspace(0.0, 1.0, 401))
    assert ref.path_clearance(e["X"], e["Y"], ob) < 0


@ALL
def test_planner_target_ringed_by_obstacles_has_no_plan(build):
    """Eight obstacles round the target: the direct path and every waypoint's two segments
    collide (or miss), GS_ERR_NO_FEASIBLE_PLAN after the waypoint stage."""
    ring = [(2.0 + 0.6 * math.cos(a), 2.0 + 0.6 * math.sin(a), 0.3)
            for a in np.linspace(0.0, 2.0 * math.pi, 8, endpoint=False)]
    free = Se2(BUILDS[build]).plan(2.0, 2.0, 0.3)
    assert free["status"] == "GS_OK"
    p = ref.path(_refsol(free["seg"][0]), np.linspace(0.0, 1.0, 2001))
    assert ref.path_clearance(p["X"], p["Y"], ring) < 0
    assert Se2(BUILDS[build]).plan(2.0, 2.0, 0.3, obstacles=ring)["status"] == "GS_ERR_NO_FEASIBLE_PLAN"


@ALL
@pytest.mark.parametrize("tgt, k", [((999.0, 300.0, 0.3), 9), ((300.0, 999.0, math.pi / 2), 9)])
def test_planner_waypoints_beyond_the_position_range_are_skipped(build, tgt, k):
    """An obstacle on the direct path near the edge of the position range (|X|, |Y| <= 1e3):
    the waypoint candidates beyond the range are skipped; the plan found is collision-free
    and inside the range."""
    from test_se2 import _compose
    free = Se2(DOUBLE).plan(*tgt)
    assert free["status"] == "GS_OK"
    p = ref.path(_refsol(free["seg"][0]), np.linspace(0.0, 1.0, 11))
    x, y = float(p["X"][k]), float(p["Y"][k])
    ob = [(x, y, max(1.0, (1000.0 - max(x, y)) / 1.3))]
    r = Se2(BUILDS[build]).plan(*tgt, obstacles=ob)
    assert r["status"] == "GS_OK" and r["collision_free"]
    assert max(abs(r["waypoint"][0]), abs(r["waypoint"][1])) <= 1e3
    X, Y, _ = _compose(r, np.linspace(0.0, 1.0, 4001))
    assert ref.path_clearance(X, Y, ob) > 0


@ALL
def test_planner_changed_after_begin_stops_with_a_status(build):
    """A planner whose caller-owned state was changed after begin: the work cap is enforced
    (GS_ERR_WORK_CAP, also from result) and an unknown stage ends the plan (GS_ERR_CONFIG)."""
    b = BUILDS[build]
    s = Se2(b)
    p = s.planner()
    assert b.lib.gs_se2_planner_begin(p, s._req(0.4, 2.0, math.pi / 2, 1.0)) == b.lib.GS_OK
    p.work_cap = 5
    assert b.status_name(int(b.lib.gs_se2_planner_resume(p, 100))) == "GS_ERR_WORK_CAP"
    assert p.work_used == 5
    out = b.ffi.new("gs_se2_plan_out_t *")
    assert b.status_name(int(b.lib.gs_se2_planner_result(p, out))) == "GS_ERR_WORK_CAP"
    p = s.planner()
    assert b.lib.gs_se2_planner_begin(p, s._req(0.4, 2.0, math.pi / 2, 1.0)) == b.lib.GS_OK
    p.stage = 77
    assert b.status_name(int(b.lib.gs_se2_planner_resume(p, 100))) == "GS_ERR_CONFIG"


# ---------------------------------------------------------------- underflow, exact roots, tiny T
TINY_THETA = {"float": (1e-20, 1e-13), "soft": (1e-20, 1e-13), "double": (1e-110, 1e-105)}


@ALL
@pytest.mark.parametrize("which", [0, 1])
def test_planner_tiny_heading_plans_as_heading_zero(build, which):
    """theta = 1e-20 (float) / 1e-110 (double): the first branch's D = (m/3) sin^3 theta RD
    underflows to 0 at every z, so its ratios are refused (gaps in the scan); theta = 1e-13 /
    1e-105: only where m = 1 - e^-z is small (a gap, then cells that evaluate). The reach
    ratio from z = GS_SE2_Z_MIN is refused (GS_ERR_RANGE, outputs untouched); the plan is
    the heading-0 plan."""
    b = BUILDS[build]
    s = Se2(b)
    th = TINY_THETA[build][which]
    r = s.plan(0.3, 2.0, th)
    assert r["status"] == "GS_OK"
    assert r["cost"] == pytest.approx(s.plan(0.3, 2.0, 0.0)["cost"], rel=1e-6 if build != "double" else 1e-12)
    z = b.ffi.new(f"{b.ctype}[8]", [SENTINEL] * 8)
    q = b.ffi.new(f"{b.ctype}[8]", [SENTINEL] * 8)
    assert b.status_name(int(b.lib.gs_se2_reach_ratio(th, 0, 8, z, q))) == "GS_ERR_RANGE"
    assert all(z[i] == SENTINEL and q[i] == SENTINEL for i in range(8))


@ALL
def test_planner_root_exactly_on_a_scan_cell(build):
    """X/Y equal to the first branch's ratio at the scan's last cell (z = GS_SE2_Z_MAX, the
    reach ratio's last point, the same float expression): the residual there is exactly 0,
    a root without refinement; the plan is the reference's least cost."""
    s = Se2(BUILDS[build])
    _, ratio = s.reach_ratio(1.0, 0, 2)
    X = float(ratio[1])
    r = s.plan(X, 1.0, 1.0)
    assert r["status"] == "GS_OK"
    best = ref.plan_free(X, 1.0, 1.0, n_grid=200)[0]
    assert r["cost"] == pytest.approx(best.cost, rel=1e-4 if build != "double" else 1e-7)


@ALL
@pytest.mark.parametrize("obstacles", [(), ((0.66, 1.52, 0.3),)])
def test_planner_tiny_T_speeds_overflow_no_plan(build, obstacles):
    """T of two subnormals: every candidate's speeds v / T overflow at the samples and the
    end, so no candidate passes its check: GS_ERR_NO_CONVERGENCE."""
    T = 1e-320 if build == "double" else float(np.float32(2.8e-45))
    r = Se2(BUILDS[build]).plan(1.0, 3.0, math.pi / 3, T=T, obstacles=list(obstacles))
    assert r["status"] == "GS_ERR_NO_CONVERGENCE"


@ALL
def test_unit_speed_rotation_past_the_period_count_is_refused(build):
    """l0 = (0.1, 0, 1e6) at t = 1e3 (both in range): the rotation's argument k w0 t ~ 5e8
    passes GS_ELL_JACOBI_J_MAX periods: GS_ERR_RANGE, output untouched; at t = 1e-6 it is
    the reference's."""
    b = BUILDS[build]
    l = b.ffi.new(f"{b.ctype}[3]", [0.1, 0.0, 1e6])
    out = _state(b)
    assert b.status_name(int(b.lib.gs_se2_unit_eval(l, 1e3, out))) == "GS_ERR_RANGE"
    assert _untouched(out)
    e = ref.unit_speed(np.array([0.1, 0.0, 1e6]), [1e-6])
    assert b.lib.gs_se2_unit_eval(l, 1e-6, out) == b.lib.GS_OK
    assert abs(float(out.theta) - e["theta"][0]) < (1e-9 if build == "double" else 1e-5)


@ALL
def test_unit_speed_rotation_with_a_tiny_force_is_the_circle(build):
    """l0 = (1e-22, 0, 1e6): k^2 = (H + sqrt M) / (2 sqrt M) = 2.5e33. The rotation's
    position was ((1 - 2k^2)(u - u0) + 2k^2 (E - E0)) / (k w0), two terms each k^2 times the
    path of size 1e-6, which overflowed float32 (GS_ERR_NONFINITE) and left only rounding in
    double; se2.c now forms it as t - 2k (D - D0) / w0 (docs/derivations.md §10). The force
    is negligible: the path is the circle of curvature l3, X = sin(th)/l3, Y = (1 - cos th)/l3,
    th = l3 t, to the rounding of the phase itself (eps th of the radius 1e-6)."""
    b = BUILDS[build]
    l = b.ffi.new(f"{b.ctype}[3]", [1e-22, 0.0, 1e6])
    out = _state(b)
    for t in (1e-6, 1e-3, 1.0):
        assert b.lib.gs_se2_unit_eval(l, t, out) == b.lib.GS_OK
        th = float(out.theta)
        assert th == pytest.approx(1e6 * t, rel=2.5e-7 if build != "double" else 1e-15)
        # the phase's own rounding: eps th of the radius (measured 0.56 eps th at th = 1e6)
        tol = 1e-6 * (2.2e-16 if build == "double" else 1.2e-7) * (10.0 + 2.0 * th)
        assert abs(float(out.X) - math.sin(th) / 1e6) <= tol
        assert abs(float(out.Y) - (1.0 - math.cos(th)) / 1e6) <= tol


@ALL
def test_unit_speed_at_extreme_costates_against_integration(build):
    """Weak forces (M down to 1e-24) against fast turning (|l3| up to 9e3): the closed form
    against the integrated ODE (3.38) (pyharness/reference/se2.py unit_speed_truth, DOP853 at
    1e-12). Before se2.c formed the rotation's X, Y as t - 2k (D - D0) / w0 and
    dn - dn0 = m (sn0^2 - sn^2) / (dn + dn0), the double build was up to 8e-2 of the path off
    here (cancellation of terms k^2 = 1e11..1e16 times the path), float up to 1e7."""
    b = BUILDS[build]
    cases = [([2.1150426893357264e-07, 3.947253584282236e-08, 3498.7816243138177], 1.2801818764989078e-04),
             ([-2.2226572954318088e-08, 6.690100381871132e-08, -8914.914371300745], 0.01121715765682776),
             ([1e-10, 0.0, 50.0], 1.0), ([0.0, -1e-12, -20.0], 2.0), ([1e-6, 1e-6, 300.0], 0.1)]
    for l0, t in cases:
        tr = ref.unit_speed_truth(l0, [t])
        rf = ref.unit_speed(l0, [t])
        out = _state(b)
        assert b.lib.gs_se2_unit_eval(b.ffi.new(f"{b.ctype}[3]", l0), t, out) == b.lib.GS_OK
        err = math.hypot(float(out.X) - tr["X"][0], float(out.Y) - tr["Y"][0]) / t
        assert err <= (1e-12 if build == "double" else 2e-6), (l0, t, err)
        assert math.hypot(rf["X"][0] - tr["X"][0], rf["Y"][0] - tr["Y"][0]) / t <= 1e-12
        assert float(out.theta) == pytest.approx(tr["theta"][0], rel=1e-12 if build == "double" else 1e-6)

@ALL
def test_motion_scale_overflowing_at_a_tiny_M_is_refused(build):
    """M = 1e-40 (float) / 1e-320 (double) with c = H = 1e6: the scale sqrt(c 2H / M)
    overflows (the path itself is of size sqrt(c M / 2H), tiny): GS_ERR_NONFINITE at every
    tau, the state untouched."""
    b = BUILDS[build]
    M = 1e-320 if build == "double" else 1e-40
    mo = b.ffi.new("gs_se2_motion_t *")
    assert b.lib.gs_se2_motion_init(mo, 1e6, M, 1e6, 1.0) == b.lib.GS_OK
    for tau in (0.0, 0.5, 1.0):
        out = _state(b)
        assert b.status_name(int(b.lib.gs_se2_motion_eval(mo, tau, out))) == "GS_ERR_NONFINITE"
        assert _untouched(out)


@ALL
def test_fixed_weight_plan_past_singular_jacobians_reaches_the_target(build):
    """c = 1e4 to a target 0.02 m away turned by 3 rad: some Newton iterates have a singular
    endpoint Jacobian (their seed is dropped); a converged costate's closed-form extremal
    (the reference) reaches the target."""
    tgt, c = (0.01, 0.02, 3.0), 1e4
    r = Se2(BUILDS[build]).plan(*tgt, c=c)
    assert r["status"] == "GS_OK"
    e = ref.extremal(np.array(r["seg"][0]["l0"]), c, [1.0])
    tol = 1e-8 if build == "double" else 1e-5
    assert abs(e["X"][0] - tgt[0]) < tol and abs(e["Y"][0] - tgt[1]) < tol
    assert abs(math.remainder(e["theta"][0] - tgt[2], 2 * math.pi)) < 10 * tol


@ALL
def test_fixed_weight_far_target_at_a_tiny_weight(build):
    """c = 1e-6 to (900, 300): the costates are ~1e3, the extremals' rate sqrt(M/c) ~ 1e6:
    in double a seed converges (the reference's extremal reaches the target); in float32
    the iterates' endpoints go beyond the period count or the reduced range (seeds dropped)
    and no seed converges: GS_ERR_NO_FEASIBLE_PLAN."""
    tgt, c = (900.0, 300.0, 1.0), 1e-6
    r = Se2(BUILDS[build]).plan(*tgt, c=c)
    if build != "double":
        assert r["status"] == "GS_ERR_NO_FEASIBLE_PLAN"
        return
    assert r["status"] == "GS_OK"
    e = ref.extremal(np.array(r["seg"][0]["l0"]), c, [1.0])
    assert abs(e["X"][0] - tgt[0]) < 1e-6 and abs(e["Y"][0] - tgt[1]) < 1e-6
    assert abs(math.remainder(e["theta"][0] - tgt[2], 2 * math.pi)) < 1e-6


@pytest.mark.parametrize("build", ["float", "soft"])
def test_costate_motion_reduced_argument_beyond_the_kernel_range_in_float(build):
    """l0 = (1e6, 1e6, 0), c = 1e-6 at u ~ 2e6: float32 rounds u - 2K round(u / 2K) by up
    to ulp(u) = 0.25, past the reduced range 1.0625 K of gs_ell_jacobi_reduced at some tau:
    those samples are refused (GS_ERR_RANGE, output untouched), the others pass."""
    b = BUILDS[build]
    st, mo = _costate_status(b, (1e6, 1e6, 0.0), 1e-6)
    assert st == "GS_OK"
    seen = set()
    for tau in np.linspace(1e-3, 2e-3, 200):
        out = _state(b)
        s = b.status_name(int(b.lib.gs_se2_motion_eval(mo, float(tau), out)))
        seen.add(s)
        assert s in ("GS_OK", "GS_ERR_RANGE")
        assert _untouched(out) == (s != "GS_OK")
    assert seen == {"GS_OK", "GS_ERR_RANGE"}


def test_fixed_weight_stiff_turn_in_place_has_no_plan_as_in_the_reference():
    """c = 1e6 (turning 1e6 times dearer than moving), a 3.1 rad turn 2 mm away: the C's
    Newton iterates run out of the costate range (init refused, the seed dropped) and no seed
    converges, GS_ERR_NO_FEASIBLE_PLAN on every build; the reference's multi-start least
    squares finds no extremal either."""
    tgt, c = (0.001, 0.002, 3.1), 1e6
    for build in ("float", "soft", "double"):
        assert Se2(BUILDS[build]).plan(*tgt, c=c)["status"] == "GS_ERR_NO_FEASIBLE_PLAN"
    assert ref.plan_fixed(*tgt, c, n_starts=20, seed=1) == []

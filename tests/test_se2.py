"""SE(2) wheeled robot (issue 15): reference vs truth, C vs reference on float/soft/double,
the planner against the reference search, the thesis examples and the obstacle case."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st
from scipy.special import ellipeinc, ellipkinc

from pyharness.flight import DOUBLE, FLOAT, SOFT, Se2
from pyharness.reference import se2 as ref

BUILDS = {"float": Se2(FLOAT), "soft": Se2(SOFT), "double": Se2(DOUBLE)}
ALL = pytest.mark.parametrize("build", ["float", "soft", "double"])
# float32: closed forms through ~10 elliptic operations on arguments up to ~30: 1e-4
# absolute on paths of size ~3 (20 ulp of the largest intermediate, measured <= 2e-5)
TOL = {"float": 2e-4, "soft": 2e-4, "double": 1e-10}
END = {"float": 1e-5, "soft": 1e-5, "double": 1e-9}
T9 = np.linspace(0.0, 1.0, 9)
SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _maxerr(a, b, keys=("X", "Y", "theta", "v", "omega")):
    return max(float(np.max(np.abs(np.asarray(a[k]) - np.asarray(b[k])))) for k in keys)


def _refsol(d):
    return ref.Solution(d["H"], d["M"], d["c"], d["regime"], d["branch"], d["cost"], mp=d["mp"],
                        ang=d["nhalf"] * math.pi + d["r"], scale=d["scale"], flip=(d["sv"], d["sr"]))


# ---------------------------------------------------------------- reference vs truth
def test_reference_FE_matches_scipy():
    phi = np.linspace(-20.0, 20.0, 41)
    for m in (0.0, 0.3, 0.9, 0.999999):
        F, E, D = ref.FE(phi, 1.0 - m)
        assert np.max(np.abs(F - ellipkinc(phi, m))) < 1e-12
        assert np.max(np.abs(E - ellipeinc(phi, m))) < 1e-12


@pytest.mark.parametrize("seed", range(3))
def test_reference_extremal_matches_integration(seed):
    rng = np.random.default_rng(seed)
    for _ in range(6):
        l0 = rng.normal(size=3) * rng.choice([0.3, 1.0, 3.0])
        c = float(np.exp(rng.normal()))
        assert _maxerr(ref.extremal(l0, c, T9), ref.truth(l0, c, T9)) < 1e-9


def test_reference_unit_speed_matches_integration():
    rng = np.random.default_rng(7)
    for _ in range(12):
        l0 = rng.normal(size=3)
        a, b = ref.unit_speed(l0, T9), ref.unit_speed_truth(l0, T9)
        assert _maxerr(a, b, ("X", "Y", "theta", "omega")) < 1e-9


def test_reference_thesis_family_path_matches_integration():
    """The internal form (m' kept exactly) against the costate integration, both regimes."""
    for tgt in ((0.4, 2.0, math.pi / 2), (1.0, 3.0, math.pi / 3), (0.3, -1.0, -0.2), (-0.5, -1.5, 2.5)):
        for s in ref.plan_free(*tgt)[:2]:
            a, b = ref.path(s, T9), ref.truth(s.l0, s.c, T9)
            assert _maxerr(a, b) < 1e-8, (tgt, s)


# ---------------------------------------------------------------- C vs reference: motions
@ALL
@SETTINGS
@given(H=st.floats(0.05, 20.0), m=st.floats(0.02, 3.0).filter(lambda m: abs(m - 1.0) > 0.02),
       c=st.floats(0.02, 5.0))
def test_c_motion_matches_reference(build, H, m, c):
    M = 2.0 * H * m
    a = BUILDS[build].motion(H, M, c, T9)
    b = ref.motion(H, M, c, T9)
    scale = 1.0 + max(float(np.max(np.abs(b[k]))) for k in b)
    assert _maxerr(a, b) <= TOL[build] * scale


@ALL
@SETTINGS
@given(l0=st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3), c=st.floats(0.05, 5.0))
def test_c_costate_motion_matches_reference_and_truth(build, l0, c):
    M = l0[0] ** 2 + l0[1] ** 2
    H = 0.5 * (l0[0] ** 2 + l0[2] ** 2 / c)
    if M < 1e-3 or H < 1e-3 or abs(M / (2 * H) - 1.0) < 0.02:
        return
    a = BUILDS[build].motion_costate(l0, c, T9)
    b = ref.extremal(l0, c, T9)
    scale = 1.0 + max(float(np.max(np.abs(b[k]))) for k in b)
    assert _maxerr(a, b) <= TOL[build] * scale
    if build == "double":
        assert _maxerr(a, ref.truth(l0, c, T9)) <= 1e-9 * scale


@ALL
@SETTINGS
@given(l0=st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3))
def test_c_unit_speed_matches_reference(build, l0):
    sM = math.hypot(l0[0], l0[1])
    if sM < 1e-2:
        return
    k2 = (0.5 * l0[2] ** 2 + l0[0] + sM) / (2 * sM)
    if abs(k2 - 1.0) < 0.02:
        return
    a = BUILDS[build].unit(l0, T9)
    b = ref.unit_speed(l0, T9)
    assert _maxerr(a, b, ("X", "Y", "theta", "omega")) <= TOL[build] * (1.0 + abs(l0[2]) + sM)


def test_c_unit_speed_constant_curvature():
    a = BUILDS["double"].unit([0.0, 0.0, 1.5], T9)
    assert np.allclose(a["X"], np.sin(1.5 * T9) / 1.5, atol=1e-14)
    assert np.allclose(a["Y"], (1 - np.cos(1.5 * T9)) / 1.5, atol=1e-14)


# ---------------------------------------------------------------- planner
def _targets(n, seed):
    """Seeded reachable targets: endpoints of random thesis-family motions."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        H = float(np.exp(rng.uniform(-1.0, 2.5)))
        m = float(rng.uniform(0.05, 2.5))
        c = float(np.exp(rng.uniform(-3.0, 0.5)))
        if abs(m - 1.0) < 0.03:
            continue
        e = ref.motion(H, 2 * H * m, c, [1.0])
        sx, sy = rng.choice([-1.0, 1.0], size=2)
        X, Y, th = float(e["X"][0]), float(e["Y"][0]), float(e["theta"][0])
        if sy < 0:
            Y, th = -Y, -th
        if sx < 0:
            X, Y = -X, -Y
        if max(abs(X), abs(Y)) < 50 and abs(X) > 1e-3 and abs(Y) > 1e-3:
            out.append((X, Y, float(math.remainder(th, 2 * math.pi))))
    return out


@ALL
def test_planner_matches_reference_search(build):
    b = BUILDS[build]
    for tgt in _targets(6, seed=11):
        best = ref.plan_free(*tgt, n_grid=200)
        r = b.plan(*tgt)
        assert best, tgt
        assert r["status"] == "GS_OK", (tgt, r)
        s = r["seg"][0]
        e = ref.path(_refsol(s), [1.0])
        err = max(abs(e["X"][0] - tgt[0]), abs(e["Y"][0] - tgt[1]), abs(math.remainder(e["theta"][0] - tgt[2], 2 * math.pi)))
        assert err <= END[build] * max(1.0, abs(tgt[0]), abs(tgt[1])), (tgt, err)
        reachable = [x for x in best if build == "double" or x.mp >= math.exp(-20.5)]
        assert s["cost"] <= reachable[0].cost * (1 + (1e-6 if build == "double" else 1e-5)), (tgt, s, reachable[0])


def test_planner_campaign_regressions():
    """Two targets of `make bench-se2` (tools/bench_se2.py, seed 15) the planner got wrong:
    #645, whose least-cost root lies on oscillating crossing 8 at m' = 3.9e-17, where
    sin^2 + cos^2 (1 - e^-z) rounded above 1 and the double build returned a root 2.2 %
    dearer; #253, a float root at z ~ 7e-8 on the oscillating fold (amplitude ~ sqrt z),
    which the absolute z tolerance left 0.1 rad off (GS_ERR_NO_CONVERGENCE)."""
    tgt = (0.008577867810452375, 1.4953606579477405, -0.1389247832681014)
    best = ref.plan_free(*tgt, n_grid=300)[0]
    s = BUILDS["double"].plan(*tgt)["seg"][0]
    assert (s["regime"], s["branch"]) == ("oscillating", 8) and abs(s["cost"] / best.cost - 1) < 1e-9
    tgt = (-0.5154769392495065, 0.3521431243817095, -0.7609350732204485)
    best = ref.plan_free(*tgt, n_grid=300)[0]
    for build in ("float", "soft", "double"):
        r = BUILDS[build].plan(*tgt)
        assert r["status"] == "GS_OK", (build, r)
        e = ref.path(_refsol(r["seg"][0]), [1.0])
        err = max(abs(e["X"][0] - tgt[0]), abs(e["Y"][0] - tgt[1]), abs(math.remainder(e["theta"][0] - tgt[2], 2 * math.pi)))
        assert err <= END[build], (build, err)
        # float: cost conditioning kappa_1 = 6.8 (tools/bench_se2.py), 4 kappa_1 u = 1.6e-6
        assert abs(r["seg"][0]["cost"] / best.cost - 1) < (1e-9 if build == "double" else 5e-6), build


@pytest.mark.parametrize("build", ["float", "soft"])
def test_float_cost_polished_to_the_float32_target_optimum(build):
    """Float builds polish each root in double-float (docs/derivations.md §10): on bench target
    #51 (cost conditioning kappa_1 = 1114: a float32 rounding of the target alone moves the
    optimum by 8.6e-6) the float cost is the exact optimum of the float32 target within 1e-6
    (it was 3e-5 off before the polish, 14 kappa_1 u)."""
    tgt = (-0.0064950230024197865, -0.5032515081756136, -2.935906391346747)
    t32 = tuple(float(np.float32(v)) for v in tgt)
    best = ref.plan_free(*t32, n_grid=300)[0]
    r = BUILDS[build].plan(*tgt)
    assert r["status"] == "GS_OK"
    assert abs(r["seg"][0]["cost"] / best.cost - 1) < 1e-6, (r["seg"][0]["cost"], best.cost)


def test_fixed_weight_planner_matches_reference_least_squares():
    """c fixed, whole family: the C Newton shooting (double) against the reference's
    multi-start least squares; the C's least cost is at most the reference's best."""
    b = BUILDS["double"]
    for tgt, c in (((1.0, 3.0, math.pi / 3), 1.0), ((0.5, -1.0, 2.0), 0.3), ((0.4, 2.0, math.pi / 2), 0.16338)):
        r = b.plan(*tgt, c=c)
        best = ref.plan_fixed(*tgt, c, n_starts=60, seed=1)
        assert r["status"] == "GS_OK" and best
        s = r["seg"][0]
        assert s["family"] == 1 and r["end_err"] < 1e-9
        e = ref.truth(s["l0"], c, [1.0])           # the extremal, integrated
        assert abs(e["X"][0] - tgt[0]) < 1e-8 and abs(e["Y"][0] - tgt[1]) < 1e-8
        assert abs(math.remainder(e["theta"][0] - tgt[2], 2 * math.pi)) < 1e-8
        assert s["cost"] <= best[0].cost * (1 + 1e-6), (tgt, s["cost"], best[0].cost)


def test_planner_resumes_with_any_budget_and_reports_progress():
    b = BUILDS["double"]
    one = b.plan(1.0, 3.0, math.pi / 3)
    step = b.plan(1.0, 3.0, math.pi / 3, budget=1)
    assert step["status"] == "GS_OK" and step["resumes"] == step["work_used"]
    assert step["seg"][0] == one["seg"][0] and step["work_used"] == one["work_used"]
    lib, ffi = b.lib, b.ffi
    p = b.planner()
    assert lib.gs_se2_planner_begin(p, b._req(1.0, 3.0, math.pi / 3, 1.0)) == lib.GS_OK
    assert lib.gs_se2_planner_resume(p, 10) == lib.GS_PENDING
    prog = ffi.new("gs_se2_progress_t *")
    assert lib.gs_se2_planner_progress(p, prog) == lib.GS_OK
    assert prog.work_used == 10 and prog.stage == 1
    while lib.gs_se2_planner_resume(p, 100) == lib.GS_PENDING:
        pass
    assert lib.gs_se2_planner_progress(p, prog) == lib.GS_OK
    used = prog.work_used
    assert lib.gs_se2_planner_resume(p, 100) == lib.GS_OK                         # final: no work
    assert lib.gs_se2_planner_progress(p, prog) == lib.GS_OK and prog.work_used == used


def test_thesis_examples_exact_parameters():
    """docs/derivations.md §10: the exact (H, M, c) of the three printed targets."""
    b = BUILDS["double"]
    cases = [((0.4, 2.0, math.pi / 2), (2.8901, 5.7796, 0.16338)),
             ((0.18, 2.5, math.pi / 2), (3.5912, 7.1824, 0.0324)),
             ((1.0, 3.0, math.pi / 3), (7.0794, 14.387, 0.45909))]
    for tgt, (H, M, c) in cases:
        s = b.plan(*tgt)["seg"][0]
        assert abs(s["H"] - H) < 1e-4 * H and abs(s["M"] - M) < 1e-3 * M and abs(s["c"] - c) < 1e-3 * c


def test_printed_parameters_miss_the_first_and_third_targets():
    """Printed (H, M, c) of Section 3.4.1 evaluated exactly: [0.4, 2] within its rounding,
    [0.18, 2.5] on a branch two turns up with a heading miss, [1, 3, pi/3] misses."""
    def miss(H, M, c, tgt):
        e = ref.motion(H, M, c, [1.0])
        return (math.hypot(e["X"][0] - tgt[0], e["Y"][0] - tgt[1]),
                abs(math.remainder(e["theta"][0] - tgt[2], 2 * math.pi)), e["theta"][0])
    d, a, th = miss(37056.3, 25.3, 374.4, (0.18, 2.5, math.pi / 2))
    assert a > 0.05 and round((th - math.pi / 2) / (2 * math.pi)) == 2
    d, a, _ = miss(2.89, 5.78, 0.16, (0.4, 2.0, math.pi / 2))
    assert d < 1e-2 and a < 1e-2
    d, a, _ = miss(6.55, 13.3, 0.46, (1.0, 3.0, math.pi / 3))
    assert d > 0.1 and a > 0.1


def test_obstacle_case_collision_free_and_heading_exact():
    """The thesis's obstacle (r = 0.3 at [0.66, 1.52]) on the way to [1, 3, pi/3]."""
    ob = [(0.66, 1.52, 0.3)]
    for build in ("double", "float"):
        b = BUILDS[build]
        free = b.plan(1.0, 3.0, math.pi / 3)
        s = free["seg"][0]
        p = ref.path(_refsol(s), np.linspace(0, 1, 2001))
        assert ref.path_clearance(p["X"], p["Y"], ob) < 0     # the exact path collides
        r = b.plan(1.0, 3.0, math.pi / 3, 1.0, ob)
        assert r["status"] == "GS_OK" and r["collision_free"]
        t = np.linspace(0, 1, 4001)
        X, Y, th = _compose(r, t)
        assert ref.path_clearance(X, Y, ob) > 0
        assert abs(math.remainder(th[-1] - math.pi / 3, 2 * math.pi)) < (1e-6 if build == "double" else 2e-6)
        assert abs(X[-1] - 1.0) < END[build] * 3 and abs(Y[-1] - 3.0) < END[build] * 3


def _compose(r, t):
    """World path of a plan through the reference (segments of T/2 each for two)."""
    if r["n_seg"] == 1:
        p = ref.path(_refsol(r["seg"][0]), t)
        return p["X"], p["Y"], p["theta"]
    p1 = ref.path(_refsol(r["seg"][0]), t)
    p2 = ref.path(_refsol(r["seg"][1]), t)
    wx, wy, wt = r["waypoint"]
    X2 = wx + math.cos(wt) * p2["X"] - math.sin(wt) * p2["Y"]
    Y2 = wy + math.sin(wt) * p2["X"] + math.cos(wt) * p2["Y"]
    return np.r_[p1["X"], X2], np.r_[p1["Y"], Y2], np.r_[p1["theta"], wt + p2["theta"]]


def test_reach_ratio_bounds_pi_over_2():
    """For theta_f = pi/2 only X/Y < 2/pi is reachable (docs/derivations.md §10)."""
    for build in ("float", "double"):
        z, r = BUILDS[build].reach_ratio(math.pi / 2, 0, 64)
        assert np.all(r < 2 / math.pi + 1e-6) and r[0] > 2 / math.pi - 1e-3
        assert np.all(np.diff(r) < 0)
    assert BUILDS["double"].plan(0.7, 1.0, math.pi / 2)["status"] == "GS_ERR_NO_FEASIBLE_PLAN"

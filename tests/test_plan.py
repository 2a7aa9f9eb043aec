"""Onboard planner (C) against the double-precision reference enumeration and the truth.

Float tolerances: the planner polishes the quaternion residual to 2.5e-7 (half-angle) in
float32, whose resolution on attitudes after ~10-30 rad of phase is a few 1e-7 rad; 1e-5 rad
leaves a 10x margin. The energy of the chosen root inherits the relative error of w(0)
(~1e-7 from the residual over T |w| >= 1 rad), so 2e-6 relative bounds it in float (the
benchmark reports the measured worst, 7e-7 on 300 manoeuvres); the double build must agree
to 1e-9.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyharness import truth
from pyharness.cases import load_cases
from pyharness.flight import Cone, DOUBLE, FLOAT, GeoslewError, SOFT
from pyharness.reference import natural as ref_nat
from pyharness.reference import plan as ref_plan
from pyharness.reference import quat as rq

J1, JS = 0.0109, 0.05
W_MAX = 0.05
CASES = load_cases()["natural_motion"]
T_ARRIVE = CASES["T_s"] - CASES["stabilise_tau_s"]  # 100 s


def _unit(q):
    q = np.asarray(q, dtype=float)
    return q / np.linalg.norm(q)


def _truth_final(w0, q0, T):
    q, _ = truth.torque_free(np.array([J1, JS, JS]), np.asarray(w0), _unit(q0), np.array([0.0, T]))
    return q[-1]


def _boresight_path(w0, q0, T, b, n=4001):
    t = np.linspace(0.0, T, n)
    q, _ = ref_nat.natural_motion(J1, JS, np.asarray(w0), t, _unit(q0))
    return np.array([rq.rotate(qk, b) for qk in q])


@pytest.mark.parametrize("name", ["NM-A", "NM-B", "NM-C", "NM-D", "NM-E"])
def test_thesis_cases_reach_target_and_match_reference_minimum(name):
    case = CASES["cases"][name]
    q0, qf = _unit(case["q0"]), _unit(case["qf"])
    r = FLOAT.plan_natural(J1, JS, q0, qf, T_ARRIVE, W_MAX)
    assert r["angle_error_rad"] <= 1e-5
    # the truth integration of the planned (float) w(0) arrives there too
    assert rq.angle_between(_truth_final(r["w0"], q0, T_ARRIVE), qf) <= 1e-5
    roots = ref_plan.natural_roots_bruteforce(J1, JS, q0, qf, T_ARRIVE, W_MAX)
    assert roots, "the reference finds no root"
    assert r["roots_found"] == len(roots)
    assert abs(r["energy_J"] - roots[0]["energy"]) <= 2e-6 * roots[0]["energy"]
    d = DOUBLE.plan_natural(J1, JS, q0, qf, T_ARRIVE, W_MAX)
    assert d["angle_error_rad"] <= 1e-12
    assert abs(d["energy_J"] - roots[0]["energy"]) <= 1e-9 * roots[0]["energy"]
    np.testing.assert_allclose(d["w0"], roots[0]["w0"], rtol=0, atol=1e-12)


def test_moon_cone_case_keeps_out():
    mc = CASES["constrained_moon_cone"]
    q0, qf = _unit(mc["q0"]), _unit(mc["qf"])
    T = mc["T_s"] - CASES["stabilise_tau_s"]
    b, c = np.array(mc["boresight_body"], float), _unit(mc["cone_centre"])
    half = math.radians(mc["half_angle_deg"])
    cone = Cone("keep-out", tuple(b), tuple(c), half)
    r = FLOAT.plan_natural(J1, JS, q0, qf, T, W_MAX, cone)
    assert r["angle_error_rad"] <= 1e-5
    d = _boresight_path(r["w0"], q0, T, b)
    worst = np.degrees(np.arccos(np.clip(d @ c, -1, 1)).min())
    assert worst >= mc["half_angle_deg"] - 1e-3
    assert r["cone_margin_rad"] >= 0.0
    assert abs(math.radians(worst) - half - r["cone_margin_rad"]) < 1e-3


def _violated_cone_problem():
    """A target whose least-energy root passes through a small keep-out cone placed on its
    own boresight path, while a costlier root stays clear of it."""
    q0 = np.array([1.0, 0.0, 0.0, 0.0])
    qf = _unit([0.2, 0.7, -0.4, 0.55])
    T, w_max = 100.0, 0.12
    roots = ref_plan.natural_roots_bruteforce(J1, JS, q0, qf, T, w_max)
    b = np.array([0.0, 0.0, 1.0])
    mid = _boresight_path(roots[0]["w0"], q0, T, b, n=3)[1]
    return q0, qf, T, w_max, roots, Cone("keep-out", tuple(b), tuple(mid), math.radians(10.0))


def test_cone_that_the_least_energy_root_violates():
    q0, qf, T, w_max, roots, cone = _violated_cone_problem()
    assert len(roots) >= 2
    free = FLOAT.plan_natural(J1, JS, q0, qf, T, w_max)
    assert abs(free["energy_J"] - roots[0]["energy"]) <= 2e-6 * roots[0]["energy"]
    r = FLOAT.plan_natural(J1, JS, q0, qf, T, w_max, cone)
    assert r["energy_J"] > 1.01 * roots[0]["energy"]
    assert r["angle_error_rad"] <= 1e-5
    d = _boresight_path(r["w0"], q0, T, np.array(cone.boresight_B))
    ang = np.arccos(np.clip(d @ _unit(cone.axis_R), -1, 1)).min()
    assert ang >= cone.half_angle_rad - 1e-4
    # it is the cheapest root that respects the cone, among the reference's roots
    feasible = []
    for root in roots:
        p = _boresight_path(root["w0"], q0, T, np.array(cone.boresight_B))
        if np.arccos(np.clip(p @ _unit(cone.axis_R), -1, 1)).min() >= cone.half_angle_rad:
            feasible.append(root["energy"])
    assert abs(r["energy_J"] - min(feasible)) <= 2e-6 * min(feasible)


def test_keep_in_cone_is_respected_or_refused():
    q0, qf, T, w_max, roots, cone = _violated_cone_problem()
    # a keep-in cone about the start boresight too tight for any root
    tight = Cone("keep-in", (1.0, 0.0, 0.0), (1.0, 0.0, 0.0), math.radians(1.0))
    with pytest.raises(GeoslewError) as exc:
        FLOAT.plan_natural(J1, JS, q0, qf, T, w_max, tight)
    assert exc.value.name == "GS_ERR_NO_FEASIBLE_PLAN"
    wide = Cone("keep-in", (1.0, 0.0, 0.0), (1.0, 0.0, 0.0), math.radians(170.0))
    r = FLOAT.plan_natural(J1, JS, q0, qf, T, w_max, wide)
    d = _boresight_path(r["w0"], q0, T, np.array([1.0, 0.0, 0.0]))
    assert np.arccos(np.clip(d[:, 0], -1, 1)).max() <= math.radians(170.0) + 1e-4


quats = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 0.1)


@settings(max_examples=40, deadline=None)
@given(q0=quats, qf=quats, T=st.floats(50.0, 400.0))
def test_plan_truth_round_trip(q0, qf, T):
    q0, qf = _unit(q0), _unit(qf)
    roots = ref_plan.natural_roots_bruteforce(J1, JS, q0, qf, T, W_MAX)
    if not roots:
        try:
            r = FLOAT.plan_natural(J1, JS, q0, qf, T, W_MAX)
        except GeoslewError as exc:
            assert exc.name == "GS_ERR_RATE_LIMIT"
            return
        # the enumeration can miss a root at degenerate inputs (e.g. a subnormal component,
        # q0 = [0, 0, 1, 5e-324]); a C plan must then be a verified exact one
        assert rq.angle_between(_truth_final(r["w0"], q0, T), qf) <= 1e-5
        assert np.linalg.norm(r["w0"]) <= W_MAX * (1 + 1e-6)
        return
    r = FLOAT.plan_natural(J1, JS, q0, qf, T, W_MAX)
    assert r["angle_error_rad"] <= 1e-5
    assert rq.angle_between(_truth_final(r["w0"], q0, T), qf) <= 1e-5
    assert np.linalg.norm(r["w0"]) <= W_MAX * (1 + 1e-6)
    # relative error of w(0) ~ residual / phase, the phase being at least the rotation angle:
    # small manoeuvres lose relative energy precision in float (2 x 5e-7 / angle)
    rel_tol = 2e-6 + 1e-6 / max(rq.angle_between(q0, qf), 1e-3)
    assert abs(r["energy_J"] - roots[0]["energy"]) <= rel_tol * roots[0]["energy"] + 1e-14


@pytest.mark.parametrize("b", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
@pytest.mark.parametrize("seed", range(4))
def test_rotation_about_a_transverse_axis_is_planned(b, seed):
    """Rotations about a transverse body axis (q_i* (x) q_f with no x component), the float
    planner's former defect (the rest point, polished towards such a rotation, failed to
    converge and displaced the exact root, then the final check refused the plan): the review's
    case and random ones, every build plans them to the truth model within 1e-5 rad."""
    rng = np.random.default_rng(seed)
    if seed == 0:   # the case of the issue-10 note: q0 = [1, 0, 0, 1]/sqrt 2, T = 50 s
        q0, qf, T = _unit([1.0, 0.0, 0.0, 1.0]), _unit([0.8125, 0.0, 0.0, 0.75]), 50.0
    else:
        q0 = _unit(rng.normal(size=4))
        ang, ph = rng.uniform(0.01, 2.5), rng.uniform(0.0, 2.0 * math.pi)
        dq = np.array([math.cos(ang / 2), 0.0, math.sin(ang / 2) * math.cos(ph), math.sin(ang / 2) * math.sin(ph)])
        qf, T = rq.mul(q0, dq), float(rng.uniform(50.0, 300.0))
    Q = rq.mul(rq.conj(q0), qf)
    assert abs(Q[1]) <= 1e-9
    r = b.plan_natural(J1, JS, q0, qf, T, W_MAX)
    assert r["angle_error_rad"] <= 1e-5
    assert rq.angle_between(_truth_final(r["w0"], q0, T), qf) <= 1e-5
    assert np.linalg.norm(r["w0"]) <= W_MAX * (1 + 1e-6)


V_SPIN = load_cases()["natural_motion"]["pure_spin_and_spin_repoint_rate_rad_s"]  # 5.236e-3


@pytest.mark.parametrize("J", [(J1, JS, JS), (0.0109, 0.0504, 0.0506)])
def test_spin_plan_section_5_5_case_matches_reference(J):
    q0 = np.array([1.0, 0.0, 0.0, 0.0])
    qf = _unit([0.5, 0.5, 0.5, 0.5])
    r = FLOAT.plan_spin(J, V_SPIN, q0, T_ARRIVE, W_MAX, q_f=qf)
    assert r["angle_error_rad"] <= 1e-5
    assert r["v"] == pytest.approx(V_SPIN, rel=1e-6)
    q = truth.prescribed_rates(_spin_rates(r), q0, np.array([0.0, T_ARRIVE]))
    assert rq.angle_between(q[-1], qf) <= 1e-5
    roots = ref_plan.spin_roots_bruteforce(np.array(J), V_SPIN, q0, qf, T_ARRIVE, W_MAX)
    assert r["roots_found"] == len(roots)
    assert abs(r["F2"] - roots[0]["F2"]) <= 1e-5 * roots[0]["F2"]


def _spin_rates(r):
    v, z, psi, beta = r["v"], r["zeta"], r["psi"], r["beta"]
    a = v + psi

    def w(t):
        return np.array([v, z * np.sin(a * t + beta), z * np.cos(a * t + beta)])

    return w


def test_spin_plan_axis_only_sail_target():
    J = (0.0109, 0.0504, 0.0506)
    q0 = _unit([0.32, -0.47, -0.47, -0.67])
    axis = _unit([0.3, -0.8, 0.5])
    r = FLOAT.plan_spin(J, V_SPIN, q0, T_ARRIVE, W_MAX, axis=axis)
    assert r["angle_error_rad"] <= 1e-5
    bx = rq.rotate(r["q_T"], np.array([1.0, 0.0, 0.0]))
    assert np.arccos(np.clip(bx @ axis, -1, 1)) <= 1e-5
    ref = ref_plan.spin_axis_bruteforce(np.array(J), V_SPIN, q0, axis, T_ARRIVE, W_MAX)
    # the onboard scan (96 points a turn + golden section) reaches the reference's minimum
    assert r["F2"] <= ref["F2"] * (1 + 1e-4) + 1e-18


def test_spin_plan_with_free_rate_finds_the_natural_motion():
    q0 = np.array([1.0, 0.0, 0.0, 0.0])
    qf = _unit([0.5, 0.5, 0.5, 0.5])
    r = FLOAT.plan_spin((J1, JS, JS), None, q0, T_ARRIVE, W_MAX, q_f=qf)
    nat = FLOAT.plan_natural(J1, JS, q0, qf, T_ARRIVE, W_MAX)
    assert r["angle_error_rad"] <= 1e-5
    assert r["F2"] <= 1e-14  # torque-free up to float rounding
    assert r["v"] == pytest.approx(nat["w0"][0], rel=1e-4)
    assert r["psi"] == pytest.approx(-J1 * nat["w0"][0] / JS, rel=1e-4)


# --- bad input -------------------------------------------------------------------

def _natural_req(binding, **over):
    ffi = binding.ffi
    req = ffi.new("gs_plan_natural_req_t *")
    req.J1, req.Js, req.T, req.w_max = J1, JS, 100.0, W_MAX
    req.q_i = [1.0, 0.0, 0.0, 0.0]
    req.q_f = [0.5, 0.5, 0.5, 0.5]
    req.cone.kind = binding.lib.GS_CONE_NONE
    for k, v in over.items():
        setattr(req, k, v)
    return req


BAD_NATURAL = [
    ({"q_f": [math.nan, 0.5, 0.5, 0.5]}, "GS_ERR_NONFINITE"),
    ({"q_f": [math.inf, 0.5, 0.5, 0.5]}, "GS_ERR_NONFINITE"),
    ({"q_i": [2.0, 0.0, 0.0, 0.0]}, "GS_ERR_NOT_UNIT"),
    ({"q_f": [0.0, 0.0, 0.0, 0.0]}, "GS_ERR_NOT_UNIT"),
    ({"T": 0.0}, "GS_ERR_TIME"),
    ({"T": -5.0}, "GS_ERR_TIME"),
    ({"T": math.nan}, "GS_ERR_NONFINITE"),
    ({"w_max": 1e-5}, "GS_ERR_RATE_LIMIT"),
    ({"w_max": 0.0}, "GS_ERR_RANGE"),
    ({"J1": -1.0}, "GS_ERR_INERTIA"),
    ({"Js": 0.0}, "GS_ERR_INERTIA"),
    ({"J1": 0.2}, "GS_ERR_INERTIA"),  # J1 > 2 Js: no rigid body
    ({"T": 1.0e6, "w_max": 1.0}, "GS_ERR_RANGE"),  # more grid than the bounded work allows
]


@pytest.mark.parametrize("binding", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
@pytest.mark.parametrize("over,status", BAD_NATURAL)
def test_plan_natural_bad_input_status_and_untouched_output(binding, over, status):
    req = _natural_req(binding, **over)
    out = binding.ffi.new("gs_plan_natural_out_t *")
    out.w0 = [7.0, 7.0, 7.0]
    out.energy = 7.0
    out.roots_found = 77
    rc = binding.lib.gs_plan_natural(req, out)
    assert binding.status_name(rc) == status
    assert list(out.w0) == [7.0, 7.0, 7.0] and out.energy == 7.0 and out.roots_found == 77


def test_plan_natural_bad_cone():
    req = _natural_req(FLOAT)
    req.cone.kind = FLOAT.lib.GS_CONE_KEEP_OUT
    req.cone.boresight_B = [0.0, 0.0, 0.0]
    req.cone.axis_R = [1.0, 0.0, 0.0]
    req.cone.half_angle = 0.5
    out = FLOAT.ffi.new("gs_plan_natural_out_t *")
    assert FLOAT.status_name(FLOAT.lib.gs_plan_natural(req, out)) == "GS_ERR_ZERO_NORM"
    req.cone.boresight_B = [1.0, 0.0, 0.0]
    req.cone.half_angle = 4.0
    assert FLOAT.status_name(FLOAT.lib.gs_plan_natural(req, out)) == "GS_ERR_RANGE"
    assert FLOAT.status_name(FLOAT.lib.gs_plan_natural(req, FLOAT.ffi.NULL)) == "GS_ERR_NULL"


def test_plan_spin_bad_input():
    q0 = np.array([1.0, 0.0, 0.0, 0.0])
    with pytest.raises(GeoslewError, match="GS_ERR_NONFINITE"):
        FLOAT.plan_spin((J1, JS, JS), V_SPIN, q0, 100.0, W_MAX, q_f=[math.nan, 0, 0, 1])
    with pytest.raises(GeoslewError, match="GS_ERR_TIME"):
        FLOAT.plan_spin((J1, JS, JS), V_SPIN, q0, 0.0, W_MAX, q_f=[0, 0, 0, 1])
    with pytest.raises(GeoslewError, match="GS_ERR_RATE_LIMIT"):
        FLOAT.plan_spin((J1, JS, JS), 0.1, q0, 100.0, W_MAX, q_f=[0, 0, 0, 1])  # |v| >= w_max
    with pytest.raises(GeoslewError, match="GS_ERR_INERTIA"):
        FLOAT.plan_spin((J1, JS, 1.0), V_SPIN, q0, 100.0, W_MAX, q_f=[0, 0, 0, 1])
    with pytest.raises(GeoslewError, match="GS_ERR_CONFIG"):
        FLOAT.plan_spin((J1, JS, JS), None, q0, 100.0, W_MAX, axis=[0, 1, 0])
    with pytest.raises(GeoslewError, match="GS_ERR_ZERO_NORM"):
        FLOAT.plan_spin((J1, JS, JS), V_SPIN, q0, 100.0, W_MAX, axis=[0, 0, 0])


def _effort(J, v, root, T, w_start, w_end):
    """sqrt(T F2) + |J (w(0) - w_start)| + |J (w(T) - w_end)| from a reference root."""
    J = np.asarray(J)
    z, psi, beta = root["zeta"], root["psi"], root["beta"]
    a = v + psi
    w0 = np.array([v, z * np.sin(beta), z * np.cos(beta)])
    wT = np.array([v, z * np.sin(a * T + beta), z * np.cos(a * T + beta)])
    return math.sqrt(T * root["F2"]) + np.linalg.norm(J * (w0 - w_start)) + np.linalg.norm(J * (wT - w_end))


@pytest.mark.parametrize("name", ["NM-A", "NM-C", "NM-E"])
@pytest.mark.parametrize("end_spin", [False, True])
def test_spin_plan_least_effort_matches_reference_roots(name, end_spin):
    J = (J1, JS, JS)
    case = CASES["cases"][name]
    q0, qf = _unit(case["q0"]), _unit(case["qf"])
    w_start = np.zeros(3)
    w_end = np.array([V_SPIN, 0.0, 0.0]) if end_spin else np.zeros(3)
    r = FLOAT.plan_spin(J, V_SPIN, q0, T_ARRIVE, W_MAX, q_f=qf, cost="effort", w_start=w_start, w_end=w_end)
    f2 = FLOAT.plan_spin(J, V_SPIN, q0, T_ARRIVE, W_MAX, q_f=qf, w_start=w_start, w_end=w_end)
    assert r["angle_error_rad"] <= 1e-5
    roots = ref_plan.spin_roots_bruteforce(np.array(J), V_SPIN, q0, qf, T_ARRIVE, W_MAX)
    best = min(_effort(J, V_SPIN, x, T_ARRIVE, w_start, w_end) for x in roots)
    assert r["effort_Nms"] == pytest.approx(best, rel=1e-4)
    assert r["effort_Nms"] <= f2["effort_Nms"] * (1 + 1e-6)
    assert r["F2"] >= f2["F2"] * (1 - 1e-5)

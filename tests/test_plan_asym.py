"""Planner for a body with three principal inertias (include/geoslew/plan_asym.h) against the
multi-start least-squares reference (pyharness/reference/plan_asym.py) and the double closed
form (reference/asym.py); the resumable interface; bad inputs.

Float32 tolerances: the plan's attitude at T, re-evaluated in double, is within
GS_PLAN_ASYM_ANGLE_TOL = 1e-4 rad (measured <= 1.1e-5); the energy of the chosen root
within 1e-4 relative of the reference's least energy (measured ~1e-6: float32 w0).
The full 1000-manoeuvre campaign is tools/bench_plan_asym.py (make bench-plan-asym).
"""

from __future__ import annotations

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT, Cone, GeoslewError
from pyharness.reference import quat
from pyharness.reference.asym import AsymMotion
from pyharness.reference.plan_asym import asym_roots_multistart

JB = [0.0109, 0.0504, 0.0506]  # spacecraft B (nanosat_B_asymmetric, Table 4.1)
W_MAX = 0.05


def unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def cases(n, seed):
    rng = np.random.default_rng(seed)
    return [(unit(rng.normal(size=4)), unit(rng.normal(size=4)), float(rng.uniform(50, 400))) for _ in range(n)]


def reached(J, w0, q_i, T):
    q, _ = AsymMotion(J, w0, q_i).eval(T)
    return q[0]


@pytest.mark.parametrize("q_i, q_f, T", cases(2, 5))
def test_least_energy_against_multistart_reference(q_i, q_f, T):
    roots = asym_roots_multistart(JB, q_i, q_f, T, W_MAX, n_starts=10, seed=1)
    out = FLOAT.plan_asym(JB, q_i, q_f, T, W_MAX)
    assert float(quat.angle_between(reached(JB, out["w0"], q_i, T), q_f)) < 1e-4
    assert roots, "the reference found no root"
    # at least as good as the best the reference found, to float32 resolution
    assert out["energy"] <= roots[0]["energy"] * (1 + 1e-4)


@pytest.mark.parametrize("name, tol", [("float", 1e-4), ("soft", 1e-4), ("double", 1e-9)])
@pytest.mark.parametrize("J", [JB, [0.0109, 0.045, 0.055], [1.0, 1.5, 2.0]])
def test_plan_reaches_target(name, tol, J):
    b = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}[name]
    for q_i, q_f, T in cases(4, 11):
        out = b.plan_asym(J, q_i, q_f, T, W_MAX)
        assert np.linalg.norm(out["w0"]) <= W_MAX * (1 + 1e-6)
        assert float(quat.angle_between(reached(J, out["w0"], q_i, T), q_f)) < tol
        assert out["energy"] == pytest.approx(0.5 * np.sum(np.asarray(J) * out["w0"] ** 2), rel=1e-5)


def test_cone_respected_or_refused():
    q_i, q_f, T = cases(1, 3)[0]
    free = FLOAT.plan_asym(JB, q_i, q_f, T, W_MAX)
    # a keep-out cone around the boresight's direction at mid-manoeuvre
    q_mid, _ = AsymMotion(JB, free["w0"], q_i).eval(T / 2)
    axis = quat.rotate(q_mid[0], [1.0, 0.0, 0.0])
    cone = Cone("keep-out", (1.0, 0.0, 0.0), tuple(axis), 0.2)
    try:
        out = FLOAT.plan_asym(JB, q_i, q_f, T, W_MAX, cone)
    except GeoslewError as e:
        assert e.name == "GS_ERR_NO_FEASIBLE_PLAN"
        return
    assert out["cone_margin"] >= 0.0
    assert not np.allclose(out["w0"], free["w0"])


def _req(b, J=JB, T=120.0, w_max=W_MAX):
    q_i, q_f, _ = cases(1, 9)[0]
    req = b.ffi.new("gs_plan_asym_req_t *")
    req.J, req.q_i, req.q_f, req.T, req.w_max = list(J), list(q_i), list(q_f), T, w_max
    req.cone.kind = b.lib.GS_CONE_NONE
    return req


def test_resumable_matches_one_shot():
    b = FLOAT
    req = _req(b)
    one = b.ffi.new("gs_plan_asym_out_t *")
    assert b.lib.gs_plan_asym(req, one) == 0
    p = b.ffi.new("gs_asym_planner_t *")
    prog = b.ffi.new("gs_asym_plan_progress_t *")
    out = b.ffi.new("gs_plan_asym_out_t *")
    assert b.lib.gs_asym_planner_result(p, out) == b.lib.GS_ERR_NOT_INIT
    assert b.lib.gs_asym_planner_resume(p, 1) == b.lib.GS_ERR_NOT_INIT
    assert b.lib.gs_asym_planner_begin(p, req) == 0
    assert b.lib.gs_asym_planner_resume(p, 0) == b.lib.GS_ERR_RANGE
    calls, last = 0, 0
    while True:
        st = b.lib.gs_asym_planner_resume(p, 1)
        calls += 1
        assert b.lib.gs_asym_planner_progress(p, prog) == 0
        assert last <= prog.work_used <= last + 1 + b.lib.GS_PLAN_ASYM_STEP_UNITS_MAX
        last = prog.work_used
        if st != b.lib.GS_PENDING:
            break
        assert b.lib.gs_asym_planner_result(p, out) == b.lib.GS_PENDING
        assert calls < 5000
    assert st == 0 and calls > 3
    assert b.lib.gs_asym_planner_resume(p, 5) == 0 and b.lib.gs_asym_planner_progress(p, prog) == 0
    assert prog.work_used == last
    assert b.lib.gs_asym_planner_result(p, out) == 0
    assert list(out.w0) == list(one.w0) and out.energy == one.energy


def test_bad_inputs():
    b = FLOAT
    p = b.ffi.new("gs_asym_planner_t *")
    nan = float("nan")
    for mutate, want in [
        (lambda r: setattr(r, "J", [1.0, 2.0, 4.0]), "GS_ERR_INERTIA"),
        (lambda r: setattr(r, "J", [1.0, nan, 1.5]), "GS_ERR_NONFINITE"),
        (lambda r: setattr(r, "q_i", [1.0, 1.0, 0.0, 0.0]), "GS_ERR_NOT_UNIT"),
        (lambda r: setattr(r, "q_f", [nan, 0.0, 0.0, 0.0]), "GS_ERR_NONFINITE"),
        (lambda r: setattr(r, "T", 0.0), "GS_ERR_TIME"),
        (lambda r: setattr(r, "T", nan), "GS_ERR_NONFINITE"),
        (lambda r: setattr(r, "w_max", -1.0), "GS_ERR_RANGE"),
        (lambda r: setattr(r, "w_max", 11.0), "GS_ERR_RANGE"),
    ]:
        req = _req(b)
        mutate(req)
        assert b.status_name(b.lib.gs_asym_planner_begin(p, req)) == want
        assert p.started == 0
    req = _req(b)
    req.cone.kind = 7
    assert b.status_name(b.lib.gs_asym_planner_begin(p, req)) == "GS_ERR_RANGE"
    assert b.status_name(b.lib.gs_asym_planner_begin(b.ffi.NULL, _req(b))) == "GS_ERR_NULL"
    with pytest.raises(GeoslewError) as e:
        FLOAT.plan_asym(JB, [1, 0, 0, 0], [0, 1, 0, 0], 100.0, 1e-4)
    assert e.value.name in ("GS_ERR_RATE_LIMIT", "GS_ERR_NO_FEASIBLE_PLAN")

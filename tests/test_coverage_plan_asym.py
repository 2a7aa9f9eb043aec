"""Asymmetric-body planner (include/geoslew/plan_asym.h): the cases the coverage gate
(issue 10) found untested, on the float, soft (GS_SOFT_KERNELS) and double builds.

- Cone requests: every field validated (a non-finite, zero or overflowing boresight or axis,
  the half angle), the instance untouched on refusal.
- Cone plans that succeed, keep-out and keep-in: the plan's cone margin is the least margin
  of the reference motion (pyharness/reference/asym.py) over the planner's 64 check samples,
  and the attitude at T is reached; a keep-in cone the boresight must leave, and a rate bound
  between the axisymmetrised seed's rate and the root's, are GS_ERR_NO_FEASIBLE_PLAN.
- The symmetry axis chosen when the middle pair is not the nearest one.
- An instance changed after its begin (work count at the cap, an unknown stage) ends with a
  status, and its result is refused.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyharness.flight import DOUBLE, FLOAT, SOFT, Cone, GeoslewError
from pyharness.reference import quat
from pyharness.reference.asym import AsymMotion

BUILDS = {"float": FLOAT, "soft": SOFT, "double": DOUBLE}
JB = [0.0109, 0.0504, 0.0506]
Q_I = [1.0, 0.0, 0.0, 0.0]
Q_F = [0.8, 0.36, 0.48, 0.0]       # unit
T, W_MAX = 120.0, 0.05


def _tol(b) -> float:
    return 1e-9 if b.ctype == "double" else 1e-4


def _req(b, J=JB, cone_kind=None):
    r = b.ffi.new("gs_plan_asym_req_t *")
    r.J, r.q_i, r.q_f, r.T, r.w_max = list(J), Q_I, Q_F, T, W_MAX
    r.cone.kind = b.lib.GS_CONE_NONE if cone_kind is None else cone_kind
    r.cone.boresight_B = [1.0, 0.0, 0.0]
    r.cone.axis_R = [0.0, 0.0, 1.0]
    r.cone.half_angle = 0.3
    return r


@pytest.mark.parametrize("name", BUILDS)
def test_cone_request_validated(name: str) -> None:
    b = BUILDS[name]
    nan, inf = math.nan, math.inf
    huge = 1e200 if b.ctype == "double" else 1e30          # its norm overflows
    cases = [("boresight_B", [nan, 0.0, 0.0], "GS_ERR_NONFINITE"), ("boresight_B", [inf, 0.0, 0.0], "GS_ERR_NONFINITE"),
             ("boresight_B", [0.0, 0.0, 0.0], "GS_ERR_ZERO_NORM"), ("boresight_B", [huge] * 3, "GS_ERR_ZERO_NORM"),
             ("axis_R", [0.0, nan, 0.0], "GS_ERR_NONFINITE"), ("axis_R", [0.0, 0.0, 0.0], "GS_ERR_ZERO_NORM"),
             ("half_angle", nan, "GS_ERR_NONFINITE"), ("half_angle", inf, "GS_ERR_NONFINITE"),
             ("half_angle", 0.0, "GS_ERR_RANGE"), ("half_angle", -0.1, "GS_ERR_RANGE"),
             ("half_angle", 3.1416, "GS_ERR_RANGE")]
    for kind in (b.lib.GS_CONE_KEEP_OUT, b.lib.GS_CONE_KEEP_IN):
        for field, value, want in cases:
            r = _req(b, cone_kind=kind)
            setattr(r.cone, field, value)
            p = b.ffi.new("gs_asym_planner_t *")
            p.started, p.status = 7, 7
            assert b.status_name(b.lib.gs_asym_planner_begin(p, r)) == want, (kind, field, value)
            assert (p.started, p.status) == (7, 7)
    r = _req(b, cone_kind=7)
    assert b.status_name(b.lib.gs_asym_planner_begin(b.ffi.new("gs_asym_planner_t *"), r)) == "GS_ERR_RANGE"


def _margin_ref(J, w0, kind: str, bore, axis, half: float) -> float:
    m = AsymMotion(J, w0, Q_I)
    bore = np.asarray(bore) / np.linalg.norm(bore)
    axis = np.asarray(axis) / np.linalg.norm(axis)
    q = m.eval(np.linspace(0.0, T, 64))[0]
    ang = np.arccos(np.clip(quat.rotate(q, bore) @ axis, -1.0, 1.0))
    return float(np.min(ang - half if kind == "keep-out" else half - ang))


@pytest.mark.parametrize("name", BUILDS)
def test_cone_plans_keep_out_and_keep_in(name: str) -> None:
    b = BUILDS[name]
    free = b.plan_asym(JB, Q_I, Q_F, T, W_MAX)
    # the boresight's path: far from -z (keep out of a 0.3 rad cone there) and within
    # 2.5 rad of +x (keep in)
    for cone in (Cone("keep-out", (1.0, 0.0, 0.0), (0.0, 0.0, -1.0), 0.3),
                 Cone("keep-in", (1.0, 0.0, 0.0), (1.0, 0.0, 0.0), 2.5)):
        out = b.plan_asym(JB, Q_I, Q_F, T, W_MAX, cone)
        assert out["angle_error"] <= _tol(b)
        assert float(quat.angle_between(AsymMotion(JB, out["w0"], Q_I).eval(T)[0][0], Q_F)) <= 10 * _tol(b)
        np.testing.assert_allclose(out["w0"], free["w0"], rtol=1e-6, atol=1e-9)  # the same root
        ref = _margin_ref(JB, out["w0"], cone.kind, cone.boresight_B, cone.axis_R, cone.half_angle_rad)
        assert ref > 0.0
        assert out["cone_margin"] == pytest.approx(ref, abs=1e-6 if b.ctype == "double" else 1e-4)
    # the boresight leaves a 0.1 rad keep-in cone about its start
    with pytest.raises(GeoslewError) as e:
        b.plan_asym(JB, Q_I, Q_F, T, W_MAX, Cone("keep-in", (1.0, 0.0, 0.0), (1.0, 0.0, 0.0), 0.1))
    assert e.value.name == "GS_ERR_NO_FEASIBLE_PLAN"


@pytest.mark.parametrize("name", BUILDS)
def test_symmetry_axis_of_the_outer_pair(name: str) -> None:
    # |J0 - J2| is the least difference: J1 is the symmetry axis of the axisymmetrised body
    b = BUILDS[name]
    J = [1.0, 1.8, 1.2]
    out = b.plan_asym(J, Q_I, Q_F, T, 0.2)
    assert out["roots_found"] >= 1
    assert float(quat.angle_between(AsymMotion(J, out["w0"], Q_I).eval(T)[0][0], Q_F)) <= 10 * _tol(b)
    assert out["energy"] == pytest.approx(0.5 * float(np.dot(J, out["w0"] ** 2)), rel=1e-5)


@pytest.mark.parametrize("name", BUILDS)
def test_instance_changed_after_begin(name: str) -> None:
    b = BUILDS[name]
    out = b.ffi.new("gs_plan_asym_out_t *")
    for field, value, want in (("work_used", 160, "GS_ERR_WORK_CAP"),       # GS_PLAN_ASYM_CAP
                               ("stage", 99, "GS_ERR_NO_CONVERGENCE")):      # not a stage: done, no root
        p = b.ffi.new("gs_asym_planner_t *")
        assert b.lib.gs_asym_planner_begin(p, _req(b)) == b.lib.GS_OK
        setattr(p, field, value)
        assert b.status_name(b.lib.gs_asym_planner_resume(p, 10)) == want
        assert b.status_name(b.lib.gs_asym_planner_resume(p, 10)) == want          # kept
        assert b.status_name(b.lib.gs_asym_planner_result(p, out)) == want


@pytest.mark.parametrize("name", BUILDS)
def test_rate_bound_between_the_seed_and_the_root(name: str) -> None:
    # spacecraft B to Q_F in T: the axisymmetrised root has |w0| = 1.08428e-2 rad/s, the
    # asymmetric root it continues to 1.08449e-2 (double; float within 1e-9): a bound between
    # the two admits the seed but not the root
    b = BUILDS[name]
    with pytest.raises(GeoslewError) as e:
        b.plan_asym(JB, Q_I, Q_F, T, 1.08438e-2)
    assert e.value.name == "GS_ERR_NO_FEASIBLE_PLAN"
    out = b.plan_asym(JB, Q_I, Q_F, T, 1.0846e-2)
    assert 1.0844e-2 < np.linalg.norm(out["w0"]) <= 1.0846e-2
    assert float(quat.angle_between(AsymMotion(JB, out["w0"], Q_I).eval(T)[0][0], Q_F)) <= 10 * _tol(b)


@pytest.mark.parametrize("name", BUILDS)
def test_an_extra_zero_seed_keeps_the_least_energy_root(name: str) -> None:
    """An instance changed after its begin: once the seed stage has found its one seed,
    n_seeds is raised to GS_PLAN_ASYM_SEEDS = 2, so the continuation also starts from the
    second (zero) initial guess. It either converges to a verified root (counted in
    roots_found) or is abandoned when the continuation step falls below 1/64; the plan stays
    GS_OK, reaches the target, and keeps the least energy of the roots it verified."""
    b = BUILDS[name]
    for J, qf, T, zero_root in ((JB, Q_F, 120.0, True), ([1.0, 1.5, 2.0], [0.8, 0.0, 0.36, 0.48], 60.0, True),
                                ([1.0, 1.5, 2.0], [0.0, 0.6, 0.0, 0.8], 30.0, False)):
        one = b.plan_asym(J, Q_I, qf, T, 0.5)
        r = _req(b, J=J)
        r.q_f, r.T, r.w_max = qf, T, 0.5
        p = b.ffi.new("gs_asym_planner_t *")
        assert b.lib.gs_asym_planner_begin(p, r) == b.lib.GS_OK
        while p.stage != 2:                 # GS_PLAN_ASYM_STAGE_JACOBIAN (plan_asym.h)
            assert b.lib.gs_asym_planner_resume(p, 1) == b.lib.GS_PENDING
        assert p.n_seeds == 1
        p.n_seeds = 2
        for _ in range(100000):
            st = b.lib.gs_asym_planner_resume(p, 50)
            if st != b.lib.GS_PENDING:
                break
        out = b.ffi.new("gs_plan_asym_out_t *")
        assert st == b.lib.GS_OK and b.lib.gs_asym_planner_result(p, out) == b.lib.GS_OK
        assert out.roots_found == (2 if zero_root else 1)
        w0 = np.array(list(out.w0))
        assert float(out.energy) <= one["energy"] * (1 + 1e-5)
        assert float(out.energy) == pytest.approx(one["energy"], rel=1e-5)
        assert float(quat.angle_between(AsymMotion(J, w0, Q_I).eval(T)[0][0], qf)) <= 10 * _tol(b)


@pytest.mark.parametrize("name", BUILDS)
def test_symmetric_bodies_plan_as_the_one_shot(name: str) -> None:
    """A symmetric request: two equal inertias (J1 = J2 or J0 = J1: a frame for each
    choice of the symmetry axis, plan_asym.c pa_frame_quat) or a sphere; every motion of the
    continuation is axisymmetric or a spin. The plan reaches q_f on the reference motion
    (pyharness/reference/asym.py) within w_max; for the sphere the root is the constant
    rotation w0 = axis angle(q_i* q_f) / T. The resumable planner, one unit a call, gives the
    one-shot plan to the bit."""
    b = BUILDS[name]
    ang = 2.0 * math.acos(Q_F[0])
    axis = np.array(Q_F[1:]) / math.sin(0.5 * ang)
    for J in ([0.0109, 0.0504, 0.0504], [0.05, 0.05, 0.0109], [0.03, 0.03, 0.03]):
        one = b.plan_asym(J, Q_I, Q_F, T, W_MAX)
        assert float(quat.angle_between(AsymMotion(J, one["w0"], Q_I).eval(T)[0][0], Q_F)) <= 10 * _tol(b)
        assert np.linalg.norm(one["w0"]) <= W_MAX
        if J[0] == J[2]:
            assert np.allclose(one["w0"], ang / T * axis, rtol=0.0, atol=10 * _tol(b) / T)
        p = b.ffi.new("gs_asym_planner_t *")
        assert b.lib.gs_asym_planner_begin(p, _req(b, J=J)) == b.lib.GS_OK
        st, calls = b.lib.GS_PENDING, 0
        while st == b.lib.GS_PENDING:
            st = b.lib.gs_asym_planner_resume(p, 1)
            calls += 1
            assert calls < 200000
        out = b.ffi.new("gs_plan_asym_out_t *")
        assert st == b.lib.GS_OK and b.lib.gs_asym_planner_result(p, out) == b.lib.GS_OK
        assert list(out.w0) == list(one["w0"]) and list(out.q_T) == list(one["q_T"])


@pytest.mark.parametrize("name", BUILDS)
def test_seed_below_the_asymmetric_models_range(name: str) -> None:
    """A body so light that the seed's momentum |J w0| is below what asym.h's model accepts
    (GS_ERR_RANGE: energy terms would underflow): in float at once by the GS_ASYM_H_MIN test of
    the set-up's begin (J ~ 1e-6 kg m^2, |J w0| ~ 5e-13 < 1e-12), in double in a later set-up
    stage (J ~ 1e-130). The first forward evaluation of the continuation fails, the seed is
    abandoned before any Newton step, and the plan ends GS_ERR_NO_CONVERGENCE with no root;
    the same model accepts the same slew on a body it can represent (scaled by 1e4)."""
    b = BUILDS[name]
    ang = 1e-5
    qf = [math.cos(0.5 * ang), 0.6 * math.sin(0.5 * ang), 0.8 * math.sin(0.5 * ang), 0.0]
    light = 1e-4 if b.ctype != "double" else 1e-130
    for scale, ok in ((light, False), (light * 1e4 if b.ctype != "double" else 1.0, True)):
        J = [j * scale for j in JB]
        r = _req(b, J=J)
        r.q_f, r.T, r.w_max = qf, 100.0, 0.05
        p = b.ffi.new("gs_asym_planner_t *")
        assert b.lib.gs_asym_planner_begin(p, r) == b.lib.GS_OK
        st = b.lib.GS_PENDING
        for _ in range(100000):
            st = b.lib.gs_asym_planner_resume(p, 1)
            if st != b.lib.GS_PENDING:
                break
        assert p.n_seeds == 1
        w0 = np.array(list(p.seeds[0]))
        np.testing.assert_allclose(w0[:2], [0.6 * ang / 100.0, 0.8 * ang / 100.0], rtol=1e-5)
        cfg = b.ffi.new("gs_asym_cfg_t *")
        cfg.J, cfg.w0, cfg.q_i = J, list(w0), Q_I
        model = b.status_name(b.lib.gs_asym_init(b.ffi.new("gs_asym_t *"), cfg))
        if ok:
            assert model == "GS_OK" and b.status_name(st) == "GS_OK" and p.roots == 1
        else:
            assert model == "GS_ERR_RANGE"
            assert b.status_name(st) == "GS_ERR_NO_CONVERGENCE"
            assert (p.roots, p.evaluations) == (0, 1)
            assert b.status_name(b.lib.gs_asym_planner_result(p, b.ffi.new("gs_plan_asym_out_t *"))) == "GS_ERR_NO_CONVERGENCE"

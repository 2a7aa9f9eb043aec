"""Bad-input cases for include/geoslew/elliptic.h, asym.h and plan_asym.h (merged by
tests/test_c_bad_inputs.py)."""

from __future__ import annotations

from test_c_bad_inputs import (
    Spec,
    arr,
    bad_unit_fields,
    huge,
    nonfinite_arg,
    nonfinite_fields,
    out,
    rate_field_cases,
    set_arg,
    set_field,
    struct,
    time_cases,
)

NAN, INF = float("nan"), float("inf")
J3 = [1.2, 2.1, 2.9]
W0 = [0.08, -0.05, 0.11]
Q_I = [0.5, 0.5, -0.5, 0.5]


def _nonneg_arg(i: int, what: str) -> list:
    return nonfinite_arg(i, what) + [(f"{what}=-1", set_arg(i, -1.0), "GS_ERR_RANGE"),
                                     (f"{what} huge", set_arg(i, huge), "GS_ERR_RANGE")]


def _chain(b, mc=0.3):
    jc = struct(b, "gs_ell_jacobi_t *")
    assert b.lib.gs_ell_jacobi_init(jc, mc) == b.lib.GS_OK
    return jc


def _not_init_chain(b, a):
    a[0] = b.ffi.new("gs_ell_jacobi_t *")


def _mc_cases(i: int) -> list:
    return nonfinite_arg(i, "mc") + [("mc<0", set_arg(i, -1e-9), "GS_ERR_RANGE"), ("mc>1", set_arg(i, 1.01), "GS_ERR_RANGE")]


def _rj_run(b, converge=False):
    s = b.ffi.new("gs_ell_rj_run_t *")
    assert b.lib.gs_ell_rj_start(s, 0.5, 1.0, 2.0, 1.5, (1.5 - 0.5) * (1.5 - 1.0) * (1.5 - 2.0)) == b.lib.GS_OK
    if converge:
        assert b.lib.gs_ell_rj_next(s, 40) == b.lib.GS_OK
    return s


def _fresh_rj_run(b, a):
    a[0] = b.ffi.new("gs_ell_rj_run_t *")


def _asym_cfg(b):
    c = b.ffi.new("gs_asym_cfg_t *")
    c.J, c.w0, c.q_i = J3, W0, Q_I
    return c


def _asym_cfg_cases(i: int) -> list:
    cases = nonfinite_fields(i, "J", 3) + nonfinite_fields(i, "w0", 3) + bad_unit_fields(i, "q_i")
    cases += rate_field_cases(i, "w0", 3)
    cases += [(f"J[{j}]={v}", set_field(i, "J", v, j), "GS_ERR_INERTIA") for j in range(3) for v in (0.0, -1.0)]
    cases += [("J triangle", set_field(i, "J", 9.0, 2), "GS_ERR_INERTIA")]
    return cases


def _asym(b):
    a = struct(b, "gs_asym_t *")
    assert b.lib.gs_asym_init(a, _asym_cfg(b)) == b.lib.GS_OK
    return a


def _req(b):
    r = b.ffi.new("gs_plan_asym_req_t *")
    r.J, r.q_i, r.q_f, r.T, r.w_max = [0.0109, 0.0504, 0.0506], [1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], 80.0, 0.05
    r.cone.kind = b.lib.GS_CONE_NONE
    return r


def _req_cases(i: int) -> list:
    cases = nonfinite_fields(i, "J", 3) + bad_unit_fields(i, "q_i") + bad_unit_fields(i, "q_f")
    cases += nonfinite_fields(i, "T") + nonfinite_fields(i, "w_max")
    cases += [(f"J[{j}]=0", set_field(i, "J", 0.0, j), "GS_ERR_INERTIA") for j in range(3)]
    cases += [("T=0", set_field(i, "T", 0.0), "GS_ERR_TIME"), ("T<0", set_field(i, "T", -5.0), "GS_ERR_TIME"),
              ("w_max=0", set_field(i, "w_max", 0.0), "GS_ERR_RANGE"),
              ("w_max>GS_RATE_MAX", set_field(i, "w_max", 11.0), "GS_ERR_RANGE")]

    def bad_cone(b, a):
        a[i].cone.kind = 9

    cases += [("cone kind 9", bad_cone, "GS_ERR_RANGE")]
    return cases


def _planner(b, finish=False):
    p = struct(b, "gs_asym_planner_t *")
    assert b.lib.gs_asym_planner_begin(p, _req(b)) == b.lib.GS_OK
    if finish:   # a few resumes: each Carlson RJ is two duplication steps a stage (docs/derivations.md §16)
        st, calls = b.lib.GS_PENDING, 0
        while st == b.lib.GS_PENDING and calls < 50:
            st, calls = b.lib.gs_asym_planner_resume(p, 400), calls + 1
        assert st == b.lib.GS_OK
    return p


def _fresh_planner(b, a):
    a[0] = b.ffi.new("gs_asym_planner_t *")


def _pending_planner(b, a):
    a[0] = _planner(b)


def _carlson3(name):
    return Spec(lambda b: [0.5, 1.0, 2.0, out(b, 1)], (3,),
                _nonneg_arg(0, "x") + _nonneg_arg(1, "y") + _nonneg_arg(2, "z")
                + [("x=y=0", lambda b, a: (set_arg(0, 0.0)(b, a), set_arg(1, 0.0)(b, a)), "GS_ERR_RANGE")])


SPECS = {
    "gs_ell_agm": Spec(lambda b: [1.0, 0.3, out(b, 1)], (2,), _nonneg_arg(0, "a") + _nonneg_arg(1, "b")),
    "gs_ell_kc": Spec(lambda b: [0.3, out(b, 1)], (1,), _mc_cases(0) + [("mc=0 (K infinite)", set_arg(0, 0.0), "GS_ERR_RANGE")]),
    "gs_ell_jacobi_init": Spec(lambda b: [struct(b, "gs_ell_jacobi_t *"), 0.3], (0,), _mc_cases(1)),
    "gs_ell_jacobi_reduced": Spec(
        lambda b: [_chain(b), 0.7, out(b, 3)], (2,),
        nonfinite_arg(1, "r") + [("r=5 > 1.0625 K", set_arg(1, 5.0), "GS_ERR_RANGE"),
                                 ("never initialised", _not_init_chain, "GS_ERR_NOT_INIT")]),
    "gs_ell_jacobi_phase": Spec(
        lambda b: [_chain(b), 0.7, out(b, 3), out(b, 2)], (2, 3),
        nonfinite_arg(1, "r") + [("r=5 > 1.0625 K", set_arg(1, 5.0), "GS_ERR_RANGE"),
                                 ("never initialised", _not_init_chain, "GS_ERR_NOT_INIT")]),
    "gs_ell_jacobi": Spec(
        lambda b: [_chain(b), 7.5, out(b, 3)], (2,),
        nonfinite_arg(1, "u") + [("u huge", set_arg(1, 1e30), "GS_ERR_RANGE"),
                                 ("never initialised", _not_init_chain, "GS_ERR_NOT_INIT")]),
    "gs_ell_sncndn": Spec(lambda b: [7.5, 0.3, out(b, 3)], (2,),
                          nonfinite_arg(0, "u") + _mc_cases(1) + [("u huge", set_arg(0, 1e30), "GS_ERR_RANGE")]),
    "gs_ell_rf": _carlson3("rf"),
    "gs_ell_rd": Spec(lambda b: [0.5, 1.0, 2.0, out(b, 1)], (3,),
                      _nonneg_arg(0, "x") + _nonneg_arg(1, "y") + _nonneg_arg(2, "z")
                      + [("z=0", set_arg(2, 0.0), "GS_ERR_RANGE")]),
    "gs_ell_rc": Spec(lambda b: [0.5, 1.0, out(b, 1)], (2,),
                      _nonneg_arg(0, "x") + _nonneg_arg(1, "y") + [("y=0", set_arg(1, 0.0), "GS_ERR_RANGE")]),
    "gs_ell_rj": Spec(lambda b: [0.5, 1.0, 2.0, 1.5, out(b, 1)], (4,),
                      _nonneg_arg(0, "x") + _nonneg_arg(1, "y") + _nonneg_arg(2, "z") + _nonneg_arg(3, "p")
                      + [("p=0", set_arg(3, 0.0), "GS_ERR_RANGE")]),
    "gs_ell_rj_delta": Spec(lambda b: [0.5, 1.0, 2.0, 1.5, (1.5 - 0.5) * (1.5 - 1.0) * (1.5 - 2.0), out(b, 1)], (5,),
                            _nonneg_arg(0, "x") + _nonneg_arg(3, "p") + nonfinite_arg(4, "delta")),
    # the resumable RJ (m3asym, docs/derivations.md §16)
    "gs_ell_rj_start": Spec(lambda b: [struct(b, "gs_ell_rj_run_t *"), 0.5, 1.0, 2.0, 1.5,
                                       (1.5 - 0.5) * (1.5 - 1.0) * (1.5 - 2.0)], (0,),
                            _nonneg_arg(1, "x") + _nonneg_arg(4, "p") + nonfinite_arg(5, "delta")
                            + [("p=0", set_arg(4, 0.0), "GS_ERR_RANGE")]),
    "gs_ell_rj_next": Spec(lambda b: [_rj_run(b), 40], (0,),
                           [("steps=0", set_arg(1, 0), "GS_ERR_RANGE"),
                            ("never started", _fresh_rj_run, "GS_ERR_NOT_INIT")]),
    "gs_ell_rj_end": Spec(lambda b: [_rj_run(b, converge=True), out(b, 1)], (1,),
                          [("not converged", lambda b, a: a.__setitem__(0, _rj_run(b)), "GS_ERR_NOT_INIT"),
                           ("never started", _fresh_rj_run, "GS_ERR_NOT_INIT")]),
    "gs_asym_init": Spec(lambda b: [struct(b, "gs_asym_t *"), _asym_cfg(b)], (0,), _asym_cfg_cases(1)),
    "gs_asym_eval": Spec(
        lambda b: [_asym(b), 12.5, out(b, 4), out(b, 3)], (2, 3),
        time_cases(1) + [("never initialised", lambda b, a: a.__setitem__(0, b.ffi.new("gs_asym_t *")), "GS_ERR_NOT_INIT")],
        optional_null=(2, 3)),
    "gs_asym_planner_begin": Spec(lambda b: [struct(b, "gs_asym_planner_t *"), _req(b)], (0,), _req_cases(1)),
    "gs_asym_planner_resume": Spec(
        lambda b: [_planner(b), 4000], (0,),   # the whole plan in one call (docs/derivations.md §16: ~18 stages an evaluation)
        [("budget=0", set_arg(1, 0), "GS_ERR_RANGE"), ("never begun", _fresh_planner, "GS_ERR_NOT_INIT")]),
    "gs_asym_planner_progress": Spec(
        lambda b: [_planner(b), struct(b, "gs_asym_plan_progress_t *")], (1,),
        [("never begun", _fresh_planner, "GS_ERR_NOT_INIT")]),
    "gs_asym_planner_result": Spec(
        lambda b: [_planner(b, finish=True), struct(b, "gs_plan_asym_out_t *")], (1,),
        [("never begun", _fresh_planner, "GS_ERR_NOT_INIT"), ("still pending", _pending_planner, "GS_PENDING")]),
    "gs_plan_asym": Spec(lambda b: [_req(b), struct(b, "gs_plan_asym_out_t *")], (1,), _req_cases(0)),
}

"""Bad-input cases for include/geoslew/se2.h (merged by tests/test_c_bad_inputs.py)."""

from __future__ import annotations

import math

from test_c_bad_inputs import NONFINITE, Spec, arr, nonfinite_arg, nonfinite_elems, nonfinite_fields, out, set_arg, set_elem, set_field, struct

NAN, INF = math.nan, math.inf
# thesis example 1 (docs/derivations.md §10): reached exactly
H1, M1, C1 = 2.8901153228387, 5.7796000485425, 0.16337764031905
TARGET = (0.4, 2.0, math.pi / 2)


def _req(b, obst=()):
    q = b.ffi.new("gs_se2_plan_req_t *")
    q.X, q.Y, q.theta, q.T = TARGET[0], TARGET[1], TARGET[2], 1.0
    q.n_obst = len(obst)
    for i, (x, y, r) in enumerate(obst):
        q.obst[i].x, q.obst[i].y, q.obst[i].r = x, y, r
    return q


def _begun(b):
    p = struct(b, "gs_se2_planner_t *")
    assert b.lib.gs_se2_planner_begin(p, _req(b)) == b.lib.GS_OK
    return p


def _done(b):
    p = _begun(b)
    assert b.lib.gs_se2_planner_resume(p, 100000) == b.lib.GS_OK
    return p


def _sol(b):
    p = _done(b)
    o = b.ffi.new("gs_se2_plan_out_t *")
    assert b.lib.gs_se2_planner_result(p, o) == b.lib.GS_OK
    s = b.ffi.new("gs_se2_sol_t *")
    s[0] = o.seg[0]
    return s


def _motion(b):
    mo = struct(b, "gs_se2_motion_t *")
    assert b.lib.gs_se2_motion_init(mo, H1, M1, C1, 1.0) == b.lib.GS_OK
    return mo


def _zeroed(ctype):
    def m(b, a):
        a[0] = b.ffi.new(ctype)
    return m


def _req_cases(i):
    cases = []
    for name in ("X", "Y", "theta", "T"):
        cases += nonfinite_fields(i, name)
    cases += [("X=1e4", set_field(i, "X", 1e4), "GS_ERR_RANGE"), ("T=0", set_field(i, "T", 0.0), "GS_ERR_RANGE"),
              ("Y=-1e4", set_field(i, "Y", -1e4), "GS_ERR_RANGE"), ("T=1e7", set_field(i, "T", 1e7), "GS_ERR_RANGE"),
              ("T<0", set_field(i, "T", -1.0), "GS_ERR_RANGE"), ("n_obst=9", set_field(i, "n_obst", 9), "GS_ERR_RANGE"),
              ("theta=1e4", set_field(i, "theta", 1e4), "GS_ERR_RANGE"),
              ("c=-1", set_field(i, "c", -1.0), "GS_ERR_RANGE"), ("c=1e7", set_field(i, "c", 1e7), "GS_ERR_RANGE")]
    cases += nonfinite_fields(i, "c")

    def obst(x, y, r):
        def m(b, a):
            a[i].n_obst = 1
            a[i].obst[0].x, a[i].obst[0].y, a[i].obst[0].r = x, y, r
        return m
    cases += [("obstacle r=NaN", obst(1.0, 1.0, NAN), "GS_ERR_NONFINITE"),
              ("obstacle x=Inf", obst(INF, 1.0, 0.1), "GS_ERR_NONFINITE"),
              ("obstacle r=0", obst(1.0, 1.0, 0.0), "GS_ERR_RANGE"),
              ("obstacle y=NaN", obst(1.0, NAN, 0.1), "GS_ERR_NONFINITE"),
              ("obstacle x=2e3", obst(2e3, 1.0, 0.1), "GS_ERR_RANGE"),
              ("obstacle y=-2e3", obst(1.0, -2e3, 0.1), "GS_ERR_RANGE"),
              # clear of the start and the target, but larger than GS_SE2_POS_MAX
              ("obstacle r=1001", obst(1e3, 1e3, 1001.0), "GS_ERR_RANGE"),
              ("obstacle covers the start", obst(0.0, 0.1, 0.3), "GS_ERR_RANGE"),
              ("obstacle covers the target", obst(0.4, 2.0, 0.1), "GS_ERR_RANGE")]
    return cases


def _motion_scalar_cases():
    c = []
    for j, nm in ((1, "H"), (2, "M"), (3, "c"), (4, "T")):
        c += nonfinite_arg(j, nm)
    c += [("H=0", set_arg(1, 0.0), "GS_ERR_RANGE"), ("H<0", set_arg(1, -1.0), "GS_ERR_RANGE"),
          ("M<0", set_arg(2, -1.0), "GS_ERR_RANGE"), ("M=0", set_arg(2, 0.0), "GS_ERR_RANGE"),
          ("c=0", set_arg(3, 0.0), "GS_ERR_RANGE"), ("c=1e7", set_arg(3, 1e7), "GS_ERR_RANGE"),
          ("T=0", set_arg(4, 0.0), "GS_ERR_RANGE"), ("T=1e7", set_arg(4, 1e7), "GS_ERR_RANGE"),
          ("M=1e7", set_arg(2, 1e7), "GS_ERR_RANGE"),
          ("1-m tiny", set_arg(2, 2 * H1 * (1 - 1e-33)), "GS_OK") if False else ("H=1e7", set_arg(1, 1e7), "GS_ERR_RANGE")]
    return c


def _sol_cases(i):
    c = []
    for name in ("mp", "r", "scale", "H", "M", "c"):
        c += nonfinite_fields(i, name)
    c += [("regime=2", set_field(i, "regime", 2), "GS_ERR_RANGE"), ("mp=0", set_field(i, "mp", 0.0), "GS_ERR_RANGE"),
          ("mp=2", set_field(i, "mp", 2.0), "GS_ERR_RANGE"), ("nhalf=-1", set_field(i, "nhalf", -1), "GS_ERR_RANGE"),
          ("nhalf=1000", set_field(i, "nhalf", 1000), "GS_ERR_RANGE"), ("r=3", set_field(i, "r", 3.0), "GS_ERR_RANGE"),
          ("scale=0", set_field(i, "scale", 0.0), "GS_ERR_RANGE"), ("sv=0", set_field(i, "sv", 0), "GS_ERR_RANGE"),
          ("sr=2", set_field(i, "sr", 2), "GS_ERR_RANGE"), ("H=0", set_field(i, "H", 0.0), "GS_ERR_RANGE"),
          ("family=2", set_field(i, "family", 2), "GS_ERR_RANGE"),
          ("scale=1e7", set_field(i, "scale", 1e7), "GS_ERR_RANGE"), ("H=1e13", set_field(i, "H", 1e13), "GS_ERR_RANGE"),
          ("M=0", set_field(i, "M", 0.0), "GS_ERR_RANGE"), ("M=1e13", set_field(i, "M", 1e13), "GS_ERR_RANGE"),
          ("c=0", set_field(i, "c", 0.0), "GS_ERR_RANGE")]

    def fam1(name, mut, status):
        # family 1 (a fixed-c costate solution): its own checks of l0, c and H
        def m(b, a):
            a[i].family = 1
            for j, x in enumerate((0.3, 1.2, -0.7)):
                a[i].l0[j] = x
            a[i].c = 0.5
            mut(b, a)
        return (f"family=1, {name}", m, status)
    c += [fam1(f"l0[{j}]={v}", set_field(i, "l0", v, j), "GS_ERR_NONFINITE") for j in range(3) for v in (NAN, INF)]
    c += [fam1(f"{k}={v}", set_field(i, k, v), "GS_ERR_NONFINITE") for k in ("c", "H") for v in (NAN, -INF)]
    c += [fam1("c=0", set_field(i, "c", 0.0), "GS_ERR_RANGE"), fam1("c=1e7", set_field(i, "c", 1e7), "GS_ERR_RANGE"),
          fam1("H=0", set_field(i, "H", 0.0), "GS_ERR_RANGE")]
    return c


SPECS = {
    "gs_se2_motion_init": Spec(lambda b: [struct(b, "gs_se2_motion_t *"), H1, M1, C1, 1.0], (0,), _motion_scalar_cases()),
    "gs_se2_motion_from_sol": Spec(
        lambda b: [struct(b, "gs_se2_motion_t *"), _sol(b), 1.0], (0,),
        _sol_cases(1) + nonfinite_arg(2, "T") + [("T=0", set_arg(2, 0.0), "GS_ERR_RANGE")]),
    "gs_se2_motion_init_costate": Spec(
        lambda b: [struct(b, "gs_se2_motion_t *"), arr(b, [0.3, 1.2, -0.7]), 0.5, 2.0], (0,),
        nonfinite_elems(1, 3, "l0") + nonfinite_arg(2, "c") + nonfinite_arg(3, "T")
        + [("l0=0", lambda b, a: [set_elem(1, j, 0.0)(b, a) for j in range(3)], "GS_ERR_RANGE"),
           ("l0[0]=1e7", set_elem(1, 0, 1e7), "GS_ERR_RANGE"), ("c=-1", set_arg(2, -1.0), "GS_ERR_RANGE"),
           ("l0[1]=1e7", set_elem(1, 1, 1e7), "GS_ERR_RANGE"), ("l0[2]=-1e7", set_elem(1, 2, -1e7), "GS_ERR_RANGE"),
           ("c=1e7", set_arg(2, 1e7), "GS_ERR_RANGE"),
           # M > 0 but H = 0: no motion
           ("l0=(0, 1, 0)", lambda b, a: [set_elem(1, j, x)(b, a) for j, x in enumerate((0.0, 1.0, 0.0))], "GS_ERR_RANGE"),
           # M = 2H exactly: the separatrix m' = 0, outside the costate form's range
           ("l0=(0, 1, 1), c=1", lambda b, a: ([set_elem(1, j, x)(b, a) for j, x in enumerate((0.0, 1.0, 1.0))],
                                               set_arg(2, 1.0)(b, a)), "GS_ERR_RANGE"),
           ("T=0", set_arg(3, 0.0), "GS_ERR_RANGE")]),
    "gs_se2_motion_eval": Spec(
        lambda b: [_motion(b), 0.5, struct(b, "gs_se2_state_t *")], (2,),
        nonfinite_arg(1, "tau") + [("tau<0", set_arg(1, -0.1), "GS_ERR_TIME"), ("tau>T", set_arg(1, 1.5), "GS_ERR_TIME"),
                                   ("never initialised", _zeroed("gs_se2_motion_t *"), "GS_ERR_NOT_INIT")]),
    "gs_se2_planner_begin": Spec(lambda b: [struct(b, "gs_se2_planner_t *"), _req(b)], (0,), _req_cases(1)),
    "gs_se2_planner_resume": Spec(
        lambda b: [_begun(b), 100000], (0,),
        [("budget=0", set_arg(1, 0), "GS_ERR_RANGE"), ("never begun", _zeroed("gs_se2_planner_t *"), "GS_ERR_NOT_INIT")]),
    "gs_se2_planner_progress": Spec(
        lambda b: [_begun(b), struct(b, "gs_se2_progress_t *")], (1,),
        [("never begun", _zeroed("gs_se2_planner_t *"), "GS_ERR_NOT_INIT")]),
    "gs_se2_planner_result": Spec(
        lambda b: [_done(b), struct(b, "gs_se2_plan_out_t *")], (1,),
        [("never begun", _zeroed("gs_se2_planner_t *"), "GS_ERR_NOT_INIT"),
         ("still pending", lambda b, a: a.__setitem__(0, _begun(b)), "GS_PENDING")]),
    "gs_se2_plan": Spec(
        lambda b: [struct(b, "gs_se2_planner_t *"), _req(b), struct(b, "gs_se2_plan_out_t *")], (2,),
        _req_cases(1) + [("unreachable (X = 0)", set_field(1, "X", 0.0), "GS_ERR_NO_FEASIBLE_PLAN")]),
    "gs_se2_reach_ratio": Spec(
        lambda b: [1.0, 0, 16, out(b, 16), out(b, 16)], (3, 4),
        nonfinite_arg(0, "theta") + [("theta=1e4", set_arg(0, 1e4), "GS_ERR_RANGE"), ("k=-1", set_arg(1, -1), "GS_ERR_RANGE"), ("k=99", set_arg(1, 99), "GS_ERR_RANGE"),
                                     ("n=1", set_arg(2, 1), "GS_ERR_RANGE"), ("n=2000", set_arg(2, 2000), "GS_ERR_RANGE")]),
    "gs_se2_unit_eval": Spec(
        lambda b: [arr(b, [0.4, -0.8, 1.1]), 0.7, struct(b, "gs_se2_state_t *")], (2,),
        nonfinite_elems(0, 3, "l0") + nonfinite_arg(1, "t")
        + [("t<0", set_arg(1, -1.0), "GS_ERR_TIME"), ("t=1e4", set_arg(1, 1e4), "GS_ERR_TIME"),
           ("l0[2]=1e7", set_elem(0, 2, 1e7), "GS_ERR_RANGE"), ("l0[0]=-1e7", set_elem(0, 0, -1e7), "GS_ERR_RANGE"),
           ("l0[1]=1e7", set_elem(0, 1, 1e7), "GS_ERR_RANGE"),
           # the separatrix k^2 = 1 (H = sqrt(M)): outside the elastica's two forms
           ("l0=(1, 0, 0)", lambda b, a: [set_elem(0, j, x)(b, a) for j, x in enumerate((1.0, 0.0, 0.0))], "GS_ERR_RANGE")]),
}

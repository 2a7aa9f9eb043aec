"""Bad-input cases for include/geoslew/plan.h (merged by tests/test_c_bad_inputs.py)."""

from __future__ import annotations

import math

from test_c_bad_inputs import (
    NONFINITE,
    Spec,
    bad_unit_fields,
    nonfinite_fields,
    set_field,
    set_field_arr,
    struct,
)


def _cone_cases(i: int) -> list:
    def cone(kind, bore=(1.0, 0.0, 0.0), axis=(0.0, 0.0, 1.0), half=0.3):
        def m(b, a):
            c = a[i].cone
            c.kind, c.boresight_B, c.axis_R, c.half_angle = kind, list(bore), list(axis), half
        return m

    K = 1  # GS_CONE_KEEP_OUT
    return [
        # a zero direction is GS_ERR_ZERO_NORM (types.h), the specific status
        ("cone boresight zero", cone(K, bore=(0, 0, 0)), "GS_ERR_ZERO_NORM"),
        ("cone axis zero", cone(K, axis=(0, 0, 0)), "GS_ERR_ZERO_NORM"),
        ("cone half angle 0", cone(K, half=0.0), "GS_ERR_RANGE"),
        ("cone half angle pi", cone(K, half=math.pi), "GS_ERR_RANGE"),
        ("cone half angle -0.1", cone(K, half=-0.1), "GS_ERR_RANGE"),
        ("cone kind 7", cone(7), "GS_ERR_RANGE"),
    ] + [(f"cone half angle {v}", cone(K, half=v), "GS_ERR_NONFINITE") for v in NONFINITE] \
      + [(f"cone boresight[1]={v}", cone(K, bore=(1.0, v, 0.0)), "GS_ERR_NONFINITE") for v in NONFINITE]


def _time_rate(i: int) -> list:
    return nonfinite_fields(i, "T") + nonfinite_fields(i, "w_max") + [
        ("T=0", set_field(i, "T", 0.0), "GS_ERR_TIME"),
        ("T=-1", set_field(i, "T", -1.0), "GS_ERR_TIME"),
        ("T huge (grid too large)", set_field(i, "T", 1e30), "GS_ERR_RANGE"),
        ("w_max=0", set_field(i, "w_max", 0.0), "GS_ERR_RANGE"),
        ("w_max=-0.05", set_field(i, "w_max", -0.05), "GS_ERR_RANGE"),
        ("w_max above GS_RATE_MAX", set_field(i, "w_max", 10.5), "GS_ERR_RANGE"),
    ]


def _nat_req(b):
    r = b.ffi.new("gs_plan_natural_req_t *")
    r.J1, r.Js, r.q_i, r.q_f, r.T, r.w_max = 0.0109, 0.05, [1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], 100.0, 0.05
    r.cone.kind = 0
    return [r, struct(b, "gs_plan_natural_out_t *")]


def _spin_req(b):
    r = b.ffi.new("gs_plan_spin_req_t *")
    r.J, r.v, r.q_i, r.target, r.q_f = [0.0109, 0.05, 0.05], 0.02, [1, 0, 0, 0], 0, [0.5, 0.5, 0.5, 0.5]
    r.axis_R, r.T, r.w_max, r.v_free = [1, 0, 0], 100.0, 0.05, 0
    r.cone.kind = 0
    return [r, struct(b, "gs_plan_spin_out_t *")]


def _nat_bad(i: int) -> list:
    return (nonfinite_fields(i, "J1") + nonfinite_fields(i, "Js") + [
            ("J1=0", set_field(i, "J1", 0.0), "GS_ERR_INERTIA"),
            ("J1=-1", set_field(i, "J1", -1.0), "GS_ERR_INERTIA"),
            ("Js=0", set_field(i, "Js", 0.0), "GS_ERR_INERTIA"),
            ("Js=-1", set_field(i, "Js", -1.0), "GS_ERR_INERTIA"),
        ] + [c for c in bad_unit_fields(i, "q_i") + bad_unit_fields(i, "q_f") if c[2] != "GS_OK"]
        + _time_rate(i) + _cone_cases(i))


def _spin_bad(i: int) -> list:
    return ([(f"J[{j}]={v}", set_field(i, "J", v, j), "GS_ERR_NONFINITE") for j in range(3) for v in NONFINITE]
        + [(f"J[{j}]={v}", set_field(i, "J", v, j), "GS_ERR_INERTIA") for j in range(3) for v in (0.0, -0.05)]
        + nonfinite_fields(i, "v") + [
            # any sign of a fixed v is allowed (plan.h); |v| >= w_max is a rate-limit case
            ("|v| >= w_max", set_field(i, "v", -0.06), "GS_ERR_RATE_LIMIT"),
            ("unknown cost", set_field(i, "cost", 2), "GS_ERR_CONFIG"),
            ("unknown target", set_field(i, "target", 2), "GS_ERR_CONFIG"),
            ("effort cost with NaN w_start",
             lambda b, a: (set_field(i, "cost", 1)(b, a), set_field(i, "w_start", float("nan"), 1)(b, a)),
             "GS_ERR_NONFINITE"),
            ("effort cost with Inf w_end",
             lambda b, a: (set_field(i, "cost", 1)(b, a), set_field(i, "w_end", float("inf"), 0)(b, a)),
             "GS_ERR_NONFINITE"),
            ("v_free with an axis target",
             lambda b, a: (set_field(i, "v_free", 1)(b, a), set_field(i, "target", 1)(b, a)), "GS_ERR_CONFIG"),
            # v free: T w_max so large that the spin-rate indices m pass PLAN_VFREE_M_MAX - 1
            # (branch count still inside GS_PLAN_BRANCH_MAX)
            ("v_free with too many spin-rate indices",
             lambda b, a: (set_field(i, "v_free", 1)(b, a), set_field(i, "T", 6200.0)(b, a)), "GS_ERR_RANGE"),
            ("axis target with zero axis",
             lambda b, a: (set_field(i, "target", 1)(b, a), set_field_arr(i, "axis_R", [0, 0, 0])(b, a)),
             "GS_ERR_ZERO_NORM"),
        ] + [c for c in bad_unit_fields(i, "q_i") + bad_unit_fields(i, "q_f") if c[2] != "GS_OK"]
        + _time_rate(i) + _cone_cases(i))


def _spin_plan_only(i: int) -> list:
    """gs_plan_spin only (begin accepts them): a least-F2 plan reports the effort measure too,
    and w_start, w_end are read only by it; a NaN or overflowing one makes that output
    non-finite, so the plan is GS_ERR_NONFINITE (never a GS_OK with a non-finite output)."""
    return [("F2 cost with NaN w_start", set_field(i, "w_start", float("nan"), 1), "GS_ERR_NONFINITE"),
            ("F2 cost with w_end 1e300", set_field(i, "w_end", 1e300, 2), "GS_ERR_NONFINITE")]


# -- the resumable planner ---------------------------------------------------------------------
def _planner(b):
    """A zeroed planner: never begun (its magic is 0)."""
    return b.ffi.new("gs_planner_t *")


def _begun_natural(b):
    p = _planner(b)
    assert b.lib.gs_planner_begin_natural(p, _nat_req(b)[0]) == b.lib.GS_OK
    return p


def _finished(b, kind):
    p = _planner(b)
    if kind == "natural":
        assert b.lib.gs_planner_begin_natural(p, _nat_req(b)[0]) == b.lib.GS_OK
    else:
        assert b.lib.gs_planner_begin_spin(p, _spin_req(b)[0]) == b.lib.GS_OK
    assert b.lib.gs_planner_resume(p, b.lib.GS_PLAN_CAP_NATURAL) == b.lib.GS_OK
    return p


def _not_begun(i: int):
    def m(b, a):
        a[i] = _planner(b)
    return m


def _pending(i: int, kind: str):
    def m(b, a):
        p = _planner(b)
        if kind == "natural":
            assert b.lib.gs_planner_begin_natural(p, _nat_req(b)[0]) == b.lib.GS_OK
        else:
            assert b.lib.gs_planner_begin_spin(p, _spin_req(b)[0]) == b.lib.GS_OK
        a[i] = p
    return m


def _kind(i: int, kind: str):
    def m(b, a):
        a[i] = _finished(b, kind)
    return m


# begin: *p is overwritten (left not started) on error, so it is not an "untouched" output;
# tests/test_plan_resumable.py checks that a failed begin leaves a planner resume refuses.
SPECS = {
    "gs_plan_natural": Spec(_nat_req, (1,), _nat_bad(0)),
    "gs_plan_spin": Spec(_spin_req, (1,), _spin_bad(0) + _spin_plan_only(0)),
    "gs_planner_begin_natural": Spec(lambda b: [_planner(b)] + _nat_req(b)[:1], (), _nat_bad(1)),
    "gs_planner_begin_spin": Spec(lambda b: [_planner(b)] + _spin_req(b)[:1], (), _spin_bad(1)),
    "gs_planner_resume": Spec(
        lambda b: [_begun_natural(b), b.lib.GS_PLAN_CAP_NATURAL], (),
        [("budget 0", lambda b, a: a.__setitem__(1, 0), "GS_ERR_RANGE"),
         ("never begun", _not_begun(0), "GS_ERR_NOT_INIT")]),
    "gs_planner_progress": Spec(
        lambda b: [_begun_natural(b), struct(b, "gs_plan_progress_t *")], (1,),
        [("never begun", _not_begun(0), "GS_ERR_NOT_INIT")]),
    "gs_planner_result_natural": Spec(
        lambda b: [_finished(b, "natural"), struct(b, "gs_plan_natural_out_t *")], (1,),
        [("never begun", _not_begun(0), "GS_ERR_NOT_INIT"),
         ("still pending", _pending(0, "natural"), "GS_PENDING"),
         ("a spin plan", _kind(0, "spin"), "GS_ERR_CONFIG")]),
    "gs_planner_result_spin": Spec(
        lambda b: [_finished(b, "spin"), struct(b, "gs_plan_spin_out_t *")], (1,),
        [("never begun", _not_begun(0), "GS_ERR_NOT_INIT"),
         ("still pending", _pending(0, "spin"), "GS_PENDING"),
         ("a natural plan", _kind(0, "natural"), "GS_ERR_CONFIG")]),
}

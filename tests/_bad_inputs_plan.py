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


SPECS = {
    "gs_plan_natural": Spec(
        _nat_req, (1,),
        nonfinite_fields(0, "J1") + nonfinite_fields(0, "Js") + [
            ("J1=0", set_field(0, "J1", 0.0), "GS_ERR_INERTIA"),
            ("J1=-1", set_field(0, "J1", -1.0), "GS_ERR_INERTIA"),
            ("Js=0", set_field(0, "Js", 0.0), "GS_ERR_INERTIA"),
            ("Js=-1", set_field(0, "Js", -1.0), "GS_ERR_INERTIA"),
        ] + [c for c in bad_unit_fields(0, "q_i") + bad_unit_fields(0, "q_f") if c[2] != "GS_OK"]
        + _time_rate(0) + _cone_cases(0)),
    "gs_plan_spin": Spec(
        _spin_req, (1,),
        [(f"J[{j}]={v}", set_field(0, "J", v, j), "GS_ERR_NONFINITE") for j in range(3) for v in NONFINITE]
        + [(f"J[{j}]={v}", set_field(0, "J", v, j), "GS_ERR_INERTIA") for j in range(3) for v in (0.0, -0.05)]
        + nonfinite_fields(0, "v") + [
            # any sign of a fixed v is allowed (plan.h); |v| >= w_max is a rate-limit case
            ("|v| >= w_max", set_field(0, "v", -0.06), "GS_ERR_RATE_LIMIT"),
            ("unknown cost", set_field(0, "cost", 2), "GS_ERR_CONFIG"),
            ("unknown target", set_field(0, "target", 2), "GS_ERR_CONFIG"),
            ("effort cost with NaN w_start",
             lambda b, a: (set_field(0, "cost", 1)(b, a), set_field(0, "w_start", float("nan"), 1)(b, a)),
             "GS_ERR_NONFINITE"),
            ("effort cost with Inf w_end",
             lambda b, a: (set_field(0, "cost", 1)(b, a), set_field(0, "w_end", float("inf"), 0)(b, a)),
             "GS_ERR_NONFINITE"),
            ("v_free with an axis target",
             lambda b, a: (set_field(0, "v_free", 1)(b, a), set_field(0, "target", 1)(b, a)), "GS_ERR_CONFIG"),
            ("axis target with zero axis",
             lambda b, a: (set_field(0, "target", 1)(b, a), set_field_arr(0, "axis_R", [0, 0, 0])(b, a)),
             "GS_ERR_ZERO_NORM"),
        ] + [c for c in bad_unit_fields(0, "q_i") + bad_unit_fields(0, "q_f") if c[2] != "GS_OK"]
        + _time_rate(0) + _cone_cases(0)),
}

"""Bad-input cases for include/geoslew/eigen.h (merged by tests/test_c_bad_inputs.py)."""

from __future__ import annotations

from test_c_bad_inputs import (
    Spec,
    arr,
    bad_unit_fields,
    huge,
    nonfinite_arg,
    nonfinite_elems,
    nonfinite_fields,
    out,
    set_arg,
    set_elem,
    set_field,
    struct,
)

QF = [0.5, 0.5, 0.5, 0.5]


def _req(b):
    r = b.ffi.new("gs_eigen_req_t *")
    r.J, r.u_max, r.du_max, r.frac = [0.0109, 0.05, 0.05], 1e-3, 1e-2, 0.8
    r.q_i, r.q_f, r.T = [1.0, 0.0, 0.0, 0.0], QF, 120.0
    return r


def _prof(b):
    p = b.ffi.new("gs_eigen_t *")
    assert b.lib.gs_eigen_design(_req(b), p) == b.lib.GS_OK
    return p


def _not_init(b, a):
    a[0] = b.ffi.new("gs_eigen_t *")  # zeroed: never designed


def _req_cases(i: int) -> list:
    cases = nonfinite_fields(i, "J", 3) + bad_unit_fields(i, "q_i") + bad_unit_fields(i, "q_f")
    for name in ("u_max", "du_max", "frac", "T"):
        cases += nonfinite_fields(i, name)
    cases += [(f"J[{j}]={v}", set_field(i, "J", v, j), "GS_ERR_INERTIA") for j in range(3) for v in (0.0, -0.05)]
    cases += [("T=0", set_field(i, "T", 0.0), "GS_ERR_TIME"), ("T=-1", set_field(i, "T", -1.0), "GS_ERR_TIME"),
              ("T=2e6", set_field(i, "T", 2.0e6), "GS_ERR_TIME"),
              ("u_max=0", set_field(i, "u_max", 0.0), "GS_ERR_RANGE"),
              ("du_max=-1", set_field(i, "du_max", -1.0), "GS_ERR_RANGE"),
              ("frac=0", set_field(i, "frac", 0.0), "GS_ERR_RANGE"),
              ("frac=1.5", set_field(i, "frac", 1.5), "GS_ERR_RANGE"),
              ("not reachable: T=1 s", set_field(i, "T", 1.0), "GS_ERR_RANGE"),
              ("not reachable: tiny u_max", set_field(i, "u_max", 1e-9), "GS_ERR_RANGE"),
              ("huge u_max, tiny J: rate above GS_RATE_MAX",
               lambda b, a: (set_field(i, "u_max", huge)(b, a)), "GS_ERR_RANGE"),
              ("huge J", set_field(i, "J", huge, 0), "GS_ERR_RANGE")]
    return cases


def _t_cases(i: int) -> list:
    return nonfinite_arg(i, "t") + [("t=-1", set_arg(i, -1.0), "GS_ERR_TIME")]


SPECS = {
    "gs_eigen_design": Spec(lambda b: [_req(b), struct(b, "gs_eigen_t *")], (1,), _req_cases(0)),
    "gs_eigen_profile": Spec(
        lambda b: [_prof(b), 60.0, out(b, 1), out(b, 1), out(b, 1)], (2, 3, 4),
        _t_cases(1) + [("never designed", _not_init, "GS_ERR_NOT_INIT")], optional_null=(2, 3, 4)),
    "gs_eigen_eval": Spec(
        lambda b: [_prof(b), 0.5, out(b, 4), out(b, 3), out(b, 3)], (2, 3, 4),
        _t_cases(1) + [("never designed", _not_init, "GS_ERR_NOT_INIT")], optional_null=(2, 3, 4)),
    "gs_eigen_track_ref": Spec(
        lambda b: [_prof(b), arr(b, [0.0109, 0.05, 0.05]), 0.5, 0.55, 0.1, out(b, 4), out(b, 3)], (5, 6),
        _t_cases(3) + nonfinite_elems(1, 3, "J_g") + nonfinite_arg(2, "k_w") + nonfinite_arg(4, "dt")
        + [(f"J_g[{j}]=0", set_elem(1, j, 0.0), "GS_ERR_INERTIA") for j in range(3)]
        + [("k_w<0", set_arg(2, -1.0), "GS_ERR_RANGE"), ("dt=0", set_arg(4, 0.0), "GS_ERR_RANGE"),
           ("t + dt overflows", lambda b, a: (set_arg(3, huge)(b, a), set_arg(4, huge)(b, a)), "GS_ERR_NONFINITE"),
           ("never designed", _not_init, "GS_ERR_NOT_INIT")]),
}

"""Bad-input cases for include/geoslew/track.h (merged by tests/test_c_bad_inputs.py)."""

from __future__ import annotations

from test_c_bad_inputs import (
    Spec,
    arr,
    bad_unit_elems,
    huge,
    nonfinite_elems,
    nonfinite_fields,
    out,
    set_arg,
    set_elem,
    set_field,
    struct,
)

Q = [0.9, 0.1, -0.3, 0.3]
QD = [0.5, 0.5, -0.5, 0.5]


def _cfg(b):
    c = b.ffi.new("gs_track_cfg_t *")
    c.J, c.k_w, c.k_q, c.u_max, c.du_max, c.coast_off, c.coast_on = [0.0109, 0.05, 0.05], 1.8, 0.8, 1e-3, 1e-2, 0.0, 0.0
    return c


def _cfg_cases(i: int) -> list:
    cases = [(f"J[{j}]={v}", set_field(i, "J", v, j), "GS_ERR_NONFINITE") for j in range(3)
             for v in (float("nan"), float("inf"))]
    cases += [(f"J[{j}]={v}", set_field(i, "J", v, j), "GS_ERR_INERTIA") for j in range(3) for v in (0.0, -0.05)]
    for name in ("k_w", "k_q", "u_max", "du_max", "coast_off", "coast_on", "k_i", "i_max", "i_zone"):
        cases += nonfinite_fields(i, name)
    cases += [("k_w<0", set_field(i, "k_w", -1.0), "GS_ERR_RANGE"),
              ("k_q<0", set_field(i, "k_q", -1.0), "GS_ERR_RANGE"),
              ("u_max=0", set_field(i, "u_max", 0.0), "GS_ERR_RANGE"),
              ("du_max=-1", set_field(i, "du_max", -1.0), "GS_ERR_RANGE"),
              ("coast_off<0", set_field(i, "coast_off", -0.1), "GS_ERR_RANGE"),
              ("k_i<0", set_field(i, "k_i", -1.0), "GS_ERR_RANGE"),
              ("i_max > u_max", set_field(i, "i_max", 2e-3), "GS_ERR_RANGE"),
              ("k_i>0, i_max=0", set_field(i, "k_i", 0.1), "GS_ERR_RANGE"),
              ("coast_on < coast_off",
               lambda b, a: (set_field(i, "coast_off", 0.02)(b, a), set_field(i, "coast_on", 0.01)(b, a)), "GS_ERR_RANGE")]
    # issue 10: a largest PD torque beyond the float range (J0 = FLT_MAX, k_w = 10 gave -Inf)
    cases += [("PD torque bound overflows",
               lambda b, a: (set_field(i, "J", huge, 0)(b, a), set_field(i, "k_w", 10.0)(b, a)), "GS_ERR_RANGE")]
    return cases


def _inst(b):
    tr = struct(b, "gs_track_t *")
    assert b.lib.gs_track_init(tr, _cfg(b)) == b.lib.GS_OK
    return tr


def _state_cases(q: int, w: int, qd: int, wd: int) -> list:
    return (bad_unit_elems(q, "q")[:-1] + nonfinite_elems(w, 3, "w") + bad_unit_elems(qd, "q_d")[:-1]
            + nonfinite_elems(wd, 3, "w_d")
            + [(f"w[{j}]=11", set_elem(w, j, 11.0), "GS_ERR_RANGE") for j in range(3)]
            + [(f"w_d[{j}]=-11", set_elem(wd, j, -11.0), "GS_ERR_RANGE") for j in range(3)])


def _dt_cases(i: int) -> list:
    # a non-finite control period is GS_ERR_DT ("control period invalid"), the specific status
    return [(f"dt={v}", set_arg(i, v), "GS_ERR_DT") for v in (float("nan"), float("inf"), -float("inf"))] + [("dt=0", set_arg(i, 0.0), "GS_ERR_DT"), ("dt=-0.1", set_arg(i, -0.1), "GS_ERR_DT")]


def _not_init(b, a):
    a[0] = b.ffi.new("gs_track_t *")  # zeroed: never initialised


SPECS = {
    "gs_track_check_cfg": Spec(lambda b: [_cfg(b)], (), _cfg_cases(0)),
    "gs_track_init": Spec(lambda b: [struct(b, "gs_track_t *"), _cfg(b)], (0,), _cfg_cases(1)),
    "gs_track_pd": Spec(
        lambda b: [_cfg(b), arr(b, Q), arr(b, [0.01, -0.02, 0.003]), arr(b, QD), arr(b, [0, 0, 0]),
                   out(b, 3), out(b, 1), out(b, 1)], (5, 6, 7),
        # gs_track_pd / gs_track_limit validate cfg as gs_track_check_cfg (issue 10)
        _cfg_cases(0) + _state_cases(1, 2, 3, 4), optional_null=(6, 7)),
    "gs_track_limit": Spec(
        lambda b: [_cfg(b), arr(b, [2e-3, -1e-4, 5e-4]), arr(b, [0, 0, 0]), 0.1, out(b, 3),
                   b.ffi.new("int32_t *", 12345)], (4, 5),
        _cfg_cases(0) + nonfinite_elems(1, 3, "u_cmd") + nonfinite_elems(2, 3, "u_prev") + _dt_cases(3),
        optional_null=(5,)),
    "gs_track_reset": Spec(
        lambda b: [_inst(b), arr(b, [1e-4, 0, -1e-4])], (0,),
        nonfinite_elems(1, 3, "u_prev") + [("u_prev beyond u_max", set_elem(1, 0, 2e-3), "GS_ERR_RANGE"),
                                           ("never initialised", _not_init, "GS_ERR_NOT_INIT")],
        optional_null=(1,), inout=(1,)),
    "gs_track_reset_integral": Spec(lambda b: [_inst(b)], (), [("never initialised", _not_init, "GS_ERR_NOT_INIT")]),
    "gs_track_step": Spec(
        lambda b: [_inst(b), arr(b, Q), arr(b, [0.01, -0.02, 0.003]), arr(b, QD), arr(b, [0, 0, 0]), 0.1, 0,
                   struct(b, "gs_track_out_t *")], (0, 7),
        _state_cases(1, 2, 3, 4) + _dt_cases(5) + [("never initialised", _not_init, "GS_ERR_NOT_INIT")]),
}

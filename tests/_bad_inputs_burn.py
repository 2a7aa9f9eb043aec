"""Bad-input cases for include/geoslew/burn.h (merged by tests/test_c_bad_inputs.py)."""

from __future__ import annotations

from test_c_bad_inputs import Spec, huge, out, set_arg, set_field, struct


def _burn(b):
    p = b.ffi.new("gs_burn_t *")
    assert b.lib.gs_burn_design(6.7e-4, 1e-6, 9e-4, 9e-3, 0.0, p) == b.lib.GS_OK
    return p


def _scalar_cases(idx_names: list[tuple[int, str]]) -> list:
    cases = []
    for i, name in idx_names:
        cases += [(f"{name}={v}", set_arg(i, v), "GS_ERR_NONFINITE") for v in (float("nan"), float("inf"), -float("inf"))]
    return cases


def _burn_field_cases(i: int) -> list:
    cases = []
    for name in ("t_b", "t_r", "g_max"):
        cases += [(f"burn.{name}={v}", set_field(i, name, v), "GS_ERR_NONFINITE") for v in (float("nan"), float("inf"))]
        cases += [(f"burn.{name}<0", set_field(i, name, -0.1), "GS_ERR_RANGE")]
    cases += [("burn.t_r > t_b/2", set_field(i, "t_r", 0.6), "GS_ERR_RANGE"),
              ("burn.t_b > GS_BURN_T_MAX", set_field(i, "t_b", 2e6), "GS_ERR_RANGE"),
              ("burn.g_max=0 with t_b>0", set_field(i, "g_max", 0.0), "GS_ERR_RANGE")]
    return cases


SPECS = {
    "gs_burn_design": Spec(
        lambda b: [6.7e-4, 1e-6, 9e-4, 9e-3, 0.0, struct(b, "gs_burn_t *")], (5,),
        _scalar_cases([(0, "H"), (1, "D"), (2, "u_lim"), (3, "du_lim"), (4, "t_min")])
        + [("H<0", set_arg(0, -1e-4), "GS_ERR_RANGE"), ("D<0", set_arg(1, -1e-6), "GS_ERR_RANGE"),
           ("u_lim=0", set_arg(2, 0.0), "GS_ERR_RANGE"), ("du_lim<0", set_arg(3, -1.0), "GS_ERR_RANGE"),
           ("t_min<0", set_arg(4, -1.0), "GS_ERR_RANGE"), ("t_min=2e6", set_arg(4, 2e6), "GS_ERR_RANGE"),
           ("H=max (duration overflows)", set_arg(0, huge), "GS_ERR_RANGE"),
           ("H=0 (no burn)", set_arg(0, 0.0), "GS_OK")]),
    "gs_burn_eval": Spec(
        lambda b: [_burn(b), 0.3, out(b, 1), out(b, 1), out(b, 1)], (2, 3, 4),
        _scalar_cases([(1, "t")]) + _burn_field_cases(0)
        + [("t<0 (clamped)", set_arg(1, -5.0), "GS_OK"), ("t huge (clamped)", set_arg(1, huge), "GS_OK")]),
    "gs_burn_warp": Spec(
        lambda b: [_burn(b), 120.0, 0.3, out(b, 1), out(b, 1), out(b, 1)], (3, 4, 5),
        _scalar_cases([(1, "T"), (2, "t")]) + _burn_field_cases(0)
        + [("T < 2 t_b", set_arg(1, 1.0), "GS_ERR_TIME"), ("T<0", set_arg(1, -1.0), "GS_ERR_TIME"),
           ("t beyond T (clamped)", set_arg(2, 500.0), "GS_OK")]),
    "gs_burn_plan": Spec(
        lambda b: [6.7e-4, 1e-6, 120.0, 9e-4, 9e-3, struct(b, "gs_burn_t *"), out(b, 1)], (5, 6),
        _scalar_cases([(0, "H0"), (1, "D0"), (2, "T"), (3, "u_lim"), (4, "du_lim")])
        + [("T=0", set_arg(2, 0.0), "GS_ERR_RANGE"), ("H0<0", set_arg(0, -1.0), "GS_ERR_RANGE"),
           ("u_lim=0", set_arg(3, 0.0), "GS_ERR_RANGE"),
           ("burns do not fit", set_arg(2, 1.0), "GS_ERR_TIME")]),
}

"""Bad-input cases for include/geoslew/fsw.h (merged by tests/test_c_bad_inputs.py).

gs_fsw_step always writes its output struct (the documented safe output on error), so it
lists no sentinel-checked outputs here; tests/test_fsw_faults.py checks the safe output
itself (finite, torque ramped towards zero within the rate limit, no dipole)."""

from __future__ import annotations

from test_c_bad_inputs import Spec, bad_unit_fields, nonfinite_fields, set_field, struct

Q = [0.9, 0.1, -0.3, 0.3]

# (field, bad value, status) for gs_fsw_cfg_t beyond the non-finite ones
_CFG_RANGE = [("dt", 0.0, "GS_ERR_DT"), ("dt", -0.1, "GS_ERR_DT"), ("dt", 11.0, "GS_ERR_DT"),
              ("k_w_qf", -1.0, "GS_ERR_RANGE"), ("k_q_track", -1.0, "GS_ERR_RANGE"),
              ("u_max", 0.0, "GS_ERR_RANGE"), ("du_max", -1.0, "GS_ERR_RANGE"), ("h_max", 0.0, "GS_ERR_RANGE"),
              ("w_max", 0.0, "GS_ERR_RANGE"), ("w_max", 11.0, "GS_ERR_RANGE"), ("tau", -1.0, "GS_ERR_RANGE"),
              ("spinup_frac", 0.0, "GS_ERR_RANGE"), ("spinup_frac", 1.5, "GS_ERR_RANGE"),
              ("track_err_max", -0.1, "GS_ERR_RANGE"), ("k_desat", -1.0, "GS_ERR_RANGE"),
              ("coast_off", -1e-4, "GS_ERR_RANGE"), ("max_missed", 101, "GS_ERR_CONFIG"),
              ("plan_budget", 4097, "GS_ERR_RANGE"),
              ("k_i_qf", -1.0, "GS_ERR_RANGE"), ("k_i_hold", 0.1, "GS_ERR_RANGE"), ("i_max", 2e-3, "GS_ERR_RANGE"),
              ("dipole_max", -1.0, "GS_ERR_RANGE"),
              ("k_w_ref", -1.0, "GS_ERR_RANGE"), ("k_q_ref", -1.0, "GS_ERR_RANGE"),
              ("w_lim_qf", -1e-3, "GS_ERR_RANGE")]
_SCALARS = ("dt", "k_w_qf", "k_q_qf", "k_w_track", "k_q_track", "u_max", "du_max", "h_max", "w_max", "tau",
            "spinup_frac", "track_err_max", "coast_off", "coast_on", "k_desat", "dipole_max",
            "k_i_qf", "k_i_hold", "i_max", "i_zone", "k_w_ref", "k_q_ref", "w_lim_qf")


def _cfg(b):
    c = b.ffi.new("gs_fsw_cfg_t *")
    c.J = [0.0109, 0.05, 0.05]
    c.J_plan = [0.0, 0.0, 0.0]
    c.dt, c.k_w_qf, c.k_q_qf, c.k_w_track, c.k_q_track = 0.1, 0.2095, 0.0222, 1.81, 0.83
    c.u_max, c.du_max, c.h_max, c.w_max, c.tau = 1e-3, 1e-2, 7e-3, 0.2, 20.0
    c.spinup_frac, c.track_err_max, c.coast_off, c.coast_on = 0.5, 0.0, 0.0, 0.0
    c.k_desat, c.dipole_max = 0.0, 0.0
    c.max_missed, c.orbital_frame = 5, 0
    return c


def _cfg_cases(i: int) -> list:
    cases = []
    for name in ("J", "J_plan", "h_wd"):
        cases += nonfinite_fields(i, name, 3)
    for name in _SCALARS:
        cases += nonfinite_fields(i, name)
    cases += [(f"J[{j}]={v}", set_field(i, "J", v, j), "GS_ERR_INERTIA") for j in range(3) for v in (0.0, -0.05)]
    cases += [("J_plan partly zero", set_field(i, "J_plan", 0.01, 0), "GS_ERR_INERTIA"),
              ("J_plan[1]<0", set_field(i, "J_plan", -0.01, 1), "GS_ERR_INERTIA")]
    cases += [(f"{n}={v}", set_field(i, n, v), s) for n, v, s in _CFG_RANGE]
    cases += [("k_desat>0 with dipole_max=0", set_field(i, "k_desat", 0.01), "GS_ERR_RANGE")]
    return cases


def _inst(b):
    f = struct(b, "gs_fsw_t *")
    assert b.lib.gs_fsw_init(f, _cfg(b)) == b.lib.GS_OK
    return f


def _used(b):
    """An instance that has been commanded and has stepped (so a reset changes it)."""
    f = _inst(b)
    assert b.lib.gs_fsw_command(f, _cmd(b)) == b.lib.GS_OK
    assert b.lib.gs_fsw_step(f, _inp(b), b.ffi.new("gs_fsw_out_t *")) == b.lib.GS_OK
    return f


def _cmd(b):
    c = b.ffi.new("gs_fsw_cmd_t *")
    c.controller, c.end, c.q_f, c.T, c.spin_v = 1, 0, [0.5, 0.5, 0.5, 0.5], 120.0, 0.0
    return c


def _inp(b):
    i = b.ffi.new("gs_fsw_in_t *")
    i.t_ms, i.q, i.w = 0, Q, [0.001, -0.002, 0.0005]
    i.q_oi = [1.0, 0.0, 0.0, 0.0]
    return i


def _purespin_spin_end_v0(b, a):
    set_field(1, "controller", 3)(b, a)
    set_field(1, "end", 1)(b, a)


def _spintarget_spin_end_v0(b, a):
    set_field(1, "controller", 4)(b, a)
    set_field(1, "end", 1)(b, a)


def _qf_spin_end_v0(b, a):
    set_field(1, "controller", 0)(b, a)
    set_field(1, "end", 1)(b, a)


def _qf_spin_end_axis(b, a):
    """Quaternion feedback to a spin takes the axis from q_f (docs/derivations.md §18)."""
    _qf_spin_end_v0(b, a)
    set_field(1, "spin_v", 0.01)(b, a)
    set_field(1, "target", 1)(b, a)
    a[1].axis = [0.0, 1.0, 0.0]


def _axis_spin(axis):
    def mod(b, a):
        set_field(1, "controller", 2)(b, a)
        set_field(1, "spin_v", 0.01)(b, a)
        set_field(1, "target", 1)(b, a)
        a[1].axis = list(axis)
    return mod


def _not_init(b, a):
    a[0] = b.ffi.new("gs_fsw_t *")  # zeroed: never initialised


def _sensor_cases(i: int) -> list:
    cases = [(label, m, "GS_ERR_SENSOR") for label, m, _ in bad_unit_fields(i, "q")[:-1]]
    cases += [(label, m, "GS_ERR_SENSOR") for label, m, _ in nonfinite_fields(i, "w", 3)]
    cases += [(f"w[{j}]=11", set_field(i, "w", 11.0, j), "GS_ERR_SENSOR") for j in range(3)]
    return cases


SPECS = {
    "gs_fsw_init": Spec(lambda b: [struct(b, "gs_fsw_t *"), _cfg(b)], (0,), _cfg_cases(1)),
    "gs_fsw_reset": Spec(lambda b: [_used(b)], (0,), [("never initialised", _not_init, "GS_ERR_NOT_INIT")]),
    "gs_fsw_command": Spec(
        lambda b: [_inst(b), _cmd(b)], (0,),
        bad_unit_fields(1, "q_f") + nonfinite_fields(1, "T") + nonfinite_fields(1, "spin_v")
        + [("T=0", set_field(1, "T", 0.0), "GS_ERR_TIME"), ("T<0", set_field(1, "T", -5.0), "GS_ERR_TIME"),
           ("controller=99 (unknown)", set_field(1, "controller", 99), "GS_ERR_CONFIG"),
           ("controller=6 (unknown)", set_field(1, "controller", 6), "GS_ERR_CONFIG"),
           ("controller=-1 (unknown)", set_field(1, "controller", -1), "GS_ERR_CONFIG"),
           ("spin target (controller 4) ending at rest", set_field(1, "controller", 4), "GS_ERR_CONFIG"),
           ("spin target ending in a spin without a spin rate", _spintarget_spin_end_v0, "GS_ERR_RANGE"),
           ("eigen-axis ending in a spin", lambda b, a: (set_field(1, "controller", 5)(b, a),
                                                        set_field(1, "spin_v", 0.01)(b, a),
                                                        set_field(1, "end", 1)(b, a)), "GS_ERR_CONFIG"),
           ("pure spin ending in a spin without a spin rate", _purespin_spin_end_v0, "GS_ERR_RANGE"),
           ("quaternion feedback ending in a spin without a spin rate", _qf_spin_end_v0, "GS_ERR_RANGE"),
           ("quaternion feedback to a spin with an axis target", _qf_spin_end_axis, "GS_ERR_CONFIG"),
           ("end=2", set_field(1, "end", 2), "GS_ERR_CONFIG"),
           ("end spin without spin controller", set_field(1, "end", 1), "GS_ERR_CONFIG"),
           ("spin with v=0", set_field(1, "controller", 2), "GS_ERR_RANGE"),
           ("spin with v=11 > GS_RATE_MAX", lambda b, a: (set_field(1, "controller", 2)(b, a),
                                                       set_field(1, "spin_v", 11.0)(b, a)), "GS_ERR_RANGE"),
           ("T=1e30 (beyond GS_PHASE_MAX * 1000)", set_field(1, "T", 1e30), "GS_ERR_TIME"),
           ("never initialised", _not_init, "GS_ERR_NOT_INIT")]
        + nonfinite_fields(1, "plan_reserve")
        + [("plan_reserve<0", set_field(1, "plan_reserve", -1.0), "GS_ERR_RANGE"),
           ("plan_reserve=T", set_field(1, "plan_reserve", 120.0), "GS_ERR_RANGE"),
           ("target=2 (unknown)", set_field(1, "target", 2), "GS_ERR_CONFIG"),
           ("axis target with natural motion", set_field(1, "target", 1), "GS_ERR_CONFIG"),
           ("axis target, zero axis", _axis_spin((0.0, 0.0, 0.0)), "GS_ERR_ZERO_NORM"),
           ("axis target, NaN axis", _axis_spin((float("nan"), 0.0, 0.0)), "GS_ERR_NONFINITE")]
        # issue 12: the execution of natural motion
        + [("execution=2 (unknown)", set_field(1, "execution", 2), "GS_ERR_CONFIG"),
           ("execution=-1 (unknown)", set_field(1, "execution", -1), "GS_ERR_CONFIG"),
           ("optimal execution with QF",
            lambda b, a: (set_field(1, "execution", 1)(b, a), set_field(1, "controller", 0)(b, a)), "GS_ERR_CONFIG"),
           # issue 14 (spinopt): the sail family's optimal execution needs the axis target and END_SPIN
           ("optimal execution with spin, attitude target",
            lambda b, a: (set_field(1, "execution", 1)(b, a), set_field(1, "controller", 2)(b, a),
                          set_field(1, "spin_v", 0.01)(b, a), set_field(1, "end", 1)(b, a)), "GS_ERR_CONFIG"),
           ("optimal execution with spin, axis target, end at rest",
            lambda b, a: (_axis_spin((1.0, 0.0, 0.0))(b, a), set_field(1, "execution", 1)(b, a)), "GS_ERR_CONFIG")]),
    # outputs (): the step always writes *out (safe output on error), see the module doc
    "gs_fsw_step": Spec(lambda b: [_inst(b), _inp(b), b.ffi.new("gs_fsw_out_t *")], (),
                        _sensor_cases(1) + [("never initialised", _not_init, "GS_ERR_NOT_INIT")]),
}

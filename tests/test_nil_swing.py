"""Spin repointing with nothing to repoint (issue 14, docs/derivations.md §19): the flight
module's TRACK-phase gains (gs_fsw_cfg_t k_w_ref, k_q_ref) and the design rule that softens
them when the planned swing of body x is inside the hold's linear range (SR-D/1, SR-D/2: the
target is a half turn about body x). The 16-case figures are `make table-sails`."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from pyharness import closed_loop as cl
from pyharness import gain_design
from pyharness.flight import DOUBLE, FLOAT, SOFT
from pyharness.reference.quat import conj, mul, rotate
from pyharness.vehicles import load_vehicle

SAIL_A = load_vehicle("sail_A")
SAIL_B = load_vehicle("sail_B")
BINDINGS = pytest.mark.parametrize("binding", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
EX = np.array([1.0, 0.0, 0.0])

_NM = dict(J=(0.0109, 0.05, 0.05), dt=0.1, k_w_qf=0.2095, k_q_qf=0.0222, u_max=1e-3, du_max=1e-2, h_max=7e-3,
           tau=20.0, w_max=0.2, plan_budget=cl.SIL_PLAN_BUDGET)


def _torques(binding, n: int, **gains) -> tuple[list[int], np.ndarray]:
    """Phases and torques of n steps of a natural-motion manoeuvre (NM-A, T = 40 s, tau = 20 s),
    open loop: the measured state is held at the start, so the outputs differ only by the gains."""
    sc = cl.scenario("NM-A")
    f = binding.fsw(**_NM, **gains)
    f.command("natural", sc.qf, 40.0, plan_reserve=0.0)
    phases, us = [], []
    for k in range(n):
        st, o = f.step(100 * k, sc.q0, (0.0, 0.0, 0.0))
        assert st == 0
        phases.append(int(o.phase))
        us.append([float(x) for x in o.torque])
    return phases, np.asarray(us)


@BINDINGS
def test_track_phase_flies_its_own_gains_and_the_hold_keeps_the_track_gains(binding):
    """k_w_ref > 0: the TRACK phase uses (k_w_ref, k_q_ref), the HOLD phase after T - tau
    (k_*_track); k_w_ref = 0 leaves the module as it was."""
    soft, stiff = (0.5, 0.1), (1.81, 0.83)
    n = 260   # 26 s: TRACK to T - tau = 20 s, then HOLD
    ph_a, u_a = _torques(binding, n, k_w_track=stiff[0], k_q_track=stiff[1], k_w_ref=soft[0], k_q_ref=soft[1])
    ph_b, u_b = _torques(binding, n, k_w_track=soft[0], k_q_track=soft[1])
    ph_c, u_c = _torques(binding, n, k_w_track=stiff[0], k_q_track=stiff[1])
    track = [i for i, p in enumerate(ph_a) if p == 2]
    hold = [i for i, p in enumerate(ph_a) if p == 3]
    assert ph_a == ph_b == ph_c and len(track) > 100 and len(hold) > 30
    # TRACK: exactly the soft loop's torque; the stiff loop's differs
    np.testing.assert_array_equal(u_a[track], u_b[track])
    assert np.max(np.abs(u_a[track] - u_c[track])) > 1e-5
    # HOLD (from zero integrator and the same rate-limited torque history once both are on
    # their limits): the stiff loop's gains; the first hold steps still ramp from TRACK's torque
    late = hold[-10:]
    np.testing.assert_allclose(u_a[late], u_c[late], rtol=0, atol=1e-9)


@BINDINGS
def test_track_phase_gains_are_validated(binding):
    for name, value, status in (("k_w_ref", -1.0, "GS_ERR_RANGE"), ("k_q_ref", -0.1, "GS_ERR_RANGE"),
                                ("k_w_ref", math.nan, "GS_ERR_NONFINITE"), ("k_q_ref", math.inf, "GS_ERR_NONFINITE")):
        c = binding.ffi.new("gs_fsw_cfg_t *")
        for k, v in dict(_NM, k_w_track=1.81, k_q_track=0.83, J_plan=(0.0, 0.0, 0.0), spinup_frac=0.5,
                         max_missed=5).items():
            setattr(c, k, v)
        setattr(c, name, value)
        f = binding.ffi.new("gs_fsw_t *")
        assert binding.status_name(binding.lib.gs_fsw_init(f, c)) == status


def test_srp_torque_bound_is_the_thesis_force_times_the_offset():
    """|r_cp| m a_c (au / r)^2: sail B at 0.24 au, F1 = 2.43 N (thesis), offset 0.35 m."""
    f = SAIL_B.mass_kg * SAIL_B.sail_characteristic_acceleration_m_s2 * (1.495978707e11 / SAIL_B.default_radius_m) ** 2
    assert f == pytest.approx(2.43, rel=5e-3)
    assert gain_design.srp_torque_bound(SAIL_B) == pytest.approx(f * math.hypot(0.2475, 0.2475), rel=1e-12)
    assert gain_design.srp_torque_bound(load_vehicle("nanosat_A")) == 0.0


def test_nil_swing_rule_counts_the_gyroscopic_stiffness_of_the_spin():
    """k_q / 2 = max(0, 2 d / (J_t theta_lin) - g), g = v^2 (J1 - J_t) / J_t: the steady cone
    |theta_ss| = (d / J_t) / |g + k_q / 2 + i v k_w| is at most theta_lin / 2 (checked here on
    the model's own formula), k_w = 4 / t_track; never stiffer than the track loop."""
    p = gain_design.params_for("sail_B", "spin")
    J1, J_t = 188650.0, 94325.0
    d = gain_design.srp_torque_bound(SAIL_B)
    for v, t_track in ((0.00785, 3825.0), (0.0209, 3400.0), (0.002, 1000.0)):
        g = gain_design.nil_swing_gains(SAIL_B, p, 1.0, v, t_track)
        gyro = v * v * (J1 - J_t) / J_t
        assert g.k_w == pytest.approx(4.0 / t_track, rel=1e-12)
        assert g.k_q == pytest.approx(2.0 * max(0.0, 2.0 * d / (J_t * p.theta_sat_track_rad) - gyro), rel=1e-9)
        theta_ss = (d / J_t) / abs(gyro + g.k_q / 2.0 + 1j * v * g.k_w)
        assert theta_ss <= 0.5 * p.theta_sat_track_rad * (1.0 + 1e-9)
        assert not g.capped and g.cone_peak_rad == pytest.approx(2.0 * theta_ss, rel=1e-12)
    # SR-D/1's spin alone holds the cone inside the range: no stiffness at all
    assert gain_design.nil_swing_gains(SAIL_B, p, 1.0, 0.0209, 3400.0).k_q == 0.0
    assert gain_design.nil_swing_gains(load_vehicle("nanosat_A"), p, 1.0, 0.01, 100.0) is None


def test_nil_swing_cap_is_reported_and_design_then_keeps_the_track_loop():
    """Never stiffer than the track loop: when the cone bound needs k_q / 2 > w_track^2 the gains
    are capped there, the result says so (`capped`) and its predicted cone 2 |theta_ss| exceeds
    theta_lin (the bound is not promised); `design` then flies the phase with the track loop's
    own gains, for both controllers."""
    p = gain_design.params_for("sail_B", "spin")
    g2 = gain_design.nil_swing_gains(SAIL_B, p, 1e-3, 0.002, 10.0)
    assert g2.capped and g2.k_q == pytest.approx(2e-6) and g2.k_w == pytest.approx(2.0 * p.zeta_hold * 1e-3)
    assert g2.cone_peak_rad > p.theta_sat_track_rad
    # a sail whose SRP torque the spin's gyroscopic stiffness and the track loop cannot keep
    # inside the range (offset x 200): the rule is capped, design leaves the track gains
    big = replace(SAIL_B, cop_offset_B_m=200.0 * np.asarray(SAIL_B.cop_offset_B_m))
    sc = cl.scenario("SR-D/2")
    for qf in (False, True):
        g = gain_design.design(big, sc.T_s, 675.0, 0.1, p, spin_v=sc.spin_v, qf_end_spin=qf, swing_rad=0.0)
        plain = gain_design.design(big, sc.T_s, 675.0, 0.1, p, spin_v=sc.spin_v, qf_end_spin=qf)
        # (w_lim_qf, the saturation-aware QF's bound, is sized from the swing itself, §22)
        drop = lambda d: {k: v for k, v in d.items() if k != "w_lim_qf"}
        assert drop(g) == drop(plain) and "k_w_ref" not in g
        assert (g.get("w_lim_qf", 0.0) > 0.0) == qf
        nil = gain_design.nil_swing_gains(big, p, math.sqrt(g["k_q_track"] / 2.0), sc.spin_v, sc.T_s - 675.0)
        assert nil.capped and nil.cone_peak_rad > p.theta_sat_track_rad


@pytest.mark.parametrize("name", ["SR-A/2", "SR-B/1", "SR-D/1", "SR-D/2", "SR-E/2", "SR-F/2", "SR-H/1"])
def test_only_a_swing_inside_the_linear_range_softens_and_both_controllers_alike(name):
    """From the manoeuvre (the swing of body x from start to target), never the case name: of
    the 16 sail cases only SR-D/1 and SR-D/2 (a half turn about body x) have a nil swing. Like
    for like: quaternion feedback to the spin state gets the same gains in its QF phase as spin
    repointing in its TRACK phase; every other gain is the one it had."""
    sc = cl.scenario(name)
    veh = load_vehicle(sc.vehicle)
    p = gain_design.params_for(sc.vehicle, "spin")
    swing = math.acos(min(1.0, float(rotate(np.asarray(sc.q0), EX) @ rotate(np.asarray(sc.qf), EX))))
    g = gain_design.design(veh, sc.T_s, 20.0, 0.1, p, spin_v=sc.spin_v, swing_rad=swing)
    nil = swing <= p.theta_sat_track_rad
    assert nil == name.startswith("SR-D")
    assert ("k_w_ref" in g) == nil
    q = gain_design.design(veh, sc.T_s, 20.0, 0.1, p, spin_v=sc.spin_v, qf_end_spin=True, swing_rad=swing)
    q0 = gain_design.design(veh, sc.T_s, 20.0, 0.1, p, spin_v=sc.spin_v, qf_end_spin=True)
    assert "k_w_ref" not in q
    # the saturation-aware QF's bound w_lim_qf is sized from the swing itself (§22), and off
    # (0: the linear law, as spin repointing's TRACK) with a nil swing
    if nil:
        assert (q["k_w_qf"], q["k_q_qf"]) == (g["k_w_ref"], g["k_q_ref"]) != (q0["k_w_qf"], q0["k_q_qf"])
        assert q["w_lim_qf"] == 0.0 < q0["w_lim_qf"]
        assert {k: v for k, v in q.items() if k not in ("k_w_qf", "k_q_qf", "w_lim_qf")} == \
            {k: v for k, v in q0.items() if k not in ("k_w_qf", "k_q_qf", "w_lim_qf")}
    else:
        assert q["w_lim_qf"] > 0.0
        assert {k: v for k, v in q.items() if k != "w_lim_qf"} == {k: v for k, v in q0.items() if k != "w_lim_qf"}


def test_sr_d2_like_for_like_both_meet_and_spin_end_leaves_the_phase_free():
    """SR-D/2 (nothing to repoint) flown by both controllers with the same nil-swing gains: both
    meet; the spin end of spin repointing's axis target leaves the spin phase free (fsw.h,
    docs/derivations.md §21), so its body-x torque there is rate damping only, as quaternion
    feedback's (measured 9.7 / 0.04 N m s of |u_x| over the spin end; 25.0 with the clock);
    IN within 1 % of each other (measured 2,086.2 / 2,073.9 N m s). About 12 s."""
    sc = replace(cl.scenario("SR-D/2"), end="spin")
    sr = cl.run(sc, "spin")
    qf = cl.run(sc, "qf")
    assert sr.meets_constraints and qf.meets_constraints
    assert abs(sr.accumulated_torque_Nms / qf.accumulated_torque_Nms - 1.0) < 0.01
    spin = sr.fsw_log["phase"] == 4
    n = len(spin)
    assert np.sum(np.abs(sr.record.control_torque_Nm[:n][spin, 0])) * 0.1 < 15.0
    # the gyroscopic torque w x J w carries much of the disturbance (0.056 N m with the stiff
    # track loop, before the rule) ...
    J = np.diag(SAIL_B.inertia_kgm2)
    w = sr.record.w_B_rad_s[:-1]
    assert np.linalg.norm(np.mean(np.cross(w, w * J), axis=0)) > 0.3
    # ... and the cone stays inside the hold's linear range (0.17 rad)
    assert np.max(sr.fsw_log["angle_err_rad"]) < gain_design.params_for("sail_B", "spin").theta_sat_track_rad


def _spin_end_step(binding, axis: bool, phi: float):
    """A spin repointing of nanosat A spinning at v about body x (target: body x where it already
    points, q_f = a half turn about body x), stepped to the spin end on the clocked reference; at
    t = T - tau + 1 s the measured attitude is the reference twisted by phi about body x at the
    spin rate. Returns (phase, q_d, measured q, torque, angle_err)."""
    v, T, tau = 0.02, 60.0, 5.0
    q_f = np.array([0.0, 1.0, 0.0, 0.0])
    f = binding.fsw(J=(0.0109, 0.05, 0.05), dt=0.1, k_w_qf=0.2, k_q_qf=0.03, k_w_track=1.0, k_q_track=0.8,
                    u_max=1e-3, du_max=1e-2, h_max=7e-3, tau=tau, w_max=0.2, plan_budget=cl.SIL_PLAN_BUDGET)
    f.command("spin", q_f, T, spin_v=v, end="spin", plan_reserve=0.0, **({"axis": rotate(q_f, EX)} if axis else {}))
    q = np.array([1.0, 0.0, 0.0, 0.0])
    n = int(round((T - tau + 1.0) / 0.1))
    for k in range(n + 1):
        meas = q if k < n else mul(q, np.array([math.cos(phi / 2), math.sin(phi / 2), 0.0, 0.0]))
        st, o = f.step(100 * k, meas, (v, 0.0, 0.0))
        assert st == 0
        q = np.array([float(x) for x in o.q_d])   # fly the reference exactly (open loop)
    return int(o.phase), q, meas, np.array([float(x) for x in o.torque]), float(o.angle_err)


@BINDINGS
def test_axis_target_spin_end_leaves_the_phase_free_and_an_attitude_target_keeps_its_clock(binding):
    """fsw.h, docs/derivations.md §21: in the SPIN phase of an axis target the set-point is the
    member of the spin orbit nearest the measured attitude (no error about body x, no body-x
    torque for a body spinning at v), as for quaternion feedback to a spin; an attitude target
    holds the clocked q_goal (x) exp(v (t - T + tau) e_x), so the same twist is an error of phi."""
    tol = 1e-9 if binding is DOUBLE else 2e-6
    phi = 0.3
    ph, qd, meas, u, err = _spin_end_step(binding, True, phi)
    assert ph == 4
    n = cl.spin_orbit_nearest(qd, meas)
    assert min(np.max(np.abs(qd - n)), np.max(np.abs(qd + n))) < 10 * tol
    assert abs(float(mul(conj(qd), meas)[1])) < 10 * tol and err < 1e3 * tol
    assert abs(u[0]) < 1e-9
    ph, qd, meas, u, err = _spin_end_step(binding, False, phi)
    assert ph == 4
    assert err == pytest.approx(phi - 0.02 * 0.1, abs=1e3 * tol)   # the reference moved on one step
    assert abs(u[0]) > 1e-5   # the clock's phase error is fought about body x


def _axis_pair_step(binding, end: str, t_s: float, phi: float):
    """Two identical axis-target spin repointings of nanosat A (body x from inertial x to y, spinning
    at v), flown open loop on their own reference; at t_s the second one measures its reference
    twisted by phi about body x. Returns (phase, q_r, w_r) of the first and (q_d, w_d, measured q)
    of the second at t_s."""
    v, T, tau = 0.02, 60.0, 5.0
    kw = dict(J=(0.0109, 0.05, 0.05), dt=0.1, k_w_qf=0.2, k_q_qf=0.03, k_w_track=1.0, k_q_track=0.8,
              u_max=1e-3, du_max=1e-2, h_max=7e-3, tau=tau, w_max=0.2, plan_budget=cl.SIL_PLAN_BUDGET)
    fs = [binding.fsw(**kw), binding.fsw(**kw)]
    for f in fs:
        f.command("spin", (0.5, 0.5, 0.5, 0.5), T, spin_v=v, end=end, plan_reserve=0.0,
                  axis=(0.0, 1.0, 0.0))
    q = np.array([1.0, 0.0, 0.0, 0.0])
    w = (v, 0.0, 0.0)
    n = int(round(t_s / 0.1))
    for k in range(n + 1):
        st, o = fs[0].step(100 * k, q, w)
        meas = q if k < n else mul(q, np.array([math.cos(phi / 2), math.sin(phi / 2), 0.0, 0.0]))
        st2, o2 = fs[1].step(100 * k, meas, w)
        assert st == 0 and st2 == 0
        q_r, w_r = np.array([float(x) for x in o.q_d]), np.array([float(x) for x in o.w_d])
        q, w = q_r, tuple(w_r)   # fly the reference (open loop)
    return int(o.phase), int(o2.phase), q_r, w_r, np.array([float(x) for x in o2.q_d]), \
        np.array([float(x) for x in o2.w_d]), meas


@BINDINGS
@pytest.mark.parametrize("end,t_s,phase", [("spin", 20.0, 2), ("rest", 57.0, 3)], ids=["track", "hold"])
def test_axis_target_track_and_hold_set_points_are_the_reference_turned_to_the_measured_phase(binding, end, t_s,
                                                                                              phase):
    """fsw.h, docs/derivations.md §21: in TRACK and HOLD an axis target's set-point is its reference
    q_r turned about its own body x to the measured phase, q_r (x) t(phi), with the body rate in the
    turned axes, R(t)^T w_r; body x of the set-point (the planned path of body x) is unchanged."""
    tol = 1e-9 if binding is DOUBLE else 3e-6
    phi = 0.3
    ph, ph2, q_r, w_r, q_d, w_d, meas = _axis_pair_step(binding, end, t_s, phi)
    assert ph == ph2 == phase
    t = np.array([math.cos(phi / 2), math.sin(phi / 2), 0.0, 0.0])
    want = mul(q_r, t)
    assert min(np.max(np.abs(q_d - want)), np.max(np.abs(q_d + want))) < 10 * tol
    np.testing.assert_allclose(w_d, rotate(conj(t), w_r), rtol=0, atol=10 * tol * max(1e-3, float(np.max(np.abs(w_r)))))
    if end == "spin":
        assert np.linalg.norm(w_r[1:]) > 1e-3   # a reference that swings body x (transverse rate)
    np.testing.assert_allclose(rotate(q_d, EX), rotate(q_r, EX), rtol=0, atol=10 * tol)

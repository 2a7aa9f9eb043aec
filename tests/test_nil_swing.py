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
from pyharness.reference.quat import rotate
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
        assert g["k_w_ref"] == pytest.approx(4.0 / t_track, rel=1e-12)
        assert g["k_q_ref"] == pytest.approx(2.0 * max(0.0, 2.0 * d / (J_t * p.theta_sat_track_rad) - gyro), rel=1e-9)
        theta_ss = (d / J_t) / abs(gyro + g["k_q_ref"] / 2.0 + 1j * v * g["k_w_ref"])
        assert theta_ss <= 0.5 * p.theta_sat_track_rad * (1.0 + 1e-9)
    # SR-D/1's spin alone holds the cone inside the range: no stiffness at all
    assert gain_design.nil_swing_gains(SAIL_B, p, 1.0, 0.0209, 3400.0)["k_q_ref"] == 0.0
    # never stiffer than the track loop
    g2 = gain_design.nil_swing_gains(SAIL_B, p, 1e-3, 0.002, 10.0)
    assert g2["k_q_ref"] == pytest.approx(2e-6) and g2["k_w_ref"] == pytest.approx(2.0 * p.zeta_hold * 1e-3)
    assert gain_design.nil_swing_gains(load_vehicle("nanosat_A"), p, 1.0, 0.01, 100.0) == {}


@pytest.mark.parametrize("name", ["SR-A/2", "SR-B/1", "SR-D/1", "SR-D/2", "SR-E/2", "SR-F/2", "SR-H/1"])
def test_only_a_planned_swing_inside_the_linear_range_softens_the_track_phase(name):
    """From the manoeuvre (the swing of body x from start to target), never the case name: of
    the 16 sail cases only SR-D/1 and SR-D/2 (a half turn about body x) have a nil swing."""
    sc = cl.scenario(name)
    veh = load_vehicle(sc.vehicle)
    p = gain_design.params_for(sc.vehicle, "spin")
    swing = math.acos(min(1.0, float(rotate(np.asarray(sc.q0), EX) @ rotate(np.asarray(sc.qf), EX))))
    g = gain_design.design(veh, sc.T_s, 20.0, 0.1, p, spin_v=sc.spin_v, swing_rad=swing)
    nil = swing <= p.theta_sat_track_rad
    assert nil == name.startswith("SR-D")
    assert ("k_w_ref" in g) == nil
    # quaternion feedback never takes it
    assert "k_w_ref" not in gain_design.design(veh, sc.T_s, 20.0, 0.1, p, spin_v=sc.spin_v, qf_end_spin=True,
                                               swing_rad=swing)


def test_sr_d2_spin_repointing_is_cheaper_than_quaternion_feedback_and_both_meet():
    """The case that was dearer (3,624 against 3,439 N m s): the softer track loop lets the spin's
    gyroscopic torque v^2 (J1 - J_t) theta carry part of sail B's SRP torque (README "Solar
    sails"; measured 2,088 N m s). About 6 s."""
    sc = replace(cl.scenario("SR-D/2"), end="spin")
    sr = cl.run(sc, "spin")
    qf = cl.run(sc, "qf")
    assert sr.meets_constraints and qf.meets_constraints
    assert sr.accumulated_torque_Nms < 0.8 * qf.accumulated_torque_Nms
    # the mechanism: the mean gyroscopic torque w x J w carries more of the disturbance than
    # with the stiff track loop's 0.056 N m (measured before the rule)
    J = np.diag(SAIL_B.inertia_kgm2)
    w = sr.record.w_B_rad_s[:-1]
    assert np.linalg.norm(np.mean(np.cross(w, w * J), axis=0)) > 0.3
    # ... and the cone stays inside the hold's linear range (0.17 rad)
    assert np.max(sr.fsw_log["angle_err_rad"]) < gain_design.params_for("sail_B", "spin").theta_sat_track_rad

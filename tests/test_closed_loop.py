"""Closed loop, software in the loop: C flight module (cffi) against the plant."""

from __future__ import annotations

import numpy as np
import pytest

from pyharness import closed_loop as cl
from pyharness.flight import DOUBLE, FLOAT, SOFT

CASES = ["NM-A", "NM-B", "NM-C", "NM-D", "NM-E"]


@pytest.mark.parametrize("b", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
@pytest.mark.parametrize("controller", ["qf", "natural"])
def test_ideal_loop_ends_on_target_to_float_precision(b, controller):
    """No disturbances, ideal actuators, held on past T: the attitude converges to the
    target to the working precision of the flight build."""
    r = cl.run(cl.scenario("NM-A"), controller, environment="ideal", ideal_actuators=True,
               duration_s=400.0, binding=b, keep_record=False)
    tol_q, tol_w = (1e-12, 1e-12) if b is DOUBLE else (1e-7, 1e-9)
    assert r.fallback == "none" and r.fsw_faults == 0
    assert r.final_q_error_max < tol_q
    assert r.final_rate_rad_s < tol_w


@pytest.fixture(scope="module")
def ideal_thesis_gain_runs():
    return {n: {c: cl.run(cl.scenario(n), c, environment="ideal", gains=cl.thesis_gains(c), keep_record=False)
                for c in ("qf", "natural")} for n in CASES}


def test_formulas_anchor_nma(ideal_thesis_gain_runs):
    """FORMULAS §7: disturbance-free, wheel limits 1e-3 N m and 1e-2 N m/s, 10 Hz, thesis
    gains: NM-A quaternion feedback IN = 0.0068, natural motion IN = 0.0019."""
    r = ideal_thesis_gain_runs["NM-A"]
    assert r["qf"].accumulated_torque_Nms == pytest.approx(0.0068, rel=0.03)
    assert r["natural"].accumulated_torque_Nms == pytest.approx(0.0019, rel=0.05)
    assert r["natural"].switch_time_s == pytest.approx(100.0)
    assert r["natural"].meets_constraints and r["qf"].meets_constraints


def test_formulas_anchor_ratios(ideal_thesis_gain_runs):
    """natural/QF over NM-A..E is 0.25-0.31 (FORMULAS §7); natural IN >= 2 |J w(0)|."""
    J = np.array([0.0109, 0.05, 0.05])
    for n, r in ideal_thesis_gain_runs.items():
        ratio = r["natural"].accumulated_torque_Nms / r["qf"].accumulated_torque_Nms
        assert 0.23 <= ratio <= 0.33, (n, ratio)
        sc = cl.scenario(n)
        p = DOUBLE.plan_natural(J[0], J[1], sc.q0, sc.qf, sc.T_s - 20.0, 0.2)
        h0 = float(np.linalg.norm(J * p["w0"]))
        assert r["natural"].accumulated_torque_Nms >= 2.0 * h0 * 0.98, n
        assert r["natural"].accumulated_torque_Nms <= 3.0 * h0, n
        assert r["natural"].fallback == "none"


def test_deterministic():
    a = cl.run(cl.scenario("NM-C"), "natural")
    b = cl.run(cl.scenario("NM-C"), "natural")
    assert np.array_equal(a.record.q, b.record.q)
    assert a.accumulated_torque_Nms == b.accumulated_torque_Nms


def test_full_environment_natural_and_coast():
    """600 km, full disturbances: natural-motion tracking meets the final constraints, and
    so does the coast switch-off (|w - w_d| < 1e-4 rad/s) of Section 4.4.5, with the
    torque off for most of the track phase and no extra accumulated torque worth noting."""
    base = cl.run(cl.scenario("NM-A"), "natural", gains=cl.thesis_gains("natural"))
    coast = cl.run(cl.scenario("NM-A"), "natural", gains=cl.thesis_gains("natural"), coast_rad_s=1e-4)
    assert base.meets_constraints
    assert coast.meets_constraints and coast.final_q_error_max <= 1e-4
    assert coast.coast_fraction > 0.5
    assert coast.accumulated_torque_Nms <= 1.05 * base.accumulated_torque_Nms


def test_fallback_path_closed_loop():
    """Planning impossible (rate bound 1e-4 rad/s): the module flies quaternion feedback
    with the QF gains, reports the fallback, and still arrives. It holds the start attitude
    (at rest, no torque needed) for the cycles the planner took to fail, so its figure is
    QF's from that slightly later start."""
    r = cl.run(cl.scenario("NM-A"), "natural", environment="ideal", fsw_overrides={"w_max": 1e-4})
    assert r.fallback == "plan" and r.plan_cycles >= 1
    q = cl.run(cl.scenario("NM-A"), "qf", environment="ideal")
    assert r.accumulated_torque_Nms == pytest.approx(q.accumulated_torque_Nms, rel=1e-3)
    assert r.final_q_error_max < 2e-4


def test_wheel_limits_respected():
    r = cl.run(cl.scenario("NM-D"), "qf")
    u = r.record.control_torque_Nm
    assert np.all(np.abs(r.record.torque_command_Nm) <= 1e-3 * (1 + 1e-6))
    assert np.all(np.abs(np.diff(r.record.torque_command_Nm, axis=0)) <= 1e-2 * 0.1 * (1 + 1e-5) + 1e-12)
    assert np.all(np.isfinite(u))
    assert r.max_wheel_momentum_Nms <= 7e-3


def test_custom_scenario():
    sc = cl.custom("nanosat_A", (1, 0, 0, 0), (0.9659258, 0.2588190, 0, 0), 90.0)
    r = cl.run(sc, "natural", environment="ideal")
    assert r.meets_constraints and r.fallback == "none"


def test_orbital_frame_option_reaches_target_in_rtn():
    """Chapter 5 option: manoeuvre defined body -> RTN frame; w_oi added to the references.
    The final attitude relative to the rotating orbit frame meets the constraints."""
    r = cl.run(cl.scenario("NM-A"), "natural", environment="ideal", orbital_frame=True,
               gains=cl.thesis_gains("natural"))
    assert r.meets_constraints and r.fallback == "none"
    # the recorded attitude is relative to the orbit frame and ends on the target
    q = r.record.q[-1]
    assert abs(abs(float(np.dot(q, cl.scenario("NM-A").qf))) - 1.0) < 1e-7


def test_desaturation_through_magnetorquers_sail_a():
    """eq 5.50 in the loop: sail A (800 km, 100 A m^2 magnetorquers) holding attitude with
    wheel momentum stored; with desaturation the momentum is unloaded, dipoles saturate at
    the limit and the attitude hold is kept."""
    from pyharness.plant import Plant, initial_state, simulate
    from pyharness.vehicles import load_vehicle

    v = load_vehicle("sail_A")
    J = tuple(np.diag(v.inertia_kgm2))
    env = cl.make_environment(v, "full")
    h_end = {}
    for kd in (0.0, 0.005):
        f = FLOAT.fsw(J=J, dt=1.0, k_w_qf=0.05, k_q_qf=0.001, u_max=v.wheels.max_torque_Nm,
                      du_max=v.wheels.torque_rate_limit_Nm_s, h_max=v.wheels.max_momentum_Nms, k_desat=kd,
                      dipole_max=v.magnetorquers.max_dipole_Am2 if kd else 0.0)
        f.command("qf", (1, 0, 0, 0), 3000.0)
        rec = simulate(Plant(v, initial_state(v, h_w_B_Nms=(2.0, -1.5, 1.0))), env, cl.FswController(f), 3000.0,
                       control_dt_s=1.0)
        h_end[kd] = float(np.linalg.norm(rec.h_w_B_Nms[-1]))
        assert np.all(np.abs(rec.magnetorquer_dipole_Am2) <= 100.0)
        assert 2 * np.degrees(np.arccos(min(1.0, abs(rec.q[-1][0])))) < 0.5
    assert h_end[0.005] < 0.5 * h_end[0.0], h_end


def test_sail_cases_by_name():
    """Chapter 5 cases resolve by name: RTN-relative, the case's (v, T), printed quaternions
    such as SR-F's [cos(7pi/72), 0, -sin(7pi/72), 0] evaluated."""
    import math

    a2 = cl.scenario("SR-A/2")
    assert a2.vehicle == "sail_A" and a2.orbit_frame and a2.spin_v == pytest.approx(0.00785) and a2.T_s == 2000.0
    assert cl.scenario("SR-A").name == "SR-A/1"
    f = cl.scenario("SR-F/1")
    assert f.vehicle == "sail_B"
    assert f.qf == pytest.approx((math.cos(7 * math.pi / 72), 0.0, -math.sin(7 * math.pi / 72), 0.0))
    assert "SR-H/2" in cl.scenario_names()
    for bad in ("SR-A/3", "SR-Z", "SR-A/x"):
        with pytest.raises(KeyError):
            cl.scenario(bad)


def test_sail_case_runs_with_the_torque_actuator_and_reports_its_status():
    """Sail B has a rate-limited torque actuator, no wheels: the loop runs, deterministic, and
    says whether the final constraints were met (they are not yet for the sail cases)."""
    sc = cl.scenario("SR-E/2").with_T(200.0)
    r1 = cl.run(sc, "purespin", end="spin", keep_record=False)
    r2 = cl.run(sc, "purespin", end="spin", keep_record=False)
    assert r1.accumulated_torque_Nms == r2.accumulated_torque_Nms
    assert r1.status in ("ok", "constraints_not_met") and r1.plan_status == 0
    assert r1.max_wheel_momentum_Nms == 0.0

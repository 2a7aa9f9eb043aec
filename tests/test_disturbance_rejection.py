"""Integral action of the tracking law in the closed loop (track.h, issue 11): quaternion
feedback with the thesis's gains meets the final constraints in the full environment with
the integrator and misses them (the residual-dipole PD offset) without it."""

from __future__ import annotations

from pyharness import closed_loop as cl

INTEGRAL = dict(k_i_qf=0.02, i_max=2e-5, i_zone=0.03)


def test_qf_thesis_gains_meet_constraints_only_with_integral():
    sc = cl.scenario("NM-A")
    g = cl.thesis_gains("qf")
    pd = cl.run(sc, "qf", gains=g, keep_record=False)
    pid = cl.run(sc, "qf", gains=g, fsw_overrides=INTEGRAL, keep_record=False)
    assert pd.final_q_error_max > 3e-4          # the PD offset 2 d / (k_q J)
    assert pid.meets_constraints and pid.final_q_error_max < 5e-5
    # the integral torque is bounded: the effort stays the thesis's (0.0068 N m s)
    assert abs(pid.accumulated_torque_Nms - pd.accumulated_torque_Nms) < 0.01 * pd.accumulated_torque_Nms


def test_hold_integral_natural_motion_meets_constraints():
    sc = cl.scenario("NM-A")
    r = cl.run(sc, "natural", fsw_overrides=dict(k_i_hold=0.01, **INTEGRAL), keep_record=False)
    assert r.meets_constraints and r.fallback == "none"

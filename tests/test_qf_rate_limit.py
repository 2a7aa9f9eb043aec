"""Saturation-aware quaternion feedback to a spin state (gs_fsw_cfg_t.w_lim_qf, docs/derivations.md
§22): the flight module's QF-phase law against the independent reference
(`pyharness.reference.control.qf_rate_limited_spin_torque`) on the three builds, the linear law
unchanged with w_lim_qf = 0 (step and closed loop), the design rule (`gain_design.qf_rate_limit`)
and one sail case that the linear law misses and the rate-limited law meets (SR-B/2, ~1 s)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyharness import closed_loop as cl
from pyharness import gain_design
from pyharness.commands.table_sails import flown_scenario
from pyharness.flight import DOUBLE, FLOAT, SOFT
from pyharness.reference.control import pd_torque, qf_rate_limited_spin_torque
from pyharness.reference.quat import conj, mul, rotate
from pyharness.vehicles import load_vehicle

BINDINGS = pytest.mark.parametrize("binding", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
J = np.array([4340.0, 2171.0, 2171.0])   # sail A
V = 0.0209
K_W, K_Q = 0.0418, 6.76e-4               # the designed QF gains of SR-C/1
W_OI_I = np.array([0.0, 0.0, 1.038e-3])


def _unit(x):
    x = np.asarray(x, dtype=float)
    return x / np.linalg.norm(x)


def _fsw(binding, w_lim: float):
    # actuator limits far away: the law itself is compared (the limits are track.c's, tested there)
    return binding.fsw(J=tuple(J), dt=0.1, k_w_qf=K_W, k_q_qf=K_Q, k_w_track=0.23, k_q_track=0.0266,
                       u_max=1e3, du_max=1e6, h_max=1e6, tau=300.0, w_max=0.05, orbital_frame=1, w_lim_qf=w_lim)


def _one_step(binding, w_lim, q_f, q_rel, w_rel_extra, q_oi):
    """One QF-phase step at q = q_oi (x) q_rel, w = v e_x + w_off + w_rel_extra; (torque, w_d,
    reference torque, reference set-point, w_off)."""
    q = mul(q_oi, q_rel)
    w_off = rotate(conj(q), W_OI_I)
    w = np.array([V, 0.0, 0.0]) + w_off + w_rel_extra
    f = _fsw(binding, w_lim)
    f.command("qf", q_f, 3000.0, spin_v=V, end="spin")
    st, o = f.step(0, q, w, q_oi=q_oi, w_oi_I=W_OI_I)
    assert st == 0 and int(o.phase) == 1
    u_ref, w_s = qf_rate_limited_spin_torque(J, K_W, K_Q, w_lim, V, q_rel, w, q_f, w_off)
    return np.array([float(x) for x in o.torque]), np.array([float(x) for x in o.w_d]), u_ref, w_s, w_off, w


@BINDINGS
@pytest.mark.parametrize("w_lim", [1.0e-3, 0.05], ids=["capped", "linear-region"])
def test_rate_limited_law_against_the_reference(binding, w_lim):
    """Random attitudes (swings up to 3 rad), rates and orbit frames: the torque and the rate
    set-point of the C law equal the double-precision reference of §22. w_lim 1e-3 rad/s is
    capped in every draw (|delta| is 0.0162 |q_e| + w_oi), 0.05 never (|delta| < 0.02 rad/s).
    Tolerance: the torque is a sum of about ten float32 products of terms up to
    k_w J |w - w_s| ~ 10 N m (relative rounding ~1e-7 each, the Q30 quaternion kernel of the
    soft build ~1e-9), so 2e-5 of the largest term; double 1e-9."""
    rng = np.random.default_rng(14)
    for _ in range(12):
        q_f = _unit(rng.normal(size=4))
        q_oi = _unit(rng.normal(size=4))
        q_rel = _unit(rng.normal(size=4))
        extra = rng.normal(scale=2e-3, size=3)
        u, w_d, u_ref, w_s, w_off, w = _one_step(binding, w_lim, q_f, q_rel, extra, q_oi)
        scale = max(float(np.max(np.abs(K_W * J * (w - w_s)))), float(np.max(np.abs(u_ref))), 1e-3)
        tol = 1e-9 if binding is DOUBLE else 2e-5
        assert np.max(np.abs(u - u_ref)) <= tol * scale
        assert np.max(np.abs(w_d - w_s)) <= tol * max(V, 1e-3)
        # the transverse commanded rate never exceeds the bound
        assert math.hypot(w_s[1], w_s[2]) <= w_lim * (1 + 1e-5)
        if w_lim < 0.01:
            assert math.hypot(w_s[1], w_s[2]) == pytest.approx(w_lim, rel=1e-5)


@BINDINGS
def test_off_is_the_linear_law(binding):
    """w_lim_qf = 0: the linear law of §18, u = -J (k_w (w - v e_x - w_off) + k_q q_e,vec) + u_ff(v e_x, w_off)."""
    rng = np.random.default_rng(5)
    for _ in range(8):
        q_f, q_oi, q_rel = (_unit(rng.normal(size=4)) for _ in range(3))
        u, w_d, _u_ref, _w_s, w_off, w = _one_step(binding, 0.0, q_f, q_rel, rng.normal(scale=2e-3, size=3), q_oi)
        p = mul(conj(q_f), q_rel)
        n = math.hypot(p[0], p[1])
        q_d = mul(q_f, np.array([p[0] / n, p[1] / n, 0.0, 0.0]))
        w_r = np.array([V, 0.0, 0.0]) + w_off
        u_pd, _, _ = pd_torque(J, K_W, K_Q, q_rel, w, q_d, w_r)
        u_lin = u_pd - J * np.cross([V, 0.0, 0.0], w_off) + np.cross(w_r, J * w_r)
        tol = 1e-9 if binding is DOUBLE else 2e-5
        assert np.max(np.abs(u - u_lin)) <= tol * max(float(np.max(np.abs(u_pd))), 1e-3)
        assert np.allclose(w_d, w_r, atol=1e-12 if binding is DOUBLE else 1e-8)


def test_closed_loop_unchanged_off_and_meets_on():
    """SR-B/2 (sail A, 1,200 s): with w_lim_qf = 0 the run is bit for bit the linear law's of
    main before this change (IN 166.81443440165373 N m s, final max |dq| 0.4624: misses, README
    "Solar sails"); with the designed bound it meets its final constraints."""
    sc = flown_scenario("SR-B/2")
    off = cl.run(sc, "qf", keep_record=False, fsw_overrides={"w_lim_qf": 0.0})
    assert off.accumulated_torque_Nms == pytest.approx(166.81443440165373, rel=1e-12)
    assert off.final_q_error_max == pytest.approx(0.4623971243253628, rel=1e-9)
    assert not off.meets_constraints
    on = cl.run(sc, "qf", keep_record=False)
    assert on.meets_constraints
    assert on.final_q_error_max < 1e-4 and on.final_rate_rad_s < 1e-4
    assert on.accumulated_torque_Nms < off.accumulated_torque_Nms


def test_design_rule():
    """w_lim = min((4/pi) u_max / (J1 v), |w_oi x a| + 1.5 max(swing, theta_lin) / (T - tau)); 0
    without a spin; only quaternion feedback to a spin gets it."""
    sail_a = load_vehicle("sail_A")
    w_auth = (4.0 / math.pi) * 0.1 / (4340.0 * V)
    assert gain_design.qf_rate_limit(sail_a, V, 2125.0, math.pi / 2, 0.0) == pytest.approx(1.5 * (math.pi / 2) / 2125.0)
    assert gain_design.qf_rate_limit(sail_a, V, 5185.0, 1.584, 1.038e-3) == pytest.approx(w_auth)
    assert gain_design.qf_rate_limit(sail_a, V, 100.0) == pytest.approx(w_auth)   # swing pi when not given
    assert gain_design.qf_rate_limit(sail_a, 0.0, 100.0) == 0.0
    # nothing to repoint (swing 0, SR-D): the swing counts as the hold's linear range
    sail_b = load_vehicle("sail_B")
    assert gain_design.qf_rate_limit(sail_b, V, 3400.0, 0.0, 1.69e-6, 0.17) == pytest.approx(1.69e-6 + 1.5 * 0.17 / 3400.0)
    p = gain_design.params_for("sail_A", "qf")
    d = gain_design.design(sail_a, 1200.0, 300.0, 0.1, p, spin_v=0.00785, qf_end_spin=True, swing_rad=2.18,
                           hold_rate_rad_s=5.9e-4)
    assert d["w_lim_qf"] == pytest.approx(min((4 / math.pi) * 0.1 / (4340.0 * 0.00785), 5.9e-4 + 1.5 * 2.18 / 900.0))
    assert "w_lim_qf" not in gain_design.design(sail_a, 1200.0, 300.0, 0.1, p, spin_v=0.00785)

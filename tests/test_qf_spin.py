"""Quaternion feedback to the target's spin state (GS_FSW_CTRL_QF with GS_FSW_END_SPIN,
docs/derivations.md §18): the set-point is the member of the spin orbit {q_f (x) exp(phi/2 e_x)}
nearest the measured attitude, w_d = v e_x; a regulator (no path, no clock), distinct from the
Table 5.7 benchmark GS_FSW_CTRL_SPINTARGET. Cheap cases (a 120 s nanosat manoeuvre ending in a
spin); the 16 sail cases are `make table-sails` (README "Solar sails (issue 14)")."""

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

BINDINGS = pytest.mark.parametrize("binding", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
V = 0.02        # spin rate of the test manoeuvre [rad/s]
QF = (0.5, 0.5, 0.5, 0.5)   # body x to inertial y: a 90 degree swing of the spin axis from q0 = 1


def _twist(phi: float) -> np.ndarray:
    return np.array([math.cos(phi / 2), math.sin(phi / 2), 0.0, 0.0])


def _spinning(T: float = 120.0, q0=(1.0, 0.0, 0.0, 0.0)) -> cl.Scenario:
    """nanosat A (axisymmetric about body x) starting in a pure spin at V about body x."""
    return replace(cl.custom("nanosat_A", q0, QF, T, name="spin-test"), spin_v=V, end="spin")


def test_nearest_member_of_the_spin_orbit_is_the_brute_force_minimum():
    """spin_orbit_nearest against a scan of the orbit: the largest |<q, q_f (x) t(phi)>|."""
    rng = np.random.default_rng(7)
    phis = np.linspace(-2 * math.pi, 2 * math.pi, 20001)
    for _ in range(20):
        q_f = rng.normal(size=4); q_f /= np.linalg.norm(q_f)
        q = rng.normal(size=4); q /= np.linalg.norm(q)
        twists = np.stack([np.cos(phis / 2), np.sin(phis / 2), 0 * phis, 0 * phis], axis=-1)
        best = float(np.max(np.abs(mul(np.broadcast_to(q_f, twists.shape), twists) @ q)))
        n = cl.spin_orbit_nearest(q_f, q)
        assert abs(abs(float(q @ n)) - best) < 1e-7
        # body x of the set-point is body x of the target, and the error has no body-x part
        assert np.allclose(rotate(n, np.array([1.0, 0, 0])), rotate(q_f, np.array([1.0, 0, 0])), atol=1e-12)
        assert abs(float(mul(conj(n), q)[1])) < 1e-12


@BINDINGS
def test_flight_module_set_point_is_the_nearest_member_and_the_spin_rate(binding):
    """One step of every build: q_d = the nearest member of q_f's spin orbit to the measured
    attitude, w_d = [v, 0, 0], phase QF; the error angle is the swing of body x."""
    rng = np.random.default_rng(3)
    tol = 1e-9 if binding is DOUBLE else 2e-6
    for k in range(5):
        q_f = rng.normal(size=4); q_f /= np.linalg.norm(q_f)
        q = rng.normal(size=4); q /= np.linalg.norm(q)
        f = binding.fsw(J=(0.0109, 0.05, 0.05), dt=0.1, k_w_qf=0.2, k_q_qf=0.03, k_w_track=1.0, k_q_track=0.8,
                        u_max=1e-3, du_max=1e-2, h_max=7e-3, tau=5.0, w_max=0.05)
        f.command("qf", q_f, 60.0, spin_v=V, end="spin")
        st, o = f.step(0, q, (V, 0.0, 0.0))
        assert st == 0 and int(o.phase) == 1
        qd = np.array([float(x) for x in o.q_d])
        n = cl.spin_orbit_nearest(q_f, q)
        assert min(np.max(np.abs(qd - n)), np.max(np.abs(qd + n))) < tol
        assert [float(x) for x in o.w_d] == pytest.approx([V, 0.0, 0.0], abs=tol * V)
        bx, tx = rotate(q, np.array([1.0, 0, 0])), rotate(q_f, np.array([1.0, 0, 0]))
        assert float(o.angle_err) == pytest.approx(math.acos(np.clip(bx @ tx, -1, 1)), abs=20 * tol)


def test_qf_at_rest_is_unchanged_for_a_target_at_rest():
    """The default end (rest) keeps q_d = q_f, w_d = 0: the rest-to-rest quaternion feedback."""
    f = FLOAT.fsw(J=(0.0109, 0.05, 0.05), dt=0.1, k_w_qf=0.2, k_q_qf=0.03, k_w_track=1.0, k_q_track=0.8,
                  u_max=1e-3, du_max=1e-2, h_max=7e-3, tau=5.0, w_max=0.05)
    f.command("qf", QF, 60.0)
    st, o = f.step(0, (1.0, 0.0, 0.0, 0.0), (V, 0.0, 0.0))
    assert st == 0
    assert [float(x) for x in o.q_d] == pytest.approx(list(QF), abs=1e-7)
    assert [float(x) for x in o.w_d] == [0.0, 0.0, 0.0]


@BINDINGS
def test_qf_to_spin_meets_its_constraints_within_the_actuator_limits(binding):
    """A spinning nanosat swung 90 degrees by quaternion feedback to the spin state, full
    environment: final attitude within 1e-4 of the spin orbit, rate within 1e-4 of v e_x, the
    spin rate reached, every torque within the wheel limits, QF gains then the hold's in the
    last tau (phase QF -> SPIN)."""
    sc = _spinning()
    veh = load_vehicle("nanosat_A")
    r = cl.run(sc, "qf", binding=binding)
    assert r.meets_constraints, (r.final_q_error_max, r.final_rate_rad_s)
    assert r.final_w[0] == pytest.approx(V, abs=1e-4)
    assert math.hypot(r.final_w[1], r.final_w[2]) < 1e-4
    u = r.record.control_torque_Nm
    assert np.max(np.abs(u)) <= veh.wheels.max_torque_Nm * (1 + 1e-5)
    du = np.abs(np.diff(u, axis=0)) / 0.1   # one command per control period of 0.1 s
    assert np.max(du) <= veh.wheels.torque_rate_limit_Nm_s * (1 + 1e-3)
    ph = r.fsw_log["phase"]
    assert ph[0] == 1 and ph[-1] == 4 and set(np.unique(ph)) == {1, 4}
    # the body x axis ends on the target direction
    bx = rotate(np.asarray(r.final_q), np.array([1.0, 0, 0]))
    assert float(bx @ rotate(np.asarray(QF), np.array([1.0, 0, 0]))) > math.cos(3e-4)


def test_regulator_has_no_phase_clock_unlike_the_spin_target_benchmark():
    """Started ON the target's spin orbit at another phase (body x already on target,
    spinning at v): the regulator has nothing to do (the set-point is the body's own
    attitude), whereas SPINTARGET's clock-driven set-point makes it chase the phase."""
    q0 = tuple(mul(np.asarray(QF), _twist(1.0)))
    sc = _spinning(T=60.0, q0=q0)
    qf_r = cl.run(sc, "qf", environment="ideal")
    st_r = cl.run(sc, "spintarget", environment="ideal")
    assert qf_r.meets_constraints
    assert qf_r.accumulated_torque_Nms < 1e-6
    assert float(np.max(qf_r.fsw_log["angle_err_rad"])) < 1e-5
    assert st_r.accumulated_torque_Nms > 100 * max(qf_r.accumulated_torque_Nms, 1e-9)


def test_qf_spin_gain_rule_settles_the_slow_precession_root():
    """gain_design.qf_spin_gains (§18) for sail A at v = 0.0209 rad/s: damping at least
    H / J_t and 6 alpha, and the slow root of the gyroscopic loop decays at alpha =
    ln(pi / theta_lin) / t_qf; a slow spin leaves the rest-to-rest gains as they are."""
    sail = load_vehicle("sail_A")
    J1, Jt = 4340.0, 2171.0
    v, t_qf, th = 0.0209, 2550.0, 0.0015
    k_w, k_q = gain_design.qf_spin_gains(sail, 0.0192, 1.84e-4, v, t_qf, th)
    alpha = math.log(math.pi / th) / t_qf
    assert k_w >= max(J1 * v / Jt, 6 * alpha) * (1 - 1e-12)
    s = (J1 - Jt) * v / Jt
    roots = np.roots([1.0, k_w + 1j * (v - s), v * s + k_q / 2 + 1j * v * k_w])
    assert -np.max(roots.real) == pytest.approx(alpha, rel=1e-6)
    assert gain_design.qf_spin_gains(sail, 0.5, 0.1, 1e-6, 1e4, 0.5) == (0.5, 0.1)


@BINDINGS
def test_body_x_opposite_its_target_takes_the_target_itself(binding):
    """Body x exactly opposite R(q_f) e_x: every phase is equally near (|(p0, p1)| = 0), the
    set-point is q_f itself and the error angle pi (docs/derivations.md §18)."""
    q_f = np.array([0.5, 0.5, 0.5, 0.5])
    q = mul(q_f, np.array([0.0, 0.0, 1.0, 0.0]))   # a half turn about body y
    f = binding.fsw(J=(0.0109, 0.05, 0.05), dt=0.1, k_w_qf=0.2, k_q_qf=0.03, k_w_track=1.0, k_q_track=0.8,
                    u_max=1e-3, du_max=1e-2, h_max=7e-3, tau=5.0, w_max=0.05)
    f.command("qf", q_f, 60.0, spin_v=V, end="spin")
    st, o = f.step(0, q, (V, 0.0, 0.0))
    assert st == 0
    qd = np.array([float(x) for x in o.q_d])
    assert min(np.max(np.abs(qd - q_f)), np.max(np.abs(qd + q_f))) < 1e-6
    assert float(o.angle_err) == pytest.approx(math.pi, abs=1e-5)


@BINDINGS
def test_orbit_frame_set_point_torque_is_fed_forward(binding):
    """orbital_frame: on the set-point (attitude on the spin orbit, rate v e_x relative to
    the orbit frame) the PD is zero and the torque is the frame feed-forward
    u_ff = -J (w_rel x w_off) + w_r x J w_r of a pure spin held in the rotating frame."""
    J = np.array([4340.0, 2171.0, 2171.0])
    q_f = np.array([0.71, 0.0, 0.0, -0.71]); q_f /= np.linalg.norm(q_f)
    q_oi = np.array([0.9, 0.1, -0.3, 0.3]); q_oi /= np.linalg.norm(q_oi)
    w_oi_I = np.array([0.0, 0.0, 1.05e-3])
    q = mul(q_oi, mul(q_f, _twist(0.7)))          # body -> inertial, on the spin orbit
    w_off = rotate(conj(q), w_oi_I)
    w = w_off + np.array([V, 0.0, 0.0])
    f = binding.fsw(J=tuple(J), dt=0.1, k_w_qf=0.04, k_q_qf=3e-4, k_w_track=0.2, k_q_track=0.02,
                    u_max=0.1, du_max=10.0, h_max=1e3, tau=300.0, w_max=0.05, orbital_frame=1)
    f.command("qf", q_f, 2000.0, spin_v=V, end="spin")
    st, o = f.step(0, q, w, q_oi=q_oi, w_oi_I=w_oi_I)
    assert st == 0 and int(o.phase) == 1
    w_rel = np.array([V, 0.0, 0.0])
    w_r = w_rel + w_off
    u_ff = -J * np.cross(w_rel, w_off) + np.cross(w_r, J * w_r)
    tol = 1e-9 if binding is DOUBLE else 2e-6
    assert np.allclose([float(x) for x in o.torque], u_ff, atol=tol * 10, rtol=1e-3)
    assert float(o.angle_err) < 1e-3


def test_cli_simulate_qf_to_the_spin_state(capsys):
    """`geoslew simulate SR-F/2 --controller qf --end spin --json`: sail B swung by
    quaternion feedback to the spin state (1,000 s), constraints met; the rest-to-rest QF
    stays the default end of --controller qf."""
    import json

    from pyharness import cli

    assert cli.main(["simulate", "SR-F/2", "--controller", "qf", "--end", "spin", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["controller"] == "qf" and out["status"] == "ok"
    assert out["final_w_rad_s"][0] == pytest.approx(0.00785, abs=1e-4)
    assert cli.main(["simulate", "NM-A", "--controller", "natural", "--end", "spin"]) == 2

"""Plant: rigid-body dynamics with wheels, actuators and the control loop."""

import dataclasses
import math

import numpy as np
import pytest

from pyharness.environment import SpaceEnvironment
from pyharness.environment.orbit import rtn_frame
from pyharness.plant import Command, Plant, initial_state, simulate
from pyharness.reference.quat import angle_between, exp as qexp, mul, rotate, to_dcm
from pyharness.vehicles import load_vehicle

NANOSAT_A = load_vehicle("nanosat_A")
NANOSAT_B = load_vehicle("nanosat_B")
ORBIT_600_S = 2 * math.pi * math.sqrt((6378137.0 + 600e3) ** 3 / 3.98601e14)


def _ideal(vehicle):
    return SpaceEnvironment.for_vehicle(vehicle).ideal()


def _energy_and_momentum(rec, j, with_wheels=True):
    w = rec.w_B_rad_s
    h_body = w @ j.T + (rec.h_w_B_Nms if with_wheels else 0.0)
    energy = 0.5 * np.einsum("ni,ij,nj->n", w, j, w)
    return energy, np.linalg.norm(h_body, axis=1), np.einsum("nij,nj->ni", to_dcm(rec.q), h_body)


def test_torque_free_energy_and_momentum_conserved_over_an_orbit():
    """Asymmetric nanosat B, 10 Hz control with 2 RK4 substeps (the default step, 0.05 s)."""
    state = initial_state(NANOSAT_B, q=(0.3, -0.5, 0.6, 0.55), w_B_rad_s=(0.04, -0.03, 0.05))
    plant = Plant(NANOSAT_B, state)
    duration = 0.1 * round(ORBIT_600_S / 0.1)
    rec = simulate(plant, _ideal(NANOSAT_B), None, duration, control_dt_s=0.1, substeps=2)
    energy, h_norm, h_inertial = _energy_and_momentum(rec, NANOSAT_B.inertia_kgm2)
    assert np.max(np.abs(energy / energy[0] - 1)) < 1e-10
    assert np.max(np.abs(h_norm / h_norm[0] - 1)) < 1e-10
    assert np.max(np.linalg.norm(h_inertial - h_inertial[0], axis=1)) / h_norm[0] < 1e-9
    assert np.max(np.abs(np.linalg.norm(rec.q, axis=1) - 1)) < 1e-14
    np.testing.assert_array_equal(rec.h_w_B_Nms, 0.0)
    assert rec.accumulated_torque_Nms[-1] == 0.0


def test_axisymmetric_free_motion_matches_the_analytic_solution():
    """docs/derivations.md §2 product form q(t) = exp(t J w0 / Js) (x) exp(sigma2 t e_x)."""
    w0 = np.array([0.03, -0.02, 0.015])
    j1, js = NANOSAT_A.inertia_kgm2[0, 0], NANOSAT_A.inertia_kgm2[1, 1]
    q0 = np.array([0.2, 0.4, -0.3, 0.84])
    q0 /= np.linalg.norm(q0)
    plant = Plant(NANOSAT_A, initial_state(NANOSAT_A, q=q0, w_B_rad_s=w0))
    rec = simulate(plant, _ideal(NANOSAT_A), None, 120.0)
    t = rec.t_s[:, None]
    sigma2 = w0[0] * (js - j1) / js
    analytic = mul(q0, mul(qexp(t * (NANOSAT_A.inertia_kgm2 @ w0) / js), qexp(t * sigma2 * np.array([1.0, 0, 0]))))
    assert np.max(angle_between(rec.q, analytic)) < 1e-9
    sigma1 = math.hypot(w0[1], w0[2])
    beta = math.atan2(w0[1], w0[2])
    np.testing.assert_allclose(rec.w_B_rad_s[:, 1], sigma1 * np.sin(sigma2 * t[:, 0] + beta), atol=1e-12)


def test_gyrostat_with_spinning_wheels_conserves_energy_and_momentum():
    """Commanding u = -w x h_w makes the motor torque exactly zero: a torque-free gyrostat."""
    h0 = np.array([2e-3, -1e-3, 3e-3])
    plant = Plant(NANOSAT_B, initial_state(NANOSAT_B, w_B_rad_s=(0.02, 0.01, -0.03), h_w_B_Nms=h0))
    rec = simulate(plant, _ideal(NANOSAT_B), lambda t, m: -np.cross(m.w_B_rad_s, m.h_w_B_Nms), 1000.0)
    energy, h_norm, h_inertial = _energy_and_momentum(rec, NANOSAT_B.inertia_kgm2)
    np.testing.assert_array_equal(rec.h_w_B_Nms, np.broadcast_to(h0, rec.h_w_B_Nms.shape))
    assert np.max(np.abs(energy / energy[0] - 1)) < 1e-10
    assert np.max(np.abs(h_norm / h_norm[0] - 1)) < 1e-10
    assert np.max(np.linalg.norm(h_inertial - h_inertial[0], axis=1)) / h_norm[0] < 1e-9
    assert rec.accumulated_motor_torque_Nms[-1] == 0.0
    # the wheels' torque on the body is the gyroscopic coupling, and IN integrates it
    np.testing.assert_allclose(rec.wheel_torque_on_body_Nm, -np.cross(rec.w_B_rad_s[:-1], rec.h_w_B_Nms[:-1]),
                               atol=1e-18)
    approx_in = np.sum(np.linalg.norm(rec.wheel_torque_on_body_Nm, axis=1)) * 0.1
    assert rec.accumulated_torque_Nms[-1] == pytest.approx(approx_in, rel=1e-3)


def test_constant_torque_about_a_principal_axis_from_rest():
    u = np.array([4e-4, 0.0, 0.0])
    plant = Plant(NANOSAT_A, initial_state(NANOSAT_A))
    rec = simulate(plant, _ideal(NANOSAT_A), lambda t, m: u, 10.0)
    assert rec.w_B_rad_s[-1, 0] == pytest.approx(4e-4 * 10 / NANOSAT_A.inertia_kgm2[0, 0], rel=1e-12)
    assert rec.h_w_B_Nms[-1, 0] == pytest.approx(-4e-3, rel=1e-12)
    assert rec.accumulated_torque_Nms[-1] == pytest.approx(4e-3, rel=1e-12)
    assert rec.accumulated_motor_torque_Nms[-1] == pytest.approx(4e-3, rel=1e-12)
    np.testing.assert_allclose(rec.wheel_torque_on_body_Nm, np.broadcast_to(u, (100, 3)), atol=1e-20)
    np.testing.assert_allclose(rec.wheel_motor_torque_Nm, np.broadcast_to(u, (100, 3)), atol=1e-20)
    angle = 0.5 * 4e-4 / NANOSAT_A.inertia_kgm2[0, 0] * 10.0**2
    assert angle_between(rec.q[-1], [math.cos(angle / 2), math.sin(angle / 2), 0, 0]) < 1e-10


def test_torque_rate_limit_ramps_the_applied_torque():
    sail = load_vehicle("sail_A")               # HR12: 0.1 N m, 1e-2 N m/s -> 1e-3 N m per 0.1 s
    plant = Plant(sail, initial_state(sail))
    rec = simulate(plant, _ideal(sail), lambda t, m: np.array([0.0, 0.05, -0.5]), 8.0)
    applied = rec.wheel_torque_on_body_Nm
    k = np.arange(1, 81)
    np.testing.assert_allclose(applied[:, 1], np.minimum(1e-3 * k, 0.05), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(applied[:, 2], -1e-3 * k, rtol=1e-9, atol=1e-12)   # saturation at 0.1 not reached
    rec2 = simulate(plant, _ideal(sail), lambda t, m: np.array([0.0, 0.05, -0.5]), 10.0)
    assert rec2.wheel_torque_on_body_Nm[-1, 2] == pytest.approx(-0.1, rel=1e-6)  # saturated


def test_momentum_limit_stops_the_wheel():
    h_max = NANOSAT_A.wheels.max_momentum_Nms
    plant = Plant(NANOSAT_A, initial_state(NANOSAT_A, h_w_B_Nms=(h_max - 5e-5, 0, 0)))
    # negative body torque about x = the wheel speeds up towards +h_max
    rec = simulate(plant, _ideal(NANOSAT_A), lambda t, m: np.array([-1e-3, 0, 0]), 2.0)
    assert rec.h_w_B_Nms[1, 0] == h_max
    assert np.all(np.abs(rec.h_w_B_Nms[:, 0]) <= h_max)
    assert rec.wheel_torque_on_body_Nm[0, 0] == pytest.approx(-5e-4, rel=1e-9)   # only half a cycle's worth left
    np.testing.assert_allclose(rec.wheel_torque_on_body_Nm[1:, 0], 0.0, atol=1e-15)
    # the other way works at once
    rec = simulate(plant, _ideal(NANOSAT_A), lambda t, m: np.array([1e-3, 0, 0]), 1.0)
    assert rec.h_w_B_Nms[-1, 0] == pytest.approx(h_max - 1e-3, rel=1e-9)


def test_motor_torque_mode_limits_the_motor_not_the_body_torque():
    # w x h_w = +6e-4 N m about x: a body torque of 1e-3 needs a motor torque of 1.6e-3
    start = dict(w_B_rad_s=(0.0, 0.0, 0.1), h_w_B_Nms=(0.0, -6e-3, 0.0))
    command = lambda t, m: np.array([1e-3, 0, 0])
    motor = Plant(NANOSAT_A, initial_state(NANOSAT_A, **start), wheel_limit_mode="motor_torque")
    rec = simulate(motor, _ideal(NANOSAT_A), command, 1.0)
    assert np.max(np.abs(rec.wheel_motor_torque_Nm)) <= 1e-3 + 1e-18
    assert rec.wheel_torque_on_body_Nm[0, 0] == pytest.approx(4e-4, rel=1e-9)
    body = Plant(NANOSAT_A, initial_state(NANOSAT_A, **start))
    rec = simulate(body, _ideal(NANOSAT_A), command, 1.0)
    np.testing.assert_allclose(rec.wheel_torque_on_body_Nm[:, 0], 1e-3, rtol=1e-12)
    assert rec.wheel_motor_torque_Nm[0, 0] == pytest.approx(1.6e-3, rel=1e-9)


def test_generic_torque_actuator_of_sail_b():
    sail = load_vehicle("sail_B")
    plant = Plant(sail, initial_state(sail))
    rec = simulate(plant, _ideal(sail), lambda t, m: np.array([5.0, 0.0, -0.25]), 10.0)
    applied = rec.actuator_torque_Nm
    np.testing.assert_allclose(applied[:, 0], np.minimum(0.1 * np.arange(1, 101), 5.0), rtol=1e-12)
    np.testing.assert_allclose(applied[:, 2], np.maximum(-0.1 * np.arange(1, 101), -0.25), rtol=1e-12)
    np.testing.assert_array_equal(rec.h_w_B_Nms, 0.0)
    impulse = np.sum(applied, axis=0) * 0.1
    # w x J w couples the axes only weakly (|w| ~ 1e-4 rad/s)
    np.testing.assert_allclose(rec.w_B_rad_s[-1], impulse / np.diag(sail.inertia_kgm2), rtol=1e-3, atol=1e-7)
    assert rec.accumulated_torque_Nms[-1] == pytest.approx(np.sum(np.linalg.norm(applied, axis=1)) * 0.1, rel=1e-9)


def test_magnetorquers_clip_the_dipole_and_apply_m_cross_b():
    sail = load_vehicle("sail_A")
    env = SpaceEnvironment.for_vehicle(sail).ideal()
    plant = Plant(sail, initial_state(sail, q=(0.9, 0.1, -0.3, 0.2)))
    rec = simulate(plant, env, lambda t, m: Command(np.zeros(3), np.array([500.0, -20.0, 0.0])), 2.0)
    np.testing.assert_array_equal(rec.magnetorquer_dipole_Am2, np.broadcast_to([100.0, -20.0, 0.0], (20, 3)))
    smp = env.sample(rec.t_s[:-1], rec.r_I_m[:-1])
    b_body = rotate(rec.q[:-1] * [1, -1, -1, -1], smp.field_T)
    np.testing.assert_allclose(rec.magnetorquer_torque_Nm, np.cross([100.0, -20.0, 0.0], b_body), rtol=1e-6)
    assert np.linalg.norm(rec.magnetorquer_torque_Nm[0]) > 1e-4    # ~ 100 A m^2 x 20 uT
    assert rec.accumulated_torque_Nms[-1] > 0


def test_controller_is_called_once_per_cycle_with_orbit_data():
    calls = []

    def controller(t, m):
        calls.append((t, m))
        return np.zeros(3)

    plant = Plant(NANOSAT_A, initial_state(NANOSAT_A, w_B_rad_s=(0.01, 0, 0)))
    simulate(plant, SpaceEnvironment.for_vehicle(NANOSAT_A), controller, 3.0, control_dt_s=0.5, substeps=5)
    assert [c[0] for c in calls] == pytest.approx([0.0, 0.5, 1.0, 1.5, 2.0, 2.5])
    m = calls[3][1]
    assert m.w_B_rad_s[0] == pytest.approx(0.01, rel=1e-3)
    n = np.cross(m.r_I_m, m.v_I_m_s)
    np.testing.assert_allclose(m.w_oi_I_rad_s, n / (m.r_I_m @ m.r_I_m))
    np.testing.assert_allclose(to_dcm(m.q_rtn_to_inertial), rtn_frame(m.r_I_m, m.v_I_m_s), atol=1e-14)
    assert np.linalg.norm(m.field_B_T) > 1e-5 and np.linalg.norm(m.sun_B) == pytest.approx(1.0)
    assert plant.state.t_s == pytest.approx(3.0)


def test_bad_runs_are_refused():
    plant = Plant(NANOSAT_A, initial_state(NANOSAT_A))
    env = SpaceEnvironment.for_vehicle(NANOSAT_A)
    with pytest.raises(ValueError, match="whole number"):
        simulate(plant, env, None, 1.05, control_dt_s=0.1)
    with pytest.raises(ValueError, match="substeps"):
        simulate(plant, env, None, 1.0, substeps=0)
    with pytest.raises(ValueError, match="orbits the earth"):
        simulate(plant, SpaceEnvironment(central_body="sun"), None, 1.0)
    with pytest.raises(ValueError, match="magnetorquers"):
        simulate(plant, env, lambda t, m: Command(np.zeros(3), np.ones(3)), 1.0)
    with pytest.raises(ValueError, match="finite 3-vector"):
        simulate(plant, env, lambda t, m: np.array([np.nan, 0, 0]), 1.0)
    bare = dataclasses.replace(NANOSAT_A, wheels=None)
    with pytest.raises(ValueError, match="no torque actuator"):
        simulate(Plant(bare, initial_state(bare)), env, lambda t, m: np.ones(3) * 1e-4, 1.0)
    with pytest.raises(ValueError, match="momentum limit"):
        Plant(NANOSAT_A, initial_state(NANOSAT_A, h_w_B_Nms=(0.0, 0.0, 0.008)))
    with pytest.raises(ValueError, match="wheel_limit_mode"):
        Plant(NANOSAT_A, initial_state(NANOSAT_A), wheel_limit_mode="motor")


def test_zero_duration_returns_the_initial_state_only():
    state = initial_state(NANOSAT_A, w_B_rad_s=(0.01, 0, 0))
    plant = Plant(NANOSAT_A, state)
    rec = simulate(plant, SpaceEnvironment.for_vehicle(NANOSAT_A), None, 0.0)
    assert rec.t_s.shape == (1,) and rec.torque_command_Nm.shape == (0, 3)
    np.testing.assert_array_equal(rec.q[0], state.q)
    assert rec.disturbance_torques_Nm["drag"].shape == (0, 3)

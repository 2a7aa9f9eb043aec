"""The plant's scalar right-hand side against the vectorised environment models."""

import dataclasses
import math

import numpy as np
import pytest

from pyharness.environment import DisturbanceSwitches, Epoch, SpaceEnvironment, TORQUE_NAMES
from pyharness.environment.orbit import propagate
from pyharness.plant import Plant, initial_state, simulate
from pyharness.vehicles import load_vehicle

EQUINOX = Epoch.from_iso8601("2024-03-20T03:06:00Z")


def _wobble(t, m):
    return 2e-4 * np.array([math.sin(0.3 * t), math.cos(0.2 * t), -math.sin(0.1 * t)])


@pytest.mark.parametrize("name, scale", [("nanosat_A", 2e-4), ("nanosat_B", 2e-4), ("sail_A", 0.02), ("sail_B", 2.0)])
def test_recorded_disturbances_equal_the_vectorised_models(name, scale):
    vehicle = load_vehicle(name)
    env = SpaceEnvironment.for_vehicle(vehicle, epoch=EQUINOX)
    plant = Plant(vehicle, initial_state(vehicle, q=(0.8, 0.2, -0.4, 0.4), w_B_rad_s=(0.01, -0.004, 0.006),
                                         arg_lat_rad=0.7))
    rec = simulate(plant, env, lambda t, m: _wobble(t, m) * scale / 2e-4, 12.0)
    n = rec.t_s.size - 1
    smp = env.sample(rec.t_s[:n], rec.r_I_m[:n])
    expected, _ = env.torques(vehicle, smp, rec.q[:n], rec.r_I_m[:n], rec.v_I_m_s[:n])
    for key in TORQUE_NAMES:
        got = rec.disturbance_torques_Nm[key]
        ref = expected[key]
        size = max(np.max(np.abs(ref)), 1e-30)
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-7 * size, err_msg=key)
    active = {k for k in TORQUE_NAMES if np.max(np.abs(expected[k])) > 0}
    assert active == ({"gravity_gradient", "srp"} if name == "sail_B" else
                      {"gravity_gradient", "drag", "srp"} if name == "sail_A" else set(TORQUE_NAMES))


def test_plant_orbit_matches_the_orbit_propagator():
    """Plant (RK4 at 0.05 s) against `orbit.propagate` (RK4 at 10 s), J2 and drag on, attitude fixed."""
    # centre of pressure at the centre of mass: the cuboid then feels drag but no drag torque
    vehicle = dataclasses.replace(load_vehicle("nanosat_A"), cop_offset_B_m=np.zeros(3))
    env = SpaceEnvironment.for_vehicle(vehicle, epoch=EQUINOX,
                                       switches=DisturbanceSwitches(gravity_gradient=False, magnetic=False, srp=False))
    state = initial_state(vehicle, q=(0.6, 0.0, 0.8, 0.0), arg_lat_rad=1.0)
    rec = simulate(Plant(vehicle, state), env, None, 600.0, control_dt_s=1.0, substeps=20)
    np.testing.assert_allclose(rec.q, np.broadcast_to(state.q, rec.q.shape), atol=1e-12)
    times = np.linspace(0.0, 600.0, 7)
    ref = propagate(state.r_I_m, state.v_I_m_s, times,
                    lambda t, r, v: env.orbit_acceleration(vehicle, t, r, v, state.q), 10.0)
    np.testing.assert_allclose(rec.r_I_m[::100], ref.r_m, rtol=0, atol=1e-3)
    np.testing.assert_allclose(rec.v_I_m_s[::100], ref.v_m_s, rtol=0, atol=1e-6)
    # drag really acts: without it the orbit differs by more than the tolerance above
    ideal = propagate(state.r_I_m, state.v_I_m_s, times,
                      lambda t, r, v: env.gravity_acceleration(r), 10.0)
    assert np.linalg.norm(ideal.r_m[-1] - ref.r_m[-1]) > 1e-2


def test_srp_switches_off_in_eclipse_inside_the_loop():
    vehicle = load_vehicle("nanosat_A")
    env = SpaceEnvironment.for_vehicle(vehicle, epoch=EQUINOX)
    # equatorial 600 km orbit at the equinox: shadow entry near argument of latitude 113.9 deg
    state = initial_state(vehicle, q=(0.9, 0.3, 0.2, 0.1), inclination_rad=0.0, arg_lat_rad=math.radians(113.0))
    rec = simulate(Plant(vehicle, state), env, None, 40.0)
    srp = np.linalg.norm(rec.disturbance_torques_Nm["srp"], axis=1)
    assert rec.eclipse[0] == False and rec.eclipse[-1] == True   # noqa: E712 (numpy bools)
    assert np.all(srp[rec.eclipse] == 0.0)
    assert np.all(srp[~rec.eclipse] > 0.0)
    entry_s = rec.t_s[np.argmax(rec.eclipse)]
    period = 2 * math.pi * math.sqrt(np.linalg.norm(state.r_I_m) ** 3 / env.mu_m3_s2)
    expected = (math.radians(180.0) - math.asin(6378137.0 / np.linalg.norm(state.r_I_m)) - math.radians(113.0)) \
        / (2 * math.pi) * period
    assert entry_s == pytest.approx(expected, abs=0.5)


def test_ideal_environment_has_no_disturbance():
    vehicle = load_vehicle("nanosat_A")
    env = SpaceEnvironment.for_vehicle(vehicle, epoch=EQUINOX).ideal()
    rec = simulate(Plant(vehicle, initial_state(vehicle, w_B_rad_s=(0.0, 0.01, 0.0))), env, None, 5.0)
    for key in TORQUE_NAMES:
        np.testing.assert_array_equal(rec.disturbance_torques_Nm[key], 0.0)


def test_all_disturbances_change_the_attitude_but_not_much():
    vehicle = load_vehicle("nanosat_A")
    state = initial_state(vehicle, q=(0.8, 0.2, -0.4, 0.4))
    env = SpaceEnvironment.for_vehicle(vehicle, epoch=EQUINOX)
    rec = simulate(Plant(vehicle, state), env, None, 60.0)
    total = sum(rec.disturbance_torques_Nm[k] for k in TORQUE_NAMES)
    impulse = np.sum(total, axis=0) * 0.1                       # body axes, attitude nearly fixed
    dw = rec.w_B_rad_s[-1] - rec.w_B_rad_s[0]
    np.testing.assert_allclose(dw, impulse / np.diag(vehicle.inertia_kgm2), rtol=2e-2, atol=1e-9)
    assert 1e-7 < np.linalg.norm(dw) < 1e-3

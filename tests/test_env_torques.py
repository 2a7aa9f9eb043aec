"""Disturbance torques: gravity gradient, residual dipole, drag and SRP per face, ideal sail."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from pyharness.environment import DisturbanceSwitches, SpaceEnvironment
from pyharness.environment.constants import (
    ASTRONOMICAL_UNIT_M,
    EARTH_EQUATORIAL_RADIUS_M,
    EARTH_ROTATION_RATE_RAD_S,
    MU_EARTH_M3_S2,
    MU_SUN_M3_S2,
    SOLAR_CONSTANT_W_M2,
    SPEED_OF_LIGHT_M_S,
)
from pyharness.environment.epoch import Epoch
from pyharness.environment.orbit import circular_orbit
from pyharness.environment.torques import (
    FlatFaces,
    drag_force_and_torque,
    flux_force_and_torque,
    gravity_gradient_torque,
    ideal_sail_force_and_torque,
    magnetic_dipole_torque,
)
from pyharness.reference.quat import to_dcm
from pyharness.vehicles import load_vehicle

EQUINOX = Epoch.from_iso8601("2024-03-20T03:06:00Z")
A_600 = EARTH_EQUATORIAL_RADIUS_M + 600e3
NANOSAT = load_vehicle("nanosat_B")


def _z_rotation(deg):
    h = math.radians(deg) / 2
    return np.array([math.cos(h), 0.0, 0.0, math.sin(h)])


# ---------------------------------------------------------------- gravity gradient

@pytest.mark.parametrize("axis", list(np.eye(3)) + list(-np.eye(3)))
def test_gravity_gradient_zero_on_principal_axes(axis):
    n = gravity_gradient_torque(A_600 * axis, NANOSAT.inertia_kgm2, MU_EARTH_M3_S2)
    np.testing.assert_array_equal(n, np.zeros(3))


def test_gravity_gradient_hand_computed_45_deg():
    # r at 45 deg between body x and y: N = 3 mu / r^3 (J2 - J1) / 2 along z
    r_b = A_600 * np.array([1, 1, 0]) / math.sqrt(2)
    j1, j2, _ = np.diag(NANOSAT.inertia_kgm2)
    expected = 3 * MU_EARTH_M3_S2 / A_600**3 * (j2 - j1) / 2
    n = gravity_gradient_torque(r_b, NANOSAT.inertia_kgm2, MU_EARTH_M3_S2)
    np.testing.assert_allclose(n, [0, 0, expected], rtol=1e-14, atol=1e-25)
    assert expected == pytest.approx(6.95e-8, rel=1e-2)


quats = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 0.1)


@settings(max_examples=40, deadline=None)
@given(quats)
def test_gravity_gradient_through_the_environment_matches_formula(q):
    q = np.array(q) / np.linalg.norm(q)
    env = SpaceEnvironment(epoch=EQUINOX)
    o = circular_orbit(A_600, 0.9, 0.2, 1.3)
    torques, _ = env.torques(NANOSAT, env.sample(0.0, o.r_m), q, o.r_m, o.v_m_s)
    r_b = to_dcm(q).T @ o.r_m
    expected = 3 * MU_EARTH_M3_S2 / A_600**5 * np.cross(r_b, NANOSAT.inertia_kgm2 @ r_b)
    np.testing.assert_allclose(torques["gravity_gradient"], expected, rtol=1e-10, atol=1e-22)


def test_gravity_gradient_around_the_sun_uses_mu_sun():
    sail = load_vehicle("sail_B")
    env = SpaceEnvironment.for_vehicle(sail)
    r = 0.24 * ASTRONOMICAL_UNIT_M * np.array([1, 1, 0]) / math.sqrt(2)
    torques, _ = env.torques(sail, env.sample(0.0, r), np.array([1.0, 0, 0, 0]), r, np.zeros(3))
    j1, j2, _ = np.diag(sail.inertia_kgm2)
    assert torques["gravity_gradient"][2] == pytest.approx(3 * MU_SUN_M3_S2 / np.linalg.norm(r) ** 3 * (j2 - j1) / 2)


# ---------------------------------------------------------------- magnetic

def test_residual_dipole_torque_hand_computed():
    b = np.array([2e-5, 0.0, 0.0])
    np.testing.assert_allclose(magnetic_dipole_torque(NANOSAT.residual_dipole_B_Am2, b), [0, 0.01 * 2e-5, 0])


# ---------------------------------------------------------------- drag

def _equatorial_case(q):
    env = SpaceEnvironment(epoch=EQUINOX, switches=DisturbanceSwitches(srp=False))
    o = circular_orbit(A_600, 0.0)          # r = +X, v = +Y
    torques, force = env.torques(NANOSAT, env.sample(0.0, o.r_m), q, o.r_m, o.v_m_s)
    v_rel = math.sqrt(MU_EARTH_M3_S2 / A_600) - EARTH_ROTATION_RATE_RAD_S * A_600
    p_drag = 0.5 * 1.454e-13 * v_rel**2 * 3.0
    return torques, force, p_drag


def test_drag_torque_hand_computed_identity_attitude():
    # body = inertial; air comes from +y onto the +y face (0.034 m^2); F = -p A y
    # torque = r_mp x F = 0.02 x x (-p A y) = -0.02 p A z
    torques, force, p = _equatorial_case(np.array([1.0, 0, 0, 0]))
    assert p == pytest.approx(0.5 * 1.454e-13 * 7049.1**2 * 3, rel=1e-4)
    np.testing.assert_allclose(force, [0, -p * 0.034, 0], rtol=1e-12, atol=1e-22)
    np.testing.assert_allclose(torques["drag"], [0, 0, -0.02 * p * 0.034], rtol=1e-12, atol=1e-22)
    assert torques["drag"][2] == pytest.approx(-7.37e-9, rel=1e-2)


def test_drag_torque_hand_computed_rotated_30_deg():
    # body x turned 30 deg towards +y: the air (along -y inertial) hits +x (cos 60) and +y (cos 30)
    torques, force, p = _equatorial_case(_z_rotation(30.0))
    d = np.array([-0.5, -math.sqrt(3) / 2, 0.0])          # flow direction in body axes
    exposed = 0.01 * 0.5 + 0.034 * math.sqrt(3) / 2
    np.testing.assert_allclose(force, p * exposed * d, rtol=1e-12)
    np.testing.assert_allclose(torques["drag"], [0, 0, 0.02 * p * exposed * d[1]], rtol=1e-12, atol=1e-24)
    assert torques["drag"][2] < 0


# ---------------------------------------------------------------- SRP

def test_srp_torque_hand_computed_rotated_30_deg():
    # Sun along +X at the equinox, spacecraft on the sunlit side; Sun->spacecraft is -x_I,
    # in body axes (-cos 30, sin 30, 0): lit faces +x (cos 30) and -y (sin 30)
    env = SpaceEnvironment(epoch=EQUINOX)
    o = circular_orbit(A_600, 0.0)
    smp = env.sample(0.0, o.r_m)
    assert not smp.eclipse
    torques, _ = env.torques(NANOSAT, smp, _z_rotation(30.0), o.r_m, o.v_m_s)
    p = 1.6 * SOLAR_CONSTANT_W_M2 / SPEED_OF_LIGHT_M_S * (ASTRONOMICAL_UNIT_M / smp.sun_distance_m) ** 2
    c, s = math.sqrt(3) / 2, 0.5
    exposed = 0.01 * c + 0.034 * s
    f_y = p * exposed * s
    np.testing.assert_allclose(torques["srp"], [0, 0, 0.02 * f_y], rtol=1e-3, atol=1e-3 * 0.02 * f_y)
    assert torques["srp"][2] == pytest.approx(1.89e-9, rel=1e-2)


def test_no_srp_in_eclipse():
    env = SpaceEnvironment(epoch=EQUINOX)
    o = circular_orbit(A_600, 0.0, 0.0, math.pi)   # on -X, behind the Earth
    smp = env.sample(0.0, o.r_m)
    assert bool(smp.eclipse)
    for vehicle in (NANOSAT, load_vehicle("sail_A")):
        torques, force = env.torques(vehicle, smp, _z_rotation(30.0), o.r_m, o.v_m_s)
        np.testing.assert_array_equal(torques["srp"], 0.0)
    _, force_off = env.ideal().torques(NANOSAT, smp, _z_rotation(30.0), o.r_m, o.v_m_s)
    np.testing.assert_array_equal(force_off, 0.0)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-1, 1), min_size=3, max_size=3).filter(lambda v: np.linalg.norm(v) > 0.1))
def test_cuboid_face_torques_sum_to_offset_cross_total_force(d):
    d = np.array(d) / np.linalg.norm(d)
    f, n = flux_force_and_torque(d, 2.0e-6, NANOSAT.faces, NANOSAT.cop_offset_B_m)
    np.testing.assert_allclose(n, np.cross(NANOSAT.cop_offset_B_m, f), atol=1e-20)
    # exposed projected area of a box: sum of A_i |d_i|
    assert np.linalg.norm(f) == pytest.approx(2.0e-6 * (0.01 * abs(d[0]) + 0.034 * (abs(d[1]) + abs(d[2]))))
    assert f @ d > 0   # pushes along the flux


def test_off_centre_face_makes_its_own_torque():
    plate = FlatFaces(np.array([[1.0, 0, 0]]), np.array([2.0]), np.array([[0.0, 0.5, 0.0]]))
    f, n = flux_force_and_torque(np.array([-1.0, 0, 0]), 1.0, plate, np.zeros(3))
    np.testing.assert_allclose(f, [-2, 0, 0])
    np.testing.assert_allclose(n, np.cross([0, 0.5, 0], [-2, 0, 0]))


def test_drag_opposes_relative_velocity_vectorised():
    v = np.array([[7000.0, 0, 0], [0, -7000.0, 0], [0, 0, 0]])
    f, _ = drag_force_and_torque(v, 1e-12, 2.2, NANOSAT.faces, NANOSAT.cop_offset_B_m)
    assert f[0, 0] < 0 and f[1, 1] > 0
    np.testing.assert_array_equal(f[2], 0.0)


# ---------------------------------------------------------------- ideal sail

def test_ideal_sail_b_force_and_torque_match_the_thesis_actuator_study():
    sail = load_vehicle("sail_B")
    d = np.array([1.0, 0, 0])   # sunlight along the sail normal
    f, n = ideal_sail_force_and_torque(d, 0.24 * ASTRONOMICAL_UNIT_M, sail.sail_characteristic_acceleration_m_s2,
                                       sail.mass_kg, sail.sail_normal_B, sail.cop_offset_B_m)
    assert f[0] == pytest.approx(2.43, rel=5e-3)            # thesis: max F1 SRP 2.43 N
    assert abs(n[1]) == pytest.approx(0.61, rel=2e-2)      # thesis: max SRP disturbance 0.61 N m
    np.testing.assert_allclose(n, np.cross(sail.cop_offset_B_m, f))


def test_ideal_sail_a_force_and_cosine_squared_law():
    sail = load_vehicle("sail_A")
    args = (ASTRONOMICAL_UNIT_M, sail.sail_characteristic_acceleration_m_s2, sail.mass_kg, sail.sail_normal_B,
            sail.cop_offset_B_m)
    f0, n0 = ideal_sail_force_and_torque(np.array([1.0, 0, 0]), *args)
    assert f0[0] == pytest.approx(9.351e-3, rel=1e-3)       # thesis: 9.351e-3 N
    assert abs(n0[2]) == pytest.approx(6.64e-4, rel=1e-2)  # thesis: 6.64e-4 N m
    tilted = np.array([math.cos(math.pi / 3), math.sin(math.pi / 3), 0])
    f60, _ = ideal_sail_force_and_torque(tilted, *args)
    np.testing.assert_allclose(f60, [f0[0] / 4, 0, 0], rtol=1e-12)
    back, _ = ideal_sail_force_and_torque(-tilted, *args)    # lit from behind: still pushed away from the Sun
    np.testing.assert_allclose(back, -f60, rtol=1e-12)
    _, n_dark = ideal_sail_force_and_torque(tilted, *args, in_shadow=True)
    np.testing.assert_array_equal(n_dark, 0.0)

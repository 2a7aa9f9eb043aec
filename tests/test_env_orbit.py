"""Orbit model: circular initial states, J2 nodal regression, RTN frame and its rate."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from pyharness.environment.constants import EARTH_EQUATORIAL_RADIUS_M, MU_EARTH_M3_S2, MU_SUN_M3_S2
from pyharness.environment.orbit import (
    circular_orbit,
    dcm_to_quaternion,
    inclination,
    j2_acceleration,
    j2_nodal_regression_rate,
    propagate,
    right_ascension_of_ascending_node,
    rtn_frame,
    rtn_quaternion,
    rtn_rate,
    two_body_acceleration,
)
from pyharness.reference.quat import to_dcm

A_600 = EARTH_EQUATORIAL_RADIUS_M + 600e3


def _period(a, mu=MU_EARTH_M3_S2):
    return 2.0 * math.pi * math.sqrt(a**3 / mu)


@pytest.mark.parametrize("inc_deg, raan_deg, u_deg", [(98, 0, 0), (51.6, 120, 45), (0, 0, 200), (180, 30, 10)])
def test_circular_orbit_elements(inc_deg, raan_deg, u_deg):
    o = circular_orbit(A_600, math.radians(inc_deg), math.radians(raan_deg), math.radians(u_deg))
    assert np.linalg.norm(o.r_m) == pytest.approx(A_600, rel=1e-14)
    assert np.linalg.norm(o.v_m_s) == pytest.approx(math.sqrt(MU_EARTH_M3_S2 / A_600), rel=1e-14)
    assert abs(o.r_m @ o.v_m_s) < 1e-6 * A_600
    assert math.degrees(inclination(o.r_m, o.v_m_s)) == pytest.approx(inc_deg, abs=1e-9)
    if 0 < inc_deg < 180:
        assert math.degrees(right_ascension_of_ascending_node(o.r_m, o.v_m_s)) % 360 == pytest.approx(raan_deg, abs=1e-9)


def test_start_on_vernal_equinox_direction():
    o = circular_orbit(A_600, math.radians(98.0))
    np.testing.assert_allclose(o.r_m, [A_600, 0, 0])
    assert o.v_m_s[1] < 0 and o.v_m_s[2] > 0  # 98 deg: slightly retrograde, going north


def test_two_body_energy_conserved_by_propagator():
    o = circular_orbit(A_600, 0.3, 0.0, 0.0)
    times = np.linspace(0.0, _period(A_600), 60)
    s = propagate(o.r_m, o.v_m_s, times, lambda t, r, v: two_body_acceleration(r), 10.0)
    energy = 0.5 * np.sum(s.v_m_s**2, axis=1) - MU_EARTH_M3_S2 / np.linalg.norm(s.r_m, axis=1)
    assert np.max(np.abs(energy / energy[0] - 1.0)) < 1e-10
    np.testing.assert_allclose(s.r_m[-1], o.r_m, atol=5e-2)  # back where it started after one period


def test_j2_acceleration_matches_gradient_of_potential():
    r = np.array([4.1e6, -3.3e6, 4.4e6])
    mu, j2, re = MU_EARTH_M3_S2, 1.08262668e-3, EARTH_EQUATORIAL_RADIUS_M

    def potential(p):  # V with a = +grad V; V_J2 = -mu J2 R^2 / r^3 P2(sin lat)
        n = np.linalg.norm(p)
        return -mu * j2 * re**2 / (2 * n**3) * (3 * (p[2] / n) ** 2 - 1)

    h = 1.0
    grad = np.array([(potential(r + h * e) - potential(r - h * e)) / (2 * h) for e in np.eye(3)])
    np.testing.assert_allclose(j2_acceleration(r), grad, rtol=1e-7)


def test_j2_nodal_regression_at_600km_98deg_within_1_percent():
    inc = math.radians(98.0)
    o = circular_orbit(A_600, inc, 0.3, 0.0)
    n_orbits = 10
    times = np.linspace(0.0, n_orbits * _period(A_600), n_orbits * 40 + 1)
    s = propagate(o.r_m, o.v_m_s, times, lambda t, r, v: two_body_acceleration(r) + j2_acceleration(r), 20.0)
    raan = np.unwrap(right_ascension_of_ascending_node(s.r_m, s.v_m_s))
    measured = np.polyfit(times, raan, 1)[0]
    analytic = j2_nodal_regression_rate(A_600, 0.0, inc)
    assert analytic > 0  # retrograde: the node advances (about 1 deg/day, near sun-synchronous)
    assert math.degrees(analytic) * 86400 == pytest.approx(1.012, abs=0.01)
    assert measured == pytest.approx(analytic, rel=0.01)


def test_rtn_frame_axes():
    o = circular_orbit(A_600, 1.0, 0.5, 2.0)
    c = rtn_frame(o.r_m, o.v_m_s)
    np.testing.assert_allclose(c.T @ c, np.eye(3), atol=1e-15)
    assert np.linalg.det(c) == pytest.approx(1.0)
    np.testing.assert_allclose(c[:, 0], o.r_m / A_600, atol=1e-15)
    np.testing.assert_allclose(c[:, 1], o.v_m_s / np.linalg.norm(o.v_m_s), atol=1e-12)  # circular: T along v
    np.testing.assert_allclose(to_dcm(rtn_quaternion(o.r_m, o.v_m_s)), c, atol=1e-15)


def test_rtn_rate_is_the_frame_derivative():
    """dC/dt = [w_oi x] C, checked by central differences along a J2-perturbed orbit."""
    o = circular_orbit(A_600, 1.2, 0.4, 0.1)
    h = 0.5
    times = np.array([0.0, 100.0 - h, 100.0, 100.0 + h])
    acc = lambda t, r, v: two_body_acceleration(r) + j2_acceleration(r)
    s = propagate(o.r_m, o.v_m_s, times, acc, 0.25)
    c_minus, c_mid, c_plus = (rtn_frame(s.r_m[k], s.v_m_s[k]) for k in (1, 2, 3))
    dc = (c_plus - c_minus) / (2 * h)
    skew = dc @ c_mid.T
    w_fd = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
    w = rtn_rate(s.r_m[2], s.v_m_s[2], j2_acceleration(s.r_m[2]))
    np.testing.assert_allclose(w_fd, w, rtol=1e-6, atol=1e-12)
    assert np.linalg.norm(w) == pytest.approx(2 * math.pi / _period(A_600), rel=2e-3)


def test_heliocentric_circular_speed():
    r = 0.24 * 1.495978707e11
    o = circular_orbit(r, 0.0, mu_m3_s2=MU_SUN_M3_S2)
    assert np.linalg.norm(o.v_m_s) == pytest.approx(math.sqrt(MU_SUN_M3_S2 / r))


quats = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 0.1)


@settings(max_examples=60, deadline=None)
@given(quats)
def test_dcm_to_quaternion_round_trip(q):
    q = np.array(q) / np.linalg.norm(q)
    back = dcm_to_quaternion(to_dcm(q))
    assert min(np.linalg.norm(back - q), np.linalg.norm(back + q)) < 1e-12

"""Geomagnetic field: the tilted dipole of eq 4.7 and the IGRF option."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from pyharness.environment.constants import EARTH_DIPOLE_STRENGTH_WB_M, EARTH_EQUATORIAL_RADIUS_M, MU_EARTH_M3_S2
from pyharness.environment.earth_rotation import earth_fixed_to_inertial, greenwich_mean_sidereal_time_rad
from pyharness.environment.epoch import Epoch
from pyharness.environment.magnetic import (
    IgrfField,
    TiltedDipoleField,
    dipole_field,
    dipole_field_geomagnetic_eq47,
    geomagnetic_frame_earth_fixed,
    igrf_dipole_strength_Wb_m,
    north_geomagnetic_pole_earth_fixed,
)
from pyharness.environment.orbit import circular_orbit, propagate, two_body_acceleration

EPOCH = Epoch.from_iso8601("2024-03-20T03:06:00Z")
R_REF = 6_371_200.0
B0 = EARTH_DIPOLE_STRENGTH_WB_M / R_REF**3


def _pole_inertial(t_s):
    return earth_fixed_to_inertial(north_geomagnetic_pole_earth_fixed(EPOCH.decimal_year(t_s)),
                                   greenwich_mean_sidereal_time_rad(EPOCH.julian_date(t_s)))


@pytest.mark.parametrize("altitude_km", [0.0, 600.0, 35786.0])
def test_dipole_magnitude_at_magnetic_equator_and_pole(altitude_km):
    jd = EPOCH.julian_date(1234.0)
    pole = _pole_inertial(1234.0)
    r = R_REF + altitude_km * 1e3
    equator_dir = np.cross(pole, [0.3, -0.2, 0.9])
    equator_dir /= np.linalg.norm(equator_dir)
    field = TiltedDipoleField()
    b_eq = field.field_T(r * equator_dir, jd)
    b_north = field.field_T(r * pole, jd)
    b_south = field.field_T(-r * pole, jd)
    expected = B0 * (R_REF / r) ** 3
    assert np.linalg.norm(b_eq) == pytest.approx(expected, rel=1e-12)
    assert np.linalg.norm(b_north) == pytest.approx(2 * expected, rel=1e-12)
    assert np.linalg.norm(b_south) == pytest.approx(2 * expected, rel=1e-12)
    # directions: northwards (towards the pole) on the equator, into the Earth at the north pole
    np.testing.assert_allclose(b_eq / np.linalg.norm(b_eq), pole, atol=1e-12)
    np.testing.assert_allclose(b_north / np.linalg.norm(b_north), -pole, atol=1e-12)
    np.testing.assert_allclose(b_south / np.linalg.norm(b_south), -pole, atol=1e-12)


def test_surface_equatorial_field_is_about_30_microtesla():
    assert B0 == pytest.approx(3.08e-5, rel=1e-2)


def test_north_geomagnetic_pole_2020():
    p = north_geomagnetic_pole_earth_fixed(2020.0)
    assert math.degrees(math.asin(p[2])) == pytest.approx(80.6, abs=0.1)
    assert math.degrees(math.atan2(p[1], p[0])) == pytest.approx(-72.7, abs=0.1)


vectors = st.lists(st.floats(-3e7, 3e7), min_size=3, max_size=3).filter(lambda v: np.linalg.norm(v) > 6.4e6)


@settings(max_examples=50, deadline=None)
@given(vectors)
def test_vector_form_equals_eq_4_7_in_the_geomagnetic_frame(r_F):
    r_F = np.array(r_F)
    frame = geomagnetic_frame_earth_fixed(2024.2)      # columns: geomagnetic axes in ECEF
    r_M = frame.T @ r_F
    b_printed = frame @ dipole_field_geomagnetic_eq47(r_M)
    b_vector = dipole_field(r_F, frame[:, 2])
    np.testing.assert_allclose(b_vector, b_printed, rtol=1e-10, atol=1e-22)


def _orbit_samples(count=120):
    a = EARTH_EQUATORIAL_RADIUS_M + 600e3
    period = 2 * math.pi * math.sqrt(a**3 / MU_EARTH_M3_S2)
    times = np.linspace(0.0, period, count)
    o = circular_orbit(a, math.radians(98.0), 0.0, 0.0)
    s = propagate(o.r_m, o.v_m_s, times, lambda t, r, v: two_body_acceleration(r), 30.0)
    return s.r_m, EPOCH.julian_date(times)


def test_igrf_degree_one_equals_the_tilted_dipole():
    pytest.importorskip("ppigrf")
    r, jd = _orbit_samples(40)
    igrf_dipole = IgrfField(max_degree=1).field_T(r, jd[0])
    ours = TiltedDipoleField(igrf_dipole_strength_Wb_m(EPOCH.decimal_year())).field_T(r, jd[0])
    np.testing.assert_allclose(ours, igrf_dipole, rtol=0, atol=2e-5 * np.max(np.abs(igrf_dipole)))


def test_igrf_against_thesis_dipole_along_a_600km_polar_orbit():
    pytest.importorskip("ppigrf")
    r, jd = _orbit_samples()
    b_dipole = TiltedDipoleField().field_T(r, jd)
    b_igrf = IgrfField().field_T(r, jd)
    n_d = np.linalg.norm(b_dipole, axis=1)
    n_i = np.linalg.norm(b_igrf, axis=1)
    angle = np.degrees(np.arccos(np.clip(np.sum(b_dipole * b_igrf, axis=1) / n_d / n_i, -1, 1)))
    ratio = n_d / n_i
    # measured (2024-03-20): mean 8.4 deg, max 16 deg, |B| ratio 0.78..1.57 (South Atlantic Anomaly)
    assert angle.mean() < 12.0
    assert angle.max() < 25.0
    assert 0.65 < ratio.min() and ratio.max() < 1.75
    assert np.sqrt(np.mean(np.sum((b_dipole - b_igrf) ** 2, 1)) / np.mean(n_i**2)) < 0.35

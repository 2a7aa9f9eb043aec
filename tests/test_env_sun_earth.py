"""Solar ephemeris, Earth shadow, Earth rotation, epochs and geodetic coordinates."""

import math

import numpy as np
import pytest

from pyharness.environment.constants import ASTRONOMICAL_UNIT_M, EARTH_EQUATORIAL_RADIUS_M, EARTH_FLATTENING
from pyharness.environment.earth_rotation import (
    corotating_air_velocity,
    earth_fixed_to_inertial,
    geodetic_from_earth_fixed,
    greenwich_mean_sidereal_time_rad,
    inertial_to_earth_fixed,
    rotation_about_z,
)
from pyharness.environment.epoch import Epoch
from pyharness.environment.sun import in_cylindrical_shadow, sun_position_m


def _angle_deg(a, b):
    return math.degrees(math.acos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1, 1)))


def _sun(iso):
    return sun_position_m(Epoch.from_iso8601(iso).julian_date_utc)


def test_sun_along_plus_x_at_the_march_equinox():
    # March equinox 2024: 2024-03-20 03:06 UTC
    s = _sun("2024-03-20T03:06:00Z")
    assert _angle_deg(s, np.array([1.0, 0.0, 0.0])) < 0.1
    assert _angle_deg(s, np.array([1.0, 0.0, 0.0])) < 0.01  # the ephemeris is good to ~0.01 deg


@pytest.mark.parametrize("iso, ra_deg, dec_deg", [
    ("2024-06-20T20:51:00Z", 90.0, 23.436),     # June solstice
    ("2024-09-22T12:44:00Z", 180.0, 0.0),       # September equinox
    ("2024-12-21T09:21:00Z", 270.0, -23.436),   # December solstice
])
def test_sun_at_solstices_and_equinoxes(iso, ra_deg, dec_deg):
    s = _sun(iso)
    ra = math.degrees(math.atan2(s[1], s[0])) % 360
    dec = math.degrees(math.asin(s[2] / np.linalg.norm(s)))
    assert ra == pytest.approx(ra_deg, abs=0.01)
    assert dec == pytest.approx(dec_deg, abs=0.01)


def test_sun_distance_at_perihelion_and_aphelion():
    assert np.linalg.norm(_sun("2024-01-03T00:39:00Z")) / ASTRONOMICAL_UNIT_M == pytest.approx(0.98331, abs=2e-5)
    assert np.linalg.norm(_sun("2024-07-05T05:06:00Z")) / ASTRONOMICAL_UNIT_M == pytest.approx(1.01671, abs=2e-5)


def test_cylindrical_shadow():
    sun = np.array([ASTRONOMICAL_UNIT_M, 0.0, 0.0])
    r = EARTH_EQUATORIAL_RADIUS_M + 600e3
    points = np.array([
        [-r, 0, 0],                                  # behind the Earth: shadow
        [r, 0, 0],                                   # sub-solar side: lit
        [0, r, 0],                                   # terminator: lit
        [-r, 0.99 * EARTH_EQUATORIAL_RADIUS_M, 0],   # behind, just inside the cylinder
        [-r, 0, 1.01 * EARTH_EQUATORIAL_RADIUS_M],   # behind, just outside the cylinder
    ])
    np.testing.assert_array_equal(in_cylindrical_shadow(points, sun), [True, False, False, True, False])


def test_epoch_parsing_and_julian_dates():
    assert Epoch.from_iso8601("2000-01-01T12:00:00Z").julian_date_utc == pytest.approx(2451545.0, abs=1e-9)
    assert Epoch.from_iso8601("2000-01-01T12:00:00").julian_date_utc == pytest.approx(2451545.0, abs=1e-9)
    assert Epoch.from_iso8601("2000-01-01T13:00:00+01:00").julian_date_utc == pytest.approx(2451545.0, abs=1e-9)
    e = Epoch.from_iso8601("2024-03-20T03:06:00Z")
    assert e.julian_date(86400.0) == pytest.approx(e.julian_date_utc + 1.0)
    assert e.isoformat() == "2024-03-20T03:06:00Z"
    with pytest.raises(ValueError):
        Epoch.from_iso8601("20th of March")


def test_gmst_reference_values():
    # J2000.0: 280.46061837 deg; Vallado Example 3-5 (1992-08-20 12:14 UT1): 152.578787810 deg
    assert math.degrees(greenwich_mean_sidereal_time_rad(2451545.0)) == pytest.approx(280.46061837, abs=1e-7)
    jd = Epoch.from_iso8601("1992-08-20T12:14:00Z").julian_date_utc
    assert math.degrees(greenwich_mean_sidereal_time_rad(jd)) == pytest.approx(152.578787810, abs=1e-6)


def test_earth_fixed_rotation_round_trip_and_matrix():
    v = np.array([[1.0, 2.0, 3.0], [-4.0, 0.5, 2.0]])
    a = np.array([0.3, 2.0])
    f = inertial_to_earth_fixed(v, a)
    np.testing.assert_allclose(earth_fixed_to_inertial(f, a), v, atol=1e-14)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", rotation_about_z(a), f), v, atol=1e-14)
    assert f[0, 2] == 3.0


def test_corotating_air_velocity():
    r = np.array([7e6, 1e6, 2e6])
    np.testing.assert_allclose(corotating_air_velocity(r), np.cross([0, 0, 7.292115e-5], r))


@pytest.mark.parametrize("lat_deg, lon_deg, h_m", [(0, 0, 600e3), (45, -70, 400e3), (-89.9, 10, 0.0), (90, 0, 550e3)])
def test_geodetic_round_trip(lat_deg, lon_deg, h_m):
    a, f = EARTH_EQUATORIAL_RADIUS_M, EARTH_FLATTENING
    e2 = f * (2 - f)
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    n = a / math.sqrt(1 - e2 * math.sin(lat) ** 2)
    r = np.array([(n + h_m) * math.cos(lat) * math.cos(lon), (n + h_m) * math.cos(lat) * math.sin(lon),
                  (n * (1 - e2) + h_m) * math.sin(lat)])
    glat, glon, gh = geodetic_from_earth_fixed(r)
    assert math.degrees(glat) == pytest.approx(lat_deg, abs=1e-9)
    if abs(lat_deg) < 90:
        assert math.degrees(glon) == pytest.approx(lon_deg, abs=1e-9)
    assert gh == pytest.approx(h_m, abs=1e-3)

"""Exponential atmosphere (Vallado Table 8-4) and the NRLMSIS option."""

import math

import numpy as np
import pytest

from pyharness.environment.atmosphere import (
    EXPONENTIAL_ATMOSPHERE_TABLE,
    ExponentialAtmosphere,
    MsisAtmosphere,
    exponential_density_kg_m3,
)
from pyharness.environment.epoch import Epoch


def test_table_values_at_band_bases():
    for base_km, rho0, _ in EXPONENTIAL_ATMOSPHERE_TABLE:
        assert exponential_density_kg_m3(base_km * 1e3) == pytest.approx(rho0, rel=1e-12)


def test_density_inside_a_band():
    assert exponential_density_kg_m3(650e3) == pytest.approx(1.454e-13 * math.exp(-50 / 71.835), rel=1e-12)
    assert exponential_density_kg_m3(300e3) == pytest.approx(2.418e-11)


def test_density_decreases_with_altitude_and_is_nearly_continuous():
    h = np.linspace(0.0, 1500e3, 3001)
    rho = exponential_density_kg_m3(h)
    assert np.all(np.diff(rho) < 0)
    for (b0, r0, s0), (b1, r1, _) in zip(EXPONENTIAL_ATMOSPHERE_TABLE, EXPONENTIAL_ATMOSPHERE_TABLE[1:]):
        end_of_band = r0 * math.exp(-(b1 - b0) / s0)
        assert end_of_band / r1 == pytest.approx(1.0, abs=0.3)  # the table's bands join within 30 %


def test_below_ground_is_sea_level():
    assert exponential_density_kg_m3(-10.0) == pytest.approx(1.225)


def test_model_interface_ignores_position_and_time():
    m = ExponentialAtmosphere()
    out = m.density_kg_m3(np.array([0.1, 1.0]), np.array([0.0, 2.0]), np.array([600e3, 600e3]), 2460000.5)
    np.testing.assert_allclose(out, [1.454e-13, 1.454e-13])


def test_msis_against_the_table_at_600km():
    pytest.importorskip("pymsis")
    jd = Epoch.from_iso8601("2024-03-20T03:06:00Z").julian_date_utc
    lat = np.radians(np.linspace(-80, 80, 9))
    lon = np.radians(np.linspace(-180, 160, 9))
    h = np.full(9, 600e3)
    moderate = MsisAtmosphere().density_kg_m3(lat, lon, h, jd)
    quiet = MsisAtmosphere(70.0, 70.0, 4.0).density_kg_m3(lat, lon, h, jd)
    active = MsisAtmosphere(250.0, 250.0, 30.0).density_kg_m3(lat, lon, h, jd)
    geometric_mean = float(np.exp(np.mean(np.log(moderate / 1.454e-13))))
    assert 1 / 3 < geometric_mean < 3        # measured 1.5 along a 600 km polar orbit
    assert np.all(quiet < moderate) and np.all(moderate < active)
    assert moderate.max() / moderate.min() > 1.5   # day/night and latitude structure
    assert moderate.shape == (9,)

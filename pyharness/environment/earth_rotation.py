"""Earth rotation, the Earth-fixed frame and geodetic coordinates.

The inertial frame is the geocentric equatorial frame of thesis Section 4.1.1: X towards
the vernal equinox, Z to the North pole (equator and equinox of date, precession and
nutation ignored). The Earth-fixed frame (ECEF) is that frame turned about Z by the
Greenwich mean sidereal time, which is the angle from the equinox of date, consistent with
the solar ephemeris in `sun.py`. Polar motion is ignored.
"""

from __future__ import annotations

import numpy as np

from pyharness.environment.constants import (
    EARTH_EQUATORIAL_RADIUS_M,
    EARTH_FLATTENING,
    EARTH_ROTATION_RATE_RAD_S,
)
from pyharness.environment.epoch import julian_centuries_since_j2000


def greenwich_mean_sidereal_time_rad(julian_date_ut1: float | np.ndarray) -> float | np.ndarray:
    """Earth rotation angle from the mean equinox of date (IAU-82 GMST), rad in [0, 2 pi)."""
    t = julian_centuries_since_j2000(julian_date_ut1)
    seconds = (67_310.548_41 + (876_600.0 * 3_600.0 + 8_640_184.812_866) * t
               + 0.093_104 * t**2 - 6.2e-6 * t**3)
    return np.mod(seconds, 86_400.0) * (2.0 * np.pi / 86_400.0)


def rotation_about_z(angle_rad: float | np.ndarray) -> np.ndarray:
    """Matrix (..., 3, 3) that turns vectors by +angle about Z (active rotation)."""
    a = np.asarray(angle_rad, dtype=float)
    c, s = np.cos(a), np.sin(a)
    out = np.zeros(a.shape + (3, 3))
    out[..., 0, 0] = c
    out[..., 0, 1] = -s
    out[..., 1, 0] = s
    out[..., 1, 1] = c
    out[..., 2, 2] = 1.0
    return out


def inertial_to_earth_fixed(vector_I: np.ndarray, rotation_angle_rad: float | np.ndarray) -> np.ndarray:
    """ECI -> ECEF components for the Earth rotation angle `rotation_angle_rad` (vectorised)."""
    v = np.asarray(vector_I, dtype=float)
    a = np.asarray(rotation_angle_rad, dtype=float)
    c, s = np.cos(a), np.sin(a)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    return np.stack([c * x + s * y, -s * x + c * y, np.broadcast_to(z, np.broadcast(x, a).shape)], axis=-1)


def earth_fixed_to_inertial(vector_F: np.ndarray, rotation_angle_rad: float | np.ndarray) -> np.ndarray:
    """ECEF -> ECI components (inverse of `inertial_to_earth_fixed`)."""
    return inertial_to_earth_fixed(vector_F, -np.asarray(rotation_angle_rad, dtype=float))


def corotating_air_velocity(r_I: np.ndarray) -> np.ndarray:
    """Inertial velocity (m/s) of air co-rotating with the Earth at position r_I (m): w_E Z x r."""
    r = np.asarray(r_I, dtype=float)
    w = EARTH_ROTATION_RATE_RAD_S
    return np.stack([-w * r[..., 1], w * r[..., 0], np.zeros_like(r[..., 2])], axis=-1)


def geodetic_from_earth_fixed(r_F: np.ndarray, iterations: int = 4) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """WGS-84 geodetic latitude (rad), longitude (rad, east) and height (m) of ECEF r_F (m).

    Fixed-point iteration on the latitude; four iterations are converged to < 1 mm in LEO.
    """
    r = np.asarray(r_F, dtype=float)
    x, y, z = r[..., 0], r[..., 1], r[..., 2]
    a = EARTH_EQUATORIAL_RADIUS_M
    e2 = EARTH_FLATTENING * (2.0 - EARTH_FLATTENING)
    p = np.hypot(x, y)
    lon = np.arctan2(y, x)
    lat = np.arctan2(z, p * (1.0 - e2))
    for _ in range(iterations):
        s = np.sin(lat)
        n = a / np.sqrt(1.0 - e2 * s * s)
        lat = np.arctan2(z + e2 * n * s, p)
    s = np.sin(lat)
    c = np.cos(lat)
    # height, robust at the poles and on the equator
    height = p * c + z * s - a * np.sqrt(1.0 - e2 * s * s)
    return lat, lon, height

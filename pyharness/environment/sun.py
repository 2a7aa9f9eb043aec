"""Low-precision solar ephemeris and the cylindrical Earth shadow.

The ephemeris is the Astronomical Almanac's low-precision formula (also Vallado,
"Fundamentals of Astrodynamics", algorithm 29): about 0.01 deg in direction over
1950-2050. It returns the Earth->Sun vector in the geocentric equatorial frame of date
(mean equator, X to the equinox of date), the inertial frame of thesis Section 4.1.1.
"""

from __future__ import annotations

import numpy as np

from pyharness.environment.constants import ASTRONOMICAL_UNIT_M, EARTH_EQUATORIAL_RADIUS_M
from pyharness.environment.epoch import julian_centuries_since_j2000


def sun_position_m(julian_date: float | np.ndarray) -> np.ndarray:
    """Earth->Sun vector (m, inertial, shape (..., 3)) at the given Julian date(s)."""
    t = julian_centuries_since_j2000(julian_date)
    mean_longitude = np.radians(280.460 + 36_000.771 * t)
    mean_anomaly = np.radians(357.529_109_2 + 35_999.050_34 * t)
    ecliptic_longitude = (mean_longitude
                          + np.radians(1.914_666_471) * np.sin(mean_anomaly)
                          + np.radians(0.019_994_643) * np.sin(2.0 * mean_anomaly))
    distance_au = (1.000_140_612 - 0.016_708_617 * np.cos(mean_anomaly)
                   - 0.000_139_589 * np.cos(2.0 * mean_anomaly))
    obliquity = np.radians(23.439_291 - 0.013_004_2 * t)
    d = distance_au * ASTRONOMICAL_UNIT_M
    return np.stack([d * np.cos(ecliptic_longitude),
                     d * np.cos(obliquity) * np.sin(ecliptic_longitude),
                     d * np.sin(obliquity) * np.sin(ecliptic_longitude)], axis=-1)


def in_cylindrical_shadow(r_I: np.ndarray, sun_I: np.ndarray,
                          body_radius_m: float = EARTH_EQUATORIAL_RADIUS_M) -> np.ndarray:
    """True where the spacecraft at r_I (m) is inside the body's cylindrical shadow.

    `sun_I` is the centre->Sun vector (m) (only its direction is used). The shadow is the
    half-cylinder of radius `body_radius_m` behind the body, away from the Sun.
    """
    r = np.asarray(r_I, dtype=float)
    s = np.asarray(sun_I, dtype=float)
    s_hat = s / np.linalg.norm(s, axis=-1, keepdims=True)
    along = np.sum(r * s_hat, axis=-1)
    perpendicular = np.linalg.norm(r - along[..., None] * s_hat, axis=-1)
    return (along < 0.0) & (perpendicular < body_radius_m)

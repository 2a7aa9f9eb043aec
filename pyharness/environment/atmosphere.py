"""Atmospheric density: exponential model by altitude band (default) or NRLMSIS 2.1 (option).

The exponential model is the standard table of Vallado, "Fundamentals of Astrodynamics
and Applications", Table 8-4 (after Wertz 1978: US Standard Atmosphere 1976 below 25 km,
CIRA-72 above, CIRA-72 with T_inf = 1000 K from 500 km): in the band with base altitude
h0 <= h, rho = rho0 exp(-(h - h0)/H). Above 1000 km the last band is extended. The
atmosphere co-rotates with the Earth (`earth_rotation.corotating_air_velocity`).

Both models take geodetic latitude/longitude (rad), height above the WGS-84 ellipsoid (m)
and a Julian date (UTC), and return density in kg/m^3.
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime, timedelta

import numpy as np

from pyharness.environment.constants import JD_UNIX_EPOCH

# base altitude (km), base density (kg/m^3), scale height (km)
EXPONENTIAL_ATMOSPHERE_TABLE: tuple[tuple[float, float, float], ...] = (
    (0.0, 1.225, 7.249), (25.0, 3.899e-2, 6.349), (30.0, 1.774e-2, 6.682),
    (40.0, 3.972e-3, 7.554), (50.0, 1.057e-3, 8.382), (60.0, 3.206e-4, 7.714),
    (70.0, 8.770e-5, 6.549), (80.0, 1.905e-5, 5.799), (90.0, 3.396e-6, 5.382),
    (100.0, 5.297e-7, 5.877), (110.0, 9.661e-8, 7.263), (120.0, 2.438e-8, 9.473),
    (130.0, 8.484e-9, 12.636), (140.0, 3.845e-9, 16.149), (150.0, 2.070e-9, 22.523),
    (180.0, 5.464e-10, 29.740), (200.0, 2.789e-10, 37.105), (250.0, 7.248e-11, 45.546),
    (300.0, 2.418e-11, 53.628), (350.0, 9.518e-12, 53.298), (400.0, 3.725e-12, 58.515),
    (450.0, 1.585e-12, 60.828), (500.0, 6.967e-13, 63.822), (600.0, 1.454e-13, 71.835),
    (700.0, 3.614e-14, 88.667), (800.0, 1.170e-14, 124.64), (900.0, 5.245e-15, 181.05),
    (1000.0, 3.019e-15, 268.00),
)
_TABLE = np.array(EXPONENTIAL_ATMOSPHERE_TABLE)
_BASE_M = _TABLE[:, 0] * 1e3
_RHO0 = _TABLE[:, 1]
_SCALE_M = _TABLE[:, 2] * 1e3


def exponential_density_kg_m3(height_m: float | np.ndarray) -> np.ndarray:
    """Density (kg/m^3) of the exponential model at height (m); heights below 0 use 0."""
    h = np.maximum(np.asarray(height_m, dtype=float), 0.0)
    band = np.searchsorted(_BASE_M, h, side="right") - 1
    return _RHO0[band] * np.exp(-(h - _BASE_M[band]) / _SCALE_M[band])


@dataclass(frozen=True)
class ExponentialAtmosphere:
    """Exponential model by altitude band; independent of position on the globe and of time."""

    def density_kg_m3(self, latitude_rad, longitude_rad, height_m, julian_date) -> np.ndarray:
        return exponential_density_kg_m3(height_m)


@dataclass(frozen=True)
class MsisAtmosphere:
    """NRLMSIS 2.1 through the `pymsis` package (pip extra `msis`).

    Solar and geomagnetic activity are given explicitly (no space-weather download):
    defaults are moderate activity, F10.7 = F10.7a = 150 sfu and Ap = 15.
    """

    f107_sfu: float = 150.0
    f107_81day_sfu: float = 150.0
    ap: float = 15.0

    def density_kg_m3(self, latitude_rad, longitude_rad, height_m, julian_date) -> np.ndarray:
        try:
            import pymsis
        except ImportError as exc:  # pragma: no cover - depends on the installation
            raise ImportError("NRLMSIS needs the 'pymsis' package: pip install 'geoslew[msis]'") from exc
        lat, lon, h, jd = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in
                                                (latitude_rad, longitude_rad, height_m, julian_date)))
        shape = lat.shape
        flat = [a.ravel() for a in (lat, lon, h, jd)]
        dates = np.array([np.datetime64(datetime(1970, 1, 1) + timedelta(days=d - JD_UNIX_EPOCH), "ms")
                          for d in flat[3]])
        n = dates.size
        out = pymsis.calculate(dates, np.degrees(flat[1]), np.degrees(flat[0]), flat[2] / 1e3,
                               f107s=np.full(n, self.f107_sfu), f107as=np.full(n, self.f107_81day_sfu),
                               aps=np.full((n, 7), self.ap))
        # pymsis returns one row per point when all inputs are 1-D of equal length
        density = np.asarray(out)[..., pymsis.Variable.MASS_DENSITY].reshape(n)
        return density.reshape(shape)


AtmosphereModel = ExponentialAtmosphere | MsisAtmosphere

"""Geomagnetic field: tilted dipole (thesis eq 4.7) by default, IGRF through `ppigrf` as an option.

Both models take inertial positions r_I (m) and Julian dates (UTC) and return the field
B_I (tesla) in inertial components. The geomagnetic frame has its Z axis towards the
north geomagnetic pole (where field lines enter the Earth), its Y axis along
Z_geographic x Z_geomagnetic and X completing the triad; it turns with the Earth.
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime, timedelta

import numpy as np

from pyharness.environment.constants import EARTH_DIPOLE_STRENGTH_WB_M, JD_UNIX_EPOCH, IGRF_REFERENCE_RADIUS_M
from pyharness.environment.earth_rotation import (
    earth_fixed_to_inertial,
    greenwich_mean_sidereal_time_rad,
    inertial_to_earth_fixed,
)

# IGRF-14 degree-1 Gauss coefficients (nT): epoch year -> (g10, g11, h11). 2030 is the
# 2025 model extrapolated with its secular variation, as in the IGRF-14 coefficient file.
_IGRF14_DIPOLE_NT = {
    2000.0: (-29619.4, -1728.2, 5186.1),
    2005.0: (-29554.63, -1669.05, 5077.99),
    2010.0: (-29496.57, -1586.42, 4944.26),
    2015.0: (-29441.46, -1501.77, 4795.99),
    2020.0: (-29403.41, -1451.37, 4653.35),
    2025.0: (-29350.0, -1410.3, 4545.5),
    2030.0: (-29287.0, -1360.3, 4438.0),
}


def igrf_dipole_coefficients_nT(decimal_year: float) -> np.ndarray:
    """(g10, g11, h11) in nT, linearly interpolated in time (held constant outside 2000-2030)."""
    years = np.array(sorted(_IGRF14_DIPOLE_NT))
    table = np.array([_IGRF14_DIPOLE_NT[y] for y in years])
    year = float(np.clip(decimal_year, years[0], years[-1]))
    return np.array([np.interp(year, years, table[:, k]) for k in range(3)])


def north_geomagnetic_pole_earth_fixed(decimal_year: float) -> np.ndarray:
    """Unit vector (ECEF) to the north geomagnetic pole, from the IGRF-14 dipole terms.

    The Earth's dipole moment points along (g11, h11, g10), to the south; the north
    geomagnetic pole is the opposite direction (80.7 N, 72.7 W in 2020).
    """
    g10, g11, h11 = igrf_dipole_coefficients_nT(decimal_year)
    pole = -np.array([g11, h11, g10])
    return pole / np.linalg.norm(pole)


def igrf_dipole_strength_Wb_m(decimal_year: float) -> float:
    """IGRF centred-dipole strength B0 R^3 (Wb m), for comparison with the thesis value."""
    b0_tesla = float(np.linalg.norm(igrf_dipole_coefficients_nT(decimal_year))) * 1e-9
    return b0_tesla * IGRF_REFERENCE_RADIUS_M**3


def geomagnetic_frame_earth_fixed(decimal_year: float) -> np.ndarray:
    """Matrix whose columns are the geomagnetic X, Y, Z axes in ECEF (maps geomagnetic -> ECEF)."""
    z = north_geomagnetic_pole_earth_fixed(decimal_year)
    y = np.cross([0.0, 0.0, 1.0], z)
    y /= np.linalg.norm(y)
    x = np.cross(y, z)
    return np.stack([x, y, z], axis=-1)


def dipole_field_geomagnetic_eq47(r_M: np.ndarray, strength_Wb_m: float = EARTH_DIPOLE_STRENGTH_WB_M) -> np.ndarray:
    """Eq 4.7 as printed: B in the geomagnetic frame from geomagnetic latitude and longitude.

    B = -mu_m/r^3 [3 sin(lat) cos(lat) cos(lon), 3 sin(lat) cos(lat) sin(lon), 3 sin^2(lat) - 1].
    """
    r = np.asarray(r_M, dtype=float)
    n = np.linalg.norm(r, axis=-1)
    lat = np.arcsin(r[..., 2] / n)
    lon = np.arctan2(r[..., 1], r[..., 0])
    sl, cl = np.sin(lat), np.cos(lat)
    k = -strength_Wb_m / n**3
    return np.stack([k * 3 * sl * cl * np.cos(lon), k * 3 * sl * cl * np.sin(lon), k * (3 * sl * sl - 1)], axis=-1)


def dipole_field(r: np.ndarray, pole_unit: np.ndarray, strength_Wb_m: float = EARTH_DIPOLE_STRENGTH_WB_M) -> np.ndarray:
    """Centred dipole field (T) at r (m) for a north geomagnetic pole along `pole_unit`.

    B = mu_m / |r|^3 (3 (m.r^) r^ - m) with m = -pole_unit: the vector form of eq 4.7, valid
    in any frame where r and pole_unit share components.
    """
    r = np.asarray(r, dtype=float)
    m = -np.asarray(pole_unit, dtype=float)
    n = np.linalg.norm(r, axis=-1, keepdims=True)
    r_hat = r / n
    m_dot_r = np.sum(r_hat * m, axis=-1, keepdims=True)
    return strength_Wb_m / n**3 * (3.0 * m_dot_r * r_hat - m)


def _decimal_year(julian_date: float) -> float:
    return 2000.0 + (float(julian_date) - 2_451_545.0) / 365.25


@dataclass(frozen=True)
class TiltedDipoleField:
    """Thesis eq 4.7: dipole of strength mu_m (default 7.96e15 Wb m), axis from IGRF-14 at the date."""

    strength_Wb_m: float = EARTH_DIPOLE_STRENGTH_WB_M

    def field_T(self, r_I: np.ndarray, julian_date: float | np.ndarray) -> np.ndarray:
        """B (T, inertial) at r_I (m). The pole is taken at the first date (it moves ~0.05 deg/yr)."""
        jd = np.asarray(julian_date, dtype=float)
        pole_F = north_geomagnetic_pole_earth_fixed(_decimal_year(jd.flat[0]))
        pole_I = earth_fixed_to_inertial(pole_F, greenwich_mean_sidereal_time_rad(jd))
        return dipole_field(r_I, pole_I, self.strength_Wb_m)


@dataclass(frozen=True)
class IgrfField:
    """IGRF-14 spherical-harmonic field through the `ppigrf` package (pip extra `igrf`).

    `max_degree=1` gives IGRF's own centred dipole. Evaluated at one date per call (the
    first), which is exact to the secular variation over a call's time span.
    """

    max_degree: int = 13

    def field_T(self, r_I: np.ndarray, julian_date: float | np.ndarray) -> np.ndarray:
        try:
            import ppigrf
        except ImportError as exc:  # pragma: no cover - depends on the installation
            raise ImportError("IGRF needs the 'ppigrf' package: pip install 'geoslew[igrf]'") from exc
        r = np.asarray(r_I, dtype=float)
        jd = np.broadcast_to(np.asarray(julian_date, dtype=float), r.shape[:-1])
        r_F = inertial_to_earth_fixed(r, greenwich_mean_sidereal_time_rad(jd))
        radius = np.linalg.norm(r_F, axis=-1)
        colat = np.arccos(r_F[..., 2] / radius)
        lon = np.arctan2(r_F[..., 1], r_F[..., 0])
        date = datetime(1970, 1, 1) + timedelta(days=float(jd.flat[0]) - JD_UNIX_EPOCH)
        b_r, b_theta, b_phi = ppigrf.igrf_gc(radius / 1e3, np.degrees(colat), np.degrees(lon), date,
                                             max_degree=self.max_degree)
        b_r, b_theta, b_phi = (np.reshape(b, radius.shape) * 1e-9 for b in (b_r, b_theta, b_phi))
        st, ct = np.sin(colat), np.cos(colat)
        sp, cp = np.sin(lon), np.cos(lon)
        # spherical (r, theta south, phi east) -> ECEF
        b_F = np.stack([
            b_r * st * cp + b_theta * ct * cp - b_phi * sp,
            b_r * st * sp + b_theta * ct * sp + b_phi * cp,
            b_r * ct - b_theta * st,
        ], axis=-1)
        return earth_fixed_to_inertial(b_F, greenwich_mean_sidereal_time_rad(jd))


MagneticFieldModel = TiltedDipoleField | IgrfField

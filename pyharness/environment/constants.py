"""Physical constants of the disturbance environment (SI units).

Values the thesis states (Table 4.1 text, Sections 4.1.5-4.1.6 and 5.1.4) are read from
`thesis_cases.json` so there is one source; the others are standard values (WGS-84, IERS,
IAU) named where they are defined.
"""

from __future__ import annotations

from pyharness.cases import load_cases

_THESIS = load_cases()["environment_constants"]

#: Earth's gravitational parameter (m^3/s^2), thesis Section 4.1.5.
MU_EARTH_M3_S2: float = float(_THESIS["mu_earth_m3_s2"])
#: Sun's gravitational parameter (m^3/s^2), thesis Section 5.1.4.
MU_SUN_M3_S2: float = float(_THESIS["mu_sun_m3_s2"])
#: Earth's magnetic dipole strength mu_m (Wb m), eq 4.7: |B| = mu_m / r^3 on the magnetic equator.
EARTH_DIPOLE_STRENGTH_WB_M: float = float(_THESIS["earth_dipole_strength_Wb_m"])
#: Solar constant S0 at 1 au (W/m^2), eq 4.9.
SOLAR_CONSTANT_W_M2: float = float(_THESIS["solar_constant_W_m2"])
#: Nominal solar radiation pressure at 1 au (N/m^2), eq 5.7.
SOLAR_PRESSURE_1AU_N_M2: float = float(_THESIS["solar_pressure_1au_N_m2"])

#: Speed of light in vacuum (m/s).
SPEED_OF_LIGHT_M_S: float = 299_792_458.0
#: Astronomical unit (m), IAU 2012.
ASTRONOMICAL_UNIT_M: float = 1.495_978_707e11

#: WGS-84 equatorial radius (m); also the reference radius of J2.
EARTH_EQUATORIAL_RADIUS_M: float = 6_378_137.0
#: WGS-84 flattening.
EARTH_FLATTENING: float = 1.0 / 298.257_223_563
#: Earth's second zonal harmonic (EGM-96/EGM-2008, unnormalised).
EARTH_J2: float = 1.082_626_68e-3
#: Earth's rotation rate (rad/s), IERS conventional value.
EARTH_ROTATION_RATE_RAD_S: float = 7.292_115e-5
#: IGRF reference radius (m); B0 = mu_m / R^3 is quoted at this radius.
IGRF_REFERENCE_RADIUS_M: float = 6_371_200.0

#: Julian date of the J2000.0 epoch (2000-01-01T12:00 TT, used here on the UTC scale).
JD_J2000: float = 2_451_545.0
#: Julian date of the Unix epoch 1970-01-01T00:00 UTC.
JD_UNIX_EPOCH: float = 2_440_587.5

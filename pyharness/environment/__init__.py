"""Disturbance environment of the harness (thesis Sections 4.1 and 5.1), numpy-vectorised, SI.

Modules: `constants`, `epoch` (UTC epochs), `orbit` (eq 4.4, J2, RTN frame), `sun`
(ephemeris, shadow), `earth_rotation` (GMST, ECEF, geodetic), `magnetic` (eq 4.7 dipole,
IGRF option), `atmosphere` (exponential table, NRLMSIS option), `torques` (eqs 4.5-4.9,
5.5-5.8) and `space_environment` (all of it for one vehicle, with switches).
"""

from pyharness.environment.epoch import Epoch
from pyharness.environment.space_environment import (
    DEFAULT_EPOCH,
    TORQUE_NAMES,
    DisturbanceSwitches,
    EnvironmentSample,
    SpaceEnvironment,
)

__all__ = ["Epoch", "DEFAULT_EPOCH", "TORQUE_NAMES", "DisturbanceSwitches", "EnvironmentSample",
           "SpaceEnvironment"]

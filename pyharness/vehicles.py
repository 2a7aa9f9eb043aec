"""Vehicle models built from the thesis case data (`thesis_cases.json`, Tables 4.1, 4.2, 5.1, 5.2).

Body axes are principal axes with the origin at the centre of mass. Choices the thesis
leaves open are stated in each vehicle's `assumptions` and here:

- Nanosat (UKube-1-like, Table 4.1): a 3U CubeSat cuboid 0.34 x 0.10 x 0.10 m with its long
  side along body x (the minor-inertia axis, J1 = 0.0109 kg m^2 against 0.05 kg m^2),
  faces of 0.01 m^2 (+-x) and 0.034 m^2 (+-y, +-z). The geometric centre, which is the
  centre of pressure of a cuboid for both drag and SRP, lies 0.02 m from the centre of
  mass along +x (Table 4.1 gives only the magnitude; the text's 0.2 m is a typo, see
  docs/derivations.md §8). Mass 4.0 kg (not given; used only for the orbit accelerations
  of drag and SRP).
- Sails (Table 5.1): a flat plate of the sail area with normal along body x, CoM->CoP
  offset as tabulated. No residual dipole is given for the sails, so none is modelled.
  Sail A's drag uses C_D = 2.2 (not given; the usual flat-plate value). The ideal-sail
  SRP model of eqs 5.5-5.8 is used for both sails.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from pyharness.cases import load_cases
from pyharness.environment.constants import ASTRONOMICAL_UNIT_M
from pyharness.environment.torques import FlatFaces


@dataclass(frozen=True)
class WheelSpec:
    """Three reaction wheels along the body axes (Tables 4.2 / 5.2), limits per axis."""

    wheel_inertia_kgm2: float
    max_torque_Nm: float
    torque_rate_limit_Nm_s: float
    max_momentum_Nms: float
    max_speed_rpm: float


@dataclass(frozen=True)
class MagnetorquerSpec:
    """Three magnetorquers along the body axes, eq 5.4, dipole limited per axis."""

    max_dipole_Am2: float


@dataclass(frozen=True)
class TorqueActuatorSpec:
    """A generic continuous body-torque actuator (sail B, Section 5.1.3): per-axis torque-rate
    limit and an optional per-axis magnitude limit (None: unlimited, 'to be determined')."""

    torque_rate_limit_Nm_s: float
    max_torque_Nm: float | None = None


@dataclass(frozen=True)
class Vehicle:
    """Mass properties, surfaces and actuators of one spacecraft (SI units, body axes)."""

    name: str
    inertia_kgm2: np.ndarray                      # (3, 3)
    mass_kg: float
    faces: FlatFaces
    cop_offset_B_m: np.ndarray                    # centre of mass -> centre of pressure
    drag_coefficient: float
    residual_dipole_B_Am2: np.ndarray
    srp_model: Literal["faces", "ideal_sail"]
    reflectivity: float = 0.0                     # kappa of eq 4.9 (faces model)
    sail_characteristic_acceleration_m_s2: float = 0.0
    sail_normal_B: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0]))
    central_body: Literal["earth", "sun"] = "earth"
    default_altitude_m: float | None = None       # circular geocentric orbit
    default_radius_m: float | None = None         # circular heliocentric orbit
    wheels: WheelSpec | None = None
    magnetorquers: MagnetorquerSpec | None = None
    torque_actuator: TorqueActuatorSpec | None = None
    assumptions: tuple[str, ...] = ()


#: CLI / API name -> key of `vehicles` in thesis_cases.json.
VEHICLE_NAMES: dict[str, str] = {
    "nanosat_A": "nanosat_A_axisymmetric",
    "nanosat_B": "nanosat_B_asymmetric",
    "sail_A": "sail_A_square_geocentric",
    "sail_B": "sail_B_disk_heliocentric",
}

NANOSAT_SIZE_M = (0.34, 0.10, 0.10)
NANOSAT_MASS_KG = 4.0
NANOSAT_COP_DIRECTION_B = np.array([1.0, 0.0, 0.0])
SAIL_A_DRAG_COEFFICIENT = 2.2
#: Per-axis bound of sail B's continuous torque actuator [N m]. The thesis gives only its
#: rate limit (1 N m/s, Section 5.1.3; the size "to be determined") and finds peak torques of
#: 3-7 N m for the 70 m sail (Section 5.6); 10 N m keeps those, and gives the flight module
#: a finite ramp time u_max / du_max = 10 s for its spin-up check.
SAIL_B_TORQUE_BOUND_NM = 10.0


def _wheels(data: dict) -> WheelSpec:
    return WheelSpec(data["wheel_inertia_kgm2"], data["max_torque_Nm"], data["torque_rate_limit_Nm_s"],
                     data["max_momentum_Nms"], data["max_speed_rpm"])


def _nanosat(name: str, key: str, cases: dict) -> Vehicle:
    v = cases["vehicles"]
    common = v["nanosat_common"]
    return Vehicle(
        name=name,
        inertia_kgm2=np.diag(v[key]["J_kgm2"]).astype(float),
        mass_kg=NANOSAT_MASS_KG,
        faces=FlatFaces.cuboid(*NANOSAT_SIZE_M),
        cop_offset_B_m=common["cop_com_offset_m"] * NANOSAT_COP_DIRECTION_B,
        drag_coefficient=float(common["drag_coefficient"]),
        residual_dipole_B_Am2=np.array(common["residual_dipole_body_Am2"], dtype=float),
        srp_model="faces",
        reflectivity=float(common["reflectivity_kappa"]),
        central_body="earth",
        default_altitude_m=600e3,
        wheels=_wheels(v["nanosat_wheels"]),
        assumptions=(
            "3U cuboid 0.34 x 0.10 x 0.10 m, long side along body x",
            "CoM->CoP offset 0.02 m along +x (direction not given)",
            "mass 4.0 kg (not given; orbit accelerations only)",
        ),
    )


def _sail(name: str, key: str, cases: dict) -> Vehicle:
    v = cases["vehicles"]
    sail = v[key]
    geocentric = key == "sail_A_square_geocentric"
    return Vehicle(
        name=name,
        inertia_kgm2=np.diag(sail["J_kgm2"]).astype(float),
        mass_kg=float(sail["total_mass_kg"]),
        faces=FlatFaces.flat_plate(float(sail["area_m2"]), np.array([1.0, 0.0, 0.0])),
        cop_offset_B_m=np.array(sail["cop_com_offset_body_m"], dtype=float),
        drag_coefficient=SAIL_A_DRAG_COEFFICIENT if geocentric else 0.0,
        residual_dipole_B_Am2=np.zeros(3),
        srp_model="ideal_sail",
        sail_characteristic_acceleration_m_s2=float(sail["characteristic_acceleration_m_s2"]),
        central_body="earth" if geocentric else "sun",
        default_altitude_m=800e3 if geocentric else None,
        default_radius_m=None if geocentric else 0.24 * ASTRONOMICAL_UNIT_M,
        wheels=_wheels(v["sail_A_wheels"]) if geocentric else None,
        magnetorquers=(MagnetorquerSpec(float(v["sail_A_magnetorquers"]["max_dipole_Am2_per_axis"]))
                       if geocentric else None),
        torque_actuator=(None if geocentric else
                         TorqueActuatorSpec(float(v["sail_B_actuators"]["torque_rate_limit_Nm_s"]),
                                            SAIL_B_TORQUE_BOUND_NM)),
        assumptions=(("flat plate, normal body x", "no residual dipole (not given)",
                      "drag coefficient 2.2 (not given)") if geocentric else
                     ("flat plate, normal body x", "heliocentric: SRP and gravity gradient only",
                      "actuator torque bounded at 10 N m per axis (thesis: 'to be determined'; its "
                      "Section 5.6 finds 3-7 N m peaks)")),
    )


def load_vehicle(name: str) -> Vehicle:
    """Vehicle by short name (`nanosat_A`, `nanosat_B`, `sail_A`, `sail_B`) or case key."""
    key = VEHICLE_NAMES.get(name, name)
    if key not in VEHICLE_NAMES.values():
        raise KeyError(f"unknown vehicle {name!r}; choose one of {', '.join(VEHICLE_NAMES)}")
    short = next(k for k, v in VEHICLE_NAMES.items() if v == key)
    cases = load_cases()
    return _nanosat(short, key, cases) if key.startswith("nanosat") else _sail(short, key, cases)

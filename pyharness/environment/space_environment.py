"""The disturbance environment of one vehicle: central body, epoch, field and density models,
and which disturbances are on.

`SpaceEnvironment.sample` evaluates the slowly varying fields (Sun, shadow, magnetic field,
density) at inertial positions and times; `SpaceEnvironment.torques` turns a sample, an
attitude and a vehicle into the four disturbance torques of Sections 4.1.6 / 5.1.4 and the
matching force; `orbit_acceleration` is eq 4.4 with J2, drag and SRP for `orbit.propagate`.
Everything is vectorised over samples (leading axes).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np

from pyharness.environment.atmosphere import AtmosphereModel, ExponentialAtmosphere
from pyharness.environment.constants import EARTH_EQUATORIAL_RADIUS_M, MU_EARTH_M3_S2, MU_SUN_M3_S2
from pyharness.environment.earth_rotation import (
    corotating_air_velocity,
    geodetic_from_earth_fixed,
    greenwich_mean_sidereal_time_rad,
    inertial_to_earth_fixed,
)
from pyharness.environment.epoch import Epoch
from pyharness.environment.magnetic import MagneticFieldModel, TiltedDipoleField
from pyharness.environment.orbit import j2_acceleration, two_body_acceleration
from pyharness.environment.sun import in_cylindrical_shadow, sun_position_m
from pyharness.environment.torques import (
    drag_force_and_torque,
    gravity_gradient_torque,
    ideal_sail_force_and_torque,
    magnetic_dipole_torque,
    srp_faces_force_and_torque,
)
from pyharness.reference.quat import conj, rotate

#: Epoch used when none is given: the March equinox of 2024, when the Sun is along +X.
DEFAULT_EPOCH = Epoch.from_iso8601("2024-03-20T03:06:00Z")

TORQUE_NAMES = ("gravity_gradient", "magnetic", "drag", "srp")


@dataclass(frozen=True)
class DisturbanceSwitches:
    """Which disturbances act. Drag and SRP switch both their torque and their orbit force;
    J2 acts on the orbit only. `ideal()` turns everything off (torque-free rigid body on a
    Keplerian orbit)."""

    gravity_gradient: bool = True
    magnetic: bool = True
    drag: bool = True
    srp: bool = True
    j2: bool = True

    @classmethod
    def ideal(cls) -> "DisturbanceSwitches":
        return cls(False, False, False, False, False)

    @property
    def any_torque(self) -> bool:
        return self.gravity_gradient or self.magnetic or self.drag or self.srp


@dataclass(frozen=True)
class EnvironmentSample:
    """Fields at sample points (leading shape S). Inertial components unless stated."""

    julian_date: np.ndarray            # (S,) UTC
    sun_unit: np.ndarray               # (S, 3) spacecraft -> Sun unit vector
    sun_distance_m: np.ndarray         # (S,) spacecraft-Sun distance
    eclipse: np.ndarray                # (S,) bool, inside the cylindrical Earth shadow
    field_T: np.ndarray                # (S, 3) magnetic field (zero around the Sun)
    density_kg_m3: np.ndarray          # (S,) (zero around the Sun)
    air_velocity_m_s: np.ndarray       # (S, 3) co-rotating atmosphere at r


@dataclass(frozen=True)
class SpaceEnvironment:
    central_body: Literal["earth", "sun"] = "earth"
    epoch: Epoch = DEFAULT_EPOCH
    magnetic_field: MagneticFieldModel = field(default_factory=TiltedDipoleField)
    atmosphere: AtmosphereModel = field(default_factory=ExponentialAtmosphere)
    switches: DisturbanceSwitches = field(default_factory=DisturbanceSwitches)

    @classmethod
    def for_vehicle(cls, vehicle, **kwargs) -> "SpaceEnvironment":
        """Environment around the vehicle's central body (Earth or Sun)."""
        return cls(central_body=vehicle.central_body, **kwargs)

    def ideal(self) -> "SpaceEnvironment":
        """The same environment with every disturbance off."""
        return replace(self, switches=DisturbanceSwitches.ideal())

    @property
    def mu_m3_s2(self) -> float:
        return MU_EARTH_M3_S2 if self.central_body == "earth" else MU_SUN_M3_S2

    def sample(self, t_s: float | np.ndarray, r_I_m: np.ndarray, *, with_field: bool = True,
               with_density: bool = True) -> EnvironmentSample:
        """Evaluate the environment at times t_s (s after the epoch) and positions r_I_m (m)."""
        r = np.asarray(r_I_m, dtype=float)
        shape = r.shape[:-1]
        jd = np.broadcast_to(self.epoch.julian_date(t_s), shape).astype(float)
        if self.central_body == "sun":
            distance = np.linalg.norm(r, axis=-1)
            return EnvironmentSample(jd, -r / distance[..., None], distance, np.zeros(shape, dtype=bool),
                                     np.zeros(shape + (3,)), np.zeros(shape), np.zeros(shape + (3,)))
        sun = sun_position_m(jd)
        to_sun = sun - r
        distance = np.linalg.norm(to_sun, axis=-1)
        eclipse = in_cylindrical_shadow(r, sun, EARTH_EQUATORIAL_RADIUS_M)
        b = self.magnetic_field.field_T(r, jd) if with_field else np.zeros(shape + (3,))
        if with_density:
            lat, lon, height = geodetic_from_earth_fixed(inertial_to_earth_fixed(r, greenwich_mean_sidereal_time_rad(jd)))
            rho = np.asarray(self.atmosphere.density_kg_m3(lat, lon, height, jd), dtype=float)
        else:
            rho = np.zeros(shape)
        return EnvironmentSample(jd, to_sun / distance[..., None], distance, eclipse, b, rho,
                                 corotating_air_velocity(r))

    def torques(self, vehicle, sample: EnvironmentSample, q: np.ndarray, r_I_m: np.ndarray,
                v_I_m_s: np.ndarray) -> tuple[dict[str, np.ndarray], np.ndarray]:
        """Disturbance torques (body, N m) by name, and the drag+SRP force (body, N).

        `q` maps body to inertial. Switched-off disturbances give zeros.
        """
        q = np.asarray(q, dtype=float)
        r = np.asarray(r_I_m, dtype=float)
        v = np.asarray(v_I_m_s, dtype=float)
        shape = np.broadcast_shapes(q.shape[:-1], r.shape[:-1])
        zeros = np.zeros(shape + (3,))
        q_inv = conj(q)
        s = self.switches
        out = {name: zeros.copy() for name in TORQUE_NAMES}
        force = zeros.copy()
        if s.gravity_gradient:
            out["gravity_gradient"] = gravity_gradient_torque(rotate(q_inv, r), vehicle.inertia_kgm2, self.mu_m3_s2)
        if s.magnetic and self.central_body == "earth":
            out["magnetic"] = np.broadcast_to(
                magnetic_dipole_torque(vehicle.residual_dipole_B_Am2, rotate(q_inv, sample.field_T)), shape + (3,)).copy()
        if s.drag and self.central_body == "earth" and vehicle.drag_coefficient > 0.0:
            v_rel_B = rotate(q_inv, v - sample.air_velocity_m_s)
            f, n = drag_force_and_torque(v_rel_B, sample.density_kg_m3, vehicle.drag_coefficient,
                                         vehicle.faces, vehicle.cop_offset_B_m)
            out["drag"], force = n, force + f
        if s.srp:
            d_B = rotate(q_inv, -sample.sun_unit)
            if vehicle.srp_model == "ideal_sail":
                f, n = ideal_sail_force_and_torque(d_B, sample.sun_distance_m,
                                                   vehicle.sail_characteristic_acceleration_m_s2, vehicle.mass_kg,
                                                   vehicle.sail_normal_B, vehicle.cop_offset_B_m, sample.eclipse)
            else:
                f, n = srp_faces_force_and_torque(d_B, sample.sun_distance_m, vehicle.reflectivity,
                                                  vehicle.faces, vehicle.cop_offset_B_m, sample.eclipse)
            out["srp"], force = n, force + f
        return out, force

    def gravity_acceleration(self, r_I_m: np.ndarray) -> np.ndarray:
        """Two-body gravity plus J2 (Earth, if switched on), m/s^2."""
        a = two_body_acceleration(r_I_m, self.mu_m3_s2)
        if self.switches.j2 and self.central_body == "earth":
            a = a + j2_acceleration(r_I_m, self.mu_m3_s2)
        return a

    def orbit_acceleration(self, vehicle, t_s: float, r_I_m: np.ndarray, v_I_m_s: np.ndarray,
                           q: np.ndarray) -> np.ndarray:
        """Eq 4.4 with J2, drag and SRP (m/s^2) for a vehicle at attitude q (body->inertial)."""
        a = self.gravity_acceleration(r_I_m)
        if self.switches.drag or self.switches.srp:
            sample = self.sample(t_s, r_I_m, with_field=False, with_density=self.switches.drag)
            _, force_B = self.torques(vehicle, sample, q, r_I_m, v_I_m_s)
            a = a + rotate(q, force_B) / vehicle.mass_kg
        return a

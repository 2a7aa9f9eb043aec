"""Disturbance torques and forces in the body frame (thesis eqs 4.5, 4.6, 4.8, 4.9, 5.5-5.8).

All inputs and outputs are body-frame components (SI units), vectorised over leading axes.

Flat-face model (eqs 4.8 and 4.9). A momentum flux travelling along the unit vector d
(for drag, the air relative to the spacecraft: d = -v_rel/|v_rel|; for SRP, sunlight:
d = Sun->spacecraft) presses on each face whose outward normal n faces it (n.d < 0) with

    F_face = p A (-n.d) d,        N_face = (c_face + r_mp) x F_face,

where p is the pressure (drag: 1/2 rho |v_rel|^2 C_D; SRP: (1 + kappa) S0/c (1 au/r_sun)^2),
c_face is the face centroid relative to the geometric centre and r_mp the vector from
the centre of mass to the geometric centre (the centre of pressure of a convex cuboid:
for a cuboid the c_face terms cancel exactly, so the total is r_mp x sum F_face, the form
of eqs 4.8/4.9). Eq 4.8/4.9 write the factor (n.v^) for the exposed faces; here it is
|n.d| and only exposed faces count.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pyharness.environment.constants import ASTRONOMICAL_UNIT_M, SOLAR_CONSTANT_W_M2, SPEED_OF_LIGHT_M_S


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b on the last axis (broadcasting)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                     a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


def gravity_gradient_torque(r_B_m: np.ndarray, inertia_kgm2: np.ndarray, mu_m3_s2: float) -> np.ndarray:
    """Eq 4.5: N_gg = 3 mu / |r|^5 (r x J r), r the orbit radius vector in body axes (m)."""
    r = np.asarray(r_B_m, dtype=float)
    j = np.asarray(inertia_kgm2, dtype=float)
    jr = np.einsum("ij,...j->...i", j, r)
    n = np.linalg.norm(r, axis=-1, keepdims=True)
    return 3.0 * mu_m3_s2 / n**5 * cross(r, jr)


def magnetic_dipole_torque(dipole_B_Am2: np.ndarray, field_B_T: np.ndarray) -> np.ndarray:
    """Eqs 4.6 / 5.4: N = M x B (N m) for a dipole M (A m^2) in a field B (T)."""
    return cross(dipole_B_Am2, field_B_T)


@dataclass(frozen=True)
class FlatFaces:
    """Flat outer faces of a vehicle: outward unit normals (n, 3), areas (n,) in m^2 and
    centroids (n, 3) in m relative to the geometric centre, all in body axes."""

    normals_B: np.ndarray
    areas_m2: np.ndarray
    centroids_B_m: np.ndarray

    @classmethod
    def cuboid(cls, size_x_m: float, size_y_m: float, size_z_m: float) -> "FlatFaces":
        """The six faces of a box centred on the geometric centre, edges along body axes."""
        sx, sy, sz = size_x_m, size_y_m, size_z_m
        normals = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float)
        areas = np.array([sy * sz, sy * sz, sx * sz, sx * sz, sx * sy, sx * sy])
        half = np.array([sx, sx, sy, sy, sz, sz]) / 2.0
        return cls(normals, areas, normals * half[:, None])

    @classmethod
    def flat_plate(cls, area_m2: float, normal_B: np.ndarray) -> "FlatFaces":
        """A thin plate: two faces of the same area with normals +n and -n at the centre."""
        n = np.asarray(normal_B, dtype=float)
        n = n / np.linalg.norm(n)
        return cls(np.stack([n, -n]), np.array([area_m2, area_m2]), np.zeros((2, 3)))


def flux_force_and_torque(direction_B: np.ndarray, pressure_N_m2: np.ndarray, faces: FlatFaces,
                          cop_offset_B_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Force (N) and torque (N m) of a momentum flux along unit `direction_B` on the faces."""
    d = np.asarray(direction_B, dtype=float)
    p = np.asarray(pressure_N_m2, dtype=float)[..., None]
    facing = -np.einsum("fj,...j->...f", faces.normals_B, d)     # -n.d per face
    weight = faces.areas_m2 * np.maximum(facing, 0.0)             # A |n.d| on exposed faces
    total = np.sum(weight, axis=-1, keepdims=True)
    force = p * total * d
    centroid_moment = p * np.einsum("...f,fj->...j", weight, faces.centroids_B_m)
    torque = cross(cop_offset_B_m, force) + cross(centroid_moment, d)
    return force, torque


def drag_force_and_torque(relative_velocity_B_m_s: np.ndarray, density_kg_m3: np.ndarray,
                          drag_coefficient: float, faces: FlatFaces,
                          cop_offset_B_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eq 4.8 per face. `relative_velocity_B_m_s` is the spacecraft's velocity relative to
    the (co-rotating) air, in body axes; the force opposes it."""
    v = np.asarray(relative_velocity_B_m_s, dtype=float)
    speed = np.linalg.norm(v, axis=-1)
    safe = np.where(speed > 0.0, speed, 1.0)
    direction = -v / safe[..., None]
    pressure = 0.5 * np.asarray(density_kg_m3, dtype=float) * speed**2 * drag_coefficient
    return flux_force_and_torque(direction, pressure, faces, cop_offset_B_m)


def solar_pressure_N_m2(sun_distance_m: np.ndarray) -> np.ndarray:
    """S0/c scaled by (1 au / distance)^2 (N/m^2)."""
    d = np.asarray(sun_distance_m, dtype=float)
    return SOLAR_CONSTANT_W_M2 / SPEED_OF_LIGHT_M_S * (ASTRONOMICAL_UNIT_M / d) ** 2


def srp_faces_force_and_torque(sun_to_spacecraft_B: np.ndarray, sun_distance_m: np.ndarray,
                               reflectivity: float, faces: FlatFaces, cop_offset_B_m: np.ndarray,
                               in_shadow: np.ndarray | bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Eq 4.9 per face: p = (1 + kappa) S0/c (1 au / r_sun)^2, force along the Sun->spacecraft
    unit vector; zero in shadow."""
    lit = ~np.asarray(in_shadow, dtype=bool)
    pressure = (1.0 + reflectivity) * solar_pressure_N_m2(sun_distance_m) * lit
    return flux_force_and_torque(sun_to_spacecraft_B, pressure, faces, cop_offset_B_m)


def ideal_sail_force_and_torque(sun_to_spacecraft_B: np.ndarray, sun_distance_m: np.ndarray,
                                characteristic_acceleration_m_s2: float, mass_kg: float,
                                sail_normal_B: np.ndarray, cop_offset_B_m: np.ndarray,
                                in_shadow: np.ndarray | bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Eqs 5.5-5.8, ideal (perfectly reflecting, both sides) sail.

    F = m F0 (r_sun^ . n)^2 sign(r_sun^ . n) n with F0 = (1 au / |r_sun|)^2 a_c, so the
    force is along the sail normal and always away from the Sun; N = r_mp x F.
    """
    d = np.asarray(sun_to_spacecraft_B, dtype=float)
    n = np.asarray(sail_normal_B, dtype=float)
    cos_incidence = np.sum(d * n, axis=-1, keepdims=True)
    f0 = (ASTRONOMICAL_UNIT_M / np.asarray(sun_distance_m, dtype=float)) ** 2 * characteristic_acceleration_m_s2
    lit = ~np.asarray(in_shadow, dtype=bool)
    force = (mass_kg * f0 * lit)[..., None] * cos_incidence * np.abs(cos_incidence) * n
    return force, cross(cop_offset_B_m, force)

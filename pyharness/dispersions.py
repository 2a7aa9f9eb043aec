"""Seeded dispersions of the Monte Carlo campaign (issue 11). Each class is one documented
distribution, drawn from its own `numpy.random.Generator` (seeded by campaign seed, class
and run index through `numpy.random.SeedSequence`, so a run's draw does not depend on which
worker runs it or in which order).

Every run draws a manoeuvre: q0 and qf uniform on the unit sphere of quaternions (Haar
measure, Shoemake's method), T uniform in [60, 600] s. On top of it a class adds:

- ``nominal``: nothing else (the full environment at the vehicle's default orbit).
- ``inertia``: the plant's inertia differs from what the flight module assumes: each
  principal moment scaled by U(0.9, 1.1), products of inertia U(-0.02, 0.02) x the largest
  moment (kept positive definite); the flight module keeps the nominal diagonal.
- ``sensors``: gyro white noise sigma = 1e-5 rad/s per sample, constant bias N(0, (2e-5 rad/s)^2)
  per axis plus a random walk 1e-6 rad/s/sqrt(s); star-tracker attitude noise sigma = 2e-5 rad
  (about 4 arcsec) per axis.
- ``wheels``: per-wheel torque scale error U(0.95, 1.05) and each wheel axis tilted by 1 deg
  in a uniformly random direction (the applied body torque is M u, M's columns the scaled
  wheel axes).
- ``rates``: initial body rate uniform in the ball of radius 1e-3 rad/s.
- ``orbit``: circular orbit at altitude U(500, 800) km, inclination U(0, 180) deg, argument
  of latitude U(0, 360) deg, epoch uniform in 2024-2026.
- ``missed``: each control cycle is missed with probability 2%, in bursts of 1-3 cycles
  (the command is held; the flight module counts them).
- ``wheel_failure``: one wheel (uniform choice) delivers zero torque from the start.
- ``all``: inertia, sensors, wheels, rates, orbit and missed together.
"""

from __future__ import annotations

import math
from datetime import timedelta
from dataclasses import dataclass, field

import numpy as np

from pyharness.environment.epoch import Epoch

CLASSES = ("nominal", "inertia", "sensors", "wheels", "rates", "orbit", "missed", "wheel_failure", "all")
T_RANGE_S = (60.0, 600.0)
_CLASS_INDEX = {c: i for i, c in enumerate(CLASSES)}


def random_quaternion(rng: np.random.Generator) -> np.ndarray:
    """Uniform random unit quaternion (Shoemake), scalar first."""
    u1, u2, u3 = rng.random(3)
    a, b = math.sqrt(1.0 - u1), math.sqrt(u1)
    q = np.array([b * math.cos(2 * math.pi * u3), a * math.sin(2 * math.pi * u2),
                  a * math.cos(2 * math.pi * u2), b * math.sin(2 * math.pi * u3)])
    return q if q[0] >= 0.0 else -q


def random_manoeuvre(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, float]:
    """(q0, qf, T_s): T a whole number of 0.1 s cycles."""
    q0, qf = random_quaternion(rng), random_quaternion(rng)
    T = round(float(rng.uniform(*T_RANGE_S)), 1)
    return q0, qf, T


@dataclass
class Dispersion:
    """What a class draws for one run (nominal values when absent)."""

    cls: str = "nominal"
    inertia_kgm2: np.ndarray | None = None          # plant's full tensor
    gyro_noise_rad_s: float = 0.0
    gyro_bias_rad_s: np.ndarray = field(default_factory=lambda: np.zeros(3))
    gyro_bias_walk: float = 0.0
    attitude_noise_rad: float = 0.0
    actuator_matrix: np.ndarray | None = None       # applied body torque = M u
    w0_rad_s: np.ndarray = field(default_factory=lambda: np.zeros(3))
    altitude_m: float | None = None
    inclination_rad: float | None = None
    arg_lat_rad: float = 0.0
    epoch: Epoch | None = None
    missed_prob: float = 0.0
    failed_wheel: int = -1
    sensor_seed: int = 0
    missed_seed: int = 0

    def summary(self) -> dict:
        """Scalar description for the per-run rows."""
        return {
            "w0_rad_s": float(np.linalg.norm(self.w0_rad_s)),
            "altitude_km": (self.altitude_m / 1e3) if self.altitude_m is not None else None,
            "failed_wheel": int(self.failed_wheel),
        }


def _tilted(axis: np.ndarray, rng: np.random.Generator, angle: float) -> np.ndarray:
    perp = np.cross(axis, rng.normal(size=3))
    perp /= np.linalg.norm(perp)
    return math.cos(angle) * axis + math.sin(angle) * perp


def draw(cls: str, vehicle, seed: int, index: int) -> tuple[np.ndarray, np.ndarray, float, Dispersion]:
    """The manoeuvre and dispersion of run `index` of class `cls` for a campaign `seed`."""
    if cls not in _CLASS_INDEX:
        raise ValueError(f"unknown dispersion class {cls!r}; choose from {', '.join(CLASSES)}")
    ss = np.random.SeedSequence([int(seed), _CLASS_INDEX[cls], int(index)])
    man_ss, disp_ss = ss.spawn(2)
    # the manoeuvre depends on (seed, index) only, so every class flies the same manoeuvres
    q0, qf, T = random_manoeuvre(np.random.default_rng([int(seed), int(index)]))
    rng = np.random.default_rng(disp_ss)
    d = Dispersion(cls=cls, sensor_seed=int(rng.integers(2**31)), missed_seed=int(rng.integers(2**31)))
    parts = {"inertia", "sensors", "wheels", "rates", "orbit", "missed"} if cls == "all" else {cls}
    J0 = np.asarray(vehicle.inertia_kgm2, dtype=float)
    if "inertia" in parts:
        J = np.diag(np.diag(J0) * rng.uniform(0.9, 1.1, 3))
        jmax = float(np.max(np.diag(J0)))
        for i, j in ((0, 1), (0, 2), (1, 2)):
            J[i, j] = J[j, i] = rng.uniform(-0.02, 0.02) * jmax
        if np.min(np.linalg.eigvalsh(J)) > 0.0:
            d.inertia_kgm2 = J
    if "sensors" in parts:
        d.gyro_noise_rad_s = 1e-5
        d.gyro_bias_rad_s = rng.normal(0.0, 2e-5, 3)
        d.gyro_bias_walk = 1e-6
        d.attitude_noise_rad = 2e-5
    if "wheels" in parts:
        scale = rng.uniform(0.95, 1.05, 3)
        d.actuator_matrix = np.column_stack([scale[i] * _tilted(np.eye(3)[i], rng, math.radians(1.0)) for i in range(3)])
    if "rates" in parts:
        v = rng.normal(size=3)
        d.w0_rad_s = v / np.linalg.norm(v) * 1e-3 * rng.random() ** (1.0 / 3.0)
    if "orbit" in parts:
        d.altitude_m = float(rng.uniform(500e3, 800e3))
        d.inclination_rad = float(rng.uniform(0.0, math.pi))
        d.arg_lat_rad = float(rng.uniform(0.0, 2 * math.pi))
        start = Epoch.from_iso8601("2024-01-01T00:00:00Z").utc
        d.epoch = Epoch(start + timedelta(seconds=float(rng.uniform(0.0, 3 * 365.25 * 86400.0))))
    if "missed" in parts:
        d.missed_prob = 0.02
    if cls == "wheel_failure":
        d.failed_wheel = int(rng.integers(3))
        M = np.eye(3)
        M[d.failed_wheel, d.failed_wheel] = 0.0
        d.actuator_matrix = M
    return q0, qf, T, d

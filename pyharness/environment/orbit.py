"""Cartesian orbit model (thesis eq 4.4): two-body gravity, J2, RTN frame, RK4 propagation.

Positions r (m) and velocities v (m/s) are inertial: geocentric equatorial for an Earth
orbit, heliocentric ecliptic for a Sun orbit (thesis Sections 4.1.1 and 5.1.1). Every
function is vectorised over leading axes, vectors on the last axis. Drag and SRP
accelerations are the forces of `torques.py` divided by the vehicle mass; the caller adds
them through the `acceleration` callback of `propagate`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from pyharness.environment.constants import EARTH_EQUATORIAL_RADIUS_M, EARTH_J2, MU_EARTH_M3_S2


@dataclass(frozen=True)
class OrbitState:
    """Inertial position r_m (m) and velocity v_m_s (m/s)."""

    r_m: np.ndarray
    v_m_s: np.ndarray


def circular_orbit(radius_m: float, inclination_rad: float, raan_rad: float = 0.0,
                   argument_of_latitude_rad: float = 0.0,
                   mu_m3_s2: float = MU_EARTH_M3_S2) -> OrbitState:
    """State on a circular orbit of the given radius, inclination, RAAN and argument of latitude.

    With RAAN = 0 and argument of latitude 0 the spacecraft is on +X (the vernal equinox
    direction), moving towards +Y for a prograde orbit.
    """
    if not radius_m > 0.0:
        raise ValueError(f"orbit radius must be positive, got {radius_m}")
    cO, sO = np.cos(raan_rad), np.sin(raan_rad)
    ci, si = np.cos(inclination_rad), np.sin(inclination_rad)
    node = np.array([cO, sO, 0.0])
    in_plane = np.array([-sO * ci, cO * ci, si])
    cu, su = np.cos(argument_of_latitude_rad), np.sin(argument_of_latitude_rad)
    speed = np.sqrt(mu_m3_s2 / radius_m)
    return OrbitState(radius_m * (cu * node + su * in_plane), speed * (-su * node + cu * in_plane))


def two_body_acceleration(r_m: np.ndarray, mu_m3_s2: float = MU_EARTH_M3_S2) -> np.ndarray:
    """Point-mass gravity -mu r / |r|^3 (m/s^2)."""
    r = np.asarray(r_m, dtype=float)
    n = np.linalg.norm(r, axis=-1, keepdims=True)
    return -mu_m3_s2 * r / n**3


def j2_acceleration(r_m: np.ndarray, mu_m3_s2: float = MU_EARTH_M3_S2, j2: float = EARTH_J2,
                    body_radius_m: float = EARTH_EQUATORIAL_RADIUS_M) -> np.ndarray:
    """Oblateness (J2) perturbing acceleration (m/s^2) in the body's equatorial frame."""
    r = np.asarray(r_m, dtype=float)
    x, y, z = r[..., 0], r[..., 1], r[..., 2]
    r2 = x * x + y * y + z * z
    k = -1.5 * j2 * mu_m3_s2 * body_radius_m**2 / r2**2.5
    z2 = 5.0 * z * z / r2
    return np.stack([k * x * (1.0 - z2), k * y * (1.0 - z2), k * z * (3.0 - z2)], axis=-1)


def j2_nodal_regression_rate(semi_major_axis_m: float, eccentricity: float, inclination_rad: float,
                             mu_m3_s2: float = MU_EARTH_M3_S2, j2: float = EARTH_J2,
                             body_radius_m: float = EARTH_EQUATORIAL_RADIUS_M) -> float:
    """Secular RAAN rate (rad/s) from J2: -3/2 n J2 (R/p)^2 cos i."""
    n = np.sqrt(mu_m3_s2 / semi_major_axis_m**3)
    p = semi_major_axis_m * (1.0 - eccentricity**2)
    return float(-1.5 * n * j2 * (body_radius_m / p) ** 2 * np.cos(inclination_rad))


def right_ascension_of_ascending_node(r_m: np.ndarray, v_m_s: np.ndarray) -> np.ndarray:
    """RAAN (rad, in (-pi, pi]) of the osculating orbit."""
    h = np.cross(r_m, v_m_s)
    return np.arctan2(h[..., 0], -h[..., 1])


def inclination(r_m: np.ndarray, v_m_s: np.ndarray) -> np.ndarray:
    """Osculating inclination (rad)."""
    h = np.cross(r_m, v_m_s)
    return np.arccos(h[..., 2] / np.linalg.norm(h, axis=-1))


def rtn_frame(r_m: np.ndarray, v_m_s: np.ndarray) -> np.ndarray:
    """Matrix (..., 3, 3) whose columns are R, T, N in inertial axes (maps RTN -> inertial).

    R is along r, N along r x v (orbit normal), T = N x R (thesis Section 4.1.1).
    """
    r = np.asarray(r_m, dtype=float)
    v = np.asarray(v_m_s, dtype=float)
    radial = r / np.linalg.norm(r, axis=-1, keepdims=True)
    h = np.cross(r, v)
    normal = h / np.linalg.norm(h, axis=-1, keepdims=True)
    transverse = np.cross(normal, radial)
    return np.stack([radial, transverse, normal], axis=-1)


def rtn_rate(r_m: np.ndarray, v_m_s: np.ndarray, perturbing_acceleration_m_s2: np.ndarray | None = None) -> np.ndarray:
    """Angular velocity w_oi (rad/s, inertial components) of the RTN frame.

    w_oi = |h|/r^2 N + (r a_N / |h|) R, where a_N is the out-of-plane part of the
    perturbing acceleration (zero by default; it is ~1e-9 of the first term in LEO).
    """
    r = np.asarray(r_m, dtype=float)
    v = np.asarray(v_m_s, dtype=float)
    h = np.cross(r, v)
    r2 = np.sum(r * r, axis=-1, keepdims=True)
    rate = h / r2
    if perturbing_acceleration_m_s2 is not None:
        a = np.asarray(perturbing_acceleration_m_s2, dtype=float)
        h_norm = np.linalg.norm(h, axis=-1, keepdims=True)
        a_normal = np.sum(a * h, axis=-1, keepdims=True) / h_norm
        rate = rate + (a_normal / h_norm) * r  # r a_N / |h| along R = r/|r| times |r|
    return rate


def rtn_quaternion(r_m: np.ndarray, v_m_s: np.ndarray) -> np.ndarray:
    """Scalar-first quaternion mapping RTN components to inertial ones (like q body->inertial)."""
    return dcm_to_quaternion(rtn_frame(r_m, v_m_s))


def dcm_to_quaternion(dcm: np.ndarray) -> np.ndarray:
    """Unit quaternion q (scalar first, q0 >= 0) with R(q) = dcm (Shepperd's method)."""
    m = np.asarray(dcm, dtype=float)
    tr = m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2]
    candidates = np.stack([tr, m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]], axis=-1)
    pick = np.argmax(candidates, axis=-1)
    q = np.empty(m.shape[:-2] + (4,))
    # each branch from the largest diagonal term
    b0 = np.sqrt(np.maximum(1.0 + tr, 0.0)) * 0.5
    b1 = np.sqrt(np.maximum(1.0 + 2 * m[..., 0, 0] - tr, 0.0)) * 0.5
    b2 = np.sqrt(np.maximum(1.0 + 2 * m[..., 1, 1] - tr, 0.0)) * 0.5
    b3 = np.sqrt(np.maximum(1.0 + 2 * m[..., 2, 2] - tr, 0.0)) * 0.5
    d21 = m[..., 2, 1] - m[..., 1, 2]
    d02 = m[..., 0, 2] - m[..., 2, 0]
    d10 = m[..., 1, 0] - m[..., 0, 1]
    s01 = m[..., 0, 1] + m[..., 1, 0]
    s02 = m[..., 0, 2] + m[..., 2, 0]
    s12 = m[..., 1, 2] + m[..., 2, 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        options = [
            np.stack([b0, d21 / (4 * b0), d02 / (4 * b0), d10 / (4 * b0)], axis=-1),
            np.stack([d21 / (4 * b1), b1, s01 / (4 * b1), s02 / (4 * b1)], axis=-1),
            np.stack([d02 / (4 * b2), s01 / (4 * b2), b2, s12 / (4 * b2)], axis=-1),
            np.stack([d10 / (4 * b3), s02 / (4 * b3), s12 / (4 * b3), b3], axis=-1),
        ]
    for k in range(4):
        sel = pick == k
        q[sel] = options[k][sel]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0.0, -q, q)


def rtn_quaternion_scalar(r_m, v_m_s) -> tuple[float, float, float, float]:
    """`rtn_quaternion` of one state on Python floats (the per-cycle call of the closed loop;
    a numpy call on 3-vectors costs ~50x this). The same frame and Shepperd branch rule,
    q0 >= 0; tests/test_orbit.py checks it against the vectorised version."""
    x, y, z = (float(a) for a in r_m)
    vx, vy, vz = (float(a) for a in v_m_s)
    rn = math.sqrt(x * x + y * y + z * z)
    r0, r1, r2 = x / rn, y / rn, z / rn
    h0, h1, h2 = y * vz - z * vy, z * vx - x * vz, x * vy - y * vx
    hn = math.sqrt(h0 * h0 + h1 * h1 + h2 * h2)
    n0, n1, n2 = h0 / hn, h1 / hn, h2 / hn
    t0, t1, t2 = n1 * r2 - n2 * r1, n2 * r0 - n0 * r2, n0 * r1 - n1 * r0
    # columns R, T, N: m[i][j] = (R, T, N)[j][i]
    m00, m01, m02 = r0, t0, n0
    m10, m11, m12 = r1, t1, n1
    m20, m21, m22 = r2, t2, n2
    tr = m00 + m11 + m22
    pick = max(range(4), key=(tr, m00, m11, m22).__getitem__)
    if pick == 0:
        b = math.sqrt(max(1.0 + tr, 0.0)) * 0.5
        q = (b, (m21 - m12) / (4 * b), (m02 - m20) / (4 * b), (m10 - m01) / (4 * b))
    elif pick == 1:
        b = math.sqrt(max(1.0 + 2 * m00 - tr, 0.0)) * 0.5
        q = ((m21 - m12) / (4 * b), b, (m01 + m10) / (4 * b), (m02 + m20) / (4 * b))
    elif pick == 2:
        b = math.sqrt(max(1.0 + 2 * m11 - tr, 0.0)) * 0.5
        q = ((m02 - m20) / (4 * b), (m01 + m10) / (4 * b), b, (m12 + m21) / (4 * b))
    else:
        b = math.sqrt(max(1.0 + 2 * m22 - tr, 0.0)) * 0.5
        q = ((m10 - m01) / (4 * b), (m02 + m20) / (4 * b), (m12 + m21) / (4 * b), b)
    s = 1.0 / math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    if q[0] < 0.0:
        s = -s
    return (q[0] * s, q[1] * s, q[2] * s, q[3] * s)


AccelerationFn = Callable[[float, np.ndarray, np.ndarray], np.ndarray]


def propagate(r0_m: np.ndarray, v0_m_s: np.ndarray, sample_times_s: np.ndarray,
              acceleration: AccelerationFn, max_step_s: float = 10.0) -> OrbitState:
    """Integrate r'' = acceleration(t, r, v) with fixed-step RK4; states at `sample_times_s`.

    `sample_times_s` must start at 0 and increase; each interval is split into equal RK4
    steps no longer than `max_step_s`. Returns arrays of shape (len(sample_times_s), 3).
    """
    times = np.asarray(sample_times_s, dtype=float)
    if times.ndim != 1 or times.size == 0 or times[0] != 0.0 or np.any(np.diff(times) <= 0.0):
        raise ValueError("sample times must start at 0 and strictly increase")
    r = np.array(r0_m, dtype=float)
    v = np.array(v0_m_s, dtype=float)
    rs = np.empty((times.size, 3))
    vs = np.empty((times.size, 3))
    rs[0], vs[0] = r, v
    t = 0.0
    for k in range(1, times.size):
        interval = times[k] - times[k - 1]
        n = max(1, int(np.ceil(interval / max_step_s - 1e-12)))
        h = interval / n
        for _ in range(n):
            a1 = acceleration(t, r, v)
            r2, v2 = r + 0.5 * h * v, v + 0.5 * h * a1
            a2 = acceleration(t + 0.5 * h, r2, v2)
            r3, v3 = r + 0.5 * h * v2, v + 0.5 * h * a2
            a3 = acceleration(t + 0.5 * h, r3, v3)
            r4, v4 = r + h * v3, v + h * a3
            a4 = acceleration(t + h, r4, v4)
            r = r + (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4)
            v = v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
            t += h
        t = times[k]
        rs[k], vs[k] = r, v
    return OrbitState(rs, vs)

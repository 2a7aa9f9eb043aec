"""Plant dynamics (split out of pyharness/plant.py, issue 11): the constants and held
values of a run, the disturbance torques and the right-hand side of docs/derivations.md §1 / §7 and
thesis eqs 2.29, 4.1, 4.3, 4.4, on Python floats (the reference model; the compiled twin is
pyharness/csim). See pyharness/plant.py for the equations and frames."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from pyharness.environment.constants import (
    EARTH_EQUATORIAL_RADIUS_M,
    EARTH_J2,
    EARTH_ROTATION_RATE_RAD_S,
    MU_EARTH_M3_S2,
)
from pyharness.environment.space_environment import SpaceEnvironment
from pyharness.vehicles import Vehicle


def _clip(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@dataclass(frozen=True)
class _Constants:
    """Everything the right-hand side needs that is fixed for a run (Python floats)."""

    j: tuple
    j_inv: tuple
    mu: float
    j2_coef: float          # -3/2 J2 mu R^2, zero when J2 is off
    earth: bool
    gravity_gradient: bool
    magnetic: bool
    drag: bool
    srp: bool
    ideal_sail: bool
    mass: float
    faces: tuple
    cop: tuple
    drag_coefficient: float
    residual_dipole: tuple
    sail_normal: tuple


def _constants(vehicle: Vehicle, env: SpaceEnvironment) -> _Constants:
    j = np.asarray(vehicle.inertia_kgm2, dtype=float)
    s = env.switches
    earth = env.central_body == "earth"
    faces = tuple(tuple(float(x) for x in (*n, a, *c)) for n, a, c in
                  zip(vehicle.faces.normals_B, vehicle.faces.areas_m2, vehicle.faces.centroids_B_m))
    return _Constants(
        j=tuple(j.ravel().tolist()), j_inv=tuple(np.linalg.inv(j).ravel().tolist()), mu=env.mu_m3_s2,
        j2_coef=(-1.5 * EARTH_J2 * MU_EARTH_M3_S2 * EARTH_EQUATORIAL_RADIUS_M**2) if (s.j2 and earth) else 0.0,
        earth=earth, gravity_gradient=s.gravity_gradient, magnetic=s.magnetic and earth,
        drag=s.drag and earth and vehicle.drag_coefficient > 0.0, srp=s.srp,
        ideal_sail=vehicle.srp_model == "ideal_sail", mass=float(vehicle.mass_kg), faces=faces,
        cop=tuple(float(x) for x in vehicle.cop_offset_B_m), drag_coefficient=float(vehicle.drag_coefficient),
        residual_dipole=tuple(float(x) for x in vehicle.residual_dipole_B_Am2),
        sail_normal=tuple(float(x) for x in vehicle.sail_normal_B),
    )


_ZERO3 = (0.0, 0.0, 0.0)


@dataclass
class _Held:
    """Values held over one control cycle (Python floats). `_ZERO3` (by identity) marks an
    absent term so the right-hand side can skip it."""

    field_I: tuple = _ZERO3
    density: float = 0.0
    sun_to_sc_I: tuple = (1.0, 0.0, 0.0)
    srp_pressure: float = 0.0    # faces: (1+kappa) S0/c (au/d)^2; sail: m a_c (au/d)^2; 0 in shadow
    motor: tuple = _ZERO3        # tau = dh_w/dt
    actuator: tuple = _ZERO3     # generic actuator torque
    dipole: tuple = _ZERO3       # magnetorquer dipole


def _flux(d, pressure, faces, cop):
    """Scalar twin of torques.flux_force_and_torque: (force, torque) tuples."""
    dx, dy, dz = d
    wsum = cx = cy = cz = 0.0
    for nx, ny, nz, area, fx, fy, fz in faces:
        c = -(nx * dx + ny * dy + nz * dz)
        if c > 0.0:
            w = area * c
            wsum += w
            cx += w * fx
            cy += w * fy
            cz += w * fz
    k = pressure * wsum
    force = (k * dx, k * dy, k * dz)
    cm = (pressure * cx, pressure * cy, pressure * cz)
    t1 = _cross(cop, force)
    t2 = _cross(cm, d)
    return force, (t1[0] + t2[0], t1[1] + t2[1], t1[2] + t2[2])


def _dcm(q0, q1, q2, q3):
    """R(q/|q|) as a row-major 9-tuple (body -> inertial)."""
    s = 1.0 / (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    return ((q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3) * s, 2.0 * (q1 * q2 - q0 * q3) * s, 2.0 * (q1 * q3 + q0 * q2) * s,
            2.0 * (q1 * q2 + q0 * q3) * s, (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3) * s, 2.0 * (q2 * q3 - q0 * q1) * s,
            2.0 * (q1 * q3 - q0 * q2) * s, 2.0 * (q2 * q3 + q0 * q1) * s, (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) * s)


def _to_body(m, x, y, z):
    return (m[0] * x + m[3] * y + m[6] * z, m[1] * x + m[4] * y + m[7] * z, m[2] * x + m[5] * y + m[8] * z)


def _disturbances(y, m, c: _Constants, h: _Held):
    """Disturbance torques (gg, magnetic, drag, srp), magnetorquer torque and the drag+SRP
    force, all body axes, at state y with DCM m."""
    x, yy, z = y[10], y[11], y[12]
    gg = mag = drag = srp = mtq = force = _ZERO3
    if c.gravity_gradient:
        rb = _to_body(m, x, yy, z)
        j = c.j
        jr = (j[0] * rb[0] + j[1] * rb[1] + j[2] * rb[2], j[3] * rb[0] + j[4] * rb[1] + j[5] * rb[2],
              j[6] * rb[0] + j[7] * rb[1] + j[8] * rb[2])
        r2 = x * x + yy * yy + z * z
        k = 3.0 * c.mu / (r2 * r2 * math.sqrt(r2))
        cr = _cross(rb, jr)
        gg = (k * cr[0], k * cr[1], k * cr[2])
    if c.magnetic or h.dipole is not _ZERO3:
        bf = h.field_I
        bb = _to_body(m, bf[0], bf[1], bf[2])
        if c.magnetic:
            mag = _cross(c.residual_dipole, bb)
        if h.dipole is not _ZERO3:
            mtq = _cross(h.dipole, bb)
    if c.drag:
        we = EARTH_ROTATION_RATE_RAD_S
        vb = _to_body(m, y[13] + we * yy, y[14] - we * x, y[15])
        speed = math.sqrt(vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2])
        if speed > 0.0:
            inv = -1.0 / speed
            f, drag = _flux((vb[0] * inv, vb[1] * inv, vb[2] * inv), 0.5 * h.density * speed * speed * c.drag_coefficient,
                            c.faces, c.cop)
            force = f
    if h.srp_pressure != 0.0:
        s = h.sun_to_sc_I
        db = _to_body(m, s[0], s[1], s[2])
        if c.ideal_sail:
            n = c.sail_normal
            ci = db[0] * n[0] + db[1] * n[1] + db[2] * n[2]
            k = h.srp_pressure * ci * abs(ci)
            f = (k * n[0], k * n[1], k * n[2])
            srp = _cross(c.cop, f)
        else:
            f, srp = _flux(db, h.srp_pressure, c.faces, c.cop)
        force = (force[0] + f[0], force[1] + f[1], force[2] + f[2])
    return gg, mag, drag, srp, mtq, force


def _make_rhs(c: _Constants, h: _Held) -> Callable[[list], list]:
    ji = c.j_inv
    j = c.j
    mu = c.mu
    j2 = c.j2_coef
    tau1, tau2, tau3 = h.motor
    act = h.actuator
    inv_mass = 1.0 / c.mass
    attitude_dependent = (c.gravity_gradient or c.magnetic or c.drag or h.srp_pressure != 0.0
                          or h.dipole is not _ZERO3)
    none = (_ZERO3,) * 6

    def rhs(y):
        q0, q1, q2, q3, w1, w2, w3, h1, h2, h3, x, yy, z, vx, vy, vz, _ = y
        if attitude_dependent:
            m = _dcm(q0, q1, q2, q3)
            gg, mag, drag, srp, mtq, f = _disturbances(y, m, c, h)
        else:
            gg, mag, drag, srp, mtq, f = none
        # wheel torque on the body, N_w = -tau - w x h_w
        nw1 = -tau1 - (w2 * h3 - w3 * h2)
        nw2 = -tau2 - (w3 * h1 - w1 * h3)
        nw3 = -tau3 - (w1 * h2 - w2 * h1)
        nc1 = nw1 + mtq[0] + act[0]
        nc2 = nw2 + mtq[1] + act[1]
        nc3 = nw3 + mtq[2] + act[2]
        l1 = j[0] * w1 + j[1] * w2 + j[2] * w3
        l2 = j[3] * w1 + j[4] * w2 + j[5] * w3
        l3 = j[6] * w1 + j[7] * w2 + j[8] * w3
        t1 = -(w2 * l3 - w3 * l2) + nc1 + gg[0] + mag[0] + drag[0] + srp[0]
        t2 = -(w3 * l1 - w1 * l3) + nc2 + gg[1] + mag[1] + drag[1] + srp[1]
        t3 = -(w1 * l2 - w2 * l1) + nc3 + gg[2] + mag[2] + drag[2] + srp[2]
        r2 = x * x + yy * yy + z * z
        r = math.sqrt(r2)
        g = -mu / (r2 * r)
        ax, ay, az = g * x, g * yy, g * z
        if j2 != 0.0:
            k = j2 / (r2 * r2 * r)
            z5 = 5.0 * z * z / r2
            ax += k * x * (1.0 - z5)
            ay += k * yy * (1.0 - z5)
            az += k * z * (3.0 - z5)
        if f is not _ZERO3:
            ax += (m[0] * f[0] + m[1] * f[1] + m[2] * f[2]) * inv_mass
            ay += (m[3] * f[0] + m[4] * f[1] + m[5] * f[2]) * inv_mass
            az += (m[6] * f[0] + m[7] * f[1] + m[8] * f[2]) * inv_mass
        return [
            -0.5 * (q1 * w1 + q2 * w2 + q3 * w3),
            0.5 * (q0 * w1 + q2 * w3 - q3 * w2),
            0.5 * (q0 * w2 - q1 * w3 + q3 * w1),
            0.5 * (q0 * w3 + q1 * w2 - q2 * w1),
            ji[0] * t1 + ji[1] * t2 + ji[2] * t3,
            ji[3] * t1 + ji[4] * t2 + ji[5] * t3,
            ji[6] * t1 + ji[7] * t2 + ji[8] * t3,
            tau1, tau2, tau3,
            vx, vy, vz, ax, ay, az,
            math.sqrt(nc1 * nc1 + nc2 * nc2 + nc3 * nc3),
        ]

    return rhs



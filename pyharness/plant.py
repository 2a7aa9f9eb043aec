"""Spacecraft plant: rigid body with reaction wheels, magnetorquers or a generic torque
actuator, on an orbit, in a `SpaceEnvironment`; fixed-step RK4 and a control loop.

State (SI units): `q` body->inertial quaternion (scalar first, `v_I = R(q) v_B`), `w_B`
body rate (rad/s, body axes), `h_w` wheel momentum (N m s, body axes; three wheels along
the body axes), `r`, `v` inertial position and velocity (m, m/s).

Dynamics (thesis eqs 2.29, 4.1, 4.3, 4.4; FORMULAS sections 1 and 7):

    dq/dt   = 1/2 q (x) [0, w]
    J dw/dt = -w x (J w) + N_w + N_mtq + N_act + N_dist
    N_w     = -dh_w/dt - w x h_w                  (torque of the wheels on the body)
    dh_w/dt = tau                                 (wheel motor torque, held per cycle)
    d2r/dt2 = -mu r/|r|^3 + a_J2 + (F_drag + F_srp)/m

so J dw/dt = -w x (J w + h_w) - tau + N_mtq + N_act + N_dist: the gyroscopic term
w x h_w enters once.

Control cycle (period `control_dt_s`): the environment fields (Sun, shadow, magnetic
field, density) are sampled at the cycle start and held; the sensors are read and the
controller called once; the actuator limits turn its `Command` into held actuator
settings; then `substeps` RK4 steps integrate the state. Within a cycle the wheel motor
torque tau is constant, so h_w moves linearly and the momentum limit is met exactly.

Wheel limits (per axis, Table 4.2 / 5.2), `wheel_limit_mode`:
- "body_torque" (default, the thesis accounting of FORMULAS section 7): the commanded body
  torque u is saturated at `max_torque_Nm`, then rate-limited (|change per cycle| <=
  `torque_rate_limit_Nm_s` * dt); tau = -u - w x h_w at the cycle start.
- "motor_torque" (a physical motor limit): tau = -u - w x h_w is saturated and rate-limited.
In both modes tau is finally clipped so that |h_w| <= `max_momentum_Nms` at the cycle end
(a wheel at its limit cannot accelerate further that way); the body torque then differs
from the command.

Accounting: `accumulated_torque_Nms` = integral of |N_w + N_mtq + N_act| dt (integrated
by RK4 with the state, the thesis's IN), `accumulated_motor_torque_Nms` = integral of
|dh_w/dt| dt.

Performance: the RK4 right-hand side works on Python floats (a 3-vector numpy call costs
about as much as the whole scalar expression); the vectorised models in
`pyharness.environment.torques` are the reference and `tests/test_plant_env.py` checks that
both give the same torques.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Literal, Protocol, Union

import numpy as np

from pyharness.environment.constants import (
    ASTRONOMICAL_UNIT_M,
    EARTH_EQUATORIAL_RADIUS_M,
    EARTH_J2,
    EARTH_ROTATION_RATE_RAD_S,
    MU_EARTH_M3_S2,
    MU_SUN_M3_S2,
)
from pyharness.environment.orbit import circular_orbit, rtn_quaternion
from pyharness.environment.space_environment import TORQUE_NAMES, SpaceEnvironment
from pyharness.environment.torques import solar_pressure_N_m2
from pyharness.sensors import Sensors
from pyharness.vehicles import Vehicle

WheelLimitMode = Literal["body_torque", "motor_torque"]


# --------------------------------------------------------------------------- state, I/O


@dataclass
class PlantState:
    """Full plant state at time `t_s` (s after the environment epoch)."""

    q: np.ndarray                 # (4,) body -> inertial
    w_B_rad_s: np.ndarray         # (3,)
    h_w_B_Nms: np.ndarray         # (3,) wheel momentum, body axes
    r_I_m: np.ndarray             # (3,)
    v_I_m_s: np.ndarray           # (3,)
    t_s: float = 0.0

    def copy(self) -> "PlantState":
        return PlantState(self.q.copy(), self.w_B_rad_s.copy(), self.h_w_B_Nms.copy(),
                          self.r_I_m.copy(), self.v_I_m_s.copy(), self.t_s)


def initial_state(vehicle: Vehicle, q=(1.0, 0.0, 0.0, 0.0), w_B_rad_s=(0.0, 0.0, 0.0),
                  h_w_B_Nms=(0.0, 0.0, 0.0), *, altitude_m: float | None = None,
                  radius_m: float | None = None, inclination_rad: float | None = None,
                  raan_rad: float = 0.0, arg_lat_rad: float = 0.0) -> PlantState:
    """A state on a circular orbit around the vehicle's central body.

    Defaults: the vehicle's orbit (nanosat 600 km, sail A 800 km, sail B 0.24 au),
    inclination 98 deg around the Earth (the thesis gives none) and 0 around the Sun
    (ecliptic), starting on +X (the vernal equinox direction, thesis Section 4.4).
    """
    earth = vehicle.central_body == "earth"
    if radius_m is None:
        if earth:
            altitude = vehicle.default_altitude_m if altitude_m is None else altitude_m
            radius_m = EARTH_EQUATORIAL_RADIUS_M + float(altitude)
        else:
            if altitude_m is not None:
                raise ValueError("a heliocentric orbit is given by radius_m, not altitude_m")
            radius_m = float(vehicle.default_radius_m)
    if inclination_rad is None:
        inclination_rad = math.radians(98.0) if earth else 0.0
    orbit = circular_orbit(radius_m, inclination_rad, raan_rad, arg_lat_rad,
                           MU_EARTH_M3_S2 if earth else MU_SUN_M3_S2)
    qa = np.asarray(q, dtype=float)
    return PlantState(qa / np.linalg.norm(qa), np.array(w_B_rad_s, dtype=float),
                      np.array(h_w_B_Nms, dtype=float), orbit.r_m, orbit.v_m_s)


@dataclass(frozen=True)
class Command:
    """Controller output: desired control torque on the body (N m, body axes) and, for a
    vehicle with magnetorquers, their dipole (A m^2, body axes)."""

    torque_B_Nm: np.ndarray = field(default_factory=lambda: np.zeros(3))
    dipole_B_Am2: np.ndarray | None = None


@dataclass(frozen=True)
class Measurement:
    """What the controller sees at a cycle start. `q` and `w_B_rad_s` come from the sensors;
    the rest is ideal. Inertial components unless the name says B (body)."""

    t_s: float
    q: np.ndarray
    w_B_rad_s: np.ndarray
    h_w_B_Nms: np.ndarray
    r_I_m: np.ndarray
    v_I_m_s: np.ndarray
    w_oi_I_rad_s: np.ndarray      # angular velocity of the RTN frame (eq 5.2's w_oi)
    field_B_T: np.ndarray         # magnetometer (true attitude)
    sun_B: np.ndarray             # spacecraft -> Sun unit vector (true attitude)
    eclipse: bool

    @property
    def q_rtn_to_inertial(self) -> np.ndarray:
        """Quaternion of the RTN frame (maps RTN components to inertial)."""
        return rtn_quaternion(self.r_I_m, self.v_I_m_s)


class Controller(Protocol):
    """Called once per control cycle. Return a `Command`, or a 3-vector body torque (N m)."""

    def __call__(self, t_s: float, measurement: Measurement) -> Union[Command, np.ndarray]: ...


@dataclass
class SimulationRecord:
    """Per-cycle history. Arrays of N+1 rows hold the state at the cycle boundaries
    (t = 0, dt, ..., N dt); arrays of N rows hold values at each cycle start."""

    t_s: np.ndarray                    # (N+1,)
    q: np.ndarray                      # (N+1, 4)
    w_B_rad_s: np.ndarray              # (N+1, 3)
    h_w_B_Nms: np.ndarray              # (N+1, 3)
    r_I_m: np.ndarray                  # (N+1, 3)
    v_I_m_s: np.ndarray                # (N+1, 3)
    accumulated_torque_Nms: np.ndarray        # (N+1,) integral |N_w + N_mtq + N_act| dt
    accumulated_motor_torque_Nms: np.ndarray  # (N+1,) integral |dh_w/dt| dt
    torque_command_Nm: np.ndarray      # (N, 3) controller output
    wheel_torque_on_body_Nm: np.ndarray  # (N, 3) N_w = -dh_w/dt - w x h_w at cycle start
    wheel_motor_torque_Nm: np.ndarray  # (N, 3) -dh_w/dt (held over the cycle)
    actuator_torque_Nm: np.ndarray     # (N, 3) generic actuator torque (held)
    magnetorquer_dipole_Am2: np.ndarray  # (N, 3) applied dipole (held)
    magnetorquer_torque_Nm: np.ndarray   # (N, 3) at cycle start
    control_torque_Nm: np.ndarray      # (N, 3) sum of the three above at cycle start
    disturbance_torques_Nm: dict[str, np.ndarray]  # name -> (N, 3) at cycle start
    eclipse: np.ndarray                # (N,) bool
    wheel_inertia_kgm2: float | None = None

    @property
    def torque_applied_Nm(self) -> np.ndarray:
        """Control torque on the body at each cycle start (alias of control_torque_Nm)."""
        return self.control_torque_Nm

    @property
    def wheel_speed_rad_s(self) -> np.ndarray:
        """Wheel speeds h_w / J_w (rad/s, relative to the body's rate about the axis ignored)."""
        if self.wheel_inertia_kgm2 is None:
            raise AttributeError("this vehicle has no reaction wheels")
        return self.h_w_B_Nms / self.wheel_inertia_kgm2


# --------------------------------------------------------------------------- the plant


class Plant:
    """A vehicle and its state; `simulate` advances it in a `SpaceEnvironment`."""

    def __init__(self, vehicle: Vehicle, state: PlantState, *,
                 wheel_limit_mode: WheelLimitMode = "body_torque") -> None:
        if wheel_limit_mode not in ("body_torque", "motor_torque"):
            raise ValueError(f"wheel_limit_mode must be 'body_torque' or 'motor_torque', got {wheel_limit_mode!r}")
        j = np.asarray(vehicle.inertia_kgm2, dtype=float)
        if j.shape != (3, 3) or not np.allclose(j, j.T) or np.any(np.linalg.eigvalsh(j) <= 0):
            raise ValueError("inertia must be a symmetric positive-definite 3x3 matrix")
        self.vehicle = vehicle
        self.state = state.copy()
        self.wheel_limit_mode = wheel_limit_mode
        w = vehicle.wheels
        if w is not None and np.any(np.abs(self.state.h_w_B_Nms) > w.max_momentum_Nms):
            raise ValueError("initial wheel momentum exceeds the momentum limit")
        if w is None and np.any(self.state.h_w_B_Nms != 0.0):
            raise ValueError(f"vehicle {vehicle.name} has no wheels but h_w is not zero")
        # last applied (rate-limited) quantity, body or motor torque: Python floats
        self._previous_limited = [0.0, 0.0, 0.0]

    def reset_rate_limits(self, previous=None) -> None:
        """Set the value the next cycle's rate limit starts from (default zero)."""
        self._previous_limited = [0.0, 0.0, 0.0] if previous is None else _vector3(previous, "previous")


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


def _rk4(rhs, y: list, step: float, n: int) -> list:
    half = 0.5 * step
    sixth = step / 6.0
    for _ in range(n):
        k1 = rhs(y)
        k2 = rhs([a + half * b for a, b in zip(y, k1)])
        k3 = rhs([a + half * b for a, b in zip(y, k2)])
        k4 = rhs([a + step * b for a, b in zip(y, k3)])
        y = [a + sixth * (b1 + 2.0 * (b2 + b3) + b4) for a, b1, b2, b3, b4 in zip(y, k1, k2, k3, k4)]
        s = 1.0 / math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[3] * y[3])
        y[0] *= s
        y[1] *= s
        y[2] *= s
        y[3] *= s
    return y


# --------------------------------------------------------------------------- actuators


def _as_command(out) -> Command:
    if out is None:
        return Command()
    if isinstance(out, Command):
        return out
    return Command(np.asarray(out, dtype=float))


def _vector3(value, name: str) -> list:
    """A finite 3-vector as a list of Python floats (ValueError otherwise)."""
    a = np.asarray(value, dtype=float).reshape(-1).tolist()
    if len(a) != 3 or not all(map(math.isfinite, a)):
        raise ValueError(f"{name} must be a finite 3-vector, got {value!r}")
    return a


_NO_COMMAND = Command()


def _wheel_motor_torque(plant: Plant, u: list, w: list, hw: list, dt: float) -> tuple:
    """Limited motor torque tau = dh_w/dt for a commanded body torque u (see module doc)."""
    spec = plant.vehicle.wheels
    gyro = _cross(w, hw)
    prev = plant._previous_limited
    step = spec.torque_rate_limit_Nm_s * dt
    tmax = spec.max_torque_Nm
    hmax = spec.max_momentum_Nms
    body_mode = plant.wheel_limit_mode == "body_torque"
    tau = [0.0, 0.0, 0.0]
    for i in range(3):
        if body_mode:
            body = _clip(_clip(u[i], -tmax, tmax), prev[i] - step, prev[i] + step)
            t = -body - gyro[i]
        else:
            t = _clip(_clip(-u[i] - gyro[i], -tmax, tmax), prev[i] - step, prev[i] + step)
        tau[i] = _clip(t, (-hmax - hw[i]) / dt, (hmax - hw[i]) / dt)
    plant._previous_limited = [-tau[i] - gyro[i] for i in range(3)] if body_mode else list(tau)
    return tuple(tau)


def _generic_actuator_torque(plant: Plant, u: list, dt: float) -> tuple:
    spec = plant.vehicle.torque_actuator
    prev = plant._previous_limited
    step = spec.torque_rate_limit_Nm_s * dt
    out = []
    for i in range(3):
        v = u[i]
        if spec.max_torque_Nm is not None:
            v = _clip(v, -spec.max_torque_Nm, spec.max_torque_Nm)
        out.append(_clip(v, prev[i] - step, prev[i] + step))
    plant._previous_limited = out
    return tuple(out)


# --------------------------------------------------------------------------- simulation

#: The environment fields of this many seconds of cycle starts are evaluated in one
#: vectorised call, at positions predicted by a third-order Taylor series of the orbit
#: (error below 1 cm over 5 s in LEO; the fields change by < 1e-8 over 1 cm).
ENVIRONMENT_BATCH_S = 5.0


def _sample_ahead(env: SpaceEnvironment, vehicle: Vehicle, c: _Constants, t: float, r: np.ndarray,
                  v: np.ndarray, dt: float, count: int, need_field: bool, need_density: bool) -> list[tuple]:
    """Held fields (field_I, density, sun_to_sc_I, srp_pressure, eclipse) for `count` cycle starts."""
    tau = dt * np.arange(count)[:, None]
    r2 = float(r @ r)
    a = env.gravity_acceleration(r)
    jerk = -env.mu_m3_s2 / r2**1.5 * (v - 3.0 * float(r @ v) / r2 * r)
    positions = r + v * tau + 0.5 * a * tau**2 + jerk * tau**3 / 6.0
    smp = env.sample(t + tau[:, 0], positions, with_field=need_field, with_density=need_density)
    if c.ideal_sail:
        pressure = vehicle.mass_kg * vehicle.sail_characteristic_acceleration_m_s2 * (
            ASTRONOMICAL_UNIT_M / smp.sun_distance_m) ** 2
    else:
        pressure = (1.0 + vehicle.reflectivity) * solar_pressure_N_m2(smp.sun_distance_m)
    pressure = np.where(smp.eclipse | (not c.srp), 0.0, pressure)
    return list(zip(map(tuple, smp.field_T.tolist()), smp.density_kg_m3.tolist(),
                    map(tuple, (-smp.sun_unit).tolist()), pressure.tolist(), smp.eclipse.tolist()))



def simulate(plant: Plant, env: SpaceEnvironment, controller: Controller | None, duration_s: float,
             control_dt_s: float = 0.1, substeps: int = 2, sensors: Sensors | None = None,
             compiled: bool | None = None) -> SimulationRecord:
    """Run the closed loop for `duration_s` (a whole number of control cycles).

    `controller(t_s, measurement)` is called once per cycle (None: zero command) and may
    wrap Python, C through cffi or emulated target code. `substeps` RK4 steps are taken
    per cycle. `plant.state` is left at the final state. Returns the `SimulationRecord`.
    `compiled` (default: when built) integrates with the harness-side compiled twin of the
    right-hand side (`pyharness.csim`); False runs this module's Python model, the reference.
    """
    if not (control_dt_s > 0.0 and math.isfinite(control_dt_s)):
        raise ValueError(f"control_dt_s must be positive, got {control_dt_s}")
    if int(substeps) != substeps or substeps < 1:
        raise ValueError(f"substeps must be a positive integer, got {substeps}")
    cycles = int(round(duration_s / control_dt_s))
    if cycles < 0 or abs(cycles * control_dt_s - duration_s) > 1e-9 * max(1.0, abs(duration_s)):
        raise ValueError(f"duration {duration_s} s is not a whole number of {control_dt_s} s cycles")
    if env.central_body != plant.vehicle.central_body:
        raise ValueError(f"vehicle {plant.vehicle.name} orbits the {plant.vehicle.central_body}, "
                         f"the environment is around the {env.central_body}")
    sensors = sensors if sensors is not None else Sensors()
    vehicle = plant.vehicle
    c = _constants(vehicle, env)
    wheels = vehicle.wheels
    need_field = c.magnetic or vehicle.magnetorquers is not None
    need_density = c.drag
    need_sample = need_field or need_density or c.srp

    from pyharness import csim
    if compiled is None:
        compiled = csim.available()
    fast = csim.CompiledPlant(c) if compiled else None
    s = plant.state
    t0 = float(s.t_s)
    y = [*map(float, s.q), *map(float, s.w_B_rad_s), *map(float, s.h_w_B_Nms), *map(float, s.r_I_m),
         *map(float, s.v_I_m_s), 0.0]
    motor_total = 0.0
    step = control_dt_s / substeps
    states = []          # y at each cycle boundary, plus the motor-torque integral
    rows = []            # per-cycle values, flattened (see the column map below)
    eclipses = []
    batch = max(1, int(ENVIRONMENT_BATCH_S / control_dt_s))
    fields: list[tuple] = []
    eclipse = False
    for k in range(cycles):
        t = t0 + k * control_dt_s
        states.append((*y, motor_total))
        held = _Held()
        if need_sample:
            if k % batch == 0:
                fields = _sample_ahead(env, vehicle, c, t, np.array(y[10:13]), np.array(y[13:16]), control_dt_s,
                                       min(batch, cycles - k), need_field, need_density)
            held.field_I, held.density, held.sun_to_sc_I, held.srp_pressure, eclipse = fields[k % batch]
        eclipses.append(eclipse)
        m = _dcm(y[0], y[1], y[2], y[3])
        w_true = y[4:7]
        hw = y[7:10]
        if controller is not None:
            x, yy, z, vx, vy, vz = y[10:16]
            h_orb = (yy * vz - z * vy, z * vx - x * vz, x * vy - yy * vx)
            r2 = x * x + yy * yy + z * z
            meas = Measurement(
                t_s=t, q=sensors.measure_attitude(np.array(y[0:4])),
                w_B_rad_s=sensors.measure_rate(np.array(w_true), control_dt_s if k else 0.0),
                h_w_B_Nms=np.array(hw), r_I_m=np.array(y[10:13]), v_I_m_s=np.array(y[13:16]),
                w_oi_I_rad_s=np.array(h_orb) / r2, field_B_T=np.array(_to_body(m, *held.field_I)),
                sun_B=-np.array(_to_body(m, *held.sun_to_sc_I)), eclipse=bool(eclipse))
            cmd = _as_command(controller(t, meas))
        else:
            cmd = _NO_COMMAND
        u = _vector3(cmd.torque_B_Nm, "torque command")
        if wheels is not None:
            held.motor = _wheel_motor_torque(plant, u, w_true, hw, control_dt_s)
        elif vehicle.torque_actuator is not None:
            held.actuator = _generic_actuator_torque(plant, u, control_dt_s)
        elif u != [0.0, 0.0, 0.0]:
            raise ValueError(f"vehicle {vehicle.name} has no torque actuator but the command is {u}")
        if cmd.dipole_B_Am2 is not None:
            if vehicle.magnetorquers is None:
                raise ValueError(f"vehicle {vehicle.name} has no magnetorquers")
            lim = vehicle.magnetorquers.max_dipole_Am2
            dip = tuple(_clip(d, -lim, lim) for d in _vector3(cmd.dipole_B_Am2, "dipole command"))
            if dip != _ZERO3:
                held.dipole = dip
        if fast is not None:
            fast.set_held(held, _ZERO3)
            gg, mag, drag, srp, mtq, _ = fast.disturbances(y)
        else:
            gg, mag, drag, srp, mtq, _ = _disturbances(y, m, c, held)
        tau = held.motor
        act = held.actuator
        if wheels is not None:
            gyro = _cross(w_true, hw)
            nw = (-tau[0] - gyro[0], -tau[1] - gyro[1], -tau[2] - gyro[2])
        else:
            nw = _ZERO3
        rows.append((*u, *nw, -tau[0], -tau[1], -tau[2], *act, *held.dipole, *mtq,
                     nw[0] + mtq[0] + act[0], nw[1] + mtq[1] + act[1], nw[2] + mtq[2] + act[2],
                     *gg, *mag, *drag, *srp))

        y = fast.rk4(y, step, substeps) if fast is not None else _rk4(_make_rhs(c, held), y, step, substeps)
        motor_total += math.sqrt(tau[0] * tau[0] + tau[1] * tau[1] + tau[2] * tau[2]) * control_dt_s
        if wheels is not None:  # remove round-off beyond the momentum limit
            hmax = wheels.max_momentum_Nms
            for i in (7, 8, 9):
                y[i] = _clip(y[i], -hmax, hmax)
    t_end = t0 + cycles * control_dt_s
    states.append((*y, motor_total))
    plant.state = PlantState(np.array(y[0:4]), np.array(y[4:7]), np.array(y[7:10]), np.array(y[10:13]),
                             np.array(y[13:16]), t_end)

    sa = np.array(states)
    ra = np.array(rows).reshape(cycles, 33)
    col = lambda i: ra[:, i:i + 3].copy()   # noqa: E731
    return SimulationRecord(
        t_s=t0 + control_dt_s * np.arange(cycles + 1), q=sa[:, 0:4], w_B_rad_s=sa[:, 4:7], h_w_B_Nms=sa[:, 7:10],
        r_I_m=sa[:, 10:13], v_I_m_s=sa[:, 13:16], accumulated_torque_Nms=sa[:, 16].copy(),
        accumulated_motor_torque_Nms=sa[:, 17].copy(), torque_command_Nm=col(0), wheel_torque_on_body_Nm=col(3),
        wheel_motor_torque_Nm=col(6), actuator_torque_Nm=col(9), magnetorquer_dipole_Am2=col(12),
        magnetorquer_torque_Nm=col(15), control_torque_Nm=col(18),
        disturbance_torques_Nm={name: col(21 + 3 * i) for i, name in enumerate(TORQUE_NAMES)},
        eclipse=np.array(eclipses, dtype=bool).reshape(cycles),
        wheel_inertia_kgm2=None if wheels is None else wheels.wheel_inertia_kgm2,
    )

"""Spacecraft plant: rigid body with reaction wheels, magnetorquers or a generic torque
actuator, on an orbit, in a `SpaceEnvironment`; fixed-step RK4 and a control loop.

State (SI units): `q` body->inertial quaternion (scalar first, `v_I = R(q) v_B`), `w_B`
body rate (rad/s, body axes), `h_w` wheel momentum (N m s, body axes; three wheels along
the body axes), `r`, `v` inertial position and velocity (m, m/s).

Dynamics (thesis eqs 2.29, 4.1, 4.3, 4.4; docs/derivations.md §1 and §7):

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
- "body_torque" (default, the thesis accounting of docs/derivations.md §7): the commanded body
  torque u is saturated at `max_torque_Nm`, then rate-limited (|change per cycle| <=
  `torque_rate_limit_Nm_s` * dt); tau = -u - w x h_w at the cycle start.
- "motor_torque" (a physical motor limit): tau = -u - w x h_w is saturated and rate-limited.
In both modes tau is finally clipped so that |h_w| <= `max_momentum_Nms` at the cycle end
(a wheel at its limit cannot accelerate further that way); the body torque then differs
from the command.

Accounting: `accumulated_torque_Nms` = integral of |N_w + N_mtq + N_act| dt (integrated
by RK4 with the state, the thesis's IN), `accumulated_motor_torque_Nms` = integral of
|dh_w/dt| dt.

Modules: actuator limits `pyharness.plant_actuators`, dynamics and disturbance torques
`pyharness.plant_dynamics`, RK4 `pyharness.plant_integrator`, the per-cycle record with named
arrays `pyharness.plant_record`; this module holds the state, the I/O types and the loop.

Performance: the compiled twin of the right-hand side (`pyharness.csim`, harness-side C)
integrates by default when built; the Python model below is its reference. The RK4 right-hand side works on Python floats (a 3-vector numpy call costs
about as much as the whole scalar expression); the vectorised models in
`pyharness.environment.torques` are the reference and `tests/test_plant_env.py` checks that
both give the same torques.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, Protocol, Union

import numpy as np

from pyharness.environment.constants import (
    ASTRONOMICAL_UNIT_M,
    EARTH_EQUATORIAL_RADIUS_M,
    MU_EARTH_M3_S2,
    MU_SUN_M3_S2,
)
from pyharness.environment.orbit import circular_orbit, rtn_quaternion, rtn_quaternion_scalar
from pyharness.environment.space_environment import SpaceEnvironment
from pyharness.environment.torques import solar_pressure_N_m2
from pyharness.sensors import Sensors
from pyharness.vehicles import Vehicle
from pyharness.plant_actuators import _generic_actuator_torque, _vector3, _wheel_motor_torque
from pyharness.plant_dynamics import (  # noqa: F401 - re-exported for the harness
    _ZERO3,
    _Constants,
    _Held,
    _clip,
    _constants,
    _cross,
    _dcm,
    _disturbances,
    _flux,
    _make_rhs,
    _to_body,
)
from pyharness.plant_integrator import _rk4
from pyharness.plant_record import CycleRecorder, SimulationRecord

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
        return np.array(rtn_quaternion_scalar(self.r_I_m, self.v_I_m_s))


class Controller(Protocol):
    """Called once per control cycle. Return a `Command`, or a 3-vector body torque (N m)."""

    def __call__(self, t_s: float, measurement: Measurement) -> Union[Command, np.ndarray]: ...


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


# --------------------------------------------------------------------------- actuators


def _as_command(out) -> Command:
    if out is None:
        return Command()
    if isinstance(out, Command):
        return out
    return Command(np.asarray(out, dtype=float))


_NO_COMMAND = Command()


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
    rec = CycleRecorder(cycles)   # named per-cycle arrays and the states at the boundaries
    batch = max(1, int(ENVIRONMENT_BATCH_S / control_dt_s))
    fields: list[tuple] = []
    eclipse = False
    for k in range(cycles):
        t = t0 + k * control_dt_s
        rec.state(y, motor_total)
        held = _Held()
        if need_sample:
            if k % batch == 0:
                fields = _sample_ahead(env, vehicle, c, t, np.array(y[10:13]), np.array(y[13:16]), control_dt_s,
                                       min(batch, cycles - k), need_field, need_density)
            held.field_I, held.density, held.sun_to_sc_I, held.srp_pressure, eclipse = fields[k % batch]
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
        rec.record(k, bool(eclipse), (gg, mag, drag, srp), torque_command_Nm=u, wheel_torque_on_body_Nm=nw,
                   wheel_motor_torque_Nm=(-tau[0], -tau[1], -tau[2]), actuator_torque_Nm=act,
                   magnetorquer_dipole_Am2=held.dipole, magnetorquer_torque_Nm=mtq,
                   control_torque_Nm=(nw[0] + mtq[0] + act[0], nw[1] + mtq[1] + act[1], nw[2] + mtq[2] + act[2]))

        y = fast.rk4(y, step, substeps) if fast is not None else _rk4(_make_rhs(c, held), y, step, substeps)
        motor_total += math.sqrt(tau[0] * tau[0] + tau[1] * tau[1] + tau[2] * tau[2]) * control_dt_s
        if wheels is not None:  # remove round-off beyond the momentum limit
            hmax = wheels.max_momentum_Nms
            for i in (7, 8, 9):
                y[i] = _clip(y[i], -hmax, hmax)
    t_end = t0 + cycles * control_dt_s
    rec.state(y, motor_total)
    plant.state = PlantState(np.array(y[0:4]), np.array(y[4:7]), np.array(y[7:10]), np.array(y[10:13]),
                             np.array(y[13:16]), t_end)
    return rec.finish(t0, control_dt_s, None if wheels is None else wheels.wheel_inertia_kgm2)

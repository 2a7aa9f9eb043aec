"""`geoslew env`: propagate an orbit with the attitude held fixed and print the environment.

Per sample: inertial position and velocity, magnetic field and spacecraft->Sun unit
vector (inertial), density, eclipse flag, and the four disturbance torques (body axes)
at the fixed inertial attitude `--q` (body -> inertial). The orbit is eq 4.4 with J2, drag
and SRP, integrated by RK4 with steps of at most 10 s.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from pyharness.commands.common import UsageError, emit_json, finite_float, print_table, unit_quaternion
from pyharness.environment import Epoch, SpaceEnvironment, TORQUE_NAMES
from pyharness.environment.atmosphere import ExponentialAtmosphere, MsisAtmosphere
from pyharness.environment.constants import ASTRONOMICAL_UNIT_M, EARTH_EQUATORIAL_RADIUS_M
from pyharness.environment.magnetic import IgrfField, TiltedDipoleField
from pyharness.environment.orbit import circular_orbit, propagate
from pyharness.vehicles import VEHICLE_NAMES, load_vehicle

MAX_SAMPLES = 100_000
MAX_INTEGRATION_STEP_S = 10.0


def register(sub: Any) -> None:
    p = sub.add_parser("env", help="environment and disturbance torques along an orbit at a fixed attitude")
    p.add_argument("--vehicle", required=True, help=f"one of {', '.join(VEHICLE_NAMES)}")
    p.add_argument("--altitude-km", type=finite_float, help="circular orbit altitude above the equator [km] (Earth orbits)")
    p.add_argument("--radius-au", type=finite_float,
                   help="circular orbit radius [au] (heliocentric vehicles; default the vehicle's)")
    p.add_argument("--inclination-deg", type=finite_float, required=True, help="inclination [deg], 0..180")
    p.add_argument("--raan-deg", type=finite_float, default=0.0, help="right ascension of the ascending node [deg]")
    p.add_argument("--arg-lat-deg", type=finite_float, default=0.0, help="argument of latitude at t = 0 [deg]")
    p.add_argument("--epoch", required=True, help="UTC epoch of t = 0, ISO 8601 (e.g. 2024-03-20T03:06:00Z)")
    p.add_argument("--q", type=finite_float, nargs=4, required=True, metavar="Q",
                   help="fixed attitude, body -> inertial quaternion, scalar first")
    p.add_argument("--duration", type=finite_float, required=True, help="span [s], >= 0")
    p.add_argument("--step", type=finite_float, required=True, help="sample spacing [s], > 0")
    p.add_argument("--field", choices=("dipole", "igrf"), default="dipole", help="magnetic field model")
    p.add_argument("--atmosphere", choices=("exponential", "msis"), default="exponential", help="density model")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def _check(args: argparse.Namespace):
    try:
        vehicle = load_vehicle(args.vehicle)
    except KeyError:
        raise UsageError(f"--vehicle: unknown vehicle {args.vehicle!r}; choose one of {', '.join(VEHICLE_NAMES)}") from None
    try:
        epoch = Epoch.from_iso8601(args.epoch)
    except ValueError:
        raise UsageError(f"--epoch: {args.epoch!r} is not an ISO 8601 date-time") from None
    if not 0.0 <= args.inclination_deg <= 180.0:
        raise UsageError(f"--inclination-deg: {args.inclination_deg} is outside 0..180")
    if args.step <= 0.0:
        raise UsageError(f"--step: must be positive, got {args.step}")
    if args.duration < 0.0:
        raise UsageError(f"--duration: must be >= 0, got {args.duration}")
    count = math.floor(args.duration / args.step + 1e-9) + 1
    if count > MAX_SAMPLES:
        raise UsageError(f"--duration/--step gives {count} samples; at most {MAX_SAMPLES}")
    q = unit_quaternion(args.q, "--q")
    if vehicle.central_body == "earth":
        if args.radius_au is not None:
            raise UsageError(f"--radius-au: {vehicle.name} orbits the Earth; give --altitude-km")
        if args.altitude_km is None:
            raise UsageError(f"--altitude-km is required for {vehicle.name}")
        if args.altitude_km <= 0.0:
            raise UsageError(f"--altitude-km: must be positive, got {args.altitude_km}")
        radius = EARTH_EQUATORIAL_RADIUS_M + 1e3 * args.altitude_km
    else:
        if args.altitude_km is not None:
            raise UsageError(f"--altitude-km: {vehicle.name} orbits the Sun; give --radius-au")
        radius = vehicle.default_radius_m if args.radius_au is None else args.radius_au * ASTRONOMICAL_UNIT_M
        if args.radius_au is not None and args.radius_au <= 0.0:
            raise UsageError(f"--radius-au: must be positive, got {args.radius_au}")
        if args.field != "dipole" or args.atmosphere != "exponential":
            raise UsageError(f"--field/--atmosphere: {vehicle.name} orbits the Sun (no field or air)")
    return vehicle, epoch, q, radius, count


def environment_samples(vehicle, env: SpaceEnvironment, q: np.ndarray, radius_m: float, inclination_rad: float,
                        raan_rad: float, arg_lat_rad: float, times_s: np.ndarray) -> list[dict[str, Any]]:
    """Propagate the orbit at a fixed attitude and evaluate the environment at `times_s`."""
    orbit0 = circular_orbit(radius_m, inclination_rad, raan_rad, arg_lat_rad, env.mu_m3_s2)
    orbit = propagate(orbit0.r_m, orbit0.v_m_s, times_s,
                      lambda t, r, v: env.orbit_acceleration(vehicle, t, r, v, q), MAX_INTEGRATION_STEP_S)
    smp = env.sample(times_s, orbit.r_m)
    torques, _ = env.torques(vehicle, smp, q, orbit.r_m, orbit.v_m_s)
    return [
        {
            "t_s": float(times_s[k]),
            "r_m": orbit.r_m[k].tolist(),
            "v_m_s": orbit.v_m_s[k].tolist(),
            "b_field_t": smp.field_T[k].tolist(),
            "sun_unit": smp.sun_unit[k].tolist(),
            "density_kg_m3": float(smp.density_kg_m3[k]),
            "eclipse": bool(smp.eclipse[k]),
            "torques_nm": {name: torques[name][k].tolist() for name in TORQUE_NAMES},
        }
        for k in range(times_s.size)
    ]


def run(args: argparse.Namespace) -> int:
    vehicle, epoch, q, radius, count = _check(args)
    env = SpaceEnvironment.for_vehicle(
        vehicle, epoch=epoch,
        magnetic_field=IgrfField() if args.field == "igrf" else TiltedDipoleField(),
        atmosphere=MsisAtmosphere() if args.atmosphere == "msis" else ExponentialAtmosphere())
    times = args.step * np.arange(count)
    try:
        samples = environment_samples(vehicle, env, q, radius, math.radians(args.inclination_deg),
                                      math.radians(args.raan_deg), math.radians(args.arg_lat_deg), times)
    except ImportError as exc:
        raise UsageError(str(exc)) from None
    if args.json:
        emit_json("env", {"status": "ok", "vehicle": vehicle.name, "central_body": vehicle.central_body,
                          "epoch": epoch.isoformat(), "q": q.tolist(), "samples": samples})
        return 0
    print(f"{vehicle.name} around the {vehicle.central_body}, epoch {epoch.isoformat()}, "
          f"attitude q = {np.array2string(q, precision=6)} (body -> inertial)")
    rows = []
    for s in samples:
        r = np.linalg.norm(s["r_m"])
        rows.append([s["t_s"], (r - EARTH_EQUATORIAL_RADIUS_M) / 1e3 if vehicle.central_body == "earth" else r / ASTRONOMICAL_UNIT_M,
                     s["density_kg_m3"], "yes" if s["eclipse"] else "no", np.linalg.norm(s["b_field_t"]) * 1e9,
                     *(float(np.linalg.norm(s["torques_nm"][n])) for n in TORQUE_NAMES)])
    print_table(["t_s", "alt_km" if vehicle.central_body == "earth" else "r_au", "rho_kg_m3", "eclipse", "|B|_nT",
                 "|N_gg|_Nm", "|N_mag|_Nm", "|N_drag|_Nm", "|N_srp|_Nm"], rows)
    return 0

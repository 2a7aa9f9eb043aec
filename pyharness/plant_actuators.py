"""Actuator limits of the plant (split out of pyharness/plant.py, issue 11): reaction
wheels in the "body_torque" or "motor_torque" limit mode and the generic rate-limited torque
actuator. See pyharness/plant.py for the limit rules."""

from __future__ import annotations

import math

import numpy as np

from pyharness.plant_dynamics import _clip, _cross


def _vector3(value, name: str) -> list:
    """A finite 3-vector as a list of Python floats (ValueError otherwise)."""
    a = np.asarray(value, dtype=float).reshape(-1).tolist()
    if len(a) != 3 or not all(map(math.isfinite, a)):
        raise ValueError(f"{name} must be a finite 3-vector, got {value!r}")
    return a




def _wheel_motor_torque(plant, u: list, w: list, hw: list, dt: float) -> tuple:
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


def _generic_actuator_torque(plant, u: list, dt: float) -> tuple:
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

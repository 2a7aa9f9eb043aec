"""Per-cycle history of a plant run (split out of pyharness/plant.py, issue 11): the
`SimulationRecord` and the `CycleRecorder` that fills it with named arrays (no column
offsets)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pyharness.environment.space_environment import TORQUE_NAMES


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


#: Per-cycle quantities recorded at each cycle start (name -> SimulationRecord field).
CYCLE_FIELDS = ("torque_command_Nm", "wheel_torque_on_body_Nm", "wheel_motor_torque_Nm", "actuator_torque_Nm",
                "magnetorquer_dipole_Am2", "magnetorquer_torque_Nm", "control_torque_Nm")


class CycleRecorder:
    """Named per-cycle arrays of a run of `cycles` control cycles."""

    def __init__(self, cycles: int) -> None:
        self.cycles = cycles
        self.cycle = {name: np.zeros((cycles, 3)) for name in CYCLE_FIELDS}
        self.disturbance = {name: np.zeros((cycles, 3)) for name in TORQUE_NAMES}
        self.eclipse = np.zeros(cycles, dtype=bool)
        self.states: list[tuple] = []

    def state(self, y: list, motor_total: float) -> None:
        """The flat state at a cycle boundary, with the motor-torque integral."""
        self.states.append((*y, motor_total))

    def record(self, k: int, eclipse: bool, disturbances: tuple, **vectors) -> None:
        """Cycle k's values: the CYCLE_FIELDS by name and the disturbance torques in TORQUE_NAMES order."""
        for name, v in vectors.items():
            self.cycle[name][k] = v
        for name, v in zip(TORQUE_NAMES, disturbances):
            self.disturbance[name][k] = v
        self.eclipse[k] = eclipse

    def finish(self, t0: float, dt: float, wheel_inertia_kgm2) -> SimulationRecord:
        sa = np.array(self.states)
        return SimulationRecord(
            t_s=t0 + dt * np.arange(self.cycles + 1), q=sa[:, 0:4], w_B_rad_s=sa[:, 4:7], h_w_B_Nms=sa[:, 7:10],
            r_I_m=sa[:, 10:13], v_I_m_s=sa[:, 13:16], accumulated_torque_Nms=sa[:, 16].copy(),
            accumulated_motor_torque_Nms=sa[:, 17].copy(), disturbance_torques_Nm=self.disturbance,
            eclipse=self.eclipse, wheel_inertia_kgm2=wheel_inertia_kgm2, **self.cycle)

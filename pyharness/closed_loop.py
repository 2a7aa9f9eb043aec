"""Software-in-the-loop closed loop: onboard planner + C flight module (gs_fsw_*, through
cffi) against the Python plant and space environment. Deterministic: no randomness unless
noisy `Sensors` are passed, and those are seeded.

A `Scenario` is a manoeuvre (vehicle, start and target attitude, time T); scenarios of
thesis_cases.json are available by name (`scenario("NM-A")`), or build a custom one.
`run(scenario, "qf" | "natural" | "spin")` returns a `Result` with the figures of merit
of docs/derivations.md §7 and the full `SimulationRecord`.

Frames: attitudes map body to inertial axes; rates are body axes; SI units throughout.
Controller timing: 10 Hz by default, the plant integrates 2 RK4 steps per cycle, the
wheel limits of the vehicle (Table 4.2) are applied by the plant and, identically, by the
flight module's limiter.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import asdict, dataclass, field, replace
from importlib import resources
from typing import Any

import numpy as np

from pyharness.cases import load_cases
from pyharness.environment.space_environment import SpaceEnvironment
from pyharness.flight import FLOAT, FALLBACKS, PHASES, PLAN_RESERVE_ASYM_S, PLAN_STAGES, Binding, plans_asymmetric
from pyharness.environment.orbit import rtn_quaternion
from pyharness.reference.quat import conj as quat_conj
from pyharness.reference.quat import mul as quat_mul
from pyharness.reference.quat import rotate as quat_rotate
from pyharness.plant import Command, Measurement, Plant, SimulationRecord, initial_state, simulate
from pyharness.sensors import Sensors
from pyharness.vehicles import VEHICLE_NAMES, load_vehicle
from pyharness import gain_design
from pyharness.dispersions import Dispersion
from pyharness.gain_design import DesignParams, params_for

#: Final constraints of the thesis (Section 4.4): each quaternion component within 1e-4 of
#: the target, |w(T)| <= 1e-4 rad/s.
Q_TOL = 1e-4
W_TOL = 1e-4
#: Spin rate of the nanosat spin-repointing runs (Section 5.5) [rad/s].
NANOSAT_SPIN_V = 5.236e-3
#: Planning budget of the host (software-in-the-loop) runs [units]: GS_FSW_PLAN_BUDGET_MAX, so
#: that a plan_reserve of 0 (planning in the command step) finishes every nanosat plan.
SIL_PLAN_BUDGET = 4096
#: gs_fsw_cmd_t.plan_reserve of the solar-sail runs on an emulated core, as a fraction of T - tau: their plans
#: need up to ~1e5 work units, tens of thousands of steps at the default budget (README,
#: "Planning out of the control step").
SAIL_PLAN_RESERVE_FRAC = 0.5
#: gs_fsw_cmd_t.plan_reserve of the solar-sail spin plans on the host [s]: 10 control steps of
#: SIL_PLAN_BUDGET units (40,960), for the sail plans beyond one step's budget.
SAIL_SIL_PLAN_RESERVE_S = 1.0
#: The same for the full-attitude spin plans of the sails (axis target off; issue 14): 50 control
#: steps of SIL_PLAN_BUDGET units (204,800), more than GS_PLAN_CAP_SPIN, so that the host run ends
#: with the planner's own status (SR-E/1 and SR-G/1 need ~148,000 units at this reserve).
SAIL_SIL_ATTITUDE_PLAN_RESERVE_S = 5.0
#: gs_fsw_cfg_t.plan_budget of the solar-sail runs per emulated core (others: the module's default,
#: GS_FSW_PLAN_BUDGET_DEFAULT): Cortex-M3's orbit-frame control step is ~7,000 instructions,
#: so a sail plans one action a step there to stay within 15,000 (README, "Planning out of the
#: control step"); on Cortex-M4F sail A's steps with two actions reached 3,023 > 3,000 (one:
#: 2,483; README "Solar sails: full-attitude spin plans"); the long sail reserves absorb the
#: slower planning.
SAIL_PLAN_BUDGET = {"cortex-m3": 1, "cortex-m4f": 1}
#: Rate bound of the nanosat plans times T [rad]: w_max = NANOSAT_W_MAX_T_RAD / T (0.06 rad/s
#: at T = 120 s, capped at 0.2 rad/s), so the planner's work (which grows with w_max T, the
#: number of turns searched) stays about that of a 120 s manoeuvre; the tuned nanosat plans
#: need under 0.05 rad/s at T = 120 s.
NANOSAT_W_MAX_T_RAD = 7.2

_VEHICLE_SHORT = {v: k for k, v in VEHICLE_NAMES.items()}


@dataclass(frozen=True)
class Scenario:
    """One manoeuvre. `inertia_kgm2` overrides the vehicle's true inertia (Table 4.7: the
    plant's body differs from what the flight module assumes, `fsw_inertia_kgm2`)."""

    name: str
    vehicle: str                       # short name (nanosat_A, ...) or case key
    q0: tuple[float, float, float, float]
    qf: tuple[float, float, float, float]
    T_s: float
    inertia_kgm2: tuple[float, float, float] | None = None
    fsw_inertia_kgm2: tuple[float, float, float] | None = None
    altitude_m: float | None = None
    inclination_rad: float | None = None
    arg_lat_rad: float = 0.0
    spin_v: float | None = None        # spin rate of the case (solar-sail cases) [rad/s]
    orbit_frame: bool = False          # q0, qf relative to the RTN orbit frame (Chapter 5)
    # how the scenario is flown unless `run` is told otherwise: gains ((k_w, k_q),
    # "thesis-tuned", or None for the vehicle's design rule), design-rule parameters, end
    gains: tuple[float, float] | str | None = None
    design: DesignParams | None = None
    end: str | None = None             # "rest" or "spin"
    axis_target: bool = False          # command only the direction of body x (the sail family)
    wheel_momentum: str = "limited"    # "unlimited": the plant does not bound the wheel momentum
    execution: str | None = None       # "tau" (the thesis's), "optimal" (natural §15, the sail family §24),
                                       # None: the design's (gain_design.spin_execution; "tau" but for the sails)

    def with_T(self, T_s: float) -> "Scenario":
        return replace(self, T_s=float(T_s))


def _normalised(q) -> tuple[float, float, float, float]:
    a = np.asarray(q, dtype=float)
    n = float(np.linalg.norm(a))
    if not (n > 0.0 and math.isfinite(n)):
        raise ValueError(f"quaternion {q!r} has no direction")
    return tuple(float(x) for x in a / n)  # type: ignore[return-value]


def _sail_cases() -> dict[str, Any]:
    ss = load_cases()["solar_sail"]
    return {**ss["geocentric_cases"], **ss["heliocentric_cases"]}


def scenario_names() -> list[str]:
    """NM-A..J, and SR-A..H with /1 or /2 for the first or second (v, T) of the case."""
    return sorted(load_cases()["natural_motion"]["cases"]) + [
        f"{n}/{k + 1}" for n, c in sorted(_sail_cases().items()) for k in range(len(c["results"]))]


_EXPR = re.compile(r"(\d+)pi")


def _quaternion(value: Any) -> tuple[float, float, float, float]:
    """A case quaternion: a list, or the printed form '[cos(7pi/72), 0, -sin(7pi/72), 0]'."""
    if isinstance(value, str):
        text = _EXPR.sub(r"\1*pi", value.strip().strip("[]"))
        env = {"__builtins__": {}, "cos": math.cos, "sin": math.sin, "pi": math.pi}
        value = [float(eval(part, env)) for part in text.split(",")]  # noqa: S307 - case data only
    return _normalised(value)


def scenario(name: str, T_s: float | None = None) -> Scenario:
    """A case of thesis_cases.json by name: a natural-motion case (NM-A ... NM-J), or a
    solar-sail case SR-A..H with the index of its (v, T) pair, e.g. "SR-A/2" (default /1).
    Sail cases are relative to the RTN orbit frame and end in a pure spin at v; their spin
    repointing commands only the direction of body x (thesis Section 5.4: "only the final
    attitude of the sail normal (the body x-axis) is of concern")."""
    nm = load_cases()["natural_motion"]
    if name in nm["cases"]:
        c = nm["cases"][name]
        return Scenario(name, _VEHICLE_SHORT.get(c["vehicle"], c["vehicle"]), _normalised(c["q0"]),
                        _normalised(c["qf"]), float(T_s if T_s is not None else nm["T_s"]))
    base, _, idx = name.partition("/")
    sails = _sail_cases()
    if base in sails and (idx == "" or (idx.isdigit() and 1 <= int(idx) <= len(sails[base]["results"]))):
        c = sails[base]
        res = c["results"][int(idx or "1") - 1]
        return Scenario(f"{base}/{idx or '1'}", _VEHICLE_SHORT.get(c["vehicle"], c["vehicle"]),
                        _quaternion(c["q0"]), _quaternion(c["qf"]),
                        float(T_s if T_s is not None else res["T_s"]), spin_v=float(res["v"]), orbit_frame=True,
                        axis_target=True)
    raise KeyError(f"unknown scenario {name!r}; choose one of {', '.join(scenario_names())}")


def custom(vehicle: str, q0, qf, T_s: float, name: str = "custom") -> Scenario:
    load_vehicle(vehicle)  # validates the name
    return Scenario(name, vehicle, _normalised(q0), _normalised(qf), float(T_s))


# --------------------------------------------------------------------------- gains

def thesis_gains(controller: str) -> tuple[float, float]:
    """Gains of Section 4.4.1 (NM-A) / 5.5.1 for a controller."""
    nm = load_cases()["natural_motion"]
    if controller == "spin":
        return 1.7, 0.83
    if controller in ("purespin", "spintarget"):
        return 1.7, 0.29
    g = nm["gains_NMA"]["qf" if controller == "qf" else "natural"]
    return float(g["k_w"]), float(g["k_q"])


def sail_gains(controller: str) -> tuple[float, float]:
    """Gains of Section 5.4 (the thesis's SR-B gains): spin repointing 0.8 / 0.1, pure spin
    2.1 / 0.036 (also used for quaternion feedback, for which the thesis gives none)."""
    g = load_cases()["solar_sail"]["gains_SRB"]["spin_repoint" if controller == "spin" else "pure_spin"]
    return float(g["k_w"]), float(g["k_q"])


def stored_gains() -> dict[str, Any]:
    """pyharness/data/tuned_gains.json (empty dict when absent)."""
    try:
        text = resources.files("pyharness.data").joinpath("tuned_gains.json").read_text()
    except FileNotFoundError:
        return {}
    return json.loads(text)


def tuned_gains(scenario_name: str, controller: str, T_s: float | None = None) -> tuple[float, float] | None:
    """Stored tuned (k_w, k_q) for a scenario and controller (and T when tuned per T)."""
    g = stored_gains().get("gains", {})
    key = scenario_name if T_s is None else f"{scenario_name}@T={T_s:g}"
    entry = g.get(key, {}).get(controller)
    if entry is None and T_s is not None:
        entry = g.get(scenario_name, {}).get(controller) if abs(T_s - 120.0) < 1e-9 else None
    return None if entry is None else (float(entry["k_w"]), float(entry["k_q"]))


# --------------------------------------------------------------------------- results

@dataclass
class Result:
    scenario: Scenario
    controller: str
    gains: tuple[float, float]
    environment: str
    status: str                          # "ok" or "constraints_not_met"
    accumulated_torque_Nms: float
    accumulated_motor_torque_Nms: float
    final_q: list[float]
    final_w: list[float]
    final_angle_error_rad: float
    final_q_error_max: float             # max |q_i(T) - q_f,i| (sign aligned)
    final_rate_rad_s: float              # |w(T) - w_target| (w_target = 0 unless ending in a spin)
    max_torque_Nm: float
    peak_rate_rad_s: float
    max_wheel_momentum_Nms: float
    fallback: str
    plan_status: int
    fsw_faults: int
    switch_time_s: float | None
    coast_fraction: float
    nonfinite_commands: int = 0
    missed_cycles: int = 0
    record: SimulationRecord | None = field(default=None, repr=False)
    # planning out of the control step (gs_fsw_out_t plan_*): work units spent, the plan's
    # cap, steps that planned, and how long the PLAN phase lasted
    plan_work_units: int = 0
    plan_cap_units: int = 0
    plan_cycles: int = 0
    plan_phase_s: float = 0.0
    plan_stage: str = "idle"              # gs_plan_stage_t name at the end of the run
    fsw_log: dict[str, np.ndarray] | None = field(default=None, repr=False)
    execution: str = "tau"               # the execution commanded ("tau", "optimal"; closed_loop.run): the
                                         # flight module flies tau where it refuses the sail family's burns (§24)

    @property
    def meets_constraints(self) -> bool:
        return self.final_q_error_max <= Q_TOL and self.final_rate_rad_s <= W_TOL

    def to_json(self) -> dict[str, Any]:
        """The `geoslew simulate --json` payload (schema pyharness/schemas/simulate.schema.json):
        status "ok" when max |q_i(T) - q_f,i| <= q_tol and final_rate_rad_s <= w_tol_rad_s."""
        from pyharness.commands.common import c_status_name

        return {
            "scenario": self.scenario.name, "controller": self.controller,
            "gains": {"k_w_per_s": self.gains[0], "k_q_per_s2": self.gains[1]}, "t_s": self.scenario.T_s,
            "environment": self.environment, "status": self.status,
            "accumulated_torque_nms": self.accumulated_torque_Nms,
            "accumulated_motor_torque_nms": self.accumulated_motor_torque_Nms,
            "final_q": self.final_q, "final_w_rad_s": self.final_w,
            "final_angle_error_rad": self.final_angle_error_rad,
            "final_q_error_max": self.final_q_error_max, "final_rate_rad_s": self.final_rate_rad_s,
            "q_tol": Q_TOL, "w_tol_rad_s": W_TOL,
            "max_torque_nm": self.max_torque_Nm, "peak_rate_rad_s": self.peak_rate_rad_s,
            "max_wheel_momentum_nms": self.max_wheel_momentum_Nms,
            "fallback": self.fallback, "plan_status": c_status_name(self.plan_status),
            "fsw_faults": self.fsw_faults, "switch_time_s": self.switch_time_s,
            "coast_fraction": self.coast_fraction,
            "plan_work_units": self.plan_work_units, "plan_cap_units": self.plan_cap_units,
            "plan_cycles": self.plan_cycles, "plan_phase_s": self.plan_phase_s, "plan_stage": self.plan_stage,
        }


# --------------------------------------------------------------------------- the loop

class FswController:
    """Plant controller that calls the C flight module once per cycle."""

    def __init__(self, fsw, log: bool = True, orbital_frame: bool = False,
                 actuator_matrix: np.ndarray | None = None, missed_prob: float = 0.0, missed_seed: int = 0) -> None:
        self.fsw = fsw
        self.log = log
        self.orbital_frame = orbital_frame
        self.rows: list[tuple] = []
        # dispersions (pyharness.dispersions): applied torque M u; missed cycles hold the command
        self.actuator_matrix = actuator_matrix
        self.missed_prob = missed_prob
        self._rng = np.random.default_rng(missed_seed) if missed_prob > 0.0 else None
        self._skip = 0
        self._last: Command | None = None
        self.nonfinite_commands = 0

    def __call__(self, t_s: float, m: Measurement) -> Command:
        if self._rng is not None and self._last is not None:
            if self._skip == 0 and self._rng.random() < self.missed_prob:
                self._skip = int(self._rng.integers(1, 4))
            if self._skip > 0:
                self._skip -= 1
                return self._last
        cmd = self._call(t_s, m)
        # math.isfinite on the floats: two numpy reductions cost more than the C step
        if not (all(map(math.isfinite, cmd.torque_B_Nm.tolist())) and
                (cmd.dipole_B_Am2 is None or all(map(math.isfinite, cmd.dipole_B_Am2.tolist())))):
            self.nonfinite_commands += 1
            cmd = Command(np.zeros(3))
        if self.actuator_matrix is not None:
            cmd = Command(self.actuator_matrix @ cmd.torque_B_Nm, cmd.dipole_B_Am2)
        self._last = cmd
        return cmd

    def _call(self, t_s: float, m: Measurement) -> Command:
        if self.orbital_frame:
            st, o = self.fsw.step(int(round(t_s * 1000.0)), m.q, m.w_B_rad_s, m.h_w_B_Nms, m.field_B_T,
                                  m.q_rtn_to_inertial, m.w_oi_I_rad_s)
        else:
            st, o = self.fsw.step(int(round(t_s * 1000.0)), m.q, m.w_B_rad_s, m.h_w_B_Nms, m.field_B_T)
        torque = np.array([o.torque[0], o.torque[1], o.torque[2]], dtype=float)
        d0, d1, d2 = o.dipole[0], o.dipole[1], o.dipole[2]
        dip = np.array([d0, d1, d2], dtype=float) if (d0 != 0.0 or d1 != 0.0 or d2 != 0.0) else None
        if self.log:
            self.rows.append((t_s, st, o.phase, o.fallback, o.coasting, float(o.angle_err), float(o.w_err),
                              *[float(x) for x in o.q_d], *[float(x) for x in o.w_d], o.plan_status,
                              o.plan_work, o.plan_cap, o.plan_stage, o.plan_cycles))
        return Command(torque, dip)

    def table(self) -> dict[str, np.ndarray]:
        a = np.array(self.rows, dtype=float).reshape(-1, 19)
        return {"t_s": a[:, 0], "status": a[:, 1].astype(int), "phase": a[:, 2].astype(int),
                "fallback": a[:, 3].astype(int), "coasting": a[:, 4].astype(int),
                "angle_err_rad": a[:, 5], "w_err_rad_s": a[:, 6], "q_d": a[:, 7:11], "w_d": a[:, 11:14],
                "plan_status": a[:, 14].astype(int), "plan_work": a[:, 15].astype(int),
                "plan_cap": a[:, 16].astype(int), "plan_stage": a[:, 17].astype(int),
                "plan_cycles": a[:, 18].astype(int)}


def make_environment(vehicle, environment: str, epoch=None) -> SpaceEnvironment:
    env = SpaceEnvironment.for_vehicle(vehicle) if epoch is None else SpaceEnvironment.for_vehicle(vehicle, epoch=epoch)
    if environment == "ideal":
        return env.ideal()
    if environment != "full":
        raise ValueError(f"environment must be 'full' or 'ideal', got {environment!r}")
    return env


def orbit_frame_start(state: Any, q0: Any) -> None:
    """Set the plant state `state` (in place) to the attitude q0 relative to the RTN orbit frame
    at its position, co-rotating with that frame (body rate R(q)^T w_oi)."""
    q_oi = rtn_quaternion(state.r_I_m, state.v_I_m_s)
    q_bi = quat_mul(q_oi, np.asarray(q0))
    w_oi = np.cross(state.r_I_m, state.v_I_m_s) / float(state.r_I_m @ state.r_I_m)
    state.q = q_bi / np.linalg.norm(q_bi)
    state.w_B_rad_s = quat_rotate(quat_conj(state.q), w_oi)


def run(sc: Scenario, controller: str = "qf", *, gains: tuple[float, float] | None = None,
        environment: str = "full", dt_s: float = 0.1, substeps: int = 2, tau_s: float | None = None,
        coast_rad_s: float = 0.0, spin_v: float = NANOSAT_SPIN_V, end: str | None = None,
        binding: Binding = FLOAT, sensors: Sensors | None = None, keep_record: bool = True,
        fsw_overrides: dict[str, Any] | None = None, duration_s: float | None = None,
        ideal_actuators: bool = False, orbital_frame: bool = False, axis_target: bool = False,
        plan_reserve_s: float | None = None,
        design: DesignParams | None = None, dispersion: Dispersion | None = None,
        wheel_momentum: str | None = None, execution: str | None = None) -> Result:
    """Plan and fly `sc` with `controller` ("qf", "natural", "spin", "purespin", the
    constant-rate benchmark of Section 5.5.1, "spintarget", the target's pure spin about
    body x from t = 0, which needs end="spin"; docs/derivations.md §12, or "eigen", the
    eigen-axis rate-limited bang-coast-bang slew arriving at T, include/geoslew/eigen.h; it
    takes the tracking gains of natural motion). `execution` (natural, and spin repointing of the sail family, §24): "tau", the
    thesis's arrival at T - tau and hold, or "optimal", feed-forward burns and natural motion
    for the full T (include/geoslew/burn.h, docs/derivations.md §15); "spin" also takes
    "optimal" with the axis target and end="spin" (§24).

    `gains`, `design` and `end` default to the scenario's own (`Scenario.gains` ...).
    Gains (default): the vehicle's design rule (`pyharness.gain_design`, parameters `design`
    or the vehicle's stored robust tuning) for this manoeuvre's T and tau, integral action
    included; orbit-frame (sail) scenarios take the Section 5.4 gains; "spintarget" on a vehicle
    whose design caps the hold's bandwidth (the sails) takes the pure-spin benchmark's design,
    `gain_design.pure_spin_benchmark_gains` (docs/derivations.md §20). `gains=(k_w, k_q)`
    sets the tracking gains explicitly; `gains="thesis-tuned"` takes the per-case gains tuned
    to reproduce the thesis's tables (pyharness/data/tuned_gains.json, else the thesis's).
    `dispersion` (pyharness.dispersions) perturbs the plant, sensors, actuators, orbit and
    control timing of the run.
    `coast_rad_s` > 0 switches the torque off while |w - w_d| < coast_rad_s (track phase).
    `duration_s` (default T) runs on past T holding the target; `ideal_actuators` lifts the
    wheel torque, rate and momentum limits (plant and flight module) by a factor 1e6.
    `orbital_frame`: q0, qf are body -> RTN orbit frame; the module tracks relative to it
    (w_oi added to the rate reference) and the final errors are taken in that frame.
    `axis_target` (spin controller): command only the direction of body x at qf, R(qf) e_x,
    spin phase free (the sail family, GS_FSW_TARGET_AXIS); the final errors are then taken
    against the attitude the flight module holds (its plan's arrival; with end="spin" the
    nearest member of its spin orbit at T, as for quaternion feedback to the spin state: the
    spin end's phase is free, docs/derivations.md §21).
    How the scenario is flown lives on the `Scenario` (`gains`, `design`, `end`,
    `axis_target`, `wheel_momentum`, `execution`); the keyword arguments of the same names
    are kept for existing callers and override the scenario's (new settings go on the
    Scenario, not here).
    `Scenario.execution`: "tau" (the thesis's T - tau arrival and hold) or "optimal"
    (GS_FSW_EXEC_OPTIMAL: natural motion, feed-forward burns around it for the full T,
    docs/derivations.md §15; spin repointing with the axis target ending in the spin, the
    sail family: burns in place of the reference's rate steps at both ends of TRACK, §24);
    None (default): the design's, `gain_design.spin_execution` (optimal for the sail family
    on the bandwidth-capped vehicles, else tau).
    `Scenario.wheel_momentum`: "limited" (the plant bounds the wheel momentum at the
    vehicle's h_max) or "unlimited" (torque and rate limits kept, momentum reported: the
    thesis's accounting of Table 5.4).
    "qf" with end="spin" is quaternion feedback to the target's spin state
    (docs/derivations.md §18): the set-point is the member of the spin orbit
    {qf (x) exp(phi/2 e_x)} nearest the measured attitude and w = spin_v e_x (phase free);
    its final errors are taken against the nearest member of that orbit at T.
    `plan_reserve_s`: gs_fsw_cmd_t.plan_reserve. Default on a host binding: 0 with the budget
    SIL_PLAN_BUDGET (planned in the command step: the manoeuvre as commanded); on an emulated
    core (pil.PilBinding), its flight configuration: the default budget and
    pyharness.flight.PLAN_RESERVE_S of the controller, or
    SAIL_PLAN_RESERVE_FRAC of T - tau for the solar-sail cases, whose plans take longer.
    Nanosat plans use w_max = NANOSAT_W_MAX_T_RAD / T unless overridden.
    """
    if controller not in ("qf", "natural", "spin", "purespin", "spintarget", "eigen"):
        raise ValueError(f"controller must be qf, natural, spin, purespin, spintarget or eigen, not {controller!r}")
    execution = execution or sc.execution
    if execution not in (None, "tau", "optimal") or (execution == "optimal" and controller not in ("natural", "spin")):
        raise ValueError(f"execution must be tau, or optimal with the natural or spin controller, not {execution!r}")
    # the scenario carries its gains, design parameters and end condition; arguments override
    gains = sc.gains if gains is None else gains
    design = sc.design if design is None else design
    end = end or sc.end or "rest"
    vehicle = load_vehicle(sc.vehicle)
    if sc.inertia_kgm2 is not None:
        vehicle = replace(vehicle, inertia_kgm2=np.diag(np.asarray(sc.inertia_kgm2, dtype=float)))
    if ideal_actuators and vehicle.wheels is not None:
        w = vehicle.wheels
        vehicle = replace(vehicle, wheels=replace(w, max_torque_Nm=w.max_torque_Nm * 1e6,
                                                  torque_rate_limit_Nm_s=w.torque_rate_limit_Nm_s * 1e6,
                                                  max_momentum_Nms=w.max_momentum_Nms * 1e6))
    elif ideal_actuators and vehicle.torque_actuator is not None:   # sail B's continuous actuator
        a = vehicle.torque_actuator
        vehicle = replace(vehicle, torque_actuator=replace(
            a, torque_rate_limit_Nm_s=a.torque_rate_limit_Nm_s * 1e6,
            max_torque_Nm=None if a.max_torque_Nm is None else a.max_torque_Nm * 1e6))
    wheel_momentum = wheel_momentum or sc.wheel_momentum
    if wheel_momentum not in ("limited", "unlimited"):
        raise ValueError(f"wheel_momentum must be 'limited' or 'unlimited', not {wheel_momentum!r}")
    J_true = np.diag(vehicle.inertia_kgm2)
    J_fsw = np.asarray(sc.fsw_inertia_kgm2 if sc.fsw_inertia_kgm2 is not None else J_true, dtype=float)
    d = dispersion or Dispersion()
    if d.inertia_kgm2 is not None:   # the plant's body differs; the flight module keeps J_true
        vehicle = replace(vehicle, inertia_kgm2=np.asarray(d.inertia_kgm2, dtype=float))
    if sensors is None and (d.gyro_noise_rad_s or d.attitude_noise_rad or np.any(d.gyro_bias_rad_s)):
        sensors = Sensors(gyro_noise_std_rad_s=d.gyro_noise_rad_s, gyro_bias_rad_s=np.asarray(d.gyro_bias_rad_s),
                          gyro_bias_walk_rad_s_sqrt_s=d.gyro_bias_walk, attitude_noise_std_rad=d.attitude_noise_rad,
                          seed=d.sensor_seed)
    nm = load_cases()["natural_motion"]
    tau = float(nm["stabilise_tau_s"]) if tau_s is None else float(tau_s)
    designed: dict[str, float] = {}
    gains_hold = None   # quaternion feedback to a spin (§18): the designed hold gains of its last tau
    if isinstance(gains, str):
        if gains != "thesis-tuned":
            raise ValueError(f"gains must be (k_w, k_q), None or 'thesis-tuned', not {gains!r}")
        # per-case tuning of the thesis's tables; runs that end spinning are tuned separately
        gains = (tuned_gains(sc.name, controller + ("-spinend" if end == "spin" else ""), sc.T_s)
                 or (sail_gains(controller) if sc.orbit_frame else thesis_gains(controller)))
        gains_qf = gains if controller == "qf" else (tuned_gains(sc.name, "qf", sc.T_s)
                                                     or (sail_gains("qf") if sc.orbit_frame else thesis_gains("qf")))
    else:
        # the vehicle's design rule; a vehicle with its own tuning per controller (the sails)
        # uses it, the nanosats the natural-motion tuning for every reference controller
        # (the spin target of a sail is the spin end's loop from t = 0: its design is the spin
        # controller's, docs/derivations.md §20)
        p = design or (params_for(vehicle.name, "qf") if controller == "qf" else
                       params_for(vehicle.name, controller, "spin" if controller == "spintarget" else "natural")
                       if sc.orbit_frame else params_for(vehicle.name, "natural"))
        swing, hold_rate = None, 0.0
        if (controller == "spin" and (axis_target or sc.axis_target)) or (controller == "qf" and end == "spin"):
            # the swing of body x (docs/derivations.md §19): start to target direction a; spin
            # repointing with the axis target and quaternion feedback to the spin state (whose
            # target is the direction of body x too) alike
            ex = np.array([1.0, 0.0, 0.0])
            a = quat_rotate(np.asarray(sc.qf), ex)
            swing = math.acos(max(-1.0, min(1.0, float(quat_rotate(np.asarray(sc.q0), ex) @ a))))
            if controller == "qf" and (orbital_frame or sc.orbit_frame):
                # saturation-aware quaternion feedback (docs/derivations.md §22): in the orbit
                # frame, the frame's precession rate |w_oi x a| of a (RTN: N is index 2)
                hold_rate = gain_design.orbit_rate(vehicle) * float(np.linalg.norm(np.cross([0.0, 0.0, 1.0], a)))
        if execution is None:   # the designed execution (docs/derivations.md §24: the sail family's optimal)
            execution = gain_design.spin_execution(p, controller, bool(axis_target or sc.axis_target), end)
        designed = gain_design.design(vehicle, sc.T_s, tau, dt_s, p, spin_v=sc.spin_v if sc.spin_v is not None else
                                      (spin_v if controller == "qf" and end == "spin" else None),
                                      qf_end_spin=controller == "qf" and end == "spin", swing_rad=swing,
                                      hold_rate_rad_s=hold_rate,
                                      spin_optimal=controller == "spin" and execution == "optimal")
        if controller == "spintarget" and p.theta_sat_track_rad > 0.0 and sc.spin_v:
            # a bandwidth-capped vehicle (the sails) flies the thesis's pure-spin benchmark with
            # its own design (gain_design.pure_spin_benchmark_gains, docs/derivations.md §20: the
            # spin end's stiffness, integral action and tau, the damping raised for a swing of up
            # to pi), as the P.S. column of `geoslew table 5.4 / 5.6` does; from the vehicle, T and
            # v, never from a case name
            designed.update(gain_design.pure_spin_benchmark_gains(vehicle, sc.T_s, tau, dt_s, p, sc.spin_v))
        if tau_s is None and "tau" in designed:
            tau = designed["tau"]
        designed.pop("tau", None)
        gains_qf = (designed["k_w_qf"], designed["k_q_qf"])
        if gains is None:
            gains = gains_qf if controller == "qf" else (designed["k_w_track"], designed["k_q_track"])
            if controller == "qf" and end == "spin":
                gains_hold = (designed["k_w_track"], designed["k_q_track"])
        elif controller == "qf":
            gains_qf = tuple(gains)
            designed = {k: v for k, v in designed.items() if k in ("w_max",)}
        else:
            designed = {k: v for k, v in designed.items() if k not in ("k_w_track", "k_q_track", "k_i_hold", "k_w_ref", "k_q_ref")}
    execution = execution or "tau"
    wheels = vehicle.wheels
    if wheels is not None:
        u_max, du_max, h_max = wheels.max_torque_Nm, wheels.torque_rate_limit_Nm_s, wheels.max_momentum_Nms
    else:  # a continuous torque actuator (sail B): rate-limited, no torque or momentum limit given
        act = vehicle.torque_actuator
        u_max = act.max_torque_Nm if act.max_torque_Nm is not None else 1e3
        du_max, h_max = act.torque_rate_limit_Nm_s, 1e12
    if sc.spin_v is not None and spin_v == NANOSAT_SPIN_V:
        spin_v = sc.spin_v
    orbital_frame = orbital_frame or sc.orbit_frame
    cfg: dict[str, Any] = dict(
        J=tuple(J_true), J_plan=tuple(J_fsw), dt=dt_s, k_w_qf=gains_qf[0], k_q_qf=gains_qf[1],
        k_w_track=(gains_hold or gains)[0], k_q_track=(gains_hold or gains)[1], u_max=u_max, du_max=du_max, h_max=h_max, tau=tau,
        coast_off=coast_rad_s, coast_on=coast_rad_s,
    )
    cfg.update({k: v for k, v in designed.items() if k not in ("k_w_qf", "k_q_qf", "k_w_track", "k_q_track")})
    if sc.spin_v is not None:  # plan within 1.5 spin rates (the sail manoeuvres are slow)
        cfg["w_max"] = 1.5 * sc.spin_v
    else:
        cfg["w_max"] = min(0.2, NANOSAT_W_MAX_T_RAD / sc.T_s)
    if orbital_frame:
        cfg["orbital_frame"] = 1
    if fsw_overrides:
        cfg.update(fsw_overrides)
    if plan_reserve_s is None and isinstance(binding, Binding):
        # software in the loop on the host: planned in the command step (the host is no
        # 30 MHz core), so the closed-loop figures are those of the manoeuvre as commanded
        plan_reserve_s = 0.0
        if sc.spin_v is not None and controller == "spin":
            # a sail plan may need more than one resume of the largest budget (SR-F/1: over
            # 4,096 units): SAIL_SIL_PLAN_RESERVE_S of steps at that budget
            plan_reserve_s = SAIL_SIL_PLAN_RESERVE_S if (axis_target or sc.axis_target) else SAIL_SIL_ATTITUDE_PLAN_RESERVE_S
        cfg.setdefault("plan_budget", SIL_PLAN_BUDGET)
    elif plan_reserve_s is None and sc.spin_v is not None and controller in ("natural", "spin"):
        plan_reserve_s = SAIL_PLAN_RESERVE_FRAC * (sc.T_s - tau)
    if sc.spin_v is not None and not isinstance(binding, Binding):
        core = getattr(getattr(binding, "target", None), "core", None)
        if core in SAIL_PLAN_BUDGET:
            cfg.setdefault("plan_budget", SAIL_PLAN_BUDGET[core])
    if plan_reserve_s is None and controller == "natural" and plans_asymmetric(J_fsw):
        plan_reserve_s = PLAN_RESERVE_ASYM_S   # emulated core: the asymmetric plan takes longer
    fsw = binding.fsw(**cfg)
    axis_target = axis_target or (sc.axis_target and controller == "spin")
    axis = quat_rotate(np.asarray(sc.qf), np.array([1.0, 0.0, 0.0])) if axis_target else None
    fsw.command(controller, sc.qf, sc.T_s, spin_v=spin_v if controller == "spin" or end == "spin" else 0.0, end=end,
                plan_reserve=plan_reserve_s, **({} if axis is None else {"axis": axis}),
                **({} if execution == "tau" else {"execution": execution}))
    ctrl = FswController(fsw, orbital_frame=orbital_frame, actuator_matrix=d.actuator_matrix,
                         missed_prob=d.missed_prob, missed_seed=d.missed_seed)
    state = initial_state(vehicle, q=sc.q0, w_B_rad_s=d.w0_rad_s,
                          altitude_m=d.altitude_m if d.altitude_m is not None else sc.altitude_m,
                          inclination_rad=d.inclination_rad if d.inclination_rad is not None else sc.inclination_rad,
                          arg_lat_rad=d.arg_lat_rad if d.altitude_m is not None else sc.arg_lat_rad)
    if orbital_frame:  # start at q0 relative to the orbit frame, co-rotating with it
        orbit_frame_start(state, sc.q0)
    if sc.spin_v is not None:  # a sail case starts in its pure spin about body x (Chapter 5)
        state.w_B_rad_s = state.w_B_rad_s + np.array([sc.spin_v, 0.0, 0.0])
    plant_vehicle = vehicle
    if wheel_momentum == "unlimited" and vehicle.wheels is not None:
        # the thesis's accounting of Table 5.4 (Section 5.4.1: "both methods ... quickly result
        # in momentum saturation"): the wheels keep their torque and rate limits, their momentum
        # is not bounded by the plant (max_wheel_momentum_Nms reports what they needed)
        plant_vehicle = replace(vehicle, wheels=replace(vehicle.wheels, max_momentum_Nms=1e12))
    plant = Plant(plant_vehicle, state)
    rec = simulate(plant, make_environment(vehicle, environment, d.epoch), ctrl,
                   sc.T_s if duration_s is None else float(duration_s), control_dt_s=dt_s,
                   substeps=substeps, sensors=sensors)
    log = ctrl.table()
    if orbital_frame:  # report the attitude and rate relative to the orbit frame
        rec = _relative_to_orbit(rec)
    if end == "spin" and controller == "qf":
        # quaternion feedback to the spin state (§18): the nearest member of the target's spin
        # orbit {qf (x) exp(phi/2 e_x)} to the attitude at T, spinning at v
        target_q = spin_orbit_nearest(np.asarray(sc.qf), rec.q[-1])
        target_w = np.array([spin_v, 0.0, 0.0])
    elif end == "spin":
        # the final target is the pure spin about body x started at T - tau
        th = spin_v * tau
        target_q = quat_mul(np.asarray(sc.qf), np.array([math.cos(th / 2), math.sin(th / 2), 0.0, 0.0]))
        target_w = np.array([spin_v, 0.0, 0.0])
    else:
        target_q, target_w = np.asarray(sc.qf), np.zeros(3)
    if axis_target and len(log["q_d"]):  # spin phase free: the attitude the module arrived at and holds
        target_q = np.asarray(log["q_d"][-1], dtype=float)
        if end == "spin":
            # the spin end of an axis target holds the spin orbit of the plan's arrival with its
            # phase free (fsw.h, docs/derivations.md §21): the nearest member of that orbit at T
            target_q = spin_orbit_nearest(target_q, rec.q[-1])
    res = _result(sc, controller, gains, environment, rec, log, keep_record, target_q, target_w)
    res.execution = execution
    res.nonfinite_commands = ctrl.nonfinite_commands
    res.missed_cycles = int(fsw.out.missed)
    if len(log["t_s"]):
        res.plan_work_units = int(np.max(log["plan_work"]))
        res.plan_cap_units = int(np.max(log["plan_cap"]))
        res.plan_cycles = int(np.max(log["plan_cycles"]))
        res.plan_phase_s = float(np.sum(log["phase"] == 5)) * dt_s
        res.plan_stage = PLAN_STAGES.get(int(log["plan_stage"][-1]), str(int(log["plan_stage"][-1])))
    return res


def spin_orbit_nearest(q_f: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The attitude with body x along R(q_f) e_x nearest q (docs/derivations.md §18):
    q_f (x) t, t the twist of p = q_f* (x) q about body x, [p0, p1, 0, 0] / |(p0, p1)|
    (q_f itself when body x is opposite its target, |(p0, p1)| <= 1e-12)."""
    p = quat_mul(quat_conj(np.asarray(q_f, dtype=float)), np.asarray(q, dtype=float))
    n = math.hypot(float(p[0]), float(p[1]))
    t = np.array([p[0] / n, p[1] / n, 0.0, 0.0]) if n > 1e-12 else np.array([1.0, 0.0, 0.0, 0.0])
    return quat_mul(np.asarray(q_f, dtype=float), t)


def _relative_to_orbit(rec: SimulationRecord) -> SimulationRecord:
    """The record's attitude and rate relative to the RTN orbit frame (vectorised over the
    samples: the per-sample loop took 60 % of a sail run's wall time)."""
    q_oi = rtn_quaternion(rec.r_I_m, rec.v_I_m_s)
    q = quat_mul(quat_conj(q_oi), rec.q)
    w_oi = np.cross(rec.r_I_m, rec.v_I_m_s) / np.sum(rec.r_I_m * rec.r_I_m, axis=-1, keepdims=True)
    w = rec.w_B_rad_s - quat_rotate(quat_conj(rec.q), w_oi)
    return replace(rec, q=q, w_B_rad_s=w)


def _result(sc: Scenario, controller: str, gains, environment: str, rec: SimulationRecord,
            log: dict[str, np.ndarray], keep_record: bool, target_q: np.ndarray,
            target_w: np.ndarray) -> Result:
    """Figures of merit; the final errors are taken against (target_q, target_w): the
    target at rest, or the pure spin at T for a spin-repointing run that ends spinning."""
    qf = np.asarray(target_q)
    qT = rec.q[-1].copy()
    if float(qT @ qf) < 0.0:
        qT = -qT
    wT = rec.w_B_rad_s[-1]
    wn = float(np.linalg.norm(wT - target_w))
    dot = min(1.0, abs(float(rec.q[-1] @ qf)) / float(np.linalg.norm(rec.q[-1])))
    qerr = float(np.max(np.abs(qT - qf)))
    phases = log["phase"]
    sw = np.nonzero((phases == 3) | (phases == 4))[0]
    fb = int(log["fallback"][-1]) if len(log["fallback"]) else 0
    track = phases == 2
    coast = float(np.mean(log["coasting"][track])) if np.any(track) else 0.0
    ok = qerr <= Q_TOL and wn <= W_TOL
    return Result(
        scenario=sc, controller=controller, gains=(float(gains[0]), float(gains[1])), environment=environment,
        status="ok" if ok else "constraints_not_met",
        accumulated_torque_Nms=float(rec.accumulated_torque_Nms[-1]),
        accumulated_motor_torque_Nms=float(rec.accumulated_motor_torque_Nms[-1]),
        final_q=[float(x) for x in qT], final_w=[float(x) for x in wT],
        final_angle_error_rad=float(2.0 * math.acos(dot)), final_q_error_max=qerr, final_rate_rad_s=wn,
        max_torque_Nm=float(np.max(np.abs(rec.control_torque_Nm))) if len(rec.control_torque_Nm) else 0.0,
        peak_rate_rad_s=float(np.max(np.linalg.norm(rec.w_B_rad_s, axis=1))),
        max_wheel_momentum_Nms=float(np.max(np.abs(rec.h_w_B_Nms))),
        fallback=FALLBACKS.get(fb, str(fb)), plan_status=0 if controller == "qf" else _plan_status(log),
        fsw_faults=int(np.sum(log["status"] != 0)),
        switch_time_s=float(log["t_s"][sw[0]]) if len(sw) else None, coast_fraction=coast,
        record=rec if keep_record else None, fsw_log=log if keep_record else None,
    )


def _plan_status(log: dict[str, np.ndarray]) -> int:
    """gs_status_t of the onboard plan, as the flight module reported it."""
    return int(log["plan_status"][-1])


__all__ = ["Scenario", "Result", "scenario", "scenario_names", "custom", "run", "thesis_gains", "sail_gains",
           "spin_orbit_nearest",
           "tuned_gains", "stored_gains", "Q_TOL", "W_TOL", "PHASES"]

"""Which reading of the thesis gives its Table 5.4 / 5.6 spin-repointing (S.R.) figures (issue 14).

Every SR case is flown closed loop (host float32 build, full environment, the tables' scenario
`pyharness.commands.table_sails.flown_scenario`: ends in the pure spin, sail A's wheel momentum not
bounded) in several readings of the thesis's text, one factor changed at a time against the
tables' run, and its IN compared with the thesis's S.R. figure:

- ``table``: the tables' run (the sail family: only body x commanded, designed gains; `table_sails.fly`);
- ``full_attitude``: full-attitude spin repointing, the axis target off (the plan reaches q_f itself,
  spin phase included; the flight module's host reserve for it, 5 s of planning steps);
- ``thesis_gains``: the sail family with the thesis's k_w 0.8, k_q 0.1 (Section 5.4.1, stated for
  Manoeuvre SR-B; thesis_cases.json ``solar_sail.gains_SRB.spin_repoint``) in TRACK and spin end,
  no integral action: the thesis's PD law (eq 4.80; the orbit-frame feed-forward of the spin end
  stays: it is no configuration field);
- ``thesis_gains_rate_free``: as ``thesis_gains``, the actuator's torque-rate limit lifted by 1e6 in
  the plant and the flight module (torque bound kept);
- ``no_integral``: designed gains, integral action off (k_i_hold = k_i_qf = 0);
- ``inertial``: q0 and q_f read as body -> inertial (no RTN frame: no frame rate in the reference,
  no orbit-frame feed-forward);
- ``dt_1s``: 1 Hz control (gains designed for it; the same 10 planning steps, 10 s; the plant's
  RK4 step kept at 0.05 s);
- ``tau_20s``: the hold time tau = 20 s of Chapter 4 (the sails' design: max(0.15 T, 300 s)),
  gains as designed for the default tau;
- ``ideal_env``: no disturbance (the ideal environment);
- ``rest``: the start at rest in the orbit frame instead of in the pure spin about body x;
- ``full_attitude_rest``: full attitude from rest (two factors);
- ``rest_thesis_unbounded``: from rest, the thesis's gains, actuator limits lifted (`ideal_actuators`).

On the harness (`HarnessSpinTracker`, checked against the module): the least-F2 plan of the
thesis's objective (eq 5.44/5.45), which the flight module does not offer (PLAN_FLIGHTS); and a
gain sweep (`gain_sweep`).

Also from the tables' run itself (no other run): IN per flight-module phase (plan / track / spin)
and IN with the 1-norm |N1| + |N2| + |N3| instead of the thesis's "norm of the control torque
vector" (cycle sums of the recorded command, checked against the plant's IN).

    python tools/sail_readings.py [--cases SR-F/1,SR-G/2] [--readings table,full_attitude]
                                  [--plan-flights all|none|CASES] [--sweep-cases CASES|none]
                                  [--json out/sail_readings.json] [--no-progress]

Writes ONE JSON object in the CLI's envelope (pyharness.commands.common.json_document:
``"command": "sail_readings"``, ``"schema_version": 1``, ``"status": "ok"`` once every flight is
flown, each run's constraint outcome its ``"meets"``; schema tools/schemas/sail_readings.schema.json)
and prints markdown tables of IN [N m s] with ours / thesis in brackets, an asterisk where the run
misses its final constraints (readings; harness flights of the plans; gain sweep). An unknown
case or reading, or an unwritable --json path: one line on stderr, exit 2, before any flight.
"""

from __future__ import annotations

import contextlib
import math
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Callable, Iterator

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pyharness import closed_loop as cl  # noqa: E402
from pyharness.cases import load_cases  # noqa: E402
from pyharness.commands import table_sails as ts  # noqa: E402
from pyharness.commands.common import (OneLineParser, check_output_file, json_document, pick_names,  # noqa: E402
                                       run_tool, write_json)
from pyharness.flight import FLOAT, PHASES  # noqa: E402
from pyharness.gain_design import params_for  # noqa: E402

#: the JSON's "command" (the tool's name)
COMMAND = "sail_readings"

#: the thesis's spin-repointing gains (Section 5.4.1, Manoeuvre SR-B: "kω = 0.8 and kq = 0.1 for the
#: spin stabilised motions")
THESIS_SR_GAINS = tuple(float(load_cases()["solar_sail"]["gains_SRB"]["spin_repoint"][k]) for k in ("k_w", "k_q"))
#: a factor of 1.5 either way: the issue's target band of ours / thesis
BAND = 1.5


@dataclass(frozen=True)
class Reading:
    key: str
    label: str
    fly: Callable[[str], cl.Result]


@contextlib.contextmanager
def vehicles_patched(transform: Callable[[Any], Any]) -> Iterator[None]:
    """Within the block, `closed_loop.run` loads `transform(vehicle)` for every vehicle (plant and
    flight module); the loader is restored after it."""
    orig = cl.load_vehicle
    cl.load_vehicle = lambda name: transform(orig(name))
    try:
        yield
    finally:
        cl.load_vehicle = orig


@contextlib.contextmanager
def rate_limit_lifted(factor: float = 1e6, torque: bool = False) -> Iterator[None]:
    """Within the block, `closed_loop.run` loads vehicles whose actuator torque-rate limit is
    `factor` times the vehicle's (plant and flight module; momentum limits kept, the torque bound
    too unless `torque`)."""

    def patched(v: Any) -> Any:
        f = factor if torque else 1.0
        if v.wheels is not None:
            v = replace(v, wheels=replace(v.wheels, torque_rate_limit_Nm_s=v.wheels.torque_rate_limit_Nm_s * factor,
                                          max_torque_Nm=v.wheels.max_torque_Nm * f))
        if v.torque_actuator is not None:
            a = v.torque_actuator
            v = replace(v, torque_actuator=replace(a, torque_rate_limit_Nm_s=a.torque_rate_limit_Nm_s * factor,
                                                   max_torque_Nm=None if a.max_torque_Nm is None else a.max_torque_Nm * f))
        return v

    with vehicles_patched(patched):
        yield


@contextlib.contextmanager
def start_at_rest() -> Iterator[list[float]]:
    """Within the block, `closed_loop.run` starts a sail case at rest in the orbit frame (the
    frame's rate only) instead of in its pure spin about body x: the plant is built from the
    start state less v e_x (the flight module plans from the state it measures)."""
    orig = cl.Plant
    spin: list[float] = []

    def patched(vehicle, state):
        state.w_B_rad_s = state.w_B_rad_s - np.array([spin[0], 0.0, 0.0])
        return orig(vehicle, state)

    cl.Plant = patched   # type: ignore[assignment, misc]
    try:
        yield spin
    finally:
        cl.Plant = orig   # type: ignore[misc]


def _at_rest(sc: cl.Scenario, **kw: Any) -> cl.Result:
    with start_at_rest() as spin:
        spin.append(float(sc.spin_v))
        return cl.run(sc, "spin", **kw)


def _table(name: str) -> cl.Result:
    return ts.fly(name, "spin")[0]


def _full_attitude(name: str) -> cl.Result:
    return cl.run(replace(ts.flown_scenario(name), axis_target=False), "spin")


# the thesis's PD law has no feed-forward of the plan's torque: ff_ref (docs/derivations.md §23)
# off in these readings, as in the harness tracker they are checked against
NO_FF = {"ff_ref": 0}


def _thesis_gains(name: str) -> cl.Result:
    return cl.run(ts.flown_scenario(name), "spin", gains=THESIS_SR_GAINS, fsw_overrides=dict(NO_FF))


def _thesis_gains_rate_free(name: str) -> cl.Result:
    with rate_limit_lifted():
        return cl.run(ts.flown_scenario(name), "spin", gains=THESIS_SR_GAINS, fsw_overrides=dict(NO_FF))


def _no_integral(name: str) -> cl.Result:
    # the tau execution: the harness tracker (fly_plan) flies the plan as the thesis does, without
    # the sail family's burns (session 7, docs/derivations.md §24)
    return cl.run(replace(ts.flown_scenario(name), execution="tau"), "spin",
                  fsw_overrides={"k_i_hold": 0.0, "k_i_qf": 0.0, **NO_FF})


def _inertial(name: str) -> cl.Result:
    # the sails' design parameters, as for the orbit-frame run (`run` picks the nanosats' natural
    # tuning for a scenario outside the orbit frame)
    sc = ts.flown_scenario(name)
    p = params_for(cl.load_vehicle(sc.vehicle).name, "spin", "natural")
    return cl.run(replace(sc, orbit_frame=False), "spin", design=p)


def _dt_1s(name: str) -> cl.Result:
    # an explicit reserve leaves the module's default budget: give it the host's, as `run` does
    return cl.run(ts.flown_scenario(name), "spin", dt_s=1.0, substeps=20,
                  plan_reserve_s=10.0 * cl.SAIL_SIL_PLAN_RESERVE_S, fsw_overrides={"plan_budget": cl.SIL_PLAN_BUDGET})


def _rest(name: str) -> cl.Result:
    return _at_rest(ts.flown_scenario(name))


def _rest_thesis_unbounded(name: str) -> cl.Result:
    return _at_rest(ts.flown_scenario(name), gains=THESIS_SR_GAINS, ideal_actuators=True)


def _full_attitude_rest(name: str) -> cl.Result:
    return _at_rest(replace(ts.flown_scenario(name), axis_target=False))


def _ideal_env(name: str) -> cl.Result:
    return cl.run(ts.flown_scenario(name), "spin", environment="ideal")


def _tau_20s(name: str) -> cl.Result:
    return cl.run(ts.flown_scenario(name), "spin", tau_s=20.0)


READINGS: list[Reading] = [
    Reading("table", "tables' run (sail family, designed gains)", _table),
    Reading("full_attitude", "full attitude (q_f itself)", _full_attitude),
    Reading("thesis_gains", "thesis gains 0.8/0.1, no integral", _thesis_gains),
    Reading("thesis_gains_rate_free", "thesis gains, rate limit lifted", _thesis_gains_rate_free),
    Reading("no_integral", "designed gains, no integral", _no_integral),
    Reading("inertial", "inertial frame", _inertial),
    Reading("dt_1s", "1 Hz control", _dt_1s),
    Reading("tau_20s", "tau = 20 s", _tau_20s),
    Reading("ideal_env", "no disturbance (ideal environment)", _ideal_env),
    Reading("rest", "start at rest", _rest),
    Reading("full_attitude_rest", "full attitude, start at rest", _full_attitude_rest),
    Reading("rest_thesis_unbounded", "start at rest, thesis gains, unbounded actuator", _rest_thesis_unbounded),
]
READING_KEYS = [r.key for r in READINGS]


#: gain grid of `gain_sweep`: factors on the designed TRACK/hold gains (k_w, k_q), integral as designed
SWEEP_KW = (0.5, 1.0, 2.0, 4.0)
SWEEP_KQ = (0.25, 1.0, 4.0, 16.0)


def gain_sweep(name: str, progress: bool = False) -> dict[str, Any]:
    """The tables' run of `name` with the designed tracking/hold gains (k_w_track, k_q_track)
    scaled over SWEEP_KW x SWEEP_KQ (integral action and everything else as designed): the
    thesis tuned its gains "iteratively until the final pointing and velocity constraints were
    satisfied ... with the lowest accumulated torque" (Section 5.4). IN of every grid point,
    and the least and largest IN among the runs that meet their constraints."""
    from tqdm import tqdm
    base = _table(name)
    kw, kq = base.gains
    pts = []
    for a, b in tqdm([(a, b) for a in SWEEP_KW for b in SWEEP_KQ], desc=f"gains {name}", disable=not progress,
                     file=sys.stderr, leave=False):
        r = cl.run(ts.flown_scenario(name), "spin", fsw_overrides={"k_w_track": a * kw, "k_q_track": b * kq})
        pts.append({"k_w_factor": a, "k_q_factor": b, "in_nms": float(r.accumulated_torque_Nms),
                    "meets": bool(r.meets_constraints), "final_q_error_max": float(r.final_q_error_max)})
    met = [p["in_nms"] for p in pts if p["meets"]]
    th = ts.thesis_row(name)["IN_spin_repoint"]
    return {"case": name, "designed_k_w_per_s": float(kw), "designed_k_q_per_s2": float(kq), "points": pts, "meets": len(met),
            "in_min_meeting_nms": min(met) if met else None, "in_max_meeting_nms": max(met) if met else None,
            "ratio_min_meeting": None if not met or th is None else min(met) / float(th),
            "ratio_max_meeting": None if not met or th is None else max(met) / float(th)}


def plan_request(name: str, axis_target: bool = True, at_rest: bool = False) -> dict[str, Any]:
    """The spin plan request the flight module forms for the tables' run (csrc/fsw_plan.c
    begin_spin; host reserve R = SAIL_SIL_PLAN_RESERVE_S, or SAIL_SIL_ATTITUDE_PLAN_RESERVE_S for the
    full attitude): the start the hold reaches at R, q0 (x) exp(R v / 2 e_x) (at rest: q0), T_a =
    T - tau - R, w_start the hold's rate (v e_x, at rest 0), w_end = v e_x, the module's w_max and
    planning inertia, orbit-frame axes."""
    from pyharness.plan_bench import _Commanded, _ConfigProbe
    sc = replace(ts.flown_scenario(name), axis_target=axis_target)
    R = cl.SAIL_SIL_PLAN_RESERVE_S if axis_target else cl.SAIL_SIL_ATTITUDE_PLAN_RESERVE_S
    probe = _ConfigProbe(None)
    try:
        cl.run(sc, "spin", keep_record=False, binding=probe, plan_reserve_s=R)  # type: ignore[arg-type]
    except _Commanded:
        pass
    cfg = probe.cfg
    v = float(sc.spin_v)
    w_c = np.zeros(3) if at_rest else np.array([v, 0.0, 0.0])
    half = 0.0 if at_rest else 0.5 * R * v
    q_s = cl.quat_mul(np.asarray(sc.q0, float), np.array([math.cos(half), math.sin(half), 0.0, 0.0]))
    J = cfg.get("J_plan") or cfg["J"]
    req: dict[str, Any] = {"J": [float(j) for j in J], "v": v, "q_i": q_s / np.linalg.norm(q_s),
                           "T": float(sc.T_s - cfg["tau"] - R), "w_max": float(cfg["w_max"]),
                           "w_start": w_c, "w_end": np.array([v, 0.0, 0.0])}
    if axis_target:
        req["axis"] = cl.quat_rotate(np.asarray(sc.qf, float), np.array([1.0, 0.0, 0.0]))
    else:
        req["q_f"] = np.asarray(sc.qf, float)
    return req


def reference_demand(req: dict[str, Any], cost: str, n: int = 20001) -> dict[str, Any]:
    """Plan `req` with `cost` ("effort": the flight module's; "F2": the thesis's objective, eq
    5.44/5.45 with the accuracy met) on the host float32 build, and the IN the planned reference
    alone needs [N m s]: the joins |J (w(0) - w_start)| and |J (w(T_a) - w_end)| (impulses at the
    start and end) plus the integral of |J dw/dt + w x J w| over [0, T_a] (trapezoid on n points,
    pyharness.reference.spin.spin_torque, double precision)."""
    from pyharness.reference.spin import spin_torque
    kw = {k: req[k] for k in ("axis", "q_f") if k in req}
    out = FLOAT.plan_spin(req["J"], req["v"], req["q_i"], req["T"], req["w_max"], cost=cost,
                          w_start=req["w_start"], w_end=req["w_end"], **kw)
    J = np.asarray(req["J"], float)
    v, z, p, b, T = out["v"], out["zeta"], out["psi"], out["beta"], req["T"]
    t = np.linspace(0.0, T, n)
    N = spin_torque(J, v, z, p, b, t)
    a = v + p
    w0 = np.array([v, z * math.sin(b), z * math.cos(b)])
    wT = np.array([v, z * math.sin(a * T + b), z * math.cos(a * T + b)])
    join = float(np.linalg.norm(J * (w0 - req["w_start"])) + np.linalg.norm(J * (wT - req["w_end"])))
    path = float(np.trapezoid(np.linalg.norm(N, axis=-1), t))
    return {"cost": cost, "v_rad_s": v, "zeta_rad_s": z, "psi_rad_s": p, "beta_rad": b, "f2_n2m2s": out["F2"],
            "angle_error_rad": out["angle_error_rad"], "path_in_nms": path, "join_in_nms": join,
            "in_nms": path + join}


def plan_objectives(name: str) -> dict[str, Any]:
    """`reference_demand` of the sail family's and the full attitude's request, least effort and
    least F2, from the spinning start."""
    out: dict[str, Any] = {"case": name}
    for key, axis in (("sail_family", True), ("full_attitude", False)):
        req = plan_request(name, axis_target=axis)
        for cost in ("effort", "F2"):
            try:
                out[f"{key}_{cost}"] = reference_demand(req, cost)
            except Exception as e:   # a plan the planner refuses: its status
                out[f"{key}_{cost}"] = {"cost": cost, "error": str(e)}
    return out


class HarnessSpinTracker:
    """The thesis's PD law (eq 4.80, no gyroscopic term, no feed-forward, no integral action)
    tracking a given spin-family reference in the orbit frame, on the harness side (to fly a
    plan the flight module does not offer: the least-F2 root; checked against the module's
    integral-free run of its own least-effort plan without feed-forward,
    tests/test_sail_readings.py::test_harness_tracker_matches_the_flight_module). Phases as the module's
    (eq 5.48): the hold of the start spin for R, the reference q_i (x) q_5.33(t - R) to T - tau,
    then its arrival spun on at v about body x. Command limited per axis at u_max and du_max dt
    (reference.control.limit; the plant limits it again)."""

    def __init__(self, J, gains: tuple[float, float], dt: float, u_max: float, du_max: float,
                 plan: dict[str, Any], req: dict[str, Any], q0, R: float, T_sw: float) -> None:
        from pyharness.reference.spin import spin_repoint
        self.J, (self.k_w, self.k_q), self.dt = np.asarray(J, float), gains, dt
        self.u_max, self.du_max = u_max, du_max
        self.p, self.q_i, self.q0, self.R, self.T_sw, self.v = plan, np.asarray(req["q_i"], float), \
            np.asarray(q0, float), R, T_sw, float(req["v"])
        self.w_start = np.asarray(req["w_start"], float)
        self._spin = spin_repoint
        self.q_arr = spin_repoint(plan["v_rad_s"], plan["zeta_rad_s"], plan["psi_rad_s"], plan["beta_rad"],
                                  T_sw - R, self.q_i)[0]
        self.u = np.zeros(3)

    def reference(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(q_d relative to the orbit frame, w_d relative to it, body axes) at t [s]."""
        v = self.v
        if t < self.R:   # the hold of the start state
            h = 0.5 * float(self.w_start[0]) * t
            return cl.quat_mul(self.q0, np.array([math.cos(h), math.sin(h), 0.0, 0.0])), self.w_start.copy()
        if t < self.T_sw:
            p = self.p
            q, w = self._spin(p["v_rad_s"], p["zeta_rad_s"], p["psi_rad_s"], p["beta_rad"], t - self.R, self.q_i)
            return q, w
        h = 0.5 * v * (t - self.T_sw)
        return cl.quat_mul(self.q_arr, np.array([math.cos(h), math.sin(h), 0.0, 0.0])), np.array([v, 0.0, 0.0])

    def __call__(self, t_s: float, m):
        from pyharness.reference.control import limit, short_way_error
        q_oi = m.q_rtn_to_inertial
        q_rel = cl.quat_mul(cl.quat_conj(q_oi), m.q)
        w_off = cl.quat_rotate(cl.quat_conj(m.q), m.w_oi_I_rad_s)
        q_d, w_d = self.reference(t_s)
        u = -self.J * (self.k_w * (m.w_B_rad_s - (w_d + w_off)) + self.k_q * short_way_error(q_rel, q_d))
        self.u = limit(u, self.u, self.dt, self.u_max, self.du_max)
        return self.u.copy()


def fly_plan(name: str, cost: str, gains: tuple[float, float] | None = None) -> dict[str, Any]:
    """The tables' scenario of `name` flown by `HarnessSpinTracker` on the sail-family plan of
    `cost` (the flight module's request, `plan_request`), the designed tracking gains (or
    `gains`), the designed tau, full environment; IN, final errors against the arrival spun on
    to T (orbit frame), and the plan's `reference_demand`."""
    from pyharness.plant import Plant, initial_state, simulate
    sc = ts.flown_scenario(name)
    req = plan_request(name)
    plan = reference_demand(req, cost)
    vehicle = cl.load_vehicle(sc.vehicle)
    from pyharness.plan_bench import _Commanded, _ConfigProbe
    probe = _ConfigProbe(None)
    try:
        cl.run(sc, "spin", keep_record=False, binding=probe, plan_reserve_s=cl.SAIL_SIL_PLAN_RESERVE_S)  # type: ignore[arg-type]
    except _Commanded:
        pass
    cfg = probe.cfg
    R, tau = cl.SAIL_SIL_PLAN_RESERVE_S, float(cfg["tau"])
    T_sw = sc.T_s - tau
    gains = gains or (float(cfg["k_w_track"]), float(cfg["k_q_track"]))   # the designed TRACK/hold gains
    ctrl = HarnessSpinTracker(cfg["J"], gains, 0.1, float(cfg["u_max"]), float(cfg["du_max"]),
                              plan, req, sc.q0, R, T_sw)
    state = initial_state(vehicle, q=sc.q0, altitude_m=sc.altitude_m, inclination_rad=sc.inclination_rad,
                          arg_lat_rad=sc.arg_lat_rad)
    cl.orbit_frame_start(state, sc.q0)   # q0 relative to the RTN frame, co-rotating, then the spin
    state.w_B_rad_s = state.w_B_rad_s + np.array([float(sc.spin_v), 0.0, 0.0])
    pv = vehicle
    if vehicle.wheels is not None:   # the tables' wheel accounting of sail A
        pv = replace(vehicle, wheels=replace(vehicle.wheels, max_momentum_Nms=1e12))
    rec = cl._relative_to_orbit(simulate(Plant(pv, state), cl.make_environment(vehicle, "full"), ctrl, sc.T_s,
                                         control_dt_s=0.1, substeps=2))
    h = 0.5 * float(sc.spin_v) * tau
    target = cl.quat_mul(ctrl.q_arr, np.array([math.cos(h), math.sin(h), 0.0, 0.0]))
    qT = rec.q[-1] if float(rec.q[-1] @ target) >= 0.0 else -rec.q[-1]
    qerr = float(np.max(np.abs(qT - target)))
    werr = float(np.linalg.norm(rec.w_B_rad_s[-1] - np.array([float(sc.spin_v), 0.0, 0.0])))
    th = ts.thesis_row(name)["IN_spin_repoint"]
    in_nms = float(rec.accumulated_torque_Nms[-1])
    peak = float(np.max(np.abs(rec.control_torque_Nm))) if len(rec.control_torque_Nm) else 0.0
    return {"case": name, "cost": cost, "in_nms": in_nms, "peak_torque_nm": peak, "ratio_to_thesis": None if th is None else in_nms / float(th),
            "final_q_error_max": qerr, "final_rate_error_rad_s": werr, "meets": qerr <= cl.Q_TOL and werr <= cl.W_TOL,
            "k_w_per_s": float(gains[0]), "k_q_per_s2": float(gains[1]), "plan": plan}


#: the harness-side flights of `fly_plan`: (key, label, plan cost, the thesis's gains, actuator unbounded)
PLAN_FLIGHTS = [
    ("f2_designed", "least F2, designed gains, vehicle's actuator", "F2", False, False),
    ("effort_thesis_unbounded", "least effort, thesis gains, unbounded actuator", "effort", True, True),
    ("f2_thesis_unbounded", "least F2, thesis gains, unbounded actuator", "F2", True, True),
]


def plan_flights(name: str) -> list[dict[str, Any]]:
    """`fly_plan` of `name` in every PLAN_FLIGHTS set-up ("unbounded": torque bound and torque-rate
    limit lifted by 1e6 in the plant and the tracker, the thesis's actuator "to be determined")."""
    out = []
    for key, label, cost, thesis, unbounded in PLAN_FLIGHTS:
        ctx = rate_limit_lifted(torque=True) if unbounded else contextlib.nullcontext()
        with ctx:
            r = fly_plan(name, cost, THESIS_SR_GAINS if thesis else None)
        r["flight"] = key
        out.append(r)
    return out


def spin_up(name: str) -> dict[str, Any]:
    """J1 v [N m s], the body-x momentum of the case's pure spin (the least IN of a run that starts
    at rest and ends in that spin, disturbances aside), and the thesis's S.R. and P.S. IN over it."""
    sc = ts.flown_scenario(name)
    j1v = float(np.max(np.diag(cl.load_vehicle(sc.vehicle).inertia_kgm2))) * float(sc.spin_v)
    th = ts.thesis_row(name)
    sr_, ps = th["IN_spin_repoint"], th["IN_pure_spin"]
    return {"case": name, "j1_v_nms": j1v, "thesis_sr_over_j1v": None if sr_ is None else float(sr_) / j1v,
            "thesis_ps_over_j1v": None if ps is None else float(ps) / j1v}


def sr_cases() -> list[str]:
    """The 16 SR cases of Tables 5.4 and 5.6, in the tables' order."""
    return ts.case_names("5.4") + ts.case_names("5.6")


def in_by_phase(r: cl.Result) -> dict[str, float]:
    """IN [N m s] of the recorded control torque per flight-module phase: the command of each
    control cycle times its duration (the plant's RK4 integral differs by the torque-rate
    limiter's ramp inside a cycle), keyed by phase name."""
    rec, log = r.record, r.fsw_log
    n = min(len(rec.control_torque_Nm), len(log["phase"]))
    dt = np.diff(rec.t_s)[:n]
    mag = np.linalg.norm(rec.control_torque_Nm[:n], axis=1) * dt
    out: dict[str, float] = {}
    for ph in np.unique(log["phase"][:n]):
        out[PHASES.get(int(ph), str(int(ph)))] = float(np.sum(mag[log["phase"][:n] == ph]))
    return out


def in_norms(r: cl.Result) -> dict[str, float]:
    """The recorded command's cycle sums with the 2-norm (the thesis's IN) and the 1-norm [N m s]."""
    rec = r.record
    n = len(rec.control_torque_Nm)
    dt = np.diff(rec.t_s)[:n]
    u = rec.control_torque_Nm
    return {"l2_nms": float(np.sum(np.linalg.norm(u, axis=1) * dt)),
            "l1_nms": float(np.sum(np.sum(np.abs(u), axis=1) * dt))}


def summarise(name: str, reading: str, r: cl.Result, wall_s: float) -> dict[str, Any]:
    th = ts.thesis_row(name)["IN_spin_repoint"]
    in_nms = float(r.accumulated_torque_Nms)
    row: dict[str, Any] = {
        "case": name, "reading": reading, "in_nms": in_nms,
        "thesis_in_sr_nms": th, "ratio_to_thesis": None if th is None else in_nms / float(th),
        "meets": bool(r.meets_constraints), "final_q_error_max": float(r.final_q_error_max),
        "final_rate_error_rad_s": float(r.final_rate_rad_s),
        "plan_status": FLOAT.status_name(int(r.plan_status)), "fallback": r.fallback,
        "peak_torque_nm": float(r.max_torque_Nm), "k_w_per_s": float(r.gains[0]), "k_q_per_s2": float(r.gains[1]),
        "in_by_phase_nms": in_by_phase(r), "wall_s": wall_s,
    }
    if reading == "table":
        row["in_norms_nms"] = in_norms(r)
    return row


def measure(cases: list[str], readings: list[str], progress: bool = True) -> list[dict[str, Any]]:
    from tqdm import tqdm
    by_key = {r.key: r for r in READINGS}
    jobs = [(c, k) for c in cases for k in readings]
    rows = []
    for c, k in tqdm(jobs, desc="sail readings", disable=not progress, file=sys.stderr):
        t = time.perf_counter()
        r = by_key[k].fly(c)
        rows.append(summarise(c, k, r, time.perf_counter() - t))
    return rows


def _fmt(x: float) -> str:
    return f"{x:.4g}" if abs(x) < 1e4 else f"{x:.3e}"


def markdown(rows: list[dict[str, Any]], readings: list[str]) -> str:
    """One row per case, one column per reading: IN (ours / thesis S.R.), * = misses its constraints."""
    labels = {r.key: r.label for r in READINGS}
    cases = list(dict.fromkeys(r["case"] for r in rows))
    get = {(r["case"], r["reading"]): r for r in rows}
    lines = ["| case | thesis S.R. | " + " | ".join(labels[k] for k in readings) + " |",
             "| --- | --- | " + " | ".join("---" for _ in readings) + " |"]
    for c in cases:
        th = ts.thesis_row(c)["IN_spin_repoint"]
        cells = []
        for k in readings:
            r = get.get((c, k))
            if r is None:
                cells.append("-")
                continue
            s = _fmt(r["in_nms"]) + ("" if r["ratio_to_thesis"] is None else f" ({r['ratio_to_thesis']:.3g})")
            cells.append(s + ("" if r["meets"] else " *") + ("" if r["fallback"] == "none" else f" [{r['fallback']}]"))
        lines.append(f"| {c} | {'NA' if th is None else _fmt(float(th))} | " + " | ".join(cells) + " |")
    n_th = sum(1 for c in cases if ts.thesis_row(c)["IN_spin_repoint"] is not None)
    counts = []
    for k in readings:
        ok = [r for r in rows if r["reading"] == k and r["ratio_to_thesis"] is not None and r["meets"]
              and 1.0 / BAND <= r["ratio_to_thesis"] <= BAND]
        counts.append(f"{len(ok)} of {n_th}")
    lines.append(f"| within {BAND:g}x and meets | | " + " | ".join(counts) + " |")
    return "\n".join(lines)


def markdown_plans(flights: list[dict[str, Any]]) -> str:
    """One row per case: the harness flights of PLAN_FLIGHTS (IN (ours / thesis), * = misses,
    peak torque) and the least-F2 plan's own demand (joins + path)."""
    labels = {k: lab for k, lab, *_ in PLAN_FLIGHTS}
    keys = [k for k, *_ in PLAN_FLIGHTS]
    get = {(f["case"], f["flight"]): f for f in flights}
    cases = list(dict.fromkeys(f["case"] for f in flights))
    lines = ["| case | thesis S.R. | " + " | ".join(labels[k] for k in keys) + " | least-F2 plan: joins + path [N m s] |",
             "| --- | --- | " + " | ".join("---" for _ in keys) + " | --- |"]
    for c in cases:
        th = ts.thesis_row(c)["IN_spin_repoint"]
        cells = []
        for k in keys:
            f = get[(c, k)]
            rr = "" if f["ratio_to_thesis"] is None else f" ({f['ratio_to_thesis']:.3g})"
            cells.append(f"{_fmt(f['in_nms'])}{rr}{'' if f['meets'] else ' *'}, peak {f['peak_torque_nm']:.3g} N m")
        pl = get[(c, "f2_thesis_unbounded")]["plan"]
        lines.append(f"| {c} | {'NA' if th is None else _fmt(float(th))} | " + " | ".join(cells)
                     + f" | {_fmt(pl['join_in_nms'])} + {_fmt(pl['path_in_nms'])} |")
    return "\n".join(lines)


def markdown_sweeps(sweeps: list[dict[str, Any]]) -> str:
    lines = ["| case | designed (k_w, k_q) | grid points meeting | least / largest IN meeting [N m s] (ours / thesis) |",
             "| --- | --- | --- | --- |"]
    for w in sweeps:
        lo, hi = w["in_min_meeting_nms"], w["in_max_meeting_nms"]
        rng = "-" if lo is None else (f"{_fmt(lo)} / {_fmt(hi)}" + ("" if w["ratio_min_meeting"] is None else
                                      f" ({w['ratio_min_meeting']:.3g} / {w['ratio_max_meeting']:.3g})"))
        lines.append(f"| {w['case']} | {w['designed_k_w_per_s']:.4g}, {w['designed_k_q_per_s2']:.4g} | "
                     f"{w['meets']} of {len(w['points'])} | {rng} |")
    return "\n".join(lines)


def to_json(rows: list[dict[str, Any]], readings: list[str], flights: list[dict[str, Any]] | None = None,
            sweeps: list[dict[str, Any]] | None = None) -> dict[str, Any]:
    """The JSON document (envelope included, status "ok": every flight was flown; how many of
    the runs meet their constraints is "runs_meeting_constraints", each run's own is "meets")."""
    inside = [r for r in rows if r["ratio_to_thesis"] is not None and 1.0 / BAND <= r["ratio_to_thesis"] <= BAND]
    return json_document(COMMAND, {
            "status": "ok", "runs_meeting_constraints": sum(1 for r in rows if r["meets"]),
            "readings": {r.key: r.label for r in READINGS if r.key in readings},
            "thesis_sr_gains": {"k_w_per_s": THESIS_SR_GAINS[0], "k_q_per_s2": THESIS_SR_GAINS[1]},
            "band": BAND, "runs_within_band": len(inside), "runs": rows,
            "plan_flights": flights or [], "gain_sweeps": sweeps or [],
            "spin_up": [spin_up(c) for c in dict.fromkeys(r["case"] for r in rows)]})


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog=COMMAND, description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default="all", help="comma-separated SR cases (default: all 16)")
    ap.add_argument("--readings", default="all", help="comma-separated readings (default all): " + ", ".join(READING_KEYS))
    ap.add_argument("--json", default=None, help="write the JSON object here")
    ap.add_argument("--plan-flights", default="all",
                    help="cases flown on the harness with the least-F2 / least-effort plans (all, none or a list)")
    ap.add_argument("--sweep-cases", default="SR-F/1,SR-G/2", help="cases of the gain sweep (none: no sweep)")
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)
    cases = pick_names(a.cases, sr_cases(), "--cases")
    readings = pick_names(a.readings, READING_KEYS, "--readings", "reading")
    flight_cases = pick_names(a.plan_flights, sr_cases(), "--plan-flights", allow_none=True)
    sweep_cases = pick_names(a.sweep_cases, sr_cases(), "--sweep-cases", allow_none=True)
    out = check_output_file(a.json, "--json") if a.json is not None else None   # before the flights
    from tqdm import tqdm
    rows = measure(cases, readings, progress=not a.no_progress)
    flights = [f for c in tqdm(flight_cases, desc="plan flights", disable=a.no_progress, file=sys.stderr)
               for f in plan_flights(c)]
    sweeps = [gain_sweep(c, progress=not a.no_progress) for c in sweep_cases]
    if out is not None:
        write_json(out, COMMAND, to_json(rows, readings, flights, sweeps))
    print(markdown(rows, readings))
    if flights:
        print()
        print(markdown_plans(flights))
    if sweeps:
        print()
        print(markdown_sweeps(sweeps))
    return 0


def _plain(x: Any) -> Any:
    """numpy values in the JSON as plain numbers and lists."""
    return x.tolist() if isinstance(x, np.ndarray) else float(x)


if __name__ == "__main__":
    raise SystemExit(run_tool(COMMAND, main))

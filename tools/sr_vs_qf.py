"""Why the rate-limited quaternion feedback (QF to the spin state, docs/derivations.md §18,
§22) costs less accumulated torque IN than spin repointing (S.R.) in some of the 16 sail
cases (issue 14): one factor at a time, per case, per flight phase (`make sr-vs-qf`; a few
minutes; JSON to out/sr_vs_qf.json, a markdown table on stdout).

Every case is flown as the sail tables fly it (`pyharness.commands.table_sails.fly`: the
onboard plan, the designed gains, ending in the pure spin) with both controllers, and the
recorded run is split by the flight module's phase (S.R.: PLAN, TRACK, SPIN; QF: QF, SPIN).
Per phase, from the record (control cycle dt, values at the cycle start):

- `in_nms`: the accumulated torque IN = ∫|N_control| dt (the plant's own integral, differenced);
- `dh_inertial_nms`: ∫|dh_I/dt| dt, the body momentum's inertial change (h_I = R(q_BI) J w_BI);
  the control torque plus the disturbance torque make it, so it is what a controller cannot
  avoid paying for the path it flies (up to the disturbance);
- `h_path_rad`: the inertial path length of the momentum's direction, Σ|Δ(h_I / |h_I|)|;
- `precession_nms`: ∫|w_OI × J w_BI| dt, the gyroscopic torque of carrying the body momentum
  with the RTN frame (w_OI the frame's inertial rate in body axes): what a reference fixed in
  the rotating frame demands;
- `disturbance_nms`: ∫|N_dist| dt, the environment's torque (sum of the modelled ones);
- `setpoint_demand_nms`: ∫|J dw_d/dt + w_d × J w_d| dt, the torque the flight module's rate
  set-point w_d (gs_fsw_out_t.w_d: the inertial body rate it commands, body axes) demands of a
  body that follows it exactly (Euler's equation; dw_d/dt by forward differences within a
  phase, the step at a phase change not counted): in S.R.'s TRACK the plan's own torque, in
  QF's QF phase the rate-limited set-point's.

Factors (one at a time): the full environment against the ideal one (no disturbance torque:
`environment="ideal"`, splits the manoeuvre's cost from the disturbance's), and S.R. flown with
QF's gains (`gains=` the QF run's (k_w, k_q); the explicit gains drop the designed integral
action of the hold, so that column changes two things and is reported as such).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pyharness import closed_loop as cl  # noqa: E402
from pyharness.commands.common import (OneLineParser, check_output_file, json_document, pick_names,  # noqa: E402
                                       run_tool, write_json)
from pyharness.commands.table_sails import case_names, flown_scenario  # noqa: E402
from pyharness.environment.orbit import rtn_quaternion  # noqa: E402
from pyharness.flight import PHASES  # noqa: E402
from pyharness.reference.quat import conj as quat_conj  # noqa: E402
from pyharness.reference.quat import mul as quat_mul  # noqa: E402
from pyharness.reference.quat import rotate as quat_rotate  # noqa: E402
from pyharness.vehicles import load_vehicle  # noqa: E402

#: the JSON's "command" (the tool's name; schema tools/schemas/sr_vs_qf.schema.json)
COMMAND = "sr_vs_qf"
#: the phases of each controller in the order it flies them (gs_fsw_phase_t names)
FLOWN = {"spin": ("plan", "track", "spin"), "qf": ("qf", "spin")}
FIGURES = ("duration_s", "in_nms", "dh_inertial_nms", "h_path_rad", "precession_nms", "disturbance_nms",
           "setpoint_demand_nms")


def all_cases() -> list[str]:
    """The 16 SR cases of Tables 5.4 and 5.6."""
    return case_names("5.4") + case_names("5.6")


def inertial_state(rec, orbit_frame: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q_BI, w_BI in body axes, w_OI in body axes) at the record's samples (N+1 rows); the
    record of an orbit-frame run holds the attitude and rate relative to the RTN frame
    (closed_loop._relative_to_orbit), undone here."""
    if not orbit_frame:
        return rec.q, rec.w_B_rad_s, np.zeros_like(rec.w_B_rad_s)
    q_oi = rtn_quaternion(rec.r_I_m, rec.v_I_m_s)
    q_bi = quat_mul(q_oi, rec.q)
    w_oi_i = np.cross(rec.r_I_m, rec.v_I_m_s) / np.sum(rec.r_I_m * rec.r_I_m, axis=-1, keepdims=True)
    w_oi_b = quat_rotate(quat_conj(q_bi), w_oi_i)
    return q_bi, rec.w_B_rad_s + w_oi_b, w_oi_b


def setpoint_demand(w_d: np.ndarray, phase: np.ndarray, J: np.ndarray, dt: float) -> np.ndarray:
    """|J dw_d/dt + w_d x J w_d| per cycle [N m] (forward differences, zero derivative on the
    last cycle of each phase run so that a phase change's step is not counted)."""
    dw = np.zeros_like(w_d)
    dw[:-1] = (w_d[1:] - w_d[:-1]) / dt
    dw[:-1][phase[1:] != phase[:-1]] = 0.0
    dw[-1] = 0.0
    Jw = w_d * J
    return np.linalg.norm(dw * J + np.cross(w_d, Jw), axis=1)


def flown_config(sc: cl.Scenario, controller: str, env: str, gains=None) -> dict[str, Any]:
    """The gs_fsw_cfg_t fields `closed_loop.run` configures for this run (captured at the
    command by plan_bench._ConfigProbe: nothing is flown)."""
    from pyharness.plan_bench import _Commanded, _ConfigProbe
    probe = _ConfigProbe(None)
    try:
        cl.run(sc, controller, environment=env, gains=gains, keep_record=False, binding=probe)  # type: ignore[arg-type]
    except _Commanded:
        pass
    return dict(probe.cfg)


def track_gains(cfg: dict[str, Any]) -> dict[str, Any]:
    """The gains of the TRACK phase as the flight module takes them (fsw.h): (k_w_ref, k_q_ref)
    when k_w_ref > 0 (the nil-swing rule, docs/derivations.md §19: SR-D/1, SR-D/2), else
    (k_w_track, k_q_track)."""
    if float(cfg.get("k_w_ref", 0.0)) > 0.0:
        return {"k_w_per_s": float(cfg["k_w_ref"]), "k_q_per_s2": float(cfg.get("k_q_ref", 0.0)), "source": "ref"}
    return {"k_w_per_s": float(cfg["k_w_track"]), "k_q_per_s2": float(cfg["k_q_track"]), "source": "track"}


def pd_lag(u_nm: float, J_t: float, k_q: float) -> float | None:
    """The lag θ = 2 |u| / (J_t k_q) [rad] of the PD law of eq 4.80 without the plan's torque fed
    forward: a body that follows the reference needs |u| = J_t k_q |q_e,vec| = J_t k_q θ / 2.
    None when k_q = 0 (no attitude stiffness: the law holds no steady lag, the prediction is
    not defined)."""
    return 2.0 * float(u_nm) / (float(J_t) * float(k_q)) if k_q > 0.0 else None


def phase_split(r: cl.Result, J: np.ndarray, dt: float, track: dict[str, Any] | None = None) -> dict[str, Any]:
    """The figures of FIGURES per flight phase of one recorded run (module docstring), plus
    "all" (the whole run) and "steps": the set-point's rate steps, |J Δw_d| [N m s], at the
    start (against the body's rate) and at each phase change (the impulse a body following
    the set-point exactly would take there). `track`: the TRACK phase's gains
    (`track_gains`), for the predicted PD lag at the hand-over into the spin end (without it,
    the run's tracking gains k_*_track)."""
    rec, log = r.record, r.fsw_log
    n = len(rec.control_torque_Nm)
    phase = np.asarray(log["phase"][:n], dtype=int)
    d_in = np.diff(rec.accumulated_torque_Nms)[:n]
    q_bi, w_bi, w_oi = inertial_state(rec, r.scenario.orbit_frame)
    h_b = w_bi * J
    h_i = quat_rotate(q_bi, h_b)
    dh = np.linalg.norm(np.diff(h_i, axis=0), axis=1)[:n]
    u_h = h_i / np.linalg.norm(h_i, axis=1, keepdims=True)
    dpath = np.linalg.norm(np.diff(u_h, axis=0), axis=1)[:n]
    prec = np.linalg.norm(np.cross(w_oi[:n], h_b[:n]), axis=1) * dt
    dist = np.zeros((n, 3))
    for v in rec.disturbance_torques_Nm.values():
        dist = dist + np.asarray(v)[:n]
    dist_n = np.linalg.norm(dist, axis=1) * dt
    demand = setpoint_demand(np.asarray(log["w_d"][:n], dtype=float), phase, J, dt) * dt
    out: dict[str, Any] = {}
    w_d = np.asarray(log["w_d"][:n], dtype=float)
    ch = np.nonzero(phase[1:] != phase[:-1])[0] + 1
    out["steps"] = [{"t_s": 0.0, "into": PHASES[int(phase[0])],
                     "j_dw_nms": float(np.linalg.norm(J * (w_d[0] - w_bi[0])))}] + \
        [{"t_s": float(k) * dt, "into": PHASES[int(phase[k])],
          "j_dw_nms": float(np.linalg.norm(J * (w_d[k] - w_d[k - 1])))} for k in ch]
    k_sp = np.nonzero(phase == 4)[0]   # the spin end's first cycle: the errors it starts from
    out["switch"] = None if not len(k_sp) else {
        "t_s": float(log["t_s"][k_sp[0]]), "angle_err_rad": float(log["angle_err_rad"][k_sp[0]]),
        "w_err_rad_s": float(log["w_err_rad_s"][k_sp[0]])}
    if out["switch"] is not None and k_sp[0] > 0 and phase[k_sp[0] - 1] == 2:
        # the lag of the PD law of eq 4.80 without the plan's torque fed forward (ff_ref = 0),
        # θ = 2 |u| / (J_t k_q) with the TRACK phase's own k_q (the nil-swing rule's k_q_ref on
        # SR-D/1, D/2); with ff_ref (the sails' design, docs/derivations.md §23) it does not lag
        g = track or {"k_w_per_s": float(r.gains[0]), "k_q_per_s2": float(r.gains[1]), "source": "track"}
        u_last = float(np.linalg.norm(rec.control_torque_Nm[k_sp[0] - 1]))
        lag = pd_lag(u_last, float(np.min(J[1:])), g["k_q_per_s2"])
        out["switch"]["pd_lag_rad"] = lag
        out["switch"]["pd_lag_k_q_per_s2"] = g["k_q_per_s2"]
        out["switch"]["pd_lag_gains"] = g["source"]
        if lag is None:
            out["switch"]["pd_lag_note"] = "not defined: the TRACK phase flies k_q = 0" + (
                " (the nil-swing rule's k_q_ref, docs/derivations.md §19)" if g["source"] == "ref" else "")
    for name, sel in [(PHASES[p], phase == p) for p in sorted(set(phase.tolist()))] + [("all", np.ones(n, bool))]:
        out[name] = {"duration_s": float(np.sum(sel)) * dt, "in_nms": float(np.sum(d_in[sel])),
                     "dh_inertial_nms": float(np.sum(dh[sel])), "h_path_rad": float(np.sum(dpath[sel])),
                     "precession_nms": float(np.sum(prec[sel])), "disturbance_nms": float(np.sum(dist_n[sel])),
                     "setpoint_demand_nms": float(np.sum(demand[sel]))}
    return out


def _run(name: str, controller: str, env: str, gains=None) -> tuple[cl.Result, dict[str, Any] | None]:
    """The run and, for spin repointing, the gains its TRACK phase flies (`track_gains`)."""
    sc = flown_scenario(name)
    track = track_gains(flown_config(sc, controller, env, gains)) if controller == "spin" else None
    return cl.run(sc, controller, environment=env, gains=gains), track


def _summary(run: tuple[cl.Result, dict[str, Any] | None], J: np.ndarray, dt: float) -> dict[str, Any]:
    r, track = run
    phases = phase_split(r, J, dt, track)
    steps, switch = phases.pop("steps"), phases.pop("switch")
    out = {"steps": steps, "spin_switch": switch, "in_nms": r.accumulated_torque_Nms, "meets": bool(r.meets_constraints),
           "final_q_error_max": r.final_q_error_max, "final_rate_rad_s": r.final_rate_rad_s,
           "k_w_per_s": r.gains[0], "k_q_per_s2": r.gains[1], "phases": phases}
    if track is not None:
        out["track_gains"] = track
    return out


def measure_case(name: str, factors: bool = True, dt: float = 0.1) -> dict[str, Any]:
    """Both controllers on one case, full environment, split per phase; with `factors`, also
    both in the ideal environment and S.R. with QF's gains."""
    sc = flown_scenario(name)
    J = np.diag(load_vehicle(sc.vehicle).inertia_kgm2).astype(float)
    runs = {"sr": _run(name, "spin", "full"), "qf": _run(name, "qf", "full")}
    if factors:
        runs["sr_ideal"] = _run(name, "spin", "ideal")
        runs["qf_ideal"] = _run(name, "qf", "ideal")
        runs["sr_qf_gains"] = _run(name, "spin", "full", gains=runs["qf"][0].gains)
    out: dict[str, Any] = {"case": name, "vehicle": sc.vehicle, "t_s": sc.T_s, "v_rad_s": sc.spin_v,
                           "runs": {k: _summary(r, J, dt) for k, r in runs.items()}}
    sr, qf = out["runs"]["sr"], out["runs"]["qf"]
    out["sr_over_qf"] = sr["in_nms"] / qf["in_nms"]
    # the manoeuvre (S.R.: PLAN + TRACK; QF: its QF phase) and the spin end, each controller's own
    man_sr = {k: sum(sr["phases"].get(p, {}).get(k, 0.0) for p in ("plan", "track")) for k in FIGURES}
    man_qf = {k: qf["phases"].get("qf", {}).get(k, 0.0) for k in FIGURES}
    # the set-point's rate steps into and out of the manoeuvre (S.R.: the plan's joins to the
    # pure spin, into TRACK and into SPIN; QF: its start and its change into SPIN), and the
    # set-point's whole torque demand, steps + ∫|u_d| (its L1 cost if flown exactly)
    for man, run, first in ((man_sr, sr, "track"), (man_qf, qf, "qf")):
        man["step_in_nms"] = sum(st["j_dw_nms"] for st in run["steps"] if st["into"] == first)
        man["step_out_nms"] = sum(st["j_dw_nms"] for st in run["steps"] if st["into"] == "spin")
        man["setpoint_l1_nms"] = man["step_in_nms"] + man["setpoint_demand_nms"] + man["step_out_nms"]
    out["manoeuvre"] = {"sr": man_sr, "qf": man_qf}
    out["spin_end"] = {"sr": sr["phases"].get("spin", {}), "qf": qf["phases"].get("spin", {})}
    out["delta_in_nms"] = {"manoeuvre": man_sr["in_nms"] - man_qf["in_nms"],
                           "spin_end": out["spin_end"]["sr"].get("in_nms", 0.0) - out["spin_end"]["qf"].get("in_nms", 0.0),
                           "total": sr["in_nms"] - qf["in_nms"]}
    if factors:
        out["sr_over_qf_ideal"] = out["runs"]["sr_ideal"]["in_nms"] / out["runs"]["qf_ideal"]["in_nms"]
    return out


def _fmt(x: float) -> str:
    return f"{x:.4g}"


def _pair(a: float, b: float) -> str:
    return f"{_fmt(a)} / {_fmt(b)}"


def _setpoint(m: dict[str, float]) -> str:
    return (f"{_fmt(m['step_in_nms'])} + {_fmt(m['setpoint_demand_nms'])} + {_fmt(m['step_out_nms'])}"
            f" = {_fmt(m['setpoint_l1_nms'])}")


def table(results: list[dict[str, Any]]) -> str:
    """The markdown table of the measured figures (one row per case; "man." the manoeuvre:
    S.R.'s PLAN + TRACK, QF's QF phase; pairs are S.R. / QF) [N m s, rad]."""
    head = ["case", "S.R. IN", "QF IN", "S.R./QF", "S.R./QF ideal env.", "man. IN", "spin-end IN",
            "S.R. set-point: step in + ∫\\|u_d\\| + step out", "QF set-point: same",
            "man. ∫\\|dh_I\\|", "man. h path [rad]", "man. precession", "man. disturbance",
            "S.R. with QF gains: IN (meets)"]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for c in results:
        sr, qf, m, e = c["runs"]["sr"], c["runs"]["qf"], c["manoeuvre"], c["spin_end"]
        g = c["runs"].get("sr_qf_gains")
        row = [c["case"], _fmt(sr["in_nms"]), _fmt(qf["in_nms"]), f"{c['sr_over_qf']:.3f}",
               f"{c['sr_over_qf_ideal']:.3f}" if "sr_over_qf_ideal" in c else "-",
               _pair(m["sr"]["in_nms"], m["qf"]["in_nms"]), _pair(e["sr"].get("in_nms", 0.0), e["qf"].get("in_nms", 0.0)),
               _setpoint(m["sr"]), _setpoint(m["qf"]),
               _pair(m["sr"]["dh_inertial_nms"], m["qf"]["dh_inertial_nms"]),
               f"{m['sr']['h_path_rad']:.3f} / {m['qf']['h_path_rad']:.3f}",
               _pair(m["sr"]["precession_nms"], m["qf"]["precession_nms"]),
               _pair(m["sr"]["disturbance_nms"], m["qf"]["disturbance_nms"]),
               f"{_fmt(g['in_nms'])} ({'yes' if g['meets'] else 'NO'})" if g else "-"]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def document(results: list[dict[str, Any]]) -> dict[str, Any]:
    """The JSON document: ONE object in the CLI's envelope (pyharness.commands.common.json_document:
    "command" "sr_vs_qf", "schema_version", "status" "ok": every case was flown; each run's own
    constraint outcome is its "meets"), the cases measured and how many QF is cheaper in."""
    return json_document(COMMAND, {"status": "ok", "qf_cheaper": sum(1 for c in results if c["sr_over_qf"] > 1.0),
                                   "cases": results})


def main(argv: list[str] | None = None) -> int:
    p = OneLineParser(prog="sr_vs_qf", description=__doc__.splitlines()[0])
    p.add_argument("--cases", default="all", help="comma-separated SR cases (default: all 16)")
    p.add_argument("--json", default="out/sr_vs_qf.json", help="JSON output path")
    p.add_argument("--no-factors", action="store_true", help="only the two full-environment runs per case")
    p.add_argument("--no-progress", action="store_true")
    a = p.parse_args(argv)
    names = pick_names(a.cases, all_cases(), "--cases")
    out = check_output_file(a.json, "--json")   # before the runs, not after them
    from tqdm import tqdm
    results = [measure_case(n, factors=not a.no_factors) for n in tqdm(names, desc="sr-vs-qf", disable=a.no_progress)]
    doc = write_json(out, COMMAND, document(results))
    print(table(results))
    print(f"\nQF cheaper than S.R. in {doc['qf_cheaper']} of {len(results)}; JSON: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(run_tool("sr_vs_qf", main))

"""The thesis's pure-spin benchmark in the sail runs (Tables 5.4 / 5.6, issue 14 item 4), one
factor at a time: the P.S. column of `geoslew table 5.4 / 5.6` (spin-target controller from
t = 0, t_a = 0, the vehicle's designed gains) and its readings: the thesis's Section 5.4
pure-spin gains (k_w 2.1, k_q 0.036), the spin phase t_a = T - tau and T (docs/derivations.md
§12), the vehicle's limits lifted (ideal actuators), the inertial frame instead of the RTN
frame; for sail A also the integral of the torque that holds the spin momentum in the rotating
RTN frame, |w_oi x J1 v e_x| (docs/derivations.md §7, §20), and the fraction of the run with
a wheel torque at its limit. README "Solar sails: the thesis's pure-spin benchmark in Tables
5.4 and 5.6". About 16 x 6 sail runs: a few minutes on this machine.

    python tools/sail_pure_spin_readings.py [--cases SR-A/1,...] [--readings designed_t0,...] [--json PATH]
                                            [--no-progress]

The JSON (`--json PATH`) is ONE object in the CLI's envelope (pyharness.commands.common.json_document:
"command" "sail_pure_spin_readings", "schema_version", "status"; schema
tools/schemas/sail_pure_spin_readings.schema.json): status "ok" when every flown IN is finite (exit 0),
"nonfinite_in" otherwise (exit 1); each run's constraint outcome is its "meets_constraints". An
unknown case or reading, or an unwritable --json path: one line on stderr, exit 2, before any run.
"""

from __future__ import annotations

import json
import math
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
from tqdm import tqdm

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pyharness import closed_loop as cl  # noqa: E402
from pyharness.commands import table_sails as ts  # noqa: E402
from pyharness.commands.common import (EXIT_FAILED, OneLineParser, check_output_file, json_document,  # noqa: E402
                                       pick_names, run_tool, write_json)
from pyharness.reference.quat import rotate  # noqa: E402
from pyharness.vehicles import load_vehicle  # noqa: E402

#: the JSON's "command" (the tool's name)
COMMAND = "sail_pure_spin_readings"
READINGS = {
    "designed_t0": ("designed", "0", ""),        # the table's P.S. column
    "thesis_gains": ("thesis", "0", ""),
    "t_a_t_minus_tau": ("designed", "T-tau", ""),
    "t_a_t": ("designed", "T", ""),
    "ideal_actuators": ("designed", "0", "ideal"),
    "inertial_frame": ("designed", "0", "inertial"),
}


def fly(name: str, reading: str) -> cl.Result:
    gains, anchor, extra = READINGS[reading]
    sc, args = ts.pure_spin_run_args(name, gains, anchor)
    if extra == "inertial":
        sc = replace(sc, orbit_frame=False)
    return cl.run(sc, "spintarget", ideal_actuators=extra == "ideal", **args)


def figures(r: cl.Result) -> dict:
    return {"in_nms": r.accumulated_torque_Nms, "meets_constraints": bool(r.meets_constraints),
            "final_q_error_max": r.final_q_error_max, "final_rate_rad_s": r.final_rate_rad_s,
            "body_x_error_rad": ts.body_x_error(r), "k_w_per_s": r.gains[0], "k_q_per_s2": r.gains[1],
            "fallback": r.fallback, "max_wheel_momentum_nms": r.max_wheel_momentum_Nms}


def sail_a_budget(r: cl.Result) -> dict:
    """The frame's share of a sail-A run: the torque that turns the spin momentum J1 v body x
    with the RTN frame, |w_oi| J1 v sin(angle of body x to the orbit normal), integrated; the
    fraction of control steps with a wheel torque at 99 % of its limit or more; the swing of
    body x from its reference at t = 0, T/2, T."""
    rec, log, sc = r.record, r.fsw_log, r.scenario
    veh = load_vehicle(sc.vehicle)
    J1 = float(veh.inertia_kgm2[0, 0])
    bx = rotate(rec.q, np.array([1.0, 0.0, 0.0]))            # body x in the RTN frame
    w_oi = np.linalg.norm(np.cross(rec.r_I_m, rec.v_I_m_s), axis=1) / np.sum(rec.r_I_m ** 2, axis=1)
    prec = w_oi * J1 * sc.spin_v * np.sqrt(np.clip(1.0 - bx[:, 2] ** 2, 0.0, 1.0))
    u = rec.control_torque_Nm
    tx = rotate(np.asarray(log["q_d"], dtype=float), np.array([1.0, 0.0, 0.0]))
    k = np.minimum(np.searchsorted(rec.t_s, log["t_s"]), len(rec.t_s) - 1)
    swing = np.arccos(np.clip(np.sum(bx[k] * tx, axis=1), -1.0, 1.0))

    def at(t: float) -> float:
        return float(swing[min(int(np.searchsorted(log["t_s"], t)), len(swing) - 1)])

    return {"frame_precession_in_nms": float(np.trapezoid(prec, rec.t_s)),
            "frame_precession_mean_nm": float(np.mean(prec)),
            "torque_at_limit_fraction": float(np.mean(np.max(np.abs(u), axis=1) >= 0.99 * veh.wheels.max_torque_Nm)),
            "swing_rad": {"t0": at(0.0), "t_half": at(0.5 * sc.T_s), "t_end": at(sc.T_s)}}


def _ratio(x: float, thesis: float | None) -> float | None:
    return None if thesis is None else x / float(thesis)


def measure_case(n: str, readings: list[str] | None = None, eigen: bool = True) -> dict:
    """One case in every reading of `readings` (default all of READINGS), the sail-A frame
    budget of the table's run, and (`eigen`) the eigen-axis extra column."""
    th = ts.thesis_row(n)["IN_pure_spin"]
    row: dict = {"case": n, "thesis_in_ps_nms": th, "readings": {}}
    for rd in readings or list(READINGS):
        r = fly(n, rd)
        f = figures(r)
        f["ratio_to_thesis"] = _ratio(f["in_nms"], th)
        if rd == "designed_t0" and r.scenario.vehicle == "sail_A":
            row["sail_a_budget"] = sail_a_budget(r)
        row["readings"][rd] = f
    if eigen:
        e, _ = ts.fly(n, "purespin")
        row["eigen_axis_extra"] = {**figures(e), "ratio_to_thesis": _ratio(e.accumulated_torque_Nms, th)}
    return row


def document(rows: list[dict], readings: list[str] | None = None) -> dict:
    """The JSON document of the measured rows (envelope included; status "ok" when every IN is
    finite, else "nonfinite_in"); `summary` counts the table's column (designed_t0; null when
    that reading was not flown)."""
    readings = readings or list(READINGS)
    finite = all(math.isfinite(v["in_nms"]) for r in rows for v in r["readings"].values())
    doc = {"status": "ok" if finite else "nonfinite_in", "cases": rows,
           "readings": {k: {"gains": g, "t_a": t, "variant": x or "none"} for k, (g, t, x) in READINGS.items()
                        if k in readings}, "summary": None}
    if "designed_t0" in readings:
        ok = [r["case"] for r in rows if r["readings"]["designed_t0"]["meets_constraints"]]
        within = [r["case"] for r in rows if r["readings"]["designed_t0"]["ratio_to_thesis"] is not None
                  and 1 / 1.5 <= r["readings"]["designed_t0"]["ratio_to_thesis"] <= 1.5]
        doc["summary"] = {"meets": len(ok), "cases": len(rows), "within_1_5": len(within),
                          "missing": [r["case"] for r in rows if r["case"] not in ok]}
    return json_document(COMMAND, doc)


def _line(row: dict) -> str:
    """One progress line per case (IN, ratio to the thesis, constraint outcome per reading)."""
    def one(k: str, v: dict) -> str:
        rt = "" if v["ratio_to_thesis"] is None else f"{v['ratio_to_thesis']:.3f}, "
        return f"{k} {v['in_nms']:.4g} ({rt}{'meets' if v['meets_constraints'] else 'MISSES'} {v['final_q_error_max']:.1e})"
    th = row["thesis_in_ps_nms"]
    text = f"{row['case']}: thesis {'NA' if th is None else f'{th:.4g}'}; " + "; ".join(
        one(k, v) for k, v in row["readings"].items())
    if "eigen_axis_extra" in row:
        text += f"; eigen-axis {row['eigen_axis_extra']['in_nms']:.4g}"
    if "sail_a_budget" in row:
        b = row["sail_a_budget"]
        text += f"; frame precession {b['frame_precession_in_nms']:.4g} N m s, at limit {b['torque_at_limit_fraction']:.0%}"
    return text


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog=COMMAND, description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", default="all", help="comma-separated SR-x/k (default all 16)")
    ap.add_argument("--readings", default="all", help="comma-separated readings (default all): " + ", ".join(READINGS))
    ap.add_argument("--json", default=None, help="write the JSON document here")
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)
    names = pick_names(a.cases, ts.case_names("5.4") + ts.case_names("5.6"), "--cases")
    readings = pick_names(a.readings, list(READINGS), "--readings", "reading")
    out = check_output_file(a.json, "--json") if a.json else None   # before the runs
    rows = []
    for n in tqdm(names, desc="P.S. readings", disable=a.no_progress):
        rows.append(measure_case(n, readings))
        print(_line(rows[-1]), flush=True)
    doc = document(rows, readings)
    print(json.dumps(doc["summary"]))
    if out is not None:
        write_json(out, COMMAND, doc)
        print(f"wrote {out}")
    return 0 if doc["status"] == "ok" else EXIT_FAILED


if __name__ == "__main__":
    raise SystemExit(run_tool(COMMAND, main))

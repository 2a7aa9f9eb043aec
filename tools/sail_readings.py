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
  gains as designed for the default tau.

Also from the tables' run itself (no other run): IN per flight-module phase (plan / track / spin)
and IN with the 1-norm |N1| + |N2| + |N3| instead of the thesis's "norm of the control torque
vector" (cycle sums of the recorded command, checked against the plant's IN).

    python tools/sail_readings.py [--cases SR-F/1,SR-G/2] [--readings table,full_attitude]
                                  [--json out/sail_readings.json] [--no-progress]

Writes one JSON object (``"command": "sail-readings"``) and prints a markdown table of
IN [N m s] with ours / thesis in brackets, an asterisk where the run misses its final constraints.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Callable, Iterator

import numpy as np

from pyharness import closed_loop as cl
from pyharness.cases import load_cases
from pyharness.commands import table_sails as ts
from pyharness.flight import FLOAT, PHASES
from pyharness.gain_design import params_for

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
def rate_limit_lifted(factor: float = 1e6) -> Iterator[None]:
    """Within the block, `closed_loop.run` loads vehicles whose actuator torque-rate limit is
    `factor` times the vehicle's (plant and flight module; torque and momentum limits kept)."""
    orig = cl.load_vehicle

    def patched(name: str):
        v = orig(name)
        if v.wheels is not None:
            v = replace(v, wheels=replace(v.wheels, torque_rate_limit_Nm_s=v.wheels.torque_rate_limit_Nm_s * factor))
        if v.torque_actuator is not None:
            a = v.torque_actuator
            v = replace(v, torque_actuator=replace(a, torque_rate_limit_Nm_s=a.torque_rate_limit_Nm_s * factor))
        return v

    cl.load_vehicle = patched
    try:
        yield
    finally:
        cl.load_vehicle = orig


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


def _thesis_gains(name: str) -> cl.Result:
    return cl.run(ts.flown_scenario(name), "spin", gains=THESIS_SR_GAINS)


def _thesis_gains_rate_free(name: str) -> cl.Result:
    with rate_limit_lifted():
        return cl.run(ts.flown_scenario(name), "spin", gains=THESIS_SR_GAINS)


def _no_integral(name: str) -> cl.Result:
    return cl.run(ts.flown_scenario(name), "spin", fsw_overrides={"k_i_hold": 0.0, "k_i_qf": 0.0})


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


def _full_attitude_rest(name: str) -> cl.Result:
    return _at_rest(replace(ts.flown_scenario(name), axis_target=False))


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
    Reading("rest", "start at rest", _rest),
    Reading("full_attitude_rest", "full attitude, start at rest", _full_attitude_rest),
]
READING_KEYS = [r.key for r in READINGS]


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
        "peak_torque_nm": float(r.max_torque_Nm), "gains": [float(g) for g in r.gains],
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
    return "\n".join(lines)


def to_json(rows: list[dict[str, Any]], readings: list[str]) -> dict[str, Any]:
    inside = [r for r in rows if r["ratio_to_thesis"] is not None and 1.0 / BAND <= r["ratio_to_thesis"] <= BAND]
    return {"command": "sail-readings", "schema_version": 1,
            "status": "ok" if all(r["meets"] for r in rows) else "constraints_not_met",
            "readings": {r.key: r.label for r in READINGS if r.key in readings},
            "thesis_sr_gains": {"k_w_per_s": THESIS_SR_GAINS[0], "k_q_per_s2": THESIS_SR_GAINS[1]},
            "band": BAND, "runs_within_band": len(inside), "runs": rows}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default=",".join(sr_cases()), help="comma-separated SR cases (default: all 16)")
    ap.add_argument("--readings", default=",".join(READING_KEYS), help="comma-separated readings: " + ", ".join(READING_KEYS))
    ap.add_argument("--json", type=Path, default=None, help="write the JSON object here")
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)
    cases = [c.strip() for c in a.cases.split(",") if c.strip()]
    readings = [k.strip() for k in a.readings.split(",") if k.strip()]
    bad = [c for c in cases if c not in sr_cases()] + [k for k in readings if k not in READING_KEYS]
    if bad:
        print(f"sail_readings: unknown case or reading {', '.join(bad)}", file=sys.stderr)
        return 2
    rows = measure(cases, readings, progress=not a.no_progress)
    if a.json is not None:
        a.json.parent.mkdir(parents=True, exist_ok=True)
        a.json.write_text(json.dumps(to_json(rows, readings), indent=1) + "\n")
    print(markdown(rows, readings))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

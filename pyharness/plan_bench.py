"""Per-mode figures of the resumable planner on the emulated cores (`geoslew bench`'s plan
entries): for each planning mode (natural, spin with a full attitude, axis-only sail family,
v free) the worst total instructions and work units of a plan against its cap, and the worst
instructions of one gs_planner_resume call with budget 1 (the finest granularity the flight
module can ask for; a call with budget B costs at most B + GS_PLAN_STEP_UNITS_MAX - 1 units)."""

from __future__ import annotations

from typing import Any

import numpy as np

from pyharness.flight import FLOAT

MODES = ("natural", "spin", "sail_family", "v_free")
CAPS = {"natural": "GS_PLAN_CAP_NATURAL", "spin": "GS_PLAN_CAP_SPIN", "sail_family": "GS_PLAN_CAP_FAMILY",
        "v_free": "GS_PLAN_CAP_VFREE"}
UNIT_INSN = {"cortex-m4f": "GS_PLAN_UNIT_INSN_M4F", "cortex-m3": "GS_PLAN_UNIT_INSN_M3"}
SAIL_CASES = ("SR-A", "SR-B", "SR-C", "SR-D", "SR-E", "SR-F", "SR-G", "SR-H")
SAIL_W_MAX = 0.05   # rad/s, the planner benchmark's bound


def _x_axis(q) -> list[float]:
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return [1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)]


def sail_requests() -> list[dict[str, Any]]:
    """Axis-target requests of every SR case and (v, T) pair: the case's vehicle inertia, start
    attitude, spin rate and T; target the body-x direction of its q_f; w_max 0.05 rad/s."""
    from pyharness.closed_loop import scenario, scenario_names
    from pyharness.vehicles import load_vehicle

    out = []
    for name in scenario_names():
        if not name.startswith(SAIL_CASES):
            continue
        sc = scenario(name)
        J = np.diag(load_vehicle(sc.vehicle).inertia_kgm2)
        out.append({"name": name, "J": [float(j) for j in J], "v": float(sc.spin_v), "q_i": list(sc.q0),
                    "T": float(sc.T_s), "w_max": SAIL_W_MAX, "axis": _x_axis(sc.qf)})
    return out


def bench_modes(t: Any, cases: list[dict], J1: float, Js: float, w_max: float, spin_v: float,
                n_max: int = 20) -> dict[str, Any]:
    """Run every mode on target `t` (pil.Target) with budget 1 per resume call."""
    res: dict[str, Any] = {}
    sub = cases[:n_max]
    J = (J1, Js, Js)
    begins = {
        "natural": [(m.get("name", i), lambda m=m: t.planner_begin_natural(J1, Js, m["q_i"], m["q_f"], m["T"], w_max))
                    for i, m in enumerate(sub)],
        "spin": [(i, lambda m=m: t.planner_begin_spin(J, spin_v, m["q_i"], m["T"], w_max, q_f=m["q_f"], cost=1))
                 for i, m in enumerate(sub)],
        "sail_family": [(r["name"], lambda r=r: t.planner_begin_spin(r["J"], r["v"], r["q_i"], r["T"], r["w_max"],
                                                                     axis=r["axis"]))
                        for r in sail_requests()],
        "v_free": [(i, lambda m=m: t.planner_begin_spin(J, None, m["q_i"], m["T"], w_max, q_f=m["q_f"]))
                   for i, m in enumerate(sub)],
    }
    for mode in MODES:
        cap = int(getattr(FLOAT.lib, CAPS[mode]))
        worst_total = worst_call = worst_units = 0
        statuses: dict[str, int] = {}
        per_case = {}
        for label, begin in begins[mode]:
            if begin() != 0:
                statuses["begin_error"] = statuses.get("begin_error", 0) + 1
                continue
            r = t.planner_run(1)
            name = FLOAT.status_name(r["status"])
            statuses[name] = statuses.get(name, 0) + 1
            worst_total = max(worst_total, r["total_instructions"])
            worst_call = max(worst_call, r["worst_call_instructions"])
            worst_units = max(worst_units, r["work_used"])
            if mode == "sail_family":
                per_case[str(label)] = {"status": name, "total_instructions": r["total_instructions"],
                                        "work_units": r["work_used"]}
        res[mode] = {"worst_total_instructions": worst_total, "worst_work_units": worst_units, "work_cap_units": cap,
                     "cap_instructions": cap * int(getattr(FLOAT.lib, UNIT_INSN[t.core])),
                     "worst_resume_call_instructions": worst_call, "statuses": statuses,
                     "plans": len(begins[mode])}
        if per_case:
            res[mode]["per_case"] = per_case
    return res

"""Per-mode figures of the resumable planner on the emulated cores (`geoslew bench`'s plan
entries): for each planning mode (natural; spin with a full attitude, least effort "spin" and
the F2 cost "spin_f2"; axis-only sail family; v free; the full-attitude spin plans of the SR
cases, sail_attitude; natural_cone and spin_cone, the natural and least-effort spin plans with a
cone constraint) the worst total instructions and work units of a plan against its cap, and the worst
instructions of one gs_planner_resume call with budget 1 (the finest granularity the flight
module can ask for; a call with budget B costs at most B + GS_PLAN_STEP_UNITS_MAX - 1 units) and the
worst instructions per unit of such a call (one action), against GS_PLAN_UNIT_INSN_M4F / _M3."""

from __future__ import annotations

from typing import Any

import numpy as np

from pyharness.flight import FLOAT

MODES = ("natural", "spin", "spin_f2", "sail_family", "v_free", "sail_attitude", "natural_cone", "spin_cone")
CAPS = {"natural": "GS_PLAN_CAP_NATURAL", "spin": "GS_PLAN_CAP_SPIN", "sail_family": "GS_PLAN_CAP_FAMILY",
        "spin_f2": "GS_PLAN_CAP_SPIN", "v_free": "GS_PLAN_CAP_VFREE", "sail_attitude": "GS_PLAN_CAP_SPIN",
        "natural_cone": "GS_PLAN_CAP_NATURAL", "spin_cone": "GS_PLAN_CAP_SPIN"}
#: modes whose per-case rows are reported (the SR cases)
PER_CASE_MODES = ("sail_family", "sail_attitude")
UNIT_INSN = {"cortex-m4f": "GS_PLAN_UNIT_INSN_M4F", "cortex-m3": "GS_PLAN_UNIT_INSN_M3"}
SAIL_CASES = ("SR-A", "SR-B", "SR-C", "SR-D", "SR-E", "SR-F", "SR-G", "SR-H")
SAIL_W_MAX = 0.05   # rad/s, the planner benchmark's bound


#: cone modes (natural_cone, spin_cone): the manoeuvres with a keep-out cone of 0.3 rad about
#: reference z for the body-x boresight (tests/test_plan_resumable.py's cone), and natural_cone
#: also the thesis's constrained_moon_cone case (keep out 58 deg, T - tau)
BENCH_CONE = {"kind": "keep-out", "boresight_B": (1.0, 0.0, 0.0), "axis_R": (0.0, 0.0, 1.0), "half_angle_rad": 0.3}


def moon_cone_request() -> dict[str, Any]:
    """The thesis's constrained_moon_cone case as a natural request: nanosat A, q0 to qf in
    T_s - stabilise_tau_s, boresight body x kept out of 58 deg about the moon direction."""
    import math

    from pyharness.cases import load_cases

    cases = load_cases()["natural_motion"]
    mc = cases["constrained_moon_cone"]
    c = np.asarray(mc["cone_centre"], float)
    return {"name": "constrained_moon_cone", "q_i": list(np.asarray(mc["q0"], float) / np.linalg.norm(mc["q0"])),
            "q_f": list(np.asarray(mc["qf"], float) / np.linalg.norm(mc["qf"])),
            "T": float(mc["T_s"] - cases["stabilise_tau_s"]),
            "cone": {"kind": "keep-out", "boresight_B": tuple(float(x) for x in mc["boresight_body"]),
                     "axis_R": tuple(float(x) for x in c / np.linalg.norm(c)),
                     "half_angle_rad": math.radians(mc["half_angle_deg"])}}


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
                n_max: int = 20, modes: tuple[str, ...] = MODES,
                sr_cases: list[str] | None = None) -> dict[str, Any]:
    """Run every mode of `modes` on target `t` (pil.Target) with budget 1 per resume call; the
    SR modes (sail_family, sail_attitude) over `sr_cases` (default every SR case)."""
    def sr(reqs: list[dict[str, Any]]) -> list[dict[str, Any]]:
        return [r for r in reqs if sr_cases is None or r["name"] in sr_cases]

    from pyharness.flight import Cone

    res: dict[str, Any] = {}
    sub = cases[:n_max]
    bench_cone = Cone(**BENCH_CONE)
    moon = moon_cone_request()
    coned = [{**m, "cone": bench_cone} for m in sub] + [{**moon, "cone": Cone(**moon["cone"])}]
    J = (J1, Js, Js)
    begins = {
        "natural": [(m.get("name", i), lambda m=m: t.planner_begin_natural(J1, Js, m["q_i"], m["q_f"], m["T"], w_max))
                    for i, m in enumerate(sub)],
        "spin": [(i, lambda m=m: t.planner_begin_spin(J, spin_v, m["q_i"], m["T"], w_max, q_f=m["q_f"], cost=1))
                 for i, m in enumerate(sub)],
        # the full-attitude spin plan with the F2 cost (the least-effort one is "spin")
        "spin_f2": [(i, lambda m=m: t.planner_begin_spin(J, spin_v, m["q_i"], m["T"], w_max, q_f=m["q_f"], cost=0))
                    for i, m in enumerate(sub)],
        "sail_family": [(r["name"], lambda r=r: t.planner_begin_spin(r["J"], r["v"], r["q_i"], r["T"], r["w_max"],
                                                                     axis=r["axis"]))
                        for r in sr(sail_requests())],
        "v_free": [(i, lambda m=m: t.planner_begin_spin(J, None, m["q_i"], m["T"], w_max, q_f=m["q_f"]))
                   for i, m in enumerate(sub)],
        # issue 14: the full-attitude least-effort spin plan of every SR case as the flight module
        # asks for it on the emulated cores (sail_attitude_requests)
        "sail_attitude": [(r["name"], lambda r=r: t.planner_begin_spin(r["J"], r["v"], r["q_i"], r["T"], r["w_max"],
                                                                       q_f=r["q_f"], cost=1, w_start=r["w_start"],
                                                                       w_end=r["w_end"]))
                          for r in sr(sail_attitude_requests())] if "sail_attitude" in modes else [],
        "natural_cone": [(m.get("name", i), lambda m=m: t.planner_begin_natural(J1, Js, m["q_i"], m["q_f"], m["T"],
                                                                                w_max, cone=m["cone"]))
                         for i, m in enumerate(coned)],
        "spin_cone": [(i, lambda m=m: t.planner_begin_spin(J, spin_v, m["q_i"], m["T"], w_max, q_f=m["q_f"], cost=1,
                                                           cone=m["cone"]))
                      for i, m in enumerate(coned[:-1])],
    }
    for mode in modes:
        cap = int(getattr(FLOAT.lib, CAPS[mode]))
        worst_total = worst_call = worst_units = 0
        worst_per_unit = 0.0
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
            worst_per_unit = max(worst_per_unit, r["worst_instructions_per_unit"])
            if mode in PER_CASE_MODES:
                per_case[str(label)] = {"status": name, "total_instructions": r["total_instructions"],
                                        "work_units": r["work_used"], "resume_calls": r["calls"],
                                        "worst_resume_call_instructions": r["worst_call_instructions"]}
        res[mode] = {"worst_total_instructions": worst_total, "worst_work_units": worst_units, "work_cap_units": cap,
                     "cap_instructions": cap * int(getattr(FLOAT.lib, UNIT_INSN[t.core])),
                     "worst_resume_call_instructions": worst_call,
                     # a resume(1) call's instructions over the units it spent (one action):
                     # plan.h documents at most GS_PLAN_UNIT_INSN_* (unit_instructions_bound)
                     "worst_instructions_per_unit": round(worst_per_unit, 1),
                     "unit_instructions_bound": int(getattr(FLOAT.lib, UNIT_INSN[t.core])),
                     "statuses": statuses,
                     "plans": len(begins[mode])}
        if per_case:
            res[mode]["per_case"] = per_case
    return res


# ---- issue 14: the full-attitude spin plans of the SR cases as the flight module asks for them ----

class _Commanded(Exception):
    """Raised by _ConfigProbe at the command: the configuration is known, nothing is flown."""


class _ConfigProbe:
    """A stand-in binding for closed_loop.run that records the flight-module configuration and
    the command of a run, then stops it (no step is flown). `core` names the emulated core
    whose flight configuration is wanted (closed_loop.SAIL_PLAN_BUDGET), None: the host's."""

    def __init__(self, core: str | None) -> None:
        self.cfg: dict[str, Any] = {}
        self.cmd: tuple[tuple, dict] = ((), {})
        self.target = type("_Core", (), {"core": core})()

    def fsw(self, **cfg: Any) -> Any:
        probe = self

        class _Fsw:
            def command(self, *args: Any, **kw: Any) -> None:
                probe.cmd = (args, kw)
                raise _Commanded()

        self.cfg = cfg
        return _Fsw()


def _quat_mul(a, b) -> np.ndarray:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def sail_attitude_requests(plan_reserve_s: float | None = None) -> list[dict[str, Any]]:
    """The full-attitude spin-repointing request (least effort) of every SR case as the flight
    module forms it (fsw_plan.c begin_spin) in the closed loop's flight configuration
    (closed_loop.run with the spin controller, axis_target off, ending in the pure spin): the
    planning inertia, w_max, T_a = T - tau - R, the start q_c (x) exp(R w_c) that the hold
    reaches at R = plan_reserve, w_start = w_c, w_end = v e_x. The command-time state is the
    case's start at rest in the orbit frame plus the spin v about body x (closed_loop: a sail
    starts in its pure spin). plan_reserve_s None: the emulated cores' reserve R
    (closed_loop.SAIL_PLAN_RESERVE_FRAC of T - tau); else that R (the host's:
    closed_loop.SAIL_SIL_ATTITUDE_PLAN_RESERVE_S)."""
    import dataclasses

    from pyharness import closed_loop

    out = []
    for name in closed_loop.scenario_names():
        if not name.startswith(SAIL_CASES):
            continue
        sc = dataclasses.replace(closed_loop.scenario(name), axis_target=False)
        probe = _ConfigProbe(None)
        try:
            closed_loop.run(sc, "spin", end="spin", keep_record=False, binding=probe,  # type: ignore[arg-type]
                            plan_reserve_s=plan_reserve_s)
        except _Commanded:
            pass
        args, kw = probe.cmd
        cfg = probe.cfg
        R = float(kw["plan_reserve"])
        v = float(sc.spin_v)
        w_c = np.array([v, 0.0, 0.0])
        half = 0.5 * R * v
        q_s = _quat_mul(np.asarray(sc.q0, float) / np.linalg.norm(sc.q0), [np.cos(half), np.sin(half), 0.0, 0.0])
        J = cfg.get("J_plan") or cfg["J"]
        out.append({"name": name, "J": [float(j) for j in J], "v": v, "q_i": [float(x) for x in q_s],
                    "q_f": [float(x) for x in np.asarray(sc.qf, float) / np.linalg.norm(sc.qf)],
                    "T": float(sc.T_s - cfg["tau"] - R), "w_max": float(cfg["w_max"]), "plan_reserve_s": R,
                    "w_start": [float(x) for x in w_c], "w_end": [v, 0.0, 0.0]})
    return out

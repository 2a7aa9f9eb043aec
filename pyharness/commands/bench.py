"""`geoslew bench [--json]`: instruction counts of the flight kernels on the emulated
Cortex-M3 and Cortex-M4F images (processor in the loop, pyharness/pil.py).

Kernels: sample_natural_direct (gs_natural_eval), sample_natural_recurrence
(gs_coning_stepper_next between re-anchors), sample_spin (gs_spin_eval), pd_step
(gs_track_step: PD law + limits), flight_step (gs_fsw_step over the NM-A closed loop at
10 Hz, the first step, which plans onboard, excluded), se2_plan (gs_se2_plan, the SE(2)
robot's one-shot plan, worst of two thesis targets), plan_natural and plan_spin (worst
over the planner benchmark's seeded manoeuvres, tools/bench_plan.py). Every figure is the
worst call seen, net of the mailbox round trip (the GS_TGT_NOP command's count).

flight_step_while_planning (issue 10): per core and planning mode (natural, axisymmetric
family; natural_asym, the asymmetric family of a planning inertia that is not axisymmetric,
issue 13; spin with a full attitude; the sail axis family, GS_FSW_TARGET_AXIS; pure spin;
a mode with no case among the scenarios is left out), the worst and median
instructions of the flight steps from the command until the planner's last sub-step
(fsw.h "Planning out of the control step"), in the closed loop of every natural-motion
and solar-sail case (pyharness.closed_loop scenarios; --while-planning picks a subset),
with how many steps and seconds at 10 Hz the plan took. flight_step (the nominal
tracking budget) is now the worst NM-A step after planning ended.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path
from typing import Any, Callable

import numpy as np

from pyharness.commands.common import UsageError, emit_json, print_table
from pyharness.flight import FLOAT

KERNELS = ("sample_natural_direct", "sample_natural_recurrence", "sample_spin", "pd_step",
           "flight_step", "plan_natural", "plan_spin", "se2_plan")
CPU_HZ = 30e6
J1, JS = 0.0109, 0.05        # nanosat A
W_MAX = 0.05                 # rad/s, as tools/bench_plan.py
SPIN_V = 5.236e-3            # rad/s, the nanosat spin-repointing runs
TARGETS = {  # issue 6 budgets [instructions]
    ("flight_step", "cortex-m4f"): 1500, ("flight_step", "cortex-m3"): 8000,
    ("sample_natural_recurrence", "cortex-m4f"): 150,
    ("plan_natural", "cortex-m4f"): 200_000, ("plan_natural", "cortex-m3"): 2_000_000,
}
# issue 13 (asymmetric body): direct sample away from the separatrix (Fourier path of the
# precession integral), near it (m' 1e-4..1e-6, Carlson RJ path), and the asymmetric plan
KERNELS = KERNELS + ("sample_asym_direct", "sample_asym_separatrix", "plan_asym")
TARGETS.update({("sample_asym_direct", "cortex-m4f"): 1000, ("sample_asym_direct", "cortex-m3"): 12000,
                ("sample_asym_separatrix", "cortex-m4f"): 1000, ("sample_asym_separatrix", "cortex-m3"): 12000,
                ("plan_asym", "cortex-m4f"): 2_000_000})
J_B = (0.0109, 0.0504, 0.0506)  # spacecraft B (nanosat_B_asymmetric)
FLASH_BUDGET = 32 * 1024
STACK_BUDGET = 2048


#: issue 10: no flight step above these while a plan is in progress [instructions]
WHILE_PLANNING_TARGETS = {"cortex-m4f": 3000, "cortex-m3": 15000}
#: planning modes of flight_step_while_planning: (controller, axis target)
PLANNING_MODES = {"natural": ("natural", False), "spin_attitude": ("spin", False),
                  "sail_family": ("spin", True), "purespin": ("purespin", False),
                  "natural_asym": ("natural", False), "spintarget": ("spintarget", False)}
#: modes flown only on the cases that end in a spin (the sails): the target's pure spin from t = 0
SPIN_END_MODES = ("spintarget",)
#: issue 13: natural motion splits by the family the flight module plans (fsw.h GS_FSW_AXI_TOL):
#: "natural" the axisymmetric planner, "natural_asym" the asymmetric one (spacecraft B, NM-F..J)
ASYM_MODES = {"natural": False, "natural_asym": True}
# issue 12 item 2: the eigen-axis flight step (GS_FSW_CTRL_EIGEN), worst step of the whole
# closed loop (design sub-steps, tracking with the folded feed-forward, hold) over NM-A..E
# (those of them --while-planning names; NM-A when it names none)
KERNELS = KERNELS + ("flight_step_eigen",)
TARGETS.update({("flight_step_eigen", "cortex-m4f"): 3000, ("flight_step_eigen", "cortex-m3"): 15000})
EIGEN_CASES = ("NM-A", "NM-B", "NM-C", "NM-D", "NM-E")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="instruction counts of the flight kernels on emulated Cortex-M3/M4F")
    p.add_argument("--json", action="store_true", help="print JSON instead of tables")
    p.add_argument("--n", type=int, default=100, help="planner-benchmark manoeuvres for the plan figures (default 100)")
    p.add_argument("--seed", type=int, default=2026, help="planner-benchmark seed (default 2026, as tools/bench_plan.py)")
    p.add_argument("--while-planning", default="all", metavar="CASES",
                   help="scenarios of flight_step_while_planning: 'all' (every NM and SR case, default) or a "
                        "comma-separated list of names (e.g. NM-A,SR-E/2)")
    p.add_argument("--sr-cases", default="all", metavar="CASES",
                   help="SR cases of the planner figures plan_modes (sail_family, sail_attitude): 'all' (default) "
                        "or a comma-separated list (e.g. SR-F/2)")
    p.set_defaults(func=run)


def _manoeuvres(n: int, seed: int) -> list[dict]:
    tools = Path(__file__).resolve().parents[2] / "tools"
    sys.path.insert(0, str(tools))
    try:
        from bench_plan import manoeuvres  # the lead's seeded set
    finally:
        sys.path.remove(str(tools))
    return manoeuvres(n, seed)


class _Worst:
    def __init__(self, target: Any, overhead: tuple[int, int]) -> None:
        self.t = target
        self.o = overhead
        self.ins = 0
        self.cyc = 0

    def take(self) -> None:
        self.ins = max(self.ins, self.t.last.instructions - self.o[0])
        self.cyc = max(self.cyc, self.t.last.cycles_est - self.o[1])

    def result(self) -> dict[str, int]:
        return {"instructions": int(self.ins), "cycles_est": int(self.cyc)}


def _guard(fn: Callable[[], Any]) -> bool:
    from pyharness.flight import GeoslewError

    try:
        fn()
        return True
    except GeoslewError:
        return False


# se2_plan (issue 15): worst of gs_se2_plan (SE(2) robot, thesis family, no obstacle, one-shot)
# for two printed targets of thesis Section 3.4.1 ([0.4, 2, pi/2]: one circulating root;
# [1, 3, pi/3]: oscillating, the most work of the printed three).
SE2_TARGETS = [(0.4, 2.0, 1.5707963267948966), (1.0, 3.0, 1.0471975511965976)]


def _bench_se2(t: Any, overhead: tuple[int, int]) -> dict[str, int]:
    w = _Worst(t, overhead)
    for X, Y, th in SE2_TARGETS:
        if _guard(lambda: t.se2_plan(X, Y, th)):
            w.take()
    return w.result()


class _PlanningDone(Exception):
    """Raised by _PhaseFsw.step once the planner's last sub-step has run (stop_after_plan)."""


def _phase_fsw_class():
    from pyharness import pil

    class _PhaseFsw(pil.PilFsw):
        """PilFsw that also keeps each step's (phase, plan_status, plan_work, plan_cycles), and
        with stop_after_plan ends the closed loop once planning is over."""

        def __init__(self, target: Any, stop_after_plan: bool = False, **cfg: Any) -> None:
            super().__init__(target, **cfg)
            self.rows: list[tuple[int, int, int, int]] = []
            self.stop_after_plan = stop_after_plan

        def step(self, *args: Any, **kw: Any) -> tuple[int, Any]:
            st, o = super().step(*args, **kw)
            self.rows.append((int(o.phase), int(o.plan_status), int(o.plan_work), int(o.plan_cycles)))
            if self.stop_after_plan and (int(o.plan_status) != int(FLOAT.lib.GS_PENDING) or int(o.phase) != 5):
                raise _PlanningDone()
            return st, o

    return _PhaseFsw


class _PhaseBinding:
    """pil.PilBinding whose flight module is a _PhaseFsw."""

    def __init__(self, core: str, target: Any, stop_after_plan: bool = False) -> None:
        self.target = target
        self.stop_after_plan = stop_after_plan
        self.last_fsw: Any = None

    def fsw(self, **cfg: Any) -> Any:
        self.last_fsw = _phase_fsw_class()(self.target, stop_after_plan=self.stop_after_plan, **cfg)
        return self.last_fsw


def _planning_steps(rows: list[tuple[int, int, int, int]]) -> list[int]:
    """Indices of the steps while a plan is in progress: the command step and every later
    step up to the one that ran the planner's last sub-step (the plan status left
    GS_PENDING, or the PLAN phase ended)."""
    pending = int(FLOAT.lib.GS_PENDING)
    out = [0]
    for k in range(1, len(rows)):
        if rows[k - 1][1] != pending or rows[k - 1][0] != 5:
            break
        out.append(k)
    return out


def _while_planning_cases(spec: str) -> list[str]:
    from pyharness import closed_loop

    names = closed_loop.scenario_names()
    if spec == "all":
        return names
    picked = [n.strip() for n in spec.split(",") if n.strip()]
    bad = [n for n in picked if n not in names]
    if bad or not picked:
        raise UsageError(f"--while-planning: unknown scenario(s) {', '.join(bad) or spec!r}; choose from "
                         f"{', '.join(names)}")
    return picked


def bench_while_planning(core: str, t: Any, overhead: tuple[int, int], names: list[str],
                         modes: dict[str, tuple[str, bool]] | None = None) -> dict[str, Any]:
    """flight_step_while_planning for one core: per planning mode, the worst and median
    instructions of the steps while a plan is in progress over the closed loops of `names`,
    and the longest planning (steps, seconds at the 10 Hz control rate)."""
    from pyharness import closed_loop

    from tqdm import tqdm

    res: dict[str, Any] = {}
    modes = modes or PLANNING_MODES
    bar = tqdm(total=len(modes) * len(names), desc=f"{core} while planning", unit="run",
               file=sys.stderr, leave=False)
    for mode, (controller, axis) in modes.items():
        ins: list[int] = []
        longest, worst_case, per_case = 0, "", {}
        for name in names:
            bar.set_postfix_str(f"{mode} {name}")
            bar.update(1)
            # the mode's target kind whatever the scenario's default (a sail case commands the
            # axis family by default: spin_attitude flies its full attitude, issue 14)
            sc = dataclasses.replace(closed_loop.scenario(name), axis_target=axis)
            if mode in ASYM_MODES and _plans_asym(sc) != ASYM_MODES[mode]:
                continue
            if mode in SPIN_END_MODES and sc.spin_v is None:
                continue
            end = "spin" if sc.spin_v is not None and controller in ("spin", "purespin", "spintarget") else "rest"
            b = _PhaseBinding(core, target=t, stop_after_plan=True)
            try:
                closed_loop.run(sc, controller, binding=b, end=end, keep_record=False, axis_target=axis)
            except _PlanningDone:
                pass
            fsw = b.last_fsw
            idx = _planning_steps(fsw.rows)
            case_ins = [fsw.stats[k].instructions - overhead[0] for k in idx]
            ins += case_ins
            last = fsw.rows[idx[-1]]
            per_case[name] = {"worst_instructions": max(case_ins), "steps": len(idx), "plan_work_units": last[2],
                              "plan_status": FLOAT.status_name(last[1]) if last[1] <= 0 else "GS_PENDING"}
            if max(case_ins) >= max(ins):
                worst_case = name
            longest = max(longest, len(idx))
        if not ins:   # no scenario of this mode among `names`
            continue
        ins.sort()
        res[mode] = {"instructions": ins[-1], "median_instructions": ins[len(ins) // 2], "worst_case": worst_case,
                     "steps_max": longest, "seconds_at_10_hz_max": longest * 0.1,
                     "target": WHILE_PLANNING_TARGETS[core], "cases": per_case}
    bar.close()
    return res


def _plans_asym(sc: Any) -> bool:
    """Whether the natural controller plans the asymmetric family for this scenario."""
    from pyharness.flight import plans_asymmetric
    from pyharness.vehicles import load_vehicle

    J = sc.fsw_inertia_kgm2 if sc.fsw_inertia_kgm2 is not None else np.diag(load_vehicle(sc.vehicle).inertia_kgm2)
    return plans_asymmetric(J)


def _json_details(details: dict[str, Any]) -> dict[str, Any]:
    """The per-core details with the planner modes' status counts and per-case rows as lists
    (status and case names are values, not JSON keys)."""
    out = {}
    for core, d in details.items():
        d = dict(d)
        if "plan_modes" in d:
            modes = {}
            for mode, r in d["plan_modes"].items():
                r = dict(r)
                r["statuses"] = [{"status": k, "count": v} for k, v in sorted(r.get("statuses", {}).items())]
                if "per_case" in r:
                    r["per_case"] = [{"case": k, **v} for k, v in r["per_case"].items()]
                modes[mode] = r
            d["plan_modes"] = modes
        out[core] = d
    return out


def bench_core(core: str, cases: list[dict], while_planning: list[str] | None = None,
               sr_cases: list[str] | None = None) -> tuple[dict[str, dict[str, int]], dict[str, Any]]:
    from pyharness import closed_loop, pil

    t = pil.Target(core)
    t.run("nop", "GS_TGT_NOP")
    overhead = (t.last.instructions, t.last.cycles_est)
    out: dict[str, dict[str, int]] = {}
    rng = np.random.default_rng(11)

    w = _Worst(t, overhead)
    for _ in range(8):
        q_i = rng.normal(size=4)
        t.natural_init(J1, JS, rng.normal(scale=0.02, size=3), q_i / np.linalg.norm(q_i))
        for tt in rng.uniform(0.0, 400.0, size=8):
            t.natural_eval(float(tt))
            w.take()
    out["sample_natural_direct"] = w.result()

    w = _Worst(t, overhead)
    anchor = _Worst(t, overhead)
    t.natural_init(J1, JS, [0.01, -0.02, 0.03], [1.0, 0.0, 0.0, 0.0])
    t.stepper_init("natural", 0.0, 0.1)
    period = int(FLOAT.lib.GS_CONING_ANCHOR)
    for k in range(4 * period + 1):
        t.stepper_next()
        # the stepper re-anchors one of its two rotations on a direct evaluation every
        # GS_CONING_ANCHOR / 2 samples (each rotation every GS_CONING_ANCHOR)
        (anchor if (k + 1) % (period // 2) == 0 else w).take()
    out["sample_natural_recurrence"] = w.result()

    w = _Worst(t, overhead)
    for _ in range(8):
        q_i = rng.normal(size=4)
        t.spin_init(SPIN_V, 0.02, -0.01, float(rng.uniform(-3, 3)), q_i / np.linalg.norm(q_i))
        for tt in rng.uniform(0.0, 400.0, size=8):
            t.spin_eval(float(tt))
            w.take()
    out["sample_spin"] = w.result()

    w = _Worst(t, overhead)
    t.track_init((J1, JS, JS), 1.81, 0.83, 1e-3, 1e-2)
    for _ in range(64):
        q, qd = rng.normal(size=4), rng.normal(size=4)
        t.track_step(q / np.linalg.norm(q), rng.normal(scale=0.01, size=3), qd / np.linalg.norm(qd),
                     rng.normal(scale=0.01, size=3), 0.1)
        w.take()
    out["pd_step"] = w.result()

    b = _PhaseBinding(core, target=t)
    closed_loop.run(closed_loop.scenario("NM-A"), "natural", binding=b, keep_record=False)
    fsw = b.last_fsw
    planning = _planning_steps(fsw.rows)
    tracking = [s for k, s in enumerate(fsw.stats) if k not in planning]
    out["flight_step"] = {"instructions": max(s.instructions for s in tracking) - overhead[0],
                          "cycles_est": max(s.cycles_est for s in tracking) - overhead[1]}
    first_step = max(fsw.stats[k].instructions for k in planning) - overhead[0]
    steps = sorted(s.instructions - overhead[0] for s in tracking)
    flight_step_median = steps[len(steps) // 2]

    eigen_cases = [n for n in EIGEN_CASES if n in (while_planning or EIGEN_CASES)] or ["NM-A"]
    out["flight_step_eigen"], eigen_median = _bench_eigen(t, overhead, eigen_cases)

    w = _Worst(t, overhead)
    ok_n = 0
    for m in cases:
        ok_n += _guard(lambda: t.plan_natural(J1, JS, m["q_i"], m["q_f"], m["T"], W_MAX))
        w.take()
    out["plan_natural"] = w.result()

    w = _Worst(t, overhead)
    ok_s = 0
    for m in cases:
        ok_s += _guard(lambda: t.plan_spin((J1, JS, JS), SPIN_V, m["q_i"], m["T"], W_MAX, q_f=m["q_f"]))
        w.take()
    out["plan_spin"] = w.result()

    ok_a = _bench_asym(t, overhead, cases, rng, out)
    # issue 13: the nominal flight step while tracking an asymmetric reference (NM-F on
    # spacecraft B: direct closed-form samples, no stepper), after planning ended
    b = _PhaseBinding(core, target=t)
    closed_loop.run(closed_loop.scenario("NM-F"), "natural", binding=b, keep_record=False)
    fsw = b.last_fsw
    planning = set(_planning_steps(fsw.rows))
    asym_steps = sorted(s.instructions - overhead[0] for k, s in enumerate(fsw.stats) if k not in planning)
    out["se2_plan"] = _bench_se2(t, overhead)

    from pyharness.plan_bench import bench_modes

    plan_modes = bench_modes(t, cases, J1, JS, W_MAX, SPIN_V, sr_cases=sr_cases)
    extra = {"dispatch_overhead": {"instructions": overhead[0], "cycles_est": overhead[1]},
             "plan_modes": plan_modes,
             "recurrence_reanchor_sample": {**anchor.result(), "every_samples": period // 2},
             "flight_step_with_onboard_plan": first_step,   # NM-A: worst step while planning
             "flight_step_median_instructions": flight_step_median,
             "flight_step_eigen_median_instructions": eigen_median,
             "flight_step_asym": {"instructions": asym_steps[-1], "median_instructions": asym_steps[len(asym_steps) // 2],
                                  "case": "NM-F"},
             "plans_ok": {"natural": ok_n, "spin": ok_s, "asym": ok_a, "of": len(cases)}}
    if while_planning:
        extra["flight_step_while_planning"] = bench_while_planning(core, t, overhead, while_planning)
    return out, extra


def _bench_eigen(t: Any, overhead: tuple[int, int], names: list[str]) -> tuple[dict[str, int], int]:
    """flight_step_eigen: worst (and median) gs_fsw_step of the eigen-axis closed loops of
    `names` (the cases of EIGEN_CASES among --while-planning's, NM-A when none) in their
    flight configuration (plan_reserve 0.5 s, pyharness.flight)."""
    from pyharness import closed_loop

    ins: list[int] = []
    cyc = 0
    for name in names:
        b = _PhaseBinding("", target=t)
        closed_loop.run(closed_loop.scenario(name), "eigen", binding=b, keep_record=False)
        ins += [s.instructions - overhead[0] for s in b.last_fsw.stats]
        cyc = max(cyc, max(s.cycles_est for s in b.last_fsw.stats) - overhead[1])
    ins.sort()
    return {"instructions": int(ins[-1]), "cycles_est": int(cyc)}, int(ins[len(ins) // 2])


def _bench_asym(t: Any, overhead: tuple[int, int], cases: list[dict], rng: Any, out: dict) -> int:
    """Issue 13 figures: gs_asym_eval (two regimes) and gs_plan_asym on spacecraft B."""
    bodies = [(J_B, 0.02), ((1.2, 2.1, 2.9), 0.1), ((3.0, 1.5, 2.2), 0.1), ((2.0, 2.001, 1.0), 0.05)]
    w = _Worst(t, overhead)
    for J, scale in bodies:
        for _ in range(3):
            q_i = rng.normal(size=4)
            t.asym_init(J, rng.normal(scale=scale, size=3), q_i / np.linalg.norm(q_i))
            for tt in rng.uniform(0.0, 200.0, size=6):
                t.asym_eval(float(tt))
                w.take()
    out["sample_asym_direct"] = w.result()
    w = _Worst(t, overhead)
    for mc in (1e-4, 1e-6):
        eps = float(np.sqrt(mc / 37.0))  # J = (1, 2, 2.5), w0 = (eps, 0.1, eps): m' ~ 37 eps^2
        t.asym_init((1.0, 2.0, 2.5), (eps, 0.1, eps), (1.0, 0.0, 0.0, 0.0))
        for tt in rng.uniform(0.0, 200.0, size=8):
            t.asym_eval(float(tt))
            w.take()
    out["sample_asym_separatrix"] = w.result()
    w = _Worst(t, overhead)
    ok = 0
    for m in cases:
        ok += _guard(lambda: t.plan_asym(J_B, list(m["q_i"]), list(m["q_f"]), m["T"], W_MAX))
        w.take()
    out["plan_asym"] = w.result()
    return ok


def run(args: argparse.Namespace) -> int:
    from pyharness import pil

    if args.n < 1:
        raise UsageError("--n must be at least 1")
    for core in pil.CORES:
        try:
            pil.require_image(core)
        except pil.PilError as exc:
            raise UsageError(str(exc)) from None
    cases = _manoeuvres(args.n, args.seed)
    wp_names = _while_planning_cases(args.while_planning)
    sr_cases = None if args.sr_cases == "all" else [n for n in _while_planning_cases(args.sr_cases)]
    if sr_cases is not None and not all(n.startswith("SR-") for n in sr_cases):
        raise UsageError(f"--sr-cases: not an SR case in {args.sr_cases!r}")
    kernels: dict[str, dict[str, dict[str, int]]] = {k: {} for k in KERNELS}
    extras: dict[str, Any] = {}
    per_core_image: dict[str, Any] = {}
    for core in pil.CORES:
        res, extra = bench_core(core, cases, wp_names, sr_cases)
        for k in KERNELS:
            kernels[k][core] = res[k]
        extras[core] = extra
        sz = pil.image_sizes(core)
        st = pil.stack_report(core)
        per_core_image[core] = {**sz, "stack_max": st["stack_max"],
                                "stack_per_entry": {e: v["stack_bytes"] for e, v in st["entries"].items()}}
    image = {key: max(per_core_image[c][key] for c in pil.CORES) for key in ("text", "data", "bss", "stack_max")}
    image["per_core"] = per_core_image
    shares = {c: {f"{hz}Hz": kernels["flight_step"][c]["cycles_est"] * hz / CPU_HZ for hz in (1, 10)} for c in pil.CORES}
    plan_s = {c: {k: kernels[k][c]["cycles_est"] / CPU_HZ for k in ("plan_natural", "plan_spin")} for c in pil.CORES}
    def core_keys(d: dict[str, Any]) -> dict[str, Any]:  # JSON keys are snake_case: cortex_m3
        return {c.replace("-", "_"): v for c, v in d.items()}

    targets: dict[str, dict[str, int]] = {}
    for (k, c), v in TARGETS.items():
        targets.setdefault(k, {})[c.replace("-", "_")] = v
    while_planning = {c: extras[c].pop("flight_step_while_planning") for c in pil.CORES}
    payload = {
        "status": "ok",
        "kernels": {k: core_keys(v) for k, v in kernels.items()},
        "image": {**{f"{k}_bytes": v for k, v in image.items() if k != "per_core"},
                  "per_core": {c.replace("-", "_"): {f"{k}_bytes": v for k, v in im.items()}
                               for c, im in image["per_core"].items()}},
        # per core, per planning mode; the per-case rows as a list (case names are not keys)
        "flight_step_while_planning": {
            c.replace("-", "_"): {mode: {**{k: v for k, v in r.items() if k != "cases"},
                                         "cases": [{"case": n, **row} for n, row in r["cases"].items()]}
                                  for mode, r in modes.items()}
            for c, modes in while_planning.items()},
        "while_planning_cases": wp_names,
        "cpu_hz": CPU_HZ,
        "flight_step_cpu_share": {c: {f"at_{hz}_hz": v for hz, v in ((1, s["1Hz"]), (10, s["10Hz"]))}
                                  for c, s in core_keys(shares).items()},
        "plan_time_s_at_30_mhz": core_keys(plan_s),
        "targets_instructions": targets,
        "manoeuvres": {"n": args.n, "seed": args.seed, "source": "tools/bench_plan.py manoeuvres()",
                       "w_max_rad_s": W_MAX, "spin_v_rad_s": SPIN_V},
        "cycle_model": pil.CYCLE_MODEL, "details": _json_details(core_keys(extras)),
        "notes": "instructions: issued, including IT-block instructions whose condition failed; "
                 "every figure is the worst call, net of the mailbox round trip (dispatch_overhead); "
                 "images built -Os (Cortex-M3) and -O2 (Cortex-M4F), tools/target/image.mk",
    }
    if args.json:
        emit_json("bench", payload)
        return 0
    print(f"geoslew bench: worst instructions per call on emulated cores (net of the "
          f"{extras['cortex-m4f']['dispatch_overhead']['instructions']}-instruction mailbox round trip); "
          f"plans over {args.n} manoeuvres (tools/bench_plan.py, seed {args.seed})")
    rows = []
    for k in KERNELS:
        row: list[Any] = [k]
        for c in pil.CORES:
            r = kernels[k][c]
            tgt = TARGETS.get((k, c))
            flag = "" if tgt is None else (f" <= {tgt:,} ok" if r["instructions"] <= tgt else f" > {tgt:,} OVER")
            row += [f"{r['instructions']:,}{flag}", f"{r['cycles_est']:,}"]
        rows.append(row)
    print_table(["kernel", "M3 instructions", "M3 cycles", "M4F instructions", "M4F cycles"], rows)
    print()
    print(f"flight step while a plan is in progress (worst / median instructions; longest plan in steps and "
          f"seconds at 10 Hz), over {len(wp_names)} closed-loop cases:")
    rows = []
    for mode in PLANNING_MODES:
        if any(mode not in while_planning[c] for c in pil.CORES):
            continue   # no case of this mode among --while-planning
        row: list[Any] = [mode]
        for c in pil.CORES:
            r = while_planning[c][mode]
            flag = "ok" if r["instructions"] <= r["target"] else "OVER"
            row += [f"{r['instructions']:,} / {r['median_instructions']:,} (<= {r['target']:,} {flag})",
                    f"{r['steps_max']} ({r['seconds_at_10_hz_max']:.1f} s)"]
        rows.append(row)
    print_table(["mode", "M3 worst / median", "M3 longest", "M4F worst / median", "M4F longest"], rows)
    print()
    for c in pil.CORES:
        print(f"{c}: flight step {shares[c]['1Hz'] * 100:.3f} % of a 30 MHz CPU at 1 Hz, "
              f"{shares[c]['10Hz'] * 100:.3f} % at 10 Hz; natural plan {plan_s[c]['plan_natural'] * 1e3:.1f} ms, "
              f"spin plan {plan_s[c]['plan_spin'] * 1e3:.1f} ms at 30 MHz; "
              f"flight step that plans onboard {extras[c]['flight_step_with_onboard_plan']:,} instructions; "
              f"median flight step {extras[c]['flight_step_median_instructions']:,} (the worst one re-anchors "
              f"the reference recurrence)")
    for c in pil.CORES:
        fa = extras[c]["flight_step_asym"]
        print(f"{c}: flight step tracking an asymmetric reference ({fa['case']}, direct closed-form samples): "
              f"worst {fa['instructions']:,}, median {fa['median_instructions']:,} instructions")
    print()
    for c in pil.CORES:
        im = per_core_image[c]
        fl = "ok" if im["flash"] <= FLASH_BUDGET else "OVER"
        sk = "ok" if im["stack_max"] <= STACK_BUDGET else "OVER"
        print(f"{c} image: text {im['text']:,} data {im['data']:,} bss {im['bss']:,} (+ {im['stack_region']:,} "
              f"stack region); flash {im['flash']:,} B vs 32 KiB {fl}; worst stack {im['stack_max']:,} B vs 2 KiB {sk}")
        print("   stack per entry point: " + ", ".join(f"{e} {v}" for e, v in im["stack_per_entry"].items()))
    print()
    print("resumable planner, budget 1 per resume call (worst over the modes' plans; sail family: every SR case):")
    prow = []
    for c in pil.CORES:
        for mode, r in extras[c]["plan_modes"].items():
            flag = "ok" if r["worst_total_instructions"] <= r["cap_instructions"] else "OVER"
            prow.append([c, mode, f"{r['worst_total_instructions']:,}", f"{r['worst_work_units']:,} / {r['work_cap_units']:,}",
                         flag, f"{r['worst_resume_call_instructions']:,}",
                         f"{r['worst_instructions_per_unit']:,.0f} / {r['unit_instructions_bound']:,}",
                         ", ".join(f"{k} {v}" for k, v in sorted(r["statuses"].items()))])
    print_table(["core", "mode", "worst total instructions", "worst units / cap", "cap", "worst resume call", "worst per unit / bound", "statuses"], prow)
    print()
    print(pil.CYCLE_MODEL)
    return 0

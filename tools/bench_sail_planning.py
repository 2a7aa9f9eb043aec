"""Sail planning modes on the emulated cores (issues 10 and 14; `make bench-sails`).

Every SR case in every planning mode the flight module offers for sails: the axis-only sail
family (GS_FSW_TARGET_AXIS), the full-attitude spin plan, the pure spin and the spin target
(closed form). Per core and mode: the worst flight step while a plan is in progress in the
closed loop of the flight configuration (pyharness.commands.bench.bench_while_planning; target
3,000 instructions on Cortex-M4F, 15,000 on Cortex-M3), and the planner alone with budget 1 per
resume call (pyharness.plan_bench.bench_modes: sail_family and sail_attitude, total instructions
per plan; target for a sail-family plan 5e6 on Cortex-M4F). ONE JSON object on stdout or --out,
in the CLI's envelope (pyharness.commands.common.json_document: "command" "bench_sail_planning",
"schema_version", "status"); an unknown case or core, or an unwritable --out: one line on stderr,
exit 2, before the emulator starts.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pyharness import closed_loop, pil  # noqa: E402
from pyharness.commands.common import (OneLineParser, UsageError, check_output_file, json_document,  # noqa: E402
                                       pick_names, run_tool, write_json)
from pyharness.commands.bench import PLANNING_MODES, WHILE_PLANNING_TARGETS, bench_while_planning  # noqa: E402
from pyharness.plan_bench import bench_modes  # noqa: E402

#: the JSON's "command" (the tool's name)
COMMAND = "bench_sail_planning"
SAIL_MODES = ("sail_family", "spin_attitude", "purespin", "spintarget")
SAIL_FAMILY_TOTAL_TARGET_M4F = 5_000_000


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog=COMMAND, description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default="all", help="comma-separated SR cases (default: all 16)")
    ap.add_argument("--out", default=None, help="write the JSON here (default: stdout)")
    ap.add_argument("--cores", default=",".join(pil.CORES), help="comma-separated emulated cores (default: both)")
    a = ap.parse_args(argv)
    names = pick_names(a.cases, [n for n in closed_loop.scenario_names() if n.startswith("SR-")], "--cases")
    cores = pick_names(a.cores, list(pil.CORES), "--cores", "core")
    path = check_output_file(a.out, "--out") if a.out else None   # before the emulator starts
    for core in cores:   # as `geoslew bench`: a missing image is one line and exit 2
        try:
            pil.require_image(core)
        except pil.PilError as exc:
            raise UsageError(str(exc)) from None
    out: dict = {"status": "ok", "cases": names,
                 "targets_instructions": {"while_planning": {c.replace("-", "_"): v for c, v in WHILE_PLANNING_TARGETS.items()},
                                          "sail_family_total_cortex_m4f": SAIL_FAMILY_TOTAL_TARGET_M4F},
                 "cores": {}}
    for core in cores:
        t = pil.Target(core)
        t.run("nop", "GS_TGT_NOP")
        overhead = (t.last.instructions, t.last.cycles_est)
        wp = bench_while_planning(core, t, overhead, names, {m: PLANNING_MODES[m] for m in SAIL_MODES})
        plans = bench_modes(t, [], 1.0, 1.0, 0.05, 0.0, modes=("sail_family", "sail_attitude"))
        for r in plans.values():   # status and case names as values, not keys
            r["statuses"] = [{"status": k, "count": v} for k, v in sorted(r["statuses"].items())]
            r["per_case"] = [{"case": k, **v} for k, v in r.get("per_case", {}).items() if k in names]
        out["cores"][core.replace("-", "_")] = {
            "dispatch_overhead_instructions": overhead[0],
            "flight_step_while_planning": {m: {**{k: v for k, v in r.items() if k != "cases"},
                                               "cases": [{"case": n, **row} for n, row in r["cases"].items()]}
                                           for m, r in wp.items()},
            "plan_modes": plans}
    out = json_document(COMMAND, out)
    if path is not None:
        write_json(path, COMMAND, out)
    else:
        print(json.dumps(out, indent=1, allow_nan=False))
    for core, d in out["cores"].items():
        for m, r in d["flight_step_while_planning"].items():
            print(f"{core} {m}: worst {r['instructions']:,} ({r['worst_case']}), target {r['target']:,}, "
                  f"longest {r['steps_max']} steps", file=sys.stderr)
        for m, r in d["plan_modes"].items():
            print(f"{core} plan {m}: worst total {r['worst_total_instructions']:,}, units {r['worst_work_units']:,} / "
                  f"{r['work_cap_units']:,}, worst resume(1) {r['worst_resume_call_instructions']:,}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(run_tool(COMMAND, main))

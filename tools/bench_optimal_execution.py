"""Flight-step instructions of the optimal execution of natural motion on the emulated cores
(issue 12 item 1; `make bench-optimal`): the closed loops of NM-A..E flown by the image in its
flight configuration (pyharness.pil, plan budget 2, plan_reserve 12 s), the same counting as
`geoslew bench` (instructions net of the mailbox round trip): the worst and median step while
the plan is in progress, and the worst and median step after it (burns and coast), for the
optimal and the tau execution. Writes one JSON object."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pyharness import closed_loop, pil  # noqa: E402
from pyharness.commands.bench import WHILE_PLANNING_TARGETS, _PhaseBinding, _planning_steps  # noqa: E402


def measure(core: str, cases: list[str], executions: list[str]) -> dict:
    t = pil.Target(core)
    t.run("nop", "GS_TGT_NOP")
    overhead = t.last.instructions
    out: dict = {}
    for ex in executions:
        rows = {}
        for name in cases:
            b = _PhaseBinding(core, target=t)
            r = closed_loop.run(closed_loop.scenario(name), "natural", binding=b, keep_record=False, execution=ex)
            fsw = b.last_fsw
            plan = _planning_steps(fsw.rows)
            ins = [s.instructions - overhead for s in fsw.stats]
            during = sorted(ins[k] for k in plan)
            after = sorted(v for k, v in enumerate(ins) if k not in plan)
            rows[name] = {"while_planning_worst": during[-1], "while_planning_median": during[len(during) // 2],
                          "after_planning_worst": after[-1], "after_planning_median": after[len(after) // 2],
                          "status": r.status, "accumulated_torque_nms": r.accumulated_torque_Nms,
                          "fallback": r.fallback}
            print(f"{core} {ex} {name}: {rows[name]}", file=sys.stderr, flush=True)
        out[ex] = {"cases": rows,
                   "worst_instructions": max(max(v["while_planning_worst"], v["after_planning_worst"])
                                             for v in rows.values()),
                   "target": WHILE_PLANNING_TARGETS[core]}
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cases", default="NM-A,NM-B,NM-C,NM-D,NM-E")
    ap.add_argument("--cores", default="cortex-m4f,cortex-m3")
    ap.add_argument("--executions", default="optimal,tau")
    ap.add_argument("--out", default="out/bench_optimal_execution.json")
    a = ap.parse_args()
    t0 = time.time()
    res = {"command": "bench-optimal", "schema_version": 1, "status": "ok",
           "cores": {c.replace("-", "_"): measure(c, a.cases.split(","), a.executions.split(","))
                     for c in a.cores.split(",")}}
    res["elapsed_s"] = time.time() - t0
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(res, indent=1))
    print(json.dumps({c: {ex: r["worst_instructions"] for ex, r in v.items()} for c, v in res["cores"].items()}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

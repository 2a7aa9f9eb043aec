#!/usr/bin/env python3
"""Instructions of the flight steps while the asymmetric family plans (natural_asym,
NM-F..J), per planning sub-step, on an emulated core, with an optional per-function
profile of each sub-step kind's worst step.

The steps from the command to the planner's last sub-step (as `geoslew bench`
flight_step_while_planning) are classified by the flight module's progress: the command
step, the begin sub-step, the resume steps (plan_cycles grows), the reference steps (the
staged set-up of the flown reference) and the check step (the last).

    python tools/profile_asym_plan.py [--core cortex-m3] [--cases NM-F,NM-G] [--profile]
"""

from __future__ import annotations

import argparse
import bisect
import json
import sys
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pyharness import closed_loop, pil  # noqa: E402
from pyharness.commands import bench  # noqa: E402

KINDS = ("command", "start", "begin", "resume", "reference", "check")


def classify(rows: list[tuple[int, int, int, int]], idx: list[int]) -> list[str]:
    """Sub-step kind of each planning step (rows: phase, plan_status, plan_work, plan_cycles)."""
    kinds = []
    last_resume = max((k for k in idx if rows[k][3] > (rows[k - 1][3] if k > 0 else 0)), default=0)
    first_resume = min((k for k in idx if rows[k][3] > (rows[k - 1][3] if k > 0 else 0)), default=0)
    for k in idx:
        if k == 0:
            kinds.append("command")
        elif k == idx[-1]:
            kinds.append("check")
        elif k < first_resume - 1:
            kinds.append("start")
        elif k == first_resume - 1:
            kinds.append("begin")
        elif k <= last_resume:
            kinds.append("resume")
        else:
            kinds.append("reference")
    return kinds


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--core", default="cortex-m3", choices=pil.CORES)
    ap.add_argument("--cases", default="NM-F,NM-G,NM-H,NM-I,NM-J")
    ap.add_argument("--profile", action="store_true", help="per-function profile of each kind's worst step")
    ap.add_argument("--top", type=int, default=15)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--series", action="store_true", help="print every step's count")
    args = ap.parse_args()
    t = pil.Target(args.core)
    t.run("nop", "GS_TGT_NOP")
    overhead = (t.last.instructions, t.last.cycles_est)
    counts: Counter = Counter()
    per_step: list[Counter] = []
    if args.profile:
        from elftools.elf.elffile import ELFFile
        from unicorn import UC_HOOK_BLOCK

        with open(t.elf_path, "rb") as fh:
            ef = ELFFile(fh)
            funcs = sorted((s["st_value"] & ~1, s.name) for s in ef.get_section_by_name(".symtab").iter_symbols()
                           if s["st_info"]["type"] == "STT_FUNC" and s.name)
        starts = [a for a, _ in funcs]

        def hook(uc, address, size, user):
            i = bisect.bisect_right(starts, address) - 1
            n, _ = t.table.block(address, size)
            counts[funcs[i][1] if i >= 0 else "?"] += n

        t.uc.hook_add(UC_HOOK_BLOCK, hook)
        t.uc.ctl_flush_tb()
    res: dict = {"core": args.core, "kinds": {}, "cases": {}}
    worst: dict[str, tuple[int, str, Counter]] = {}
    allk: dict[str, list[int]] = {k: [] for k in KINDS}
    for name in args.cases.split(","):
        sc = closed_loop.scenario(name)
        b = bench._PhaseBinding(args.core, target=t, stop_after_plan=True)
        per_step.clear()
        if args.profile:
            orig = bench._phase_fsw_class()

            class Prof(orig):  # type: ignore[misc, valid-type]
                def step(self, *a, **kw):
                    counts.clear()
                    try:
                        return super().step(*a, **kw)
                    finally:
                        per_step.append(Counter(counts))

            b.fsw = lambda **cfg: setattr(b, "last_fsw", Prof(t, stop_after_plan=True, **cfg)) or b.last_fsw
        try:
            closed_loop.run(sc, "natural", binding=b, end="rest", keep_record=False)
        except bench._PlanningDone:
            pass
        fsw = b.last_fsw
        idx = bench._planning_steps(fsw.rows)
        kinds = classify(fsw.rows, idx)
        ins = [fsw.stats[k].instructions - overhead[0] for k in idx]
        res["cases"][name] = {"steps": len(idx), "worst": max(ins),
                              "plan_status": fsw.rows[idx[-1]][1],
                              "series": [(kind[:3], n) for kind, n in zip(kinds, ins)]}
        for k, kind, n in zip(idx, kinds, ins):
            allk[kind].append(n)
            if n > worst.get(kind, (-1, "", None))[0]:
                worst[kind] = (n, f"{name} step {k}", per_step[k] if args.profile and k < len(per_step) else Counter())
    for kind in KINDS:
        v = sorted(allk[kind])
        if v:
            res["kinds"][kind] = {"worst": v[-1], "median": v[len(v) // 2], "n": len(v), "at": worst[kind][1]}
    every = sorted(n for v in allk.values() for n in v)
    res["all"] = {"worst": every[-1], "median": every[len(every) // 2]}
    res["longest_steps"] = max(c["steps"] for c in res["cases"].values())
    if args.json:
        print(json.dumps(res, indent=1))
    else:
        print(f"{args.core}: all worst {res['all']['worst']} median {res['all']['median']}, "
              f"longest {res['longest_steps']} steps")
        for kind, r in res["kinds"].items():
            print(f"  {kind:9s} worst {r['worst']:7d} median {r['median']:7d} n {r['n']:4d}  ({r['at']})")
        for name, c in res["cases"].items():
            print(f"  {name}: {c['steps']} steps, worst {c['worst']}, last status {c['plan_status']}")
            if args.series:
                print("    " + " ".join(f"{k}:{n}" for k, n in c["series"]))
        if args.profile:
            for kind in KINDS:
                if kind not in worst:
                    continue
                n, at, cnt = worst[kind]
                print(f"\n{kind} worst {n} ({at}):")
                for fn, c in cnt.most_common(args.top):
                    print(f"  {c:7d}  {fn}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

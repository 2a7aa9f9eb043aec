#!/usr/bin/env python3
"""Per-function instruction profile of one flight-module step on an emulated core.

Runs NM-A (natural motion) through the PIL flight module for a few cycles after the
planning step and attributes every executed instruction to the function containing it
(symbol table of the image). Prints the top functions of the worst tracking step.

    python tools/profile_pil.py [--core cortex-m3] [--steps 20]
"""

from __future__ import annotations

import argparse
import bisect
import sys
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402
from elftools.elf.elffile import ELFFile  # noqa: E402
from unicorn import UC_HOOK_BLOCK  # noqa: E402

from pyharness import pil  # noqa: E402
from pyharness.cases import load_cases  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--core", default="cortex-m3", choices=pil.CORES)
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--top", type=int, default=25)
    args = ap.parse_args()
    t = pil.Target(args.core)
    with open(t.elf_path, "rb") as fh:
        ef = ELFFile(fh)
        funcs = sorted((s["st_value"] & ~1, s.name) for s in ef.get_section_by_name(".symtab").iter_symbols()
                       if s["st_info"]["type"] == "STT_FUNC" and s.name)
    starts = [a for a, _ in funcs]
    counts: Counter = Counter()
    calls: Counter = Counter()

    def hook(uc, address, size, user):
        i = bisect.bisect_right(starts, address) - 1
        n, _ = t.table.block(address, size)
        name = funcs[i][1] if i >= 0 else "?"
        counts[name] += n
        if i >= 0 and address == starts[i]:
            calls[name] += 1

    case = load_cases()["natural_motion"]["cases"]["NM-A"]
    fsw = pil.PilFsw(t, J=(0.0109, 0.05, 0.05), dt=0.1, k_w_qf=0.2, k_q_qf=0.02, k_w_track=1.8, k_q_track=0.8,
                     u_max=1e-3, du_max=1e-2, h_max=7e-3, w_max=0.05, tau=20.0, plan_budget=4096)
    # plan_reserve 0: planned in the command step, so the profiled steps are tracking steps
    fsw.command("natural", np.array(case["qf"]) / np.linalg.norm(case["qf"]), 120.0, plan_reserve=0.0)
    q = np.array(case["q0"], float)
    fsw.step(0, q, [0.0, 0.0, 0.0])  # plans
    h = t.uc.hook_add(UC_HOOK_BLOCK, hook)
    t.uc.ctl_flush_tb()  # blocks translated before the hook was added would not call it
    worst, worst_counts, worst_calls = 0, Counter(), Counter()
    for k in range(1, args.steps + 1):
        counts.clear()
        calls.clear()
        # feed the reference back as the measurement: a tracking step on the nominal path
        fsw.step(100 * k, list(fsw.out.q_d), list(fsw.out.w_d))
        if t.last.instructions > worst:
            worst, worst_counts, worst_calls = t.last.instructions, Counter(counts), Counter(calls)
    t.uc.hook_del(h)
    print(f"{args.core}: worst tracking step {worst} instructions (incl. mailbox round trip)")
    print(f"  {'instr':>7}  {'share':>6}  {'calls':>5}  function")
    for name, n in worst_counts.most_common(args.top):
        print(f"  {n:7d}  {100 * n / worst:5.1f}%  {worst_calls[name]:5d}  {name}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

#!/usr/bin/env python3
"""Worst-case stack per entry point of a geoslew target image.

Frames: gcc's -fstack-usage (.su) for every function compiled from geoslew sources (the
library and tools/target/main.c); for the rest (newlib libm/libc, libgcc's soft-float
helpers, the assembly startup) the frame is read from the disassembly: the deepest
running total of SP decrements (push/stmdb/vpush/sub sp/pre-indexed stores to sp) minus
increments (pop/vpop/add sp/post-indexed loads) over the function's instructions, reset
at zero, which bounds a shrink-wrapped prologue too. Where both exist the two are
compared and the larger is used.

Call graph: the linked image's disassembly (bl/blx to a symbol, and b/b.w to another
function's first instruction, a tail call, counted as a nested call, which is
conservative). gcc's -fcallgraph-info=su (.ci) graphs are cross-checked against it: every
call edge gcc records between two functions that survive in the image must appear in
the disassembly graph. Indirect calls (blx/bx through a register other than lr) and
recursion are reported and make the tool fail, since neither would have a static bound.

Output JSON: {"core", "entries": {name: {"stack_bytes", "path"}}, "frames": {...},
"from_reset": {...}, "stack_max"}; `stack_max` is the worst entry point the harness can
call (kernel frames plus the dispatcher and main above them).
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # the checkout: pyharness.armregs
from pyharness.armregs import reglist_words  # noqa: E402

# Entry points the mailbox dispatcher calls (tools/target/main.c), plus the dispatcher.
ENTRY_POINTS = [
    "gs_natural_init", "gs_natural_eval", "gs_coning_stepper_init", "gs_coning_stepper_next",
    "gs_spin_init", "gs_spin_eval", "gs_plan_natural", "gs_plan_spin",
    "gs_track_init", "gs_track_step", "gs_fsw_init", "gs_fsw_reset", "gs_fsw_command", "gs_fsw_step",
]
# issue 13 (asymmetric body)
ENTRY_POINTS += ["gs_asym_init", "gs_asym_eval", "gs_asym_planner_begin", "gs_asym_planner_resume",
                 "gs_asym_planner_result"]

_FUNC_RE = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
_INSN_RE = re.compile(r"^\s*([0-9a-f]+):\s+((?:[0-9a-f]{4}\s?){1,2})\s+(\S+)\s*(.*)$")
_TARGET_RE = re.compile(r"([0-9a-f]+) <([^>+]+)(\+0x[0-9a-f]+)?>")


def _reglist_bytes(operands: str) -> int:
    return 4 * reglist_words(operands)


def _sp_delta(mnem: str, ops: str) -> tuple[int, bool]:
    """(SP change in bytes, negative = grows the stack; dynamic flag)."""
    base = mnem.split(".")[0]
    if base in ("push", "vpush"):
        return -_reglist_bytes(ops), False
    if base in ("pop", "vpop"):
        return _reglist_bytes(ops), False
    if base in ("stmdb", "stmfd") and ops.startswith("sp!"):
        return -_reglist_bytes(ops), False
    if base in ("ldmia", "ldm", "ldmfd") and ops.startswith("sp!"):
        return _reglist_bytes(ops), False
    if base in ("vstmdb",) and ops.startswith("sp!"):
        return -_reglist_bytes(ops), False
    if base in ("vldmia", "vldm") and ops.startswith("sp!"):
        return _reglist_bytes(ops), False
    if base in ("sub", "subw", "add", "addw"):
        m = re.match(r"sp,\s*(?:sp,\s*)?#(\d+)", ops)
        if m:
            v = int(m.group(1))
            return (-v if base.startswith("sub") else v), False
        if re.match(r"sp,\s*(?:sp,\s*)?r\d+", ops):
            return 0, True
    m = re.search(r"\[sp,\s*#(-?\d+)\]!", ops)
    if m:
        return int(m.group(1)), False
    m = re.search(r"\[sp\],\s*#(-?\d+)", ops)
    if m:
        return int(m.group(1)), False
    if base == "mov" and ops.startswith("sp,"):
        return 0, True
    return 0, False


def parse_disassembly(elf: str) -> dict[str, dict]:
    text = subprocess.run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", elf],
                          check=True, capture_output=True, text=True).stdout
    # Static functions of the same name in several translation units (the inline helpers
    # of quat_inline.h at -Os) have one body each: analyse each body, then merge by name
    # (largest frame, union of callees), which is conservative.
    bodies: list[tuple[str, dict]] = []
    cur = None
    insn_re = re.compile(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$")
    for line in text.splitlines():
        m = _FUNC_RE.match(line)
        if m:
            cur = {"addr": int(m.group(1), 16), "insns": []}
            bodies.append((m.group(2), cur))
            continue
        if cur is None:
            continue
        m = insn_re.match(line)
        if m:
            cur["insns"].append((int(m.group(1), 16), m.group(2), m.group(3)))
    starts = {f["addr"]: name for name, f in bodies}
    for name, f in bodies:
        depth = worst = 0
        dynamic = False
        calls: set[str] = set()
        indirect = []
        for addr, mnem, ops in f["insns"]:
            d, dyn = _sp_delta(mnem, ops)
            if name == "Reset_Handler" and mnem == "mov" and ops.startswith("sp,"):
                dyn = False  # the one SP load of the image: sets the initial stack
            dynamic |= dyn
            depth = max(0, depth - d)
            worst = max(worst, depth)
            base = mnem.split(".")[0]
            if base in ("bl", "blx", "b", "beq", "bne") or base.startswith("b"):
                t = _TARGET_RE.search(ops)
                if t:
                    tgt_addr = int(t.group(1), 16)
                    if base in ("bl", "blx"):
                        calls.add(starts.get(tgt_addr, t.group(2)))
                    elif tgt_addr in starts and starts[tgt_addr] != name:
                        calls.add(starts[tgt_addr])  # tail call
                elif base == "blx" or (base == "bx" and ops.strip() != "lr"):
                    indirect.append(f"{addr:08x}: {mnem} {ops}")
        f.update(frame_asm=worst, dynamic=dynamic, calls=sorted(calls), indirect=indirect)
    funcs: dict[str, dict] = {}
    for name, f in bodies:
        g = funcs.get(name)
        if g is None:
            funcs[name] = f
            continue
        g["insns"] = g["insns"] + f["insns"]
        g["frame_asm"] = max(g["frame_asm"], f["frame_asm"])
        g["dynamic"] = g["dynamic"] or f["dynamic"]
        g["calls"] = sorted(set(g["calls"]) | set(f["calls"]))
        g["indirect"] = g["indirect"] + f["indirect"]
    return funcs


def parse_su(su_dir: str) -> dict[str, tuple[int, str]]:
    out: dict[str, tuple[int, str]] = {}
    for path in glob.glob(os.path.join(su_dir, "**", "*.su"), recursive=True):
        with open(path) as fh:
            for line in fh:
                parts = line.rstrip("\n").split("\t")
                if len(parts) < 3:
                    continue
                name = parts[0].split(":")[-1]
                size = int(parts[1])
                prev = out.get(name)
                if prev is None or size > prev[0]:
                    out[name] = (size, parts[2])
    return out


def parse_ci_edges(su_dir: str) -> set[tuple[str, str]]:
    edges = set()
    edge_re = re.compile(r'edge:\s*\{\s*sourcename:\s*"([^"]+)"\s*targetname:\s*"([^"]+)"')
    for path in glob.glob(os.path.join(su_dir, "**", "*.ci"), recursive=True):
        with open(path) as fh:
            for m in edge_re.finditer(fh.read()):
                edges.add((m.group(1).split(":")[-1], m.group(2).split(":")[-1]))
    return edges


def analyse(elf: str, su_dir: str) -> dict:
    funcs = parse_disassembly(elf)
    su = parse_su(su_dir)
    problems: list[str] = []
    frames: dict[str, dict] = {}
    for name, f in funcs.items():
        entry = {"asm": f["frame_asm"]}
        frame = f["frame_asm"]
        if name in su:
            entry["su"] = su[name][0]
            entry["su_kind"] = su[name][1]
            frame = max(frame, su[name][0])
            if "dynamic" in su[name][1] and "bounded" not in su[name][1]:
                problems.append(f"{name}: unbounded dynamic stack ({su[name][1]})")
        elif f["dynamic"]:
            problems.append(f"{name}: SP set from a register (no static bound)")
        if f["indirect"]:
            problems.append(f"{name}: indirect call(s) {f['indirect']}")
        entry["frame"] = frame
        frames[name] = entry

    # cross-check gcc's call graph against the disassembly's
    for src, dst in parse_ci_edges(su_dir):
        if src in funcs and dst in funcs and dst not in funcs[src]["calls"]:
            # gcc may have inlined dst into src after recording the edge only if dst has
            # no body of its own in src; an out-of-line callee must be called.
            ins = " ".join(o for _, _, o in funcs[src]["insns"])
            if f"<{dst}>" not in ins:
                problems.append(f".ci edge {src} -> {dst} missing from the disassembly")

    memo: dict[str, tuple[int, list[str]]] = {}

    def worst(name: str, stack: tuple[str, ...]) -> tuple[int, list[str]]:
        if name in stack:
            problems.append(f"recursion: {' -> '.join(stack + (name,))}")
            return 0, [name]
        if name in memo:
            return memo[name]
        f = funcs.get(name)
        if f is None:
            problems.append(f"call to {name}, which has no body in the image")
            return 0, [name]
        best, path = 0, []
        for c in f["calls"]:
            d, p = worst(c, stack + (name,))
            if d > best:
                best, path = d, p
        res = (frames[name]["frame"] + best, [name] + path)
        memo[name] = res
        return res

    entries = {}
    for e in ENTRY_POINTS:
        if e in funcs:
            d, p = worst(e, ())
            entries[e] = {"stack_bytes": d, "path": p}
    dispatch_d, dispatch_p = worst("gs_target_dispatch", ())
    main_frame = frames["main"]["frame"] + frames.get("Reset_Handler", {"frame": 0})["frame"]
    reset_d, reset_p = worst("Reset_Handler", ())
    return {
        "entries": entries,
        "dispatch": {"stack_bytes": dispatch_d, "path": dispatch_p},
        "from_reset": {"stack_bytes": reset_d, "path": reset_p},
        "main_frames": main_frame,
        "stack_max": reset_d,
        "frames": frames,
        "problems": sorted(set(problems)),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--su-dir", required=True, help="directory searched recursively for .su/.ci")
    ap.add_argument("--core", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    res = analyse(args.elf, args.su_dir)
    res["core"] = args.core
    with open(args.out, "w") as fh:
        json.dump(res, fh, indent=1, sort_keys=True)
    print(f"{args.core}: worst stack per entry point (bytes, kernel frames only; "
          f"+{res['from_reset']['stack_bytes'] - res['dispatch']['stack_bytes'] + res['frames']['gs_target_dispatch']['frame']}"
          " for reset/main/dispatch above them)")
    for name, e in res["entries"].items():
        print(f"  {name:26s} {e['stack_bytes']:6d}  {' > '.join(e['path'])}")
    print(f"  {'from reset (stack_max)':26s} {res['stack_max']:6d}  {' > '.join(res['from_reset']['path'])}")
    for p in res["problems"]:
        print(f"  PROBLEM: {p}", file=sys.stderr)
    return 1 if res["problems"] else 0


if __name__ == "__main__":
    sys.exit(main())

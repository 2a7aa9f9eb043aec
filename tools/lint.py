"""`make lint`: cppcheck with its MISRA C:2012 addon over the flight library (csrc/).

cppcheck checks every preprocessor configuration it finds (the float32 flight build,
GS_REAL_DOUBLE, GS_SOFT_KERNELS / GS_FIXED_KERNELS), with the public headers. Printed: the
findings per rule and file, then every finding of the serious rules (10.8, 21.16, 14.4,
15.7, 17.8). Those must be fixed or listed as a deviation, with its reason, in
tools/misra_deviations.txt (a cppcheck suppressions file); the exit status is 1 while one
is neither. The MISRA rule texts are not shipped with cppcheck (they are the standard's);
the short titles below are this project's own summaries.

    python tools/lint.py [--json out/lint.json] [--files csrc/a.c ...]
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from collections import Counter, defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DEVIATIONS = ROOT / "tools" / "misra_deviations.txt"
SERIOUS = {
    "10.8": "composite expression cast to a wider type or another essential type category",
    "21.16": "memcmp on operands that are not pointers, Boolean, signed/unsigned or enum",
    "14.4": "controlling expression of if/while not essentially Boolean",
    "15.7": "if ... else if chain without a final else",
    "17.8": "function parameter modified",
}


def rule_texts(path: Path) -> None:
    """A rule-texts file in the layout misra.py reads, one distinct line per rule (without
    it cppcheck merges different rules reported on one line into one finding)."""
    lines = ["Appendix A Summary of guidelines"]
    for a in range(1, 24):
        for b in range(1, 16):
            title = SERIOUS.get(f"{a}.{b}", "see the MISRA C:2012 guidelines")
            lines += [f"Rule {a}.{b} Required", f"R{a}.{b}: {title}", ""]
    lines.append("Appendix B")
    path.write_text("\n".join(lines) + "\n")


def run_cppcheck(files: list[str], build: Path) -> list[dict]:
    if shutil.which("cppcheck") is None:
        raise SystemExit("lint: cppcheck not found (make lint installs it through apt: tools/ensure_cppcheck.sh)")
    build.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as td:
        rt = Path(td) / "rules.txt"
        rule_texts(rt)
        addon = Path(td) / "misra.json"
        addon.write_text(json.dumps({"script": "misra.py", "args": [f"--rule-texts={rt}"]}))
        cmd = ["cppcheck", "--std=c11", f"--addon={addon}", "--enable=style,warning,portability",
               "--inline-suppr", "-q", "--xml", "-I", "include", "-I", "csrc",
               f"--suppressions-list={DEVIATIONS.relative_to(ROOT)}", "--suppress=missingIncludeSystem",
               f"--cppcheck-build-dir={build}", *files]
        r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0 and "<results" not in r.stderr:
        raise SystemExit(f"lint: cppcheck failed ({r.returncode}): {r.stderr[-2000:]}")
    out = []
    for e in ET.fromstring(r.stderr).iter("error"):
        loc = e.find("location")
        if loc is None:
            continue
        out.append({"id": e.get("id"), "file": loc.get("file"), "line": int(loc.get("line", "0")),
                    "msg": e.get("msg", "")})
    return out


def rule_of(err_id: str) -> str | None:
    m = re.fullmatch(r"misra-c2012-(\d+\.\d+)", err_id)
    return m.group(1) if m else None


def rule_key(r: str) -> tuple[int, int]:
    a, b = r.split(".")
    return int(a), int(b)


def deviations() -> list[str]:
    return [ln.strip() for ln in DEVIATIONS.read_text().splitlines()
            if ln.strip() and not ln.lstrip().startswith(("#", "//"))]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", type=Path, help="write the counts and the serious findings here")
    ap.add_argument("--files", nargs="*", help="sources to check (default csrc/*.c)")
    a = ap.parse_args(argv)
    files = a.files or sorted(str(p.relative_to(ROOT)) for p in (ROOT / "csrc").glob("*.c"))
    errs = run_cppcheck(files, ROOT / "build" / "lint")
    # one finding per (rule, place): cppcheck reports a place once per configuration
    seen, uniq = set(), []
    for e in errs:
        k = (e["id"], e["file"], e["line"])
        if k not in seen:
            seen.add(k)
            uniq.append(e)
    by = defaultdict(Counter)
    for e in uniq:
        by[e["id"]][e["file"]] += 1
    fnames = sorted({e["file"] for e in uniq})
    ids = sorted((i for i in by if rule_of(i)), key=lambda i: rule_key(rule_of(i)))
    ids += sorted(i for i in by if not rule_of(i))

    def label(i: str) -> str:
        r = rule_of(i)
        return (r + ("*" if r in SERIOUS else "")) if r else i

    print("cppcheck " + subprocess.run(["cppcheck", "--version"], capture_output=True, text=True).stdout.strip()
          + " with the MISRA C:2012 addon (* = serious rule; other ids are cppcheck's own checks)")
    print("per rule, all files: " + ", ".join(f"{label(i)}: {sum(by[i].values())}" for i in ids))
    print(f"per file ({len(uniq)} findings):")
    for f in fnames:
        n = sum(by[i][f] for i in ids)
        print(f"  {f} ({n}): " + ", ".join(f"{label(i)} x{by[i][f]}" for i in ids if by[i][f]))
    serious = [e for e in uniq if rule_of(e["id"]) in SERIOUS]
    print()
    print(f"serious rules ({', '.join(SERIOUS)}): {len(serious)} finding(s) neither fixed nor a "
          f"listed deviation; {len(deviations())} deviation(s) in {DEVIATIONS.relative_to(ROOT)}")
    per_file = Counter(e["file"] for e in serious)
    for f in sorted(per_file):
        rules = Counter(rule_of(e["id"]) for e in serious if e["file"] == f)
        print(f"  {f}: " + ", ".join(f"{r} x{n}" for r, n in sorted(rules.items(), key=lambda x: rule_key(x[0]))))
    for e in sorted(serious, key=lambda e: (e["file"], e["line"])):
        r = rule_of(e["id"])
        print(f"    {e['file']}:{e['line']}: rule {r}: {SERIOUS[r]}")
    if a.json:
        a.json.parent.mkdir(parents=True, exist_ok=True)
        a.json.write_text(json.dumps({"counts": {i: dict(by[i]) for i in by}, "serious": serious,
                                      "deviations": deviations()}, indent=1))
    return 1 if serious else 0


if __name__ == "__main__":
    raise SystemExit(main())

"""`make coverage`: line and branch coverage of csrc/ over the test suite (gcov + gcovr).

Builds the three cffi extensions (float, soft = GS_SOFT_KERNELS, double) with -O0 --coverage
into one directory each under build/coverage/ (so their .gcda files never collide), runs
pytest with those extensions first on the import path (GEOSLEW_EXT_PATH, see
pyharness/__init__.py), then prints gcovr's per-file line and branch figures for csrc/: per
configuration and merged over the three. Exceptions: tools/coverage_exceptions.md (the
gcovr exclusion markers in csrc/ name their entry there; tests/test_coverage_exceptions.py
keeps the two in step).

    python tools/coverage.py [--json out/coverage.json] [--no-tests] [-- PYTEST ARGS]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "build" / "coverage"
CONFIGS = ("float", "soft", "double")
# gcovr: csrc/ only; branches on lines without code (closing braces of inlined calls) dropped
GCOVR_COMMON = ["--root", str(ROOT), "--filter", r"csrc/", "--exclude-unreachable-branches",
                "--exclude-noncode-lines", "--merge-mode-functions", "separate"]


def build(cfg: str) -> Path:
    """Compile one configuration's extension with gcov into build/coverage/<cfg>."""
    d = OUT / cfg
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    code = (
        "import sys; sys.path.insert(0, 'pyharness'); import _build_ffi as b; "
        f"b.ffi_{cfg}.compile(tmpdir={str(d)!r}, verbose=False)"
    )
    env = dict(os.environ, GEOSLEW_COVERAGE="1")
    subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, check=True,
                   stdout=subprocess.DEVNULL)
    return d / "pyharness"


def gcovr_json(dirs: list[Path], dest: Path) -> dict:
    subprocess.run([sys.executable, "-m", "gcovr", *GCOVR_COMMON, "--json-summary", str(dest),
                    *[str(d) for d in dirs]], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    return json.loads(dest.read_text())


def pct(covered: int, total: int) -> str:
    return "  n/a " if total == 0 else f"{100.0 * covered / total:6.2f}"


def table(title: str, s: dict) -> str:
    lines = [title, f"{'file':28s} {'lines':>15s} {'line %':>7s} {'branches':>15s} {'br %':>7s}"]
    for f in sorted(s["files"], key=lambda f: f["filename"]):
        lines.append(f"{f['filename']:28s} {f['line_covered']:7d}/{f['line_total']:<7d} "
                     f"{pct(f['line_covered'], f['line_total'])} "
                     f"{f['branch_covered']:7d}/{f['branch_total']:<7d} "
                     f"{pct(f['branch_covered'], f['branch_total'])}")
    lines.append(f"{'TOTAL':28s} {s['line_covered']:7d}/{s['line_total']:<7d} "
                 f"{pct(s['line_covered'], s['line_total'])} "
                 f"{s['branch_covered']:7d}/{s['branch_total']:<7d} "
                 f"{pct(s['branch_covered'], s['branch_total'])}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", type=Path, help="write the merged per-file figures here")
    ap.add_argument("--no-tests", action="store_true", help="report the existing .gcda data only")
    ap.add_argument("pytest_args", nargs="*", help="arguments for pytest (default: the suite, -q)")
    a, extra = ap.parse_known_args(argv)
    a.pytest_args = [*a.pytest_args, *extra]
    if a.no_tests:
        dirs = [OUT / c / "pyharness" for c in CONFIGS]
    else:
        dirs = [build(c) for c in CONFIGS]
        for d in dirs:
            for g in d.parent.rglob("*.gcda"):
                g.unlink()
        env = dict(os.environ, GEOSLEW_EXT_PATH=os.pathsep.join(str(d) for d in dirs))
        r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                            *(a.pytest_args or [])], cwd=ROOT, env=env)
        if r.returncode not in (0,):
            print(f"coverage: pytest exited {r.returncode}; figures below are from that run", file=sys.stderr)
    per = {}
    for c in CONFIGS:
        per[c] = gcovr_json([OUT / c], OUT / f"summary-{c}.json")
    merged = gcovr_json([OUT / c for c in CONFIGS], OUT / "summary.json")
    for c in CONFIGS:
        s = per[c]
        print(f"{c:7s} lines {pct(s['line_covered'], s['line_total'])} %  "
              f"branches {pct(s['branch_covered'], s['branch_total'])} %")
    print()
    print(table("csrc/ merged over float, soft and double "
                "(exceptions: tools/coverage_exceptions.md)", merged))
    if a.json:
        a.json.parent.mkdir(parents=True, exist_ok=True)
        a.json.write_text(json.dumps({"merged": merged, "per_config": per}, indent=1))
    return 0 if a.no_tests or r.returncode == 0 else 1


if __name__ == "__main__":
    raise SystemExit(main())

"""Start-up time of the `geoslew` command line (`make bench-cli`): a benchmark figure, not a
test. Runs each command line N times in a fresh interpreter and prints the median and the
best wall time; the target for `geoslew --help` is 0.5 s.

    python tools/bench_cli.py [--n 7] [--json PATH]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

LINES = [["--help"], ["--version"], ["plan", "natural", "--help"], ["simulate", "--help"],
         ["reference", "natural", "--J1", "0.0109", "--Js", "0.05", "--w0", "0.01", "-0.004", "0.006",
          "--t", "0", "50", "--json"]]
TARGET_HELP_S = 0.5


def measure(argv: list[str], n: int) -> list[float]:
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "pyharness", *argv], stdout=subprocess.DEVNULL, check=True)
        times.append(time.perf_counter() - t0)
    return times


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=7)
    ap.add_argument("--json", metavar="PATH", help="also write the figures as JSON to PATH")
    args = ap.parse_args()
    measure(["--version"], 1)  # warm the file cache
    rows = []
    for argv in LINES:
        t = measure(argv, args.n)
        rows.append({"argv": " ".join(argv), "median_s": statistics.median(t), "best_s": min(t)})
    print(f"geoslew start-up, {args.n} runs each (python -m pyharness ...):")
    for r in rows:
        print(f"  {r['median_s'] * 1e3:7.0f} ms median, {r['best_s'] * 1e3:7.0f} ms best   geoslew {r['argv']}")
    help_s = rows[0]["median_s"]
    print(f"geoslew --help: {help_s:.3f} s median (target {TARGET_HELP_S} s: "
          f"{'met' if help_s < TARGET_HELP_S else 'NOT met'})")
    if args.json:
        Path(args.json).write_text(json.dumps({"runs": args.n, "lines": rows, "help_target_s": TARGET_HELP_S}, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

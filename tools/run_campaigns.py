"""The issue-11 campaigns (`make campaign`): every dispersion class on nanosat_A, nominal
dispersed runs of natural motion and quaternion feedback on nanosat_A and nanosat_B, and the
1-vs-2-worker throughput measured in the same run. Figures to out/campaign/ (report.json is
rewritten after every block of runs, so an interrupted campaign keeps what it finished; a
run depends only on its seed and index, so the blocks give the same rows as one campaign)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from pyharness import campaign as cp
from pyharness.dispersions import CLASSES


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1000, help="nominal runs per vehicle and controller")
    ap.add_argument("--n-class", type=int, default=100, help="runs per dispersion class and controller (nanosat_A)")
    ap.add_argument("--n-throughput", type=int, default=16, help="runs of the 1-vs-2-worker measurement (0: skip)")
    ap.add_argument("--block", type=int, default=250, help="runs per controller in one block")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="out/campaign")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    report: dict = {}

    def save() -> None:
        (out / "report.json").write_text(json.dumps(report, indent=1) + "\n")

    if a.n_throughput:
        tp = cp.tasks_for("nanosat_A", ["natural", "qf"], ["nominal"], a.n_throughput // 2, a.seed + 1000)
        r1 = cp.run_campaign(tp, workers=1, progress=False)
        r2 = cp.run_campaign(tp, workers=2, progress=False)
        report["throughput"] = {"runs": len(tp), "wall_1_worker_s": r1.wall_s, "wall_2_workers_s": r2.wall_s,
                                "speedup": r1.wall_s / r2.wall_s, "same_rows": r1.rows == r2.rows}
        print(json.dumps(report["throughput"]), flush=True)
        save()
    # classes first, then the two vehicles' nominal runs interleaved block by block, so that an
    # interrupted campaign has as many nominal runs of each
    plan = [("nanosat_A_classes", "nanosat_A", [c for c in CLASSES if c != "nominal"], start, min(a.block, a.n_class - start))
            for start in range(0, a.n_class, a.block)]
    for start in range(0, a.n, a.block):
        for vehicle in ("nanosat_A", "nanosat_B"):
            plan.append((f"{vehicle}_nominal", vehicle, ["nominal"], start, min(a.block, a.n - start)))
    rows_of: dict = {}
    for name, vehicle, classes, start, count in plan:
        res = cp.run_campaign(cp.tasks_for(vehicle, ["natural", "qf"], classes, count, a.seed, start), workers=2)
        acc = rows_of.setdefault(name, {"rows": [], "wall": 0.0, "sim": 0.0})
        acc["rows"] += res.rows
        acc["wall"] += res.wall_s
        acc["sim"] += res.simulated_s
        rows = sorted(acc["rows"], key=lambda r: (r["class"], r["controller"], r["index"]))
        s = cp.summarise(rows)
        cp.write_outputs(rows, s, out / name)
        report[name] = {"summary": s, "runs": len(rows), "wall_s": acc["wall"], "workers": 2,
                        "realtime_factor_per_worker_wall": acc["sim"] / acc["wall"] / 2}
        save()
        print(json.dumps({name: len(rows)}), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

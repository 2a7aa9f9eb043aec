"""The issue-11 campaigns (`make campaign`): nominal dispersed runs of natural motion and
quaternion feedback on nanosat_A and nanosat_B, every dispersion class on nanosat_A, and the
1-vs-2-worker throughput measured in the same run. Figures to out/campaign/."""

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
    ap.add_argument("--n-throughput", type=int, default=12)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="out/campaign")
    a = ap.parse_args()
    out = Path(a.out)
    report: dict = {}
    tp = cp.tasks_for("nanosat_A", ["natural", "qf"], ["nominal"], a.n_throughput // 2, a.seed + 1000)
    r1 = cp.run_campaign(tp, workers=1, progress=False)
    r2 = cp.run_campaign(tp, workers=2, progress=False)
    report["throughput"] = {"runs": len(tp), "wall_1_worker_s": r1.wall_s, "wall_2_workers_s": r2.wall_s,
                            "speedup": r1.wall_s / r2.wall_s, "same_rows": r1.rows == r2.rows,
                            "realtime_factor_1_worker": r1.realtime_factor_per_worker}
    print(json.dumps(report["throughput"]), flush=True)
    for vehicle in ("nanosat_A", "nanosat_B"):
        res = cp.run_campaign(cp.tasks_for(vehicle, ["natural", "qf"], ["nominal"], a.n, a.seed), workers=2)
        s = cp.summarise(res.rows)
        cp.write_outputs(res.rows, s, out / f"{vehicle}_nominal")
        report[f"{vehicle}_nominal"] = {"summary": s, "wall_s": res.wall_s,
                                        "realtime_factor_per_worker": res.realtime_factor_per_worker}
        print(json.dumps({vehicle: s["by_class"]["nominal"]}), flush=True)
        (out / "report.json").write_text(json.dumps(report, indent=1) + "\n")
    classes = [c for c in CLASSES if c != "nominal"]
    res = cp.run_campaign(cp.tasks_for("nanosat_A", ["natural", "qf"], classes, a.n_class, a.seed), workers=2)
    s = cp.summarise(res.rows)
    cp.write_outputs(res.rows, s, out / "nanosat_A_classes")
    report["nanosat_A_classes"] = {"summary": s, "wall_s": res.wall_s}
    print(json.dumps(s), flush=True)
    (out / "report.json").write_text(json.dumps(report, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Campaign of issue 12 item 1 (`make campaign-optimal`): seeded random rest-to-rest manoeuvres
of nanosat_A (q0, qf uniform, T = 120 s, disturbance-free), each flown by the C flight module
with the optimal and the tau execution of natural motion (host closed loop) and solved by the
numerical optimum (pyharness.optimum, body torque, rate limit, one start; the mesh given by
--end-step/--mid-step: 0.1 s / 4 s reproduces NM-A's 0.05 s / 2 s figure to 1e-5). One JSON
line per manoeuvre as it finishes, then a summary object (the ratio optimal execution /
optimum, the final constraints)."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pyharness import closed_loop as cl  # noqa: E402
from pyharness import optimum as opt  # noqa: E402
from pyharness.vehicles import load_vehicle  # noqa: E402

TARGET_RATIO = 1.05


def manoeuvres(n: int, seed: int) -> list[tuple[list[float], list[float]]]:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        q0, qf = rng.normal(size=4), rng.normal(size=4)
        out.append(((q0 / np.linalg.norm(q0)).tolist(), (qf / np.linalg.norm(qf)).tolist()))
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n", type=int, default=20)
    ap.add_argument("--seed", type=int, default=12)
    ap.add_argument("--T", type=float, default=120.0)
    ap.add_argument("--vehicle", default="nanosat_A")
    ap.add_argument("--end-step", type=float, default=0.1)
    ap.add_argument("--mid-step", type=float, default=4.0)
    ap.add_argument("--roots-only", action="store_true",
                    help="no IPOPT: the optimal execution's IN against 2 min|h| of the exact roots for T (the "
                         "impulsive natural-motion cost, pyharness.optimum's least-|h| roots), seconds per manoeuvre")
    ap.add_argument("--start", type=int, default=0, help="first manoeuvre index (resume a campaign into another file)")
    ap.add_argument("--out", default="out/optimal_execution_campaign.jsonl")
    a = ap.parse_args()
    path = Path(a.out)
    path.parent.mkdir(parents=True, exist_ok=True)
    vehicle = load_vehicle(a.vehicle)
    if a.roots_only:
        J = np.diag(vehicle.inertia_kgm2)
        out = []
        for i, (q0, qf) in enumerate(manoeuvres(a.n, a.seed)):
            hs = [float(np.linalg.norm(J * w)) for w in opt._least_momentum_roots(opt.manoeuvre_for(vehicle, q0, qf, a.T), 3)]
            r = cl.run(cl.custom(a.vehicle, q0, qf, a.T), "natural", environment="ideal", execution="optimal",
                       keep_record=False)
            out.append({"index": i, "optimal_execution_in_nms": r.accumulated_torque_Nms, "status": r.status,
                        "two_h_min_nms": 2 * hs[0], "ratio_to_two_h_min": r.accumulated_torque_Nms / (2 * hs[0]),
                        "two_h_next_roots_nms": [2 * h for h in hs[1:]]})
            print(json.dumps(out[-1]), flush=True)
        ratios = [o["ratio_to_two_h_min"] for o in out]
        print(json.dumps({"command": "campaign-optimal", "schema_version": 1, "status": "ok", "n": len(out),
                          "ratio_to_two_h_min_max": max(ratios), "ratio_to_two_h_min_min": min(ratios),
                          "constraints_met": sum(o["status"] == "ok" for o in out)}))
        return 0
    rows = []
    with path.open("w") as fh:
        for i, (q0, qf) in enumerate(manoeuvres(a.n, a.seed)):
            if i < a.start:
                continue
            t0 = time.time()
            sc = cl.custom(a.vehicle, q0, qf, a.T, name=f"random-{a.seed}-{i}")
            r_opt = cl.run(sc, "natural", environment="ideal", execution="optimal", keep_record=False)
            r_tau = cl.run(sc, "natural", environment="ideal", keep_record=False)
            o = opt.solve(opt.manoeuvre_for(vehicle, q0, qf, a.T), "body", starts=1,
                          end_step_s=a.end_step, mid_step_s=a.mid_step)
            row = {"index": i, "q0": q0, "qf": qf, "T_s": a.T,
                   "optimal_execution_in_nms": r_opt.accumulated_torque_Nms, "optimal_execution_status": r_opt.status,
                   "optimal_execution_fallback": r_opt.fallback,
                   "optimal_execution_q_error_max": r_opt.final_q_error_max,
                   "optimal_execution_rate_rad_s": r_opt.final_rate_rad_s,
                   "tau_in_nms": r_tau.accumulated_torque_Nms, "tau_status": r_tau.status,
                   "optimum_in_nms": o.in_nms, "optimum_status": o.status, "optimum_check": o.primer.get("test", ""),
                   "ratio": r_opt.accumulated_torque_Nms / o.in_nms, "tau_ratio": r_tau.accumulated_torque_Nms / o.in_nms,
                   "elapsed_s": time.time() - t0}
            rows.append(row)
            fh.write(json.dumps(row) + "\n")
            fh.flush()
            print(f"{i}: ratio {row['ratio']:.4f} (tau {row['tau_ratio']:.3f}) {r_opt.status} "
                  f"{r_opt.fallback} optimum {o.status} {row['elapsed_s']:.0f}s", file=sys.stderr, flush=True)
        ratios = [r["ratio"] for r in rows]
        summary = {"command": "campaign-optimal", "schema_version": 1, "status": "ok", "n": len(rows), "seed": a.seed,
                   "ratio_max": max(ratios), "ratio_median": float(np.median(ratios)),
                   "within_target": sum(r["ratio"] <= TARGET_RATIO and r["optimal_execution_status"] == "ok"
                                        for r in rows),
                   "constraints_met": sum(r["optimal_execution_status"] == "ok" for r in rows),
                   "beats_tau": sum(r["optimal_execution_in_nms"] < r["tau_in_nms"] for r in rows),
                   "target_ratio": TARGET_RATIO}
        fh.write(json.dumps(summary) + "\n")
    print(json.dumps(summary))
    return 0 if summary["within_target"] == len(rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())

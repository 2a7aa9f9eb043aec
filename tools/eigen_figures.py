"""The eigen-axis controller's figures of the README (issue 12 item 2, docs/derivations.md §14).

NM-A..E and six seeded random manoeuvres (nanosat_A and nanosat_B, T = 60 / 120 / 300 s),
disturbance-free and in the full environment, with the eigen-axis and the natural-motion
controllers: accumulated body and motor torque, final errors, fallback. The eigen-axis
bounds printed beside them come from the independent reference (pyharness/reference/eigen.py):
the profile at the full limits (frac = 1) and 2 |J e| theta / T (instantaneous burns). The
numerical optimum is not solved here (`geoslew optimum CASE --accounting motor`, minutes each).

    python tools/eigen_figures.py [--json PATH]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from pyharness import closed_loop as cl
from pyharness.reference import eigen as ref

CASES = ["NM-A", "NM-B", "NM-C", "NM-D", "NM-E"]


def random_manoeuvres(seed: int = 12) -> list[cl.Scenario]:
    rng = np.random.default_rng(seed)
    out = []
    for k in range(6):
        q0 = rng.normal(size=4)
        qf = rng.normal(size=4)
        out.append(cl.custom("nanosat_A" if k < 3 else "nanosat_B", q0 / np.linalg.norm(q0), qf / np.linalg.norm(qf),
                             [60.0, 120.0, 300.0][k % 3], name=f"R{k + 1}"))
    return out


def figures(sc: cl.Scenario) -> dict:
    v = cl.load_vehicle(sc.vehicle)
    J = np.diag(v.inertia_kgm2)
    w = v.wheels
    lim = ref.design(J, w.max_torque_Nm, w.torque_rate_limit_Nm_s, sc.q0, sc.qf, sc.T_s, 1.0)
    row = {"name": sc.name, "vehicle": sc.vehicle, "t_s": sc.T_s, "q0": list(sc.q0), "qf": list(sc.qf),
           "theta_deg": float(np.degrees(lim.theta)), "full_limit_profile_motor_nms": lim.motor_in(),
           "bound_2_je_theta_over_t_nms": 2 * float(np.linalg.norm(J * lim.e)) * lim.theta / sc.T_s}
    for env in ("ideal", "full"):
        for c in ("eigen", "natural"):
            r = cl.run(sc, c, environment=env, keep_record=False)
            row[f"{c}_{env}"] = {"status": r.status, "body_nms": r.accumulated_torque_Nms,
                                 "motor_nms": r.accumulated_motor_torque_Nms, "q_error_max": r.final_q_error_max,
                                 "rate_rad_s": r.final_rate_rad_s, "fallback": r.fallback}
    return row


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", metavar="PATH", help="also write the rows as JSON")
    args = ap.parse_args()
    rows = []
    for sc in [cl.scenario(n) for n in CASES] + random_manoeuvres():
        r = figures(sc)
        rows.append(r)
        e, f, n = r["eigen_ideal"], r["eigen_full"], r["natural_ideal"]
        print(f"{r['name']} {r['vehicle']} T={r['t_s']:.0f} s theta={r['theta_deg']:.1f} deg | full-limit profile "
              f"{r['full_limit_profile_motor_nms']:.6f}, bound {r['bound_2_je_theta_over_t_nms']:.6f} | eigen ideal: "
              f"motor {e['motor_nms']:.6f} ({e['motor_nms'] / r['full_limit_profile_motor_nms']:.4f}x), body "
              f"{e['body_nms']:.6f}, {e['status']}, dq {e['q_error_max']:.1e}, w {e['rate_rad_s']:.1e} | full: motor "
              f"{f['motor_nms']:.6f}, body {f['body_nms']:.6f}, {f['status']}, dq {f['q_error_max']:.1e} | natural "
              f"ideal: motor {n['motor_nms']:.6f}, body {n['body_nms']:.6f}, {n['status']}", flush=True)
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

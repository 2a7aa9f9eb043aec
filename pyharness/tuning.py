"""Gain tuning (thesis Section 4.4): for each scenario and controller find (k_w, k_q) that
minimise the accumulated torque IN subject to the final constraints (each quaternion
component within 1e-4 of the target and |w(T)| <= 1e-4 rad/s), in the full environment.

scipy's Nelder-Mead works on (log k_w, log k_q) from the thesis gains with an exact
penalty for constraint violation; the constraints are tightened by `MARGIN` so that the
stored gains keep a little slack. Tuning is slow (tens of closed-loop runs per entry), so
it runs offline:

    python -m pyharness.tuning [--jobs 2] [--maxfev 45]

and writes pyharness/data/tuned_gains.json. These per-case gains exist to reproduce the
thesis's tables, where the thesis tuned per case: `closed_loop.run(..., gains="thesis-tuned")`
(`geoslew table`, `geoslew demo`). Any other manoeuvre, and the default path, takes the
vehicle's design rule (pyharness/gain_design.py, pyharness/data/vehicle_gains.json).
"""

from __future__ import annotations

import argparse
import json
import math
import time
from multiprocessing import Pool
from pathlib import Path

import numpy as np
from scipy.optimize import minimize

from pyharness import closed_loop as cl

MARGIN = 0.9
OUT = Path(__file__).resolve().parent / "data" / "tuned_gains.json"
#: (scenario, T, controllers) tuned by default: Tables 4.4/5.8 and 4.8.
DEFAULT_JOBS = ([(n, 120.0, c) for n in ("NM-A", "NM-B", "NM-C", "NM-D", "NM-E") for c in ("qf", "natural")]
                + [("NM-A", T, c) for T in (50.0, 220.0, 420.0) for c in ("qf", "natural")]
                + [(n, 120.0, "spin") for n in ("NM-A", "NM-B", "NM-C", "NM-D", "NM-E")]
                + [(n, 120.0, c) for n in ("NM-A", "NM-B", "NM-C", "NM-D", "NM-E")
                   for c in ("purespin-spinend", "spin-spinend")])
#: controller names ending in this are flown to a pure spin about body x (Table 5.7)
SPIN_END = "-spinend"


def violation(r: cl.Result) -> float:
    return (max(0.0, r.final_q_error_max / (MARGIN * cl.Q_TOL) - 1.0)
            + max(0.0, r.final_rate_rad_s / (MARGIN * cl.W_TOL) - 1.0))


def evaluate(name: str, T: float, controller: str, gains, environment: str = "full") -> cl.Result:
    end = "spin" if controller.endswith(SPIN_END) else "rest"
    return cl.run(cl.scenario(name, T), controller.removesuffix(SPIN_END), gains=tuple(gains),
                  environment=environment, end=end, keep_record=False)


#: log-spaced start grid (k_w, k_q) of the optional global stage
GRID_KW = np.geomspace(0.1, 6.0, 7)
GRID_KQ = np.geomspace(0.01, 1.5, 7)


def tune_one(job: tuple[str, float, str], maxfev: int = 45, environment: str = "full",
             grid: bool = False) -> dict:
    """Tune one (scenario, T, controller). With `grid`, a 7 x 7 log grid picks the start
    (the best feasible point, else the least violating) before Nelder-Mead."""
    name, T, controller = job
    t0 = time.time()
    best: dict = {}

    def cost(x: np.ndarray) -> float:
        g = np.exp(x)
        r = evaluate(name, T, controller, g, environment)
        v = violation(r)
        c = r.accumulated_torque_Nms * (1.0 + 10.0 * v) + 1e-2 * v
        if v == 0.0 and (not best or r.accumulated_torque_Nms < best["IN"]):
            best.update(IN=r.accumulated_torque_Nms, k_w=float(g[0]), k_q=float(g[1]),
                        q_err=r.final_q_error_max, w_err=r.final_rate_rad_s, fallback=r.fallback)
        return c

    x0 = np.log(np.array(cl.thesis_gains(controller.removesuffix(SPIN_END))))
    if grid:
        pts = [(cost(np.log([kw, kq])), kw, kq) for kw in GRID_KW for kq in GRID_KQ]
        x0 = np.log(np.array(min(pts)[1:]))
    minimize(cost, x0, method="Nelder-Mead",
             options={"maxfev": maxfev, "xatol": 1e-3, "fatol": 1e-7, "initial_simplex":
                      np.array([x0, x0 + [0.3, 0.0], x0 + [0.0, 0.3]])})
    best.update(scenario=name, T_s=T, controller=controller, seconds=round(time.time() - t0, 1),
                feasible=bool(best))
    return best


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--maxfev", type=int, default=45)
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--grid", action="store_true", help="global 7x7 log-grid stage before Nelder-Mead")
    ap.add_argument("--only", nargs="*", metavar="KEY:CTRL",
                    help="tune only these entries (e.g. NM-A:qf NM-A@T=420:natural)")
    ap.add_argument("--merge", action="store_true",
                    help="keep the other entries of --out; replace an entry only by a cheaper feasible one")
    args = ap.parse_args(argv)
    jobs = DEFAULT_JOBS
    if args.only:
        def key(j):
            return (j[0] if j[1] == 120.0 else f"{j[0]}@T={j[1]:g}") + ":" + j[2]
        jobs = [j for j in DEFAULT_JOBS if key(j) in set(args.only)]
    with Pool(args.jobs) as pool:
        results = pool.starmap(tune_one, [(j, args.maxfev, "full", args.grid) for j in jobs])
    gains: dict = json.loads(args.out.read_text())["gains"] if args.merge and args.out.exists() else {}
    for r in results:
        key = r["scenario"] if r["T_s"] == 120.0 else f"{r['scenario']}@T={r['T_s']:g}"
        if not r["feasible"]:
            print(f"{key} {r['controller']}: no feasible gains found")
            continue
        old = gains.get(key, {}).get(r["controller"])
        if old is not None and old["IN_Nms"] <= r["IN"]:
            print(f"{key:12s} {r['controller']:8s} kept the stored gains (IN {old['IN_Nms']:.5f} <= {r['IN']:.5f})")
            continue
        gains.setdefault(key, {})[r["controller"]] = {
            "k_w": r["k_w"], "k_q": r["k_q"], "IN_Nms": r["IN"], "final_q_error_max": r["q_err"],
            "final_rate_rad_s": r["w_err"]}
        print(f"{key:12s} {r['controller']:8s} k_w={r['k_w']:.4f} k_q={r['k_q']:.4f} IN={r['IN']:.5f} "
              f"({r['seconds']} s)")
    payload = {
        "_about": "PER-CASE gains, kept only to reproduce the thesis's tables (closed_loop.run gains='thesis-tuned'; "
                  "the default path uses the vehicle's design rule, pyharness/gain_design.py). "
                  "Tuned PD gains (k_w [1/s], k_q [1/s^2]; K = k J) minimising the accumulated torque "
                  "subject to the final constraints (|q_i(T) - q_f,i| <= 1e-4, |w(T)| <= 1e-4 rad/s, "
                  f"tightened by {MARGIN}) in the full 600 km environment, 10 Hz, Table 4.2 wheels, tau = 20 s. "
                  "Written by `python -m pyharness.tuning` (scipy Nelder-Mead in log-gain space from the "
                  "thesis gains, optionally after a 7 x 7 log-grid start search: --grid).",
        "environment": "full", "margin": MARGIN, "gains": gains,
    }
    args.out.write_text(json.dumps(payload, indent=1) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

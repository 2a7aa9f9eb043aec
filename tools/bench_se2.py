"""Benchmark of the SE(2) planner (issue 15): 1000 seeded reachable targets, C (double,
float, soft) against the reference search, plus the thesis's obstacle case.

Targets are endpoints of random thesis-family motions (H ~ e^U(-1, 2.5), m ~ U(0.05, 2.5),
c ~ e^U(-3, 0.5), random quadrant), so every one is reachable. For each target:
- the reference (pyharness.reference.se2.plan_free, scipy brentq on a 300-cell grid per
  branch, k_max = 12 as the C's GS_SE2_BRANCH_MAX) gives all solutions and the least cost;
- each C build plans it (gs_se2 planner, one-shot); its solution is evaluated by the
  reference (double, exact m') for the endpoint error, and its cost compared with the
  reference's best (float: the best among roots with m' >= e^-20.5, the float scan range).
Host time per plan: C double / float and the reference, measured in the same run.

Usage: python tools/bench_se2.py [--n 1000] [--seed 15] [--json PATH]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pyharness.flight import DOUBLE, FLOAT, SOFT, Se2  # noqa: E402
from pyharness.reference import se2 as ref  # noqa: E402

FLOAT_MP_MIN = math.exp(-20.5)


def targets(n: int, seed: int) -> list[tuple[float, float, float]]:
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        H = float(np.exp(rng.uniform(-1.0, 2.5)))
        m = float(rng.uniform(0.05, 2.5))
        c = float(np.exp(rng.uniform(-3.0, 0.5)))
        if abs(m - 1.0) < 0.03:
            continue
        e = ref.motion(H, 2 * H * m, c, [1.0])
        sx, sy = rng.choice([-1.0, 1.0], size=2)
        X, Y, th = float(e["X"][0]), float(e["Y"][0]), float(e["theta"][0])
        if sy < 0:
            Y, th = -Y, -th
        if sx < 0:
            X, Y = -X, -Y
        if max(abs(X), abs(Y)) < 50 and abs(X) > 1e-3 and abs(Y) > 1e-3:
            out.append((X, Y, float(math.remainder(th, 2 * math.pi))))
    return out


def refsol(d: dict) -> ref.Solution:
    return ref.Solution(d["H"], d["M"], d["c"], d["regime"], d["branch"], d["cost"], mp=d["mp"],
                        ang=d["nhalf"] * math.pi + d["r"], scale=d["scale"], flip=(d["sv"], d["sr"]))


def end_error(d: dict, tgt) -> float:
    e = ref.path(refsol(d), [1.0])
    return max(abs(e["X"][0] - tgt[0]), abs(e["Y"][0] - tgt[1]),
               abs(math.remainder(e["theta"][0] - tgt[2], 2 * math.pi)))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=15)
    ap.add_argument("--json", type=Path)
    a = ap.parse_args(argv)
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover
        def tqdm(x, **_k):
            return x
    builds = {"double": Se2(DOUBLE), "float": Se2(FLOAT), "soft": Se2(SOFT)}
    tg = targets(a.n, a.seed)
    stats = {b: dict(ok=0, fail=0, end_max=0.0, cost_rel_max=0.0, cost_worse=0, cost_worse5=0, t=0.0,
                     rel_end_max=0.0, fails=[]) for b in builds}
    ref_t = 0.0
    ref_found = 0
    n_roots = []
    for X, Y, th in tqdm(tg, desc="se2 targets"):
        t0 = time.perf_counter()
        sols = ref.plan_free(X, Y, th, n_grid=300)
        ref_t += time.perf_counter() - t0
        if not sols:
            continue
        ref_found += 1
        n_roots.append(len(sols))
        for name, b in builds.items():
            s = stats[name]
            t0 = time.perf_counter()
            r = b.plan(X, Y, th)
            s["t"] += time.perf_counter() - t0
            if r["status"] != "GS_OK":
                s["fail"] += 1
                s["fails"].append([X, Y, th, r["status"]])
                continue
            s["ok"] += 1
            d = r["seg"][0]
            err = end_error(d, (X, Y, th))
            s["end_max"] = max(s["end_max"], err)
            s["rel_end_max"] = max(s["rel_end_max"], err / max(1.0, abs(X), abs(Y)))
            best = [x for x in sols if name == "double" or x.mp >= FLOAT_MP_MIN]
            if best:
                rel = (d["cost"] - best[0].cost) / best[0].cost
                s["cost_rel_max"] = max(s["cost_rel_max"], rel)
                if rel > 1e-6:
                    s["cost_worse"] += 1
                if rel > 1e-5:
                    s["cost_worse5"] += 1
    # obstacle case of the thesis
    ob = [(0.66, 1.52, 0.3)]
    obst = {}
    for name in ("double", "float"):
        b = builds[name]
        t0 = time.perf_counter()
        r = b.plan(1.0, 3.0, math.pi / 3, 1.0, ob)
        dt = time.perf_counter() - t0
        t = np.linspace(0, 1, 4001)
        p1 = ref.path(refsol(r["seg"][0]), t)
        if r["n_seg"] == 2:
            p2 = ref.path(refsol(r["seg"][1]), t)
            wx, wy, wt = r["waypoint"]
            Xs = np.r_[p1["X"], wx + math.cos(wt) * p2["X"] - math.sin(wt) * p2["Y"]]
            Ys = np.r_[p1["Y"], wy + math.sin(wt) * p2["X"] + math.cos(wt) * p2["Y"]]
            th_end = wt + p2["theta"][-1]
        else:
            Xs, Ys, th_end = p1["X"], p1["Y"], p1["theta"][-1]
        obst[name] = dict(status=r["status"], n_seg=r["n_seg"], cost=r["cost"], collision_free=r["collision_free"],
                          clearance_ref_m=ref.path_clearance(Xs, Ys, ob),
                          heading_error_rad=abs(math.remainder(th_end - math.pi / 3, 2 * math.pi)),
                          end_error_m=max(abs(Xs[-1] - 1.0), abs(Ys[-1] - 3.0)), work_used=r["work_used"],
                          host_ms=dt * 1e3)
    res = dict(n_targets=len(tg), reference_found=ref_found, roots_per_target_mean=float(np.mean(n_roots)),
               reference_ms_per_plan=ref_t / len(tg) * 1e3, builds={}, obstacle_case=obst)
    for name, s in stats.items():
        res["builds"][name] = dict(success=s["ok"], failed=s["fail"],
                                   success_rate=s["ok"] / max(1, ref_found),
                                   endpoint_error_max=s["end_max"], endpoint_error_rel_max=s["rel_end_max"],
                                   cost_rel_excess_max=s["cost_rel_max"], cost_worse_than_1e6=s["cost_worse"],
                                   cost_worse_than_1e5=s["cost_worse5"], failures=s["fails"],
                                   host_ms_per_plan=s["t"] / max(1, ref_found) * 1e3)
    print(json.dumps(res, indent=2))
    if a.json:
        a.json.write_text(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Benchmark of the SE(2) planner (issue 15): 1000 seeded reachable targets, C (double,
float, soft) against the reference search, plus the thesis's obstacle case.

Targets are endpoints of random thesis-family motions (H ~ e^U(-1, 2.5), m ~ U(0.05, 2.5),
c ~ e^U(-3, 0.5), random quadrant), so every one is reachable. For each target:
- the reference (pyharness.reference.se2.plan_free, scipy brentq on a 300-cell grid per
  branch, k_max = 12 as the C's GS_SE2_BRANCH_MAX) gives all solutions and the least cost;
- each C build plans it (gs_se2 planner, one-shot); its solution is evaluated by the
  reference (double, exact m') for the endpoint error, and its cost compared with the
  reference's best (float: the best among roots with m' >= e^-20.5, the float scan range).
Cost conditioning (float): kappa_1 = sum |d ln J / d ln x| over x = X, Y, theta of the
reference's best root, and the relative change of that optimum when the target is rounded to
float32 (what the float planner is given: its own exact optimum). A float cost that misses
1e-6 on a target whose float32 rounding alone moves the optimum by more than 1e-6 cannot be
met by any float32-input planner; the float cost is also compared with the optimum of its
float32 target, in units of kappa_1 u (u = 2^-24).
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

from scipy.optimize import brentq  # noqa: E402

from pyharness.flight import DOUBLE, FLOAT, SOFT, Se2  # noqa: E402
from pyharness.reference import se2 as ref  # noqa: E402

FLOAT_MP_MIN = math.exp(-20.5)
U32 = 2.0 ** -24


def _branch_f(X, Y, th, regime, branch):
    """f(z) of one branch of the reference's search (as in ref.plan_free) and the solution at z."""
    Xr, Yr, thr, sv, sr = ref._quadrant(X, Y, th)
    R = Xr / Yr
    if regime == "circulating":
        Th = thr % (2 * math.pi) + 2 * math.pi * branch

        def f(z):
            return ref.free_ratio("circulating", math.exp(-z), Th) - R

        def sol(z):
            mp = math.exp(-z)
            sn, cn = math.sin(Th), math.cos(Th)
            dn = math.sqrt(cn * cn + mp * sn * sn)
            return ref.solution_from("circulating", mp, Th, Xr * (1.0 + dn) / ((1.0 - mp) * sn * sn), branch, (sv, sr))
        return f, sol
    thw = float(ref._wrap(thr))
    c2 = 1.0 - math.sin(thw) ** 2

    def f(z):
        mp = c2 * math.exp(-z)
        return ref.free_ratio("oscillating", mp, ref._osc_psi1(1.0 - mp, thw, branch)) - R

    def sol(z):
        mp = c2 * math.exp(-z)
        ps = ref._osc_psi1(1.0 - mp, thw, branch)
        return ref.solution_from("oscillating", mp, ps, Xr / (math.sqrt(1.0 - mp) * (1.0 - math.cos(ps))), branch, (sv, sr))
    return f, sol


def branch_cost(X, Y, th, regime, branch, z0):
    """Cost of the root of one branch nearest z0 (bracket grown about z0, brentq); nan if none."""
    f, sol = _branch_f(X, Y, th, regime, branch)
    f0 = f(z0)
    if f0 == 0.0:
        return sol(z0).cost
    for k in range(60):
        d = 1e-9 * max(z0, 1e-9) * 2.0 ** k
        for a, b in ((z0 - d, z0), (z0, z0 + d)):
            if a <= 0.0:
                continue
            fa, fb = f(a), f(b)
            if np.isfinite(fa) and np.isfinite(fb) and fa * fb <= 0.0:
                return sol(brentq(f, a, b, xtol=1e-300, rtol=1e-15, maxiter=300)).cost
    return float("nan")


def cost_conditioning(X, Y, th, s):
    """kappa_1 = sum |d ln J / d ln x| over x = X, Y, theta of the reference's best root s (one
    branch, root followed by brentq; relative steps 1e-6) and the relative cost change when the
    target is rounded to float32 (what the float planner is given)."""
    z0 = -math.log(s.mp) if s.regime == "circulating" else \
        -math.log(s.mp / (1.0 - math.sin(float(ref._wrap(ref._quadrant(X, Y, th)[2]))) ** 2))
    J0 = branch_cost(X, Y, th, s.regime, s.branch, z0)
    kap = 0.0
    for i in range(3):
        p = [X, Y, th]
        h = 1e-6 * abs(p[i])
        p[i] += h
        J = branch_cost(*p, s.regime, s.branch, z0)
        kap += abs((J - J0) / J0) / 1e-6
    p32 = [float(np.float32(v)) for v in (X, Y, th)]
    d_in = (branch_cost(*p32, s.regime, s.branch, z0) - J0) / J0
    return kap, d_in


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
                     rel_end_max=0.0, fails=[], work=[], input_limited=0, rel32=[], kappa_units=[],
                     worse_rows=[]) for b in builds}
    kappas = []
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
        cond = None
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
            s["work"].append(r["work_used"])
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
                if name != "double":
                    if cond is None:
                        cond = cost_conditioning(X, Y, th, best[0])
                        kappas.append(cond[0])
                    kap, d_in = cond
                    rel32 = (d["cost"] - best[0].cost * (1.0 + d_in)) / (best[0].cost * (1.0 + d_in))
                    s["rel32"].append(rel32)
                    s["kappa_units"].append(abs(rel32) / max(kap * U32, 1e-300))
                    if rel > 1e-6:
                        s["worse_rows"].append(dict(target=[X, Y, th], cost_rel_excess=rel, kappa_1=kap,
                                                    input_rounding_shift=d_in, cost_rel_vs_f32_target=rel32))
                        if abs(d_in) > 1e-6:
                            s["input_limited"] += 1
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
    kap = np.array(kappas) if kappas else np.zeros(1)
    res["float_cost_conditioning"] = dict(
        targets=len(kappas), kappa_1_median=float(np.median(kap)), kappa_1_max=float(kap.max()),
        kappa_u_above_1e6=int((kap * U32 > 1e-6).sum()))
    for name, s in stats.items():
        r32 = np.abs(np.array(s["rel32"])) if s["rel32"] else np.zeros(1)
        ku = np.array(s["kappa_units"]) if s["kappa_units"] else np.zeros(1)
        wk = np.array(s["work"]) if s["work"] else np.zeros(1)
        res["builds"][name] = dict(success=s["ok"], failed=s["fail"],
                                   success_rate=s["ok"] / max(1, ref_found),
                                   endpoint_error_max=s["end_max"], endpoint_error_rel_max=s["rel_end_max"],
                                   cost_rel_excess_max=s["cost_rel_max"], cost_worse_than_1e6=s["cost_worse"],
                                   cost_worse_than_1e5=s["cost_worse5"], failures=s["fails"],
                                   host_ms_per_plan=s["t"] / max(1, ref_found) * 1e3,
                                   work_units_mean=float(wk.mean()), work_units_max=int(wk.max()))
        if name != "double":
            res["builds"][name].update(
                cost_misses_input_limited=s["input_limited"],
                cost_rel_vs_f32_target_max=float(r32.max()),
                cost_vs_f32_target_worse_than_1e6=int((r32 > 1e-6).sum()),
                cost_error_in_kappa_u_max=float(ku.max()),
                cost_error_in_kappa_u_p99=float(np.percentile(ku, 99)),
                cost_misses=s["worse_rows"])
    print(json.dumps(res, indent=2))
    if a.json:
        a.json.write_text(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""`geoslew se2 plan|reach`: the Chapter 3 wheeled robot on SE(2) (issue 15).

plan  --to X Y THETA [--T 1] [--c C | --c free] [--obstacle X Y R ...] [--json] [--plot DIR]
      --c free (default): the thesis's family (force along +Y, start heading +X, v(0) = 0),
      (H, M, c) unknown: the C planner (float32 flight build; --double for the double build),
      one root per winding branch, least cost J = H, obstacles by another branch or a
      two-segment plan through a waypoint (each segment T/2, heading kept exact).
      --c C: the weight is fixed and the whole Pontryagin family is searched (the force
      direction is free, so v(0) need not be 0): the C planner's Newton shooting on the initial
      costate (λ1, λ2, λ3) from seeded starts, closed-form forward model; least cost J = H.
      In float, roots close to the separatrix (1 - m below ~1e-3) are lost to cancellation in
      the costate form: use --double there.
reach --theta TH [--plot DIR]: the reachable directions X/Y of the thesis family at final
      heading TH (per circulating branch, the C's gs_se2_reach_ratio), and with --plot a map
      of the least cost over a grid of targets planned by the C planner.

Exit 3 when no plan is found (with --json: {"status": "no_feasible_plan", "plan_status": the C
status}); bad input exit 2 (one line on stderr).

JSON (pyharness/schemas/se2_plan.schema.json, se2_reach.schema.json): the style of
commands/common.py, except that `se2 plan` keeps the keys issue 15 specifies (H, M, c, branch,
cost, collision_free, samples of t, X, Y, theta, v, omega: common.ISSUE_KEYS); float-build
values at float32 precision.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from pyharness.commands.common import UsageError, c_status_name, emit_json, finite_float
from pyharness.flight import DOUBLE, FLOAT, Se2
from pyharness.reference import se2 as ref  # table 3, reach notes

EXIT_NO_PLAN = 3
N_SAMPLES = 101


def register(sub: Any) -> None:
    p = sub.add_parser("se2", help="SE(2) wheeled robot of Chapter 3: plan to a pose, reachable sets")
    kinds = p.add_subparsers(dest="kind", required=True, parser_class=type(p))
    pl = kinds.add_parser("plan", help="least-cost optimal motion to (X, Y, theta) at T")
    pl.add_argument("--to", type=finite_float, nargs=3, required=True, metavar=("X", "Y", "THETA"),
                    help="target position [m] and heading [rad]")
    pl.add_argument("--T", type=finite_float, default=1.0, help="duration [s] (default 1)")
    pl.add_argument("--c", default="free", help="weight of omega^2 in the cost, or 'free' (default)")
    pl.add_argument("--obstacle", type=finite_float, nargs=3, action="append", default=[], metavar=("X", "Y", "R"),
                    help="circle obstacle (repeatable)")
    pl.add_argument("--samples", type=int, default=N_SAMPLES, help="samples in the output (default 101)")
    pl.add_argument("--double", action="store_true", help="use the double-precision C build")
    pl.add_argument("--json", action="store_true", help="machine-readable output")
    pl.add_argument("--plot", metavar="DIR", help="write a PNG of the path, obstacles and velocities")
    pl.set_defaults(func=run_plan)
    rc = kinds.add_parser("reach", help="reachable set of the thesis family for a final heading")
    rc.add_argument("--theta", type=finite_float, required=True, help="final heading [rad]")
    rc.add_argument("--branches", type=int, default=3, help="circulating branches to list (default 3)")
    rc.add_argument("--json", action="store_true")
    rc.add_argument("--plot", metavar="DIR", help="write a PNG of the reachable set and least-cost map")
    rc.add_argument("--grid", type=int, default=61, help="targets per axis of the least-cost map (default 61)")
    rc.set_defaults(func=run_reach)


def _weight(text: str) -> float | None:
    if text == "free":
        return None
    try:
        c = float(text)
    except ValueError:
        raise UsageError(f"--c: {text!r} is neither a number nor 'free'") from None
    if not math.isfinite(c) or c <= 0.0:
        raise UsageError(f"--c: weight {text} must be a positive finite number (or 'free')")
    return c


def _samples_from_motion(paths: list[tuple[dict, float, tuple]], T: float, n: int) -> list[dict]:
    """Rows t, X, Y, theta, v, omega over segments (path arrays, duration, frame)."""
    rows = []
    t0 = 0.0
    for k, (p, Tk, (wx, wy, wt)) in enumerate(paths):
        cs, sn = math.cos(wt), math.sin(wt)
        m = len(p["X"])
        for i in range(m):
            if k > 0 and i == 0:
                continue
            tau = Tk * i / (m - 1)
            rows.append(dict(t=t0 + tau, X=wx + cs * p["X"][i] - sn * p["Y"][i], Y=wy + sn * p["X"][i] + cs * p["Y"][i],
                             theta=wt + p["theta"][i], v=p["v"][i], omega=p["omega"][i]))
        t0 += Tk
    return rows


def run_plan(args: argparse.Namespace) -> int:
    X, Y, th = args.to
    if args.T <= 0.0 or args.T > 1e6:
        raise UsageError(f"--T: duration {args.T} s must be in (0, 1e6]")
    if not 2 <= args.samples <= 100000:
        raise UsageError(f"--samples: {args.samples} must be between 2 and 100000")
    c = _weight(args.c)
    for ox, oy, r in args.obstacle:
        if r <= 0.0:
            raise UsageError(f"--obstacle: radius {r} must be positive")
        if math.hypot(ox, oy) <= r:
            raise UsageError(f"--obstacle: the circle at ({ox}, {oy}) of radius {r} covers the start")
        if math.hypot(X - ox, Y - oy) <= r:
            raise UsageError(f"--obstacle: the circle at ({ox}, {oy}) of radius {r} covers the target")
    if len(args.obstacle) > 8:
        raise UsageError("--obstacle: at most 8 obstacles")
    b = Se2(DOUBLE if args.double else FLOAT)
    n = args.samples
    if c is None:
        out, paths = _plan_free(b, X, Y, th, args.T, args.obstacle, n)
    else:
        out, paths = _plan_fixed(b, X, Y, th, args.T, c, args.obstacle, n)
    if out is None:
        why, status = paths
        print(f"geoslew: no feasible plan: {why}", file=sys.stderr)
        if args.json:
            emit_json("se2 plan", {"status": "no_feasible_plan", "plan_status": status})
        return EXIT_NO_PLAN
    out["samples"] = _samples_from_motion(paths, args.T, n)
    if args.plot:
        base = None
        if args.obstacle:   # the least-cost path without the obstacles, for comparison
            o2, p2 = (_plan_free(b, X, Y, th, args.T, [], n) if c is None
                      else _plan_fixed(b, X, Y, th, args.T, c, [], n))
            if o2 is not None:
                base = _samples_from_motion(p2, args.T, n)
        out["plot"] = str(_plot_plan(Path(args.plot), out, args.obstacle, (X, Y, th), base))
    if args.json:
        emit_json("se2 plan", out, float32=not args.double)  # float build: float32 precision
    else:
        _print_plan(out)
    return 0


def _plan_free(b: Se2, X, Y, th, T, obstacles, n):
    r = b.plan(X, Y, th, T, [tuple(o) for o in obstacles])
    if r["status"] != "GS_OK":
        why = {"GS_ERR_NO_FEASIBLE_PLAN": "no exact solution of the thesis family reaches this pose "
               "(for theta = pi/2 only X/Y < 2/pi is reachable; see `geoslew se2 reach`)"
               + (" without touching an obstacle" if obstacles else "")}.get(r["status"], r["status"])
        return None, (f"{why} [{r['status']}]", r["status"])
    segs = r["seg"]
    paths = []
    if r["n_seg"] == 1:
        frames = [(0.0, 0.0, 0.0)]
        Ts = [T]
    else:
        frames = [(0.0, 0.0, 0.0), tuple(r["waypoint"])]
        Ts = [T / 2, T / 2]
    counts = [n] if len(segs) == 1 else [(n + 1) // 2, n - (n + 1) // 2 + 1]   # joint sample shared
    for s, Tk, fr, m in zip(segs, Ts, frames, counts):
        m = max(2, m)
        paths.append((b.sol_path(s, np.linspace(0, Tk, m), Tk), Tk, fr))
    end = paths[-1][0]
    fr = frames[-1]
    th_end = fr[2] + end["theta"][-1]
    out = {"status": "ok", "plan_status": c_status_name(0), "family": "thesis (c free)",
           "H": segs[0]["H"], "M": segs[0]["M"], "c": segs[0]["c"], "branch": segs[0]["branch"],
           "regime": segs[0]["regime"], "cost": r["cost"], "collision_free": r["collision_free"],
           "n_found": r["n_found"], "n_segments": r["n_seg"],
           "segments": [dict(H=s["H"], M=s["M"], c=s["c"], branch=s["branch"], regime=s["regime"], cost=s["cost"],
                             one_minus_m=s["mp"], duration_s=Tk) for s, Tk in zip(segs, Ts)],
           "waypoint": r["waypoint"] if r["n_seg"] == 2 else None,
           "clearance_m": r["clearance"] if obstacles else None,
           "heading_error_rad": abs(math.remainder(th_end - th, 2 * math.pi)),
           "end_error_m": r["end_err"], "work_units": r["work_used"],
           "build": "double" if b.b is DOUBLE else "float"}
    return out, paths


def _plan_fixed(b: Se2, X, Y, th, T, c, obstacles, n, starts=0):
    r = b.plan(X, Y, th, T, [tuple(o) for o in obstacles], c=c)
    if r["status"] != "GS_OK":
        why = {"GS_ERR_NO_FEASIBLE_PLAN": f"no extremal with c = {c} found by the Newton shooting"
               + (" that clears the obstacles" if obstacles else "")}.get(r["status"], r["status"])
        return None, (f"{why} [{r['status']}]", r["status"])
    s = r["seg"][0]
    p = b.sol_path(s, np.linspace(0, T, n), T)
    out = {"status": "ok", "plan_status": c_status_name(0), "family": "whole Pontryagin family (c fixed)",
           "H": s["H"], "M": s["M"], "c": c, "branch": s["branch"], "regime": s["regime"],
           "cost": r["cost"], "collision_free": r["collision_free"], "n_found": r["n_found"], "n_segments": 1,
           "l0": s["l0"], "v0_m_s": s["l0"][0] / T,
           "clearance_m": r["clearance"] if obstacles else None,
           "heading_error_rad": abs(math.remainder(p["theta"][-1] - th, 2 * math.pi)),
           "end_error_m": r["end_err"], "work_units": r["work_used"],
           "search": "C Newton shooting on the initial costate from GS_SE2_FIXED_SEEDS seeds",
           "build": "double" if b.b is DOUBLE else "float"}
    return out, [(p, T, (0.0, 0.0, 0.0))]


def _print_plan(out: dict) -> None:
    print(f"SE(2) plan ({out['family']}, {out['build']} build): {out['status']}")
    for k in ("H", "M", "c", "branch", "regime", "cost", "collision_free", "n_found", "n_segments", "waypoint",
              "clearance_m", "heading_error_rad", "end_error_m"):
        v = out.get(k)
        if v is None:
            continue
        print(f"  {k:<18} {v:.9g}" if isinstance(v, float) else f"  {k:<18} {v}")
    if out["n_segments"] == 2:
        for i, s in enumerate(out["segments"], 1):
            print(f"  segment {i}: H {s['H']:.6g}  M {s['M']:.6g}  c {s['c']:.6g}  {s['regime']} branch {s['branch']}")
    print(f"  {'t_s':>8} {'X_m':>10} {'Y_m':>10} {'theta_rad':>10} {'v_m_s':>10} {'omega_rad_s':>12}")
    rows = out["samples"]
    for r in rows[:: max(1, len(rows) // 10)] + ([rows[-1]] if (len(rows) - 1) % max(1, len(rows) // 10) else []):
        print(f"  {r['t']:8.4f} {r['X']:10.5f} {r['Y']:10.5f} {r['theta']:10.5f} {r['v']:10.5f} {r['omega']:12.5f}")


def _plot_plan(d: Path, out: dict, obstacles, tgt, base=None) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    d.mkdir(parents=True, exist_ok=True)
    s = out["samples"]
    t = np.array([r["t"] for r in s]); X = np.array([r["X"] for r in s]); Y = np.array([r["Y"] for r in s])
    th = np.array([r["theta"] for r in s])
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(11, 5), gridspec_kw=dict(width_ratios=[1.2, 1]))
    if base is not None:
        a0.plot([r["X"] for r in base], [r["Y"] for r in base], "--", color="0.5", lw=1.2,
                label="least-cost path ignoring obstacles")
    a0.plot(X, Y, "b-", lw=2, label=f"path (cost {out['cost']:.4g})")
    k = np.linspace(0, len(X) - 1, 14).astype(int)
    span = max(np.ptp(X), np.ptp(Y), 1e-3)
    a0.quiver(X[k], Y[k], np.cos(th[k]), np.sin(th[k]), color="0.2", angles="xy", scale_units="xy",
              scale=8.0 / span, width=0.005, label="heading")
    for ox, oy, r in obstacles:
        a0.add_patch(plt.Circle((ox, oy), r, color="r", alpha=0.35))
    if out.get("waypoint"):
        a0.plot(out["waypoint"][0], out["waypoint"][1], "ks", label="waypoint")
    a0.plot(0, 0, "go", label="start")
    a0.plot(tgt[0], tgt[1], "k*", ms=12, label=f"target θ = {tgt[2]:.3g}")
    a0.set_aspect("equal"); a0.grid(alpha=0.3); a0.legend(fontsize=7, loc="lower right", framealpha=0.8)
    a0.set_xlabel("X [m]"); a0.set_ylabel("Y [m]")
    a0.set_title(f"{out['family']}: H {out['H']:.4g}, M {out['M']:.4g}, c {out['c']:.4g}\n"
                 f"{out['regime']} branch {out['branch']}, collision free: {out['collision_free']}", fontsize=9)
    a1.plot(t, [r["v"] for r in s], label="v [m/s]")
    a1.plot(t, [r["omega"] for r in s], label="ω [rad/s]")
    a1.plot(t, th, "--", label="θ [rad]")
    a1.set_xlabel("t [s]"); a1.grid(alpha=0.3); a1.legend(fontsize=8)
    fig.tight_layout()
    path = d / "se2_plan.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def reach_data(theta: float, branches: int, b: Se2 = Se2(DOUBLE)) -> list[dict]:
    rows = []
    for k in range(branches):
        z, r = b.reach_ratio(theta, k, 400)
        rows.append(dict(branch=k, ratio_min=float(r.min()), ratio_max=float(r.max()),
                         one_minus_m_at_max=float(math.exp(-z[int(np.argmax(r))]))))
    return rows


def run_reach(args: argparse.Namespace) -> int:
    if not 5 <= args.grid <= 401:
        raise UsageError(f"--grid: {args.grid} must be between 5 and 401")
    if not 1 <= args.branches <= 9:
        raise UsageError(f"--branches: {args.branches} must be between 1 and 9")
    rows = reach_data(args.theta, args.branches)
    out = {"status": "ok", "theta_rad": args.theta,
           "circulating": rows,
           "note": "a target (X, Y) with X, Y > 0 is reached on branch k when X/Y lies in [ratio_min, ratio_max] "
                   "(the scale sqrt(c/m) is free); other quadrants by v -> -v and the reflection about X; "
                   "oscillating branches (|theta| < pi/2) add more"}
    if args.plot:
        out["plot"] = str(_plot_reach(Path(args.plot), args.theta, args.grid))
    if args.json:
        emit_json("se2 reach", out)  # the double build
        return 0
    print(f"Reachable set of the thesis family at theta = {args.theta:.6g} rad (circulating branches)")
    print(f"  {'branch':>6} {'X/Y min':>12} {'X/Y max':>12}")
    for r in rows:
        print(f"  {r['branch']:>6} {r['ratio_min']:12.6g} {r['ratio_max']:12.6g}")
    if "plot" in out:
        print(f"wrote {out['plot']}")
    return 0


def _plot_reach(d: Path, theta: float, grid: int = 61) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm
    d.mkdir(parents=True, exist_ok=True)
    b = Se2(DOUBLE)
    g = np.linspace(-3.0, 3.0, grid)
    cost = np.full((g.size, g.size), np.nan)
    for i, y in enumerate(g):
        for j, x in enumerate(g):
            if abs(x) < 1e-9 or abs(y) < 1e-9:
                continue
            r = b.plan(float(x), float(y), theta)
            if r["status"] == "GS_OK":
                cost[i, j] = r["cost"]
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(12, 5.2))
    im = a0.pcolormesh(g, g, cost, shading="auto", norm=LogNorm(vmin=np.nanmin(cost), vmax=np.nanmax(cost)), cmap="viridis")
    fig.colorbar(im, ax=a0, label="least cost J = H")
    a0.set_aspect("equal"); a0.set_xlabel("X [m]"); a0.set_ylabel("Y [m]")
    a0.set_title(f"targets reachable at θ = {theta:.3g} rad (white: none), C planner", fontsize=9)
    a0.plot(0, 0, "r^")
    for k in range(4):
        z, r = b.reach_ratio(theta, k, 400)
        a1.plot(np.exp(-z), r, label=f"circulating branch k = {k}")
    a1.set_xscale("log"); a1.set_xlabel("1 - m"); a1.set_ylabel("X / Y at the end")
    a1.set_title("end direction X/Y against the parameter (each value reached at every scale)", fontsize=9)
    if abs(math.remainder(theta - math.pi / 2, 2 * math.pi)) < 1e-12:
        a1.axhline(2 / math.pi, color="k", ls="--", lw=0.8, label="2/π")
    a1.grid(alpha=0.3); a1.legend(fontsize=8)
    fig.tight_layout()
    path = d / "se2_reach.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# --------------------------------------------------------------------------- geoslew table 3
PRINTED = [((0.18, 2.5, math.pi / 2), (37056.3, 25.3, 374.4)),
           ((0.4, 2.0, math.pi / 2), (2.89, 5.78, 0.16)),
           ((1.0, 3.0, math.pi / 3), (6.55, 13.3, 0.46))]
OBSTACLE = (0.66, 1.52, 0.3)


def _collision_interval(p: dict, t: np.ndarray, ob) -> tuple[float, float] | None:
    d = np.hypot(p["X"] - ob[0], p["Y"] - ob[1]) - ob[2]
    inside = np.nonzero(d < 0.0)[0]
    if inside.size == 0:
        return None
    return float(t[inside[0]]), float(t[inside[-1]])


def table3() -> tuple[str, list[str], list[list]]:
    """Rows of `geoslew table 3` (all cells pre-formatted strings)."""
    b = Se2(DOUBLE)
    header = ["case", "target [X, Y, theta]", "thesis H, M, c", "thesis miss pos m / heading rad",
              "ours H, M, c (exact)", "ours branch", "ours end error", "roots"]
    rows = []
    for (tgt, (H, M, c)) in PRINTED:
        e = ref.motion(H, M, c, [1.0])
        miss_p = math.hypot(e["X"][0] - tgt[0], e["Y"][0] - tgt[1])
        miss_h = abs(math.remainder(e["theta"][0] - tgt[2], 2 * math.pi))
        turns = round((e["theta"][0] - tgt[2]) / (2 * math.pi))
        r = b.plan(*tgt)
        s = r["seg"][0]
        rows.append([f"[{tgt[0]:g}, {tgt[1]:g}]", f"[{tgt[0]:g}, {tgt[1]:g}, {tgt[2]:.4f}]", f"{H:g}, {M:g}, {c:g}",
                     f"{miss_p:.2e} / {miss_h:.2e}" + (f" (+{turns} turns)" if turns else ""),
                     f"{s['H']:.5g}, {s['M']:.5g}, {s['c']:.5g}", f"{s['regime'][:4]} {s['branch']}",
                     f"{r['end_err']:.1e}", str(r["n_found"])])
    # obstacle case: the exact path, the thesis's increment method (docs/derivations.md §10), ours
    tgt = PRINTED[2][0]
    free = b.plan(*tgt)
    t = np.linspace(0.0, 1.0, 20001)
    p = b.sol_path(free["seg"][0], t, 1.0)
    iv = _collision_interval(p, t, OBSTACLE)
    r = b.plan(*tgt, 1.0, [OBSTACLE])
    tt = np.linspace(0.0, 0.5, 4001)
    p1 = b.sol_path(r["seg"][0], tt, 0.5)
    heading_err = 0.0
    if r["n_seg"] == 2:
        p2 = b.sol_path(r["seg"][1], tt, 0.5)
        wx, wy, wt = r["waypoint"]
        X = np.r_[p1["X"], wx + math.cos(wt) * p2["X"] - math.sin(wt) * p2["Y"]]
        Y = np.r_[p1["Y"], wy + math.sin(wt) * p2["X"] + math.cos(wt) * p2["Y"]]
        heading_err = abs(math.remainder(wt + p2["theta"][-1] - tgt[2], 2 * math.pi))
    else:
        X, Y = p1["X"], p1["Y"]
    clr = ref.path_clearance(X, Y, [OBSTACLE])
    rows.append(["obstacle r 0.3 at [0.66, 1.52]", "[1, 3, 1.0472]", "exact path collides at t = 0.56 s",
                 "increment method: clear, heading 41.9 deg vs 60 (0.317 rad miss)",
                 f"exact path inside for t in [{iv[0]:.2f}, {iv[1]:.2f}] s" if iv else "exact path clear",
                 f"{r['n_seg']} segment(s), cost {r['cost']:.4g}",
                 f"heading {heading_err:.1e} rad, clearance {clr:.3f} m",
                 "collision free" if r["collision_free"] and clr > 0 else "COLLIDES"])
    title = ("Table 3 (Chapter 3, SE(2) robot, T = 1 s): printed parameters of Section 3.4.1 evaluated exactly "
             "beside the C planner's (double); obstacle case")
    return title, header, rows

"""`geoslew campaign`: dispersed Monte Carlo campaign on dask.distributed.

    geoslew campaign --vehicle nanosat_A --controller natural qf --n 1000 [--seed S]
        [--workers N] [--scheduler tcp://HOST:8786] [--classes nominal ...] [--out DIR] [--json]

A LocalCluster over the machine's cores by default (`--workers N` processes), or an
existing cluster through `--scheduler`. Per-run rows go to DIR/runs.parquet, the summary to
DIR/summary.json, PNG plots to DIR. `--json` prints the summary and the rows (`runs`).
"""

from __future__ import annotations

from typing import Any

from pyharness.commands.common import UsageError, emit_json
from pyharness.dispersions import CLASSES
from pyharness.vehicles import VEHICLE_NAMES

CONTROLLERS = ("natural", "qf", "spin")


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise UsageError(f"expected a positive integer, got {text!r}") from None
    if v < 1:
        raise UsageError(f"expected a positive integer, got {text!r}")
    return v


def register(sub: Any) -> None:
    p = sub.add_parser("campaign", help="dispersed Monte Carlo campaign of closed-loop runs on dask.distributed")
    p.add_argument("--vehicle", default="nanosat_A", help="vehicle (nanosat_A, nanosat_B)")
    p.add_argument("--controller", nargs="+", default=["natural", "qf"], help="natural, qf and/or spin")
    p.add_argument("--n", type=str, default="100", help="runs per class and controller")
    p.add_argument("--seed", type=str, default="1", help="campaign seed (rows depend on it only)")
    p.add_argument("--workers", type=str, help="LocalCluster worker processes (default: the machine's cores)")
    p.add_argument("--scheduler", help="address of an existing dask scheduler, e.g. tcp://127.0.0.1:8786")
    p.add_argument("--classes", nargs="+", default=["nominal"], help=f"dispersion classes: {', '.join(CLASSES)}")
    p.add_argument("--out", metavar="DIR", help="write runs.parquet, summary.json and PNG plots to DIR")
    p.add_argument("--json", action="store_true", help="print the summary and the per-run rows as JSON")
    p.set_defaults(func=run)


def run(args: Any) -> int:
    from pyharness import campaign as cp

    if args.vehicle not in VEHICLE_NAMES or not args.vehicle.startswith("nanosat"):
        raise UsageError(f"--vehicle: {args.vehicle!r} is not a campaign vehicle (nanosat_A, nanosat_B)")
    for c in args.controller:
        if c not in CONTROLLERS:
            raise UsageError(f"--controller: {c!r} is not one of {', '.join(CONTROLLERS)}")
    for k in args.classes:
        if k not in CLASSES:
            raise UsageError(f"--classes: {k!r} is not one of {', '.join(CLASSES)}")
    n = _positive_int(args.n)
    try:
        seed = int(args.seed)
    except ValueError:
        raise UsageError(f"--seed: expected an integer, got {args.seed!r}") from None
    if seed < 0:
        raise UsageError(f"--seed: expected a non-negative integer, got {seed}")
    workers = _positive_int(args.workers) if args.workers is not None else None
    if args.scheduler and workers is not None:
        raise UsageError("--workers and --scheduler exclude each other (the cluster's workers are used)")
    tasks = cp.tasks_for(args.vehicle, args.controller, args.classes, n, seed)
    try:
        res = cp.run_campaign(tasks, workers=workers, scheduler=args.scheduler, progress=not args.json)
    except OSError as exc:
        raise UsageError(f"--scheduler: cannot reach {args.scheduler}: {exc}") from None
    summary = cp.summarise(res.rows)
    summary.update(vehicle=args.vehicle, controllers=list(args.controller), classes=list(args.classes),
                   n_per_class=n, seed=seed)
    timing = {"wall_s": res.wall_s, "workers": res.workers, "simulated_s": res.simulated_s,
              "realtime_factor_per_worker": res.realtime_factor_per_worker}
    files = cp.write_outputs(res.rows, {**summary, "timing": timing}, args.out) if args.out else []
    if args.json:
        emit_json({"command": "campaign", "schema_version": 1, "status": "ok", "summary": summary,
                   "timing": timing, "files": files, "runs": res.rows})
        return 0
    print(f"campaign {args.vehicle}: {len(res.rows)} runs on {res.workers} workers in {res.wall_s:.1f} s "
          f"({res.realtime_factor_per_worker:.0f}x real time per worker)")
    print(f"{'class':>14s} {'controller':>10s} {'runs':>5s} {'in spec':>8s} {'IN p50':>9s} {'IN p95':>9s} "
          f"{'worst dq':>9s} {'fallbacks':>20s} {'nonfinite':>9s} {'diverged':>8s}")
    for k, per in summary["by_class"].items():
        for c, s in per.items():
            if not isinstance(s, dict):
                continue
            fb = ",".join(f"{a}:{b}" for a, b in sorted(s["fallbacks"].items()))
            print(f"{k:>14s} {c:>10s} {s['runs']:5d} {s['in_spec_fraction']:8.3f} "
                  f"{s['in_nms_percentiles']['p50'] or float('nan'):9.5f} {s['in_nms_percentiles']['p95'] or float('nan'):9.5f} "
                  f"{s['worst_final_q_error']:9.2e} {fb:>20s} {s['nonfinite_command_runs']:9d} {s['diverged_runs']:8d}")
        if "natural_over_qf_median_in" in per:
            print(f"{k:>14s} natural/QF median IN: {per['natural_over_qf_median_in']:.3f}")
    for f in files:
        print(f"wrote {f}")
    return 0

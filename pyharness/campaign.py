"""Dispersed Monte Carlo campaign on dask.distributed (issue 11, `geoslew campaign`).

A campaign is (vehicle, controllers, classes, n, seed). Run i of class c draws its
manoeuvre and dispersion from `pyharness.dispersions.draw(c, vehicle, seed, i)`, which
depends only on (seed, class, i): the rows are the same whatever the number of workers or
the order in which they finish (rows are sorted by class, controller and index). Every
controller flies the same manoeuvres and dispersions, so their IN can be compared run by
run. Rows carry no wall-clock fields; the timing of the campaign is reported separately.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Iterable

import numpy as np

from pyharness.dispersions import CLASSES, draw

#: A diverging attitude: the final rate above this [rad/s] (the wheels alone cannot stop it
#: within the run) or a non-finite state.
DIVERGED_RATE_RAD_S = 0.5


def run_one(vehicle: str, controller: str, cls: str, seed: int, index: int) -> dict[str, Any]:
    """One dispersed run: a row of snake_case scalars (units in the names)."""
    from pyharness import closed_loop as cl
    from pyharness.vehicles import load_vehicle

    v = load_vehicle(vehicle)
    q0, qf, T, d = draw(cls, v, seed, index)
    row: dict[str, Any] = {"vehicle": vehicle, "controller": controller, "class": cls, "index": index,
                           "seed": seed, "T_s": T, "q0": [float(x) for x in q0], "qf": [float(x) for x in qf]}
    row.update(d.summary())
    try:
        r = cl.run(cl.custom(vehicle, q0, qf, T), controller, dispersion=d, keep_record=False)
    except Exception as exc:  # a failed run is a row, not a lost campaign
        row.update(status="error", error=f"{type(exc).__name__}: {exc}", meets_constraints=False,
                   in_nms=float("nan"), motor_in_nms=float("nan"), final_q_error_max=float("nan"),
                   final_angle_error_rad=float("nan"), final_rate_rad_s=float("nan"), max_torque_nm=float("nan"),
                   peak_rate_rad_s=float("nan"), fallback="error", plan_status="error", fsw_faults=0,
                   missed_cycles=0, nonfinite_commands=0, diverged=True)
        return row
    finite = all(math.isfinite(x) for x in (r.final_q_error_max, r.final_rate_rad_s, r.accumulated_torque_Nms))
    row.update(
        status=r.status, error="", meets_constraints=bool(r.meets_constraints), in_nms=r.accumulated_torque_Nms,
        motor_in_nms=r.accumulated_motor_torque_Nms, final_q_error_max=r.final_q_error_max,
        final_angle_error_rad=r.final_angle_error_rad, final_rate_rad_s=r.final_rate_rad_s,
        max_torque_nm=r.max_torque_Nm, peak_rate_rad_s=r.peak_rate_rad_s, fallback=r.fallback,
        plan_status=_status_name(r.plan_status), fsw_faults=int(r.fsw_faults), missed_cycles=int(r.missed_cycles),
        nonfinite_commands=int(r.nonfinite_commands),
        diverged=bool(not finite or r.peak_rate_rad_s > DIVERGED_RATE_RAD_S or r.final_rate_rad_s > DIVERGED_RATE_RAD_S),
    )
    return row


def _status_name(code: int) -> str:
    from pyharness.flight import FLOAT
    try:
        return FLOAT.status_name(int(code))
    except Exception:
        return str(code)


def _run_chunk(tasks: list[tuple]) -> list[dict[str, Any]]:
    return [run_one(*t) for t in tasks]


@dataclass
class CampaignResult:
    rows: list[dict[str, Any]]
    wall_s: float
    workers: int
    simulated_s: float

    @property
    def realtime_factor_per_worker(self) -> float:
        return self.simulated_s / max(self.wall_s, 1e-9) / max(self.workers, 1)


def tasks_for(vehicle: str, controllers: Iterable[str], classes: Iterable[str], n: int, seed: int,
              start: int = 0) -> list[tuple]:
    """Runs start .. start + n - 1 of every class and controller (a run depends on its index only)."""
    return [(vehicle, c, k, seed, i) for k in classes for c in controllers for i in range(start, start + n)]


def run_campaign(tasks: list[tuple], workers: int | None = None, scheduler: str | None = None,
                 progress: bool = True, chunk: int = 2) -> CampaignResult:
    """Run `tasks` on a dask.distributed cluster: a LocalCluster of `workers` single-threaded
    processes (default: the machine's cores), or the existing scheduler at `scheduler`."""
    from dask.distributed import Client, LocalCluster, as_completed
    from tqdm import tqdm
    import os

    cluster = None
    if scheduler:
        client = Client(scheduler, timeout=30)
    else:
        nw = int(workers) if workers else (os.cpu_count() or 1)
        cluster = LocalCluster(n_workers=nw, threads_per_worker=1, processes=True, dashboard_address=None,
                               host="127.0.0.1", silence_logs=50)
        client = Client(cluster)
    try:
        nworkers = max(1, len(client.scheduler_info()["workers"]))
        chunks = [tasks[i:i + chunk] for i in range(0, len(tasks), chunk)]
        t0 = time.perf_counter()
        futures = client.map(_run_chunk, chunks, pure=False)
        rows: list[dict[str, Any]] = []
        with tqdm(total=len(tasks), desc="campaign", unit="run", disable=not progress, leave=False) as bar:
            for fut in as_completed(futures):
                part = fut.result()
                rows.extend(part)
                bar.update(len(part))
        wall = time.perf_counter() - t0
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    rows.sort(key=lambda r: (r["class"], r["controller"], r["index"]))
    return CampaignResult(rows, wall, nworkers, float(sum(r["T_s"] for r in rows)))


def summarise(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """In-spec fraction per controller and class, IN percentiles, worst final errors,
    fallbacks, non-finite commands and divergences; natural/QF median ratio on the same runs."""
    out: dict[str, Any] = {"by_class": {}}
    classes = sorted({r["class"] for r in rows}, key=lambda c: CLASSES.index(c) if c in CLASSES else 99)
    for k in classes:
        per: dict[str, Any] = {}
        for c in sorted({r["controller"] for r in rows if r["class"] == k}):
            rs = [r for r in rows if r["class"] == k and r["controller"] == c]
            ins = np.array([r["in_nms"] for r in rs], dtype=float)
            fin = ins[np.isfinite(ins)]
            fb: dict[str, int] = {}
            for r in rs:
                fb[r["fallback"]] = fb.get(r["fallback"], 0) + 1
            per[c] = {
                "runs": len(rs), "in_spec": int(sum(r["meets_constraints"] for r in rs)),
                "in_spec_fraction": float(np.mean([r["meets_constraints"] for r in rs])) if rs else 0.0,
                "in_nms_percentiles": {f"p{p}": float(np.percentile(fin, p)) if len(fin) else None
                                       for p in (5, 25, 50, 75, 95)},
                "worst_final_q_error": float(np.nanmax([r["final_q_error_max"] for r in rs])) if rs else None,
                "worst_final_rate_rad_s": float(np.nanmax([r["final_rate_rad_s"] for r in rs])) if rs else None,
                "fallbacks": fb,
                "nonfinite_command_runs": int(sum(r["nonfinite_commands"] > 0 for r in rs)),
                "diverged_runs": int(sum(bool(r["diverged"]) for r in rs)),
                "error_runs": int(sum(r["status"] == "error" for r in rs)),
            }
        if "natural" in per and "qf" in per:
            per["natural_over_qf_median_in"] = (per["natural"]["in_nms_percentiles"]["p50"]
                                                / per["qf"]["in_nms_percentiles"]["p50"])
        out["by_class"][k] = per
    out["nonfinite_command_runs"] = int(sum(r["nonfinite_commands"] > 0 for r in rows))
    out["diverged_runs"] = int(sum(bool(r["diverged"]) for r in rows))
    return out


def write_outputs(rows: list[dict[str, Any]], summary: dict[str, Any], out_dir) -> list[str]:
    """runs.parquet (pyarrow), summary.json and the PNG plots in out_dir."""
    import json
    from pathlib import Path

    import pyarrow as pa
    import pyarrow.parquet as pq

    d = Path(out_dir)
    d.mkdir(parents=True, exist_ok=True)
    pq.write_table(pa.Table.from_pylist(rows), d / "runs.parquet")
    (d / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    files = [str(d / "runs.parquet"), str(d / "summary.json")]
    files += _plots(rows, d)
    return files


def _plots(rows: list[dict[str, Any]], d) -> list[str]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []
    ctrls = sorted({r["controller"] for r in rows})
    fig, ax = plt.subplots(figsize=(6, 4))
    vals = [np.array([r["in_nms"] for r in rows if r["controller"] == c and r["class"] == "nominal"], dtype=float)
            for c in ctrls]
    allv = np.concatenate([v[np.isfinite(v)] for v in vals]) if vals else np.array([])
    bins = np.linspace(0.0, float(np.max(allv)) if len(allv) else 1.0, 30)
    for c, v in zip(ctrls, vals):
        ax.hist(v[np.isfinite(v)], bins=bins, alpha=0.6, label=c)
    ax.set_xlabel("IN [N m s]"); ax.set_ylabel("runs"); ax.legend(); ax.set_title("IN, nominal class, same manoeuvres")
    fig.tight_layout(); fig.savefig(d / "in_histogram.png", dpi=100); plt.close(fig)
    files.append(str(d / "in_histogram.png"))

    fig, ax = plt.subplots(figsize=(6, 4))
    for c in ctrls:
        rs = [r for r in rows if r["controller"] == c]
        ax.semilogy([r["T_s"] for r in rs], [max(r["final_q_error_max"], 1e-9) for r in rs], ".", label=c, alpha=0.6)
    ax.axhline(1e-4, color="k", lw=0.8)
    ax.set_xlabel("T [s]"); ax.set_ylabel("max |q_i(T) - q_f,i|"); ax.legend()
    fig.tight_layout(); fig.savefig(d / "final_error_vs_T.png", dpi=100); plt.close(fig)
    files.append(str(d / "final_error_vs_T.png"))

    classes = [k for k in CLASSES if any(r["class"] == k for r in rows)]
    fig, ax = plt.subplots(figsize=(7, 4))
    width = 0.8 / max(len(ctrls), 1)
    for j, c in enumerate(ctrls):
        fr = [np.mean([r["meets_constraints"] for r in rows if r["class"] == k and r["controller"] == c] or [0.0])
              for k in classes]
        ax.bar(np.arange(len(classes)) + j * width, fr, width, label=c)
    ax.set_xticks(np.arange(len(classes)) + 0.4 - width / 2, classes, rotation=30)
    ax.set_ylabel("in-spec fraction"); ax.set_ylim(0, 1.05); ax.legend()
    fig.tight_layout(); fig.savefig(d / "in_spec_by_class.png", dpi=100); plt.close(fig)
    files.append(str(d / "in_spec_by_class.png"))
    return files

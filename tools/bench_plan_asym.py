#!/usr/bin/env python3
"""Asymmetric-body planner benchmark (issue 13): the C planner (plan_asym.h, float32 flight
build) against the brute-force multi-start least-squares reference
(pyharness/reference/plan_asym.py) on seeded spacecraft-B manoeuvres (J of
nanosat_B_asymmetric in thesis_cases.json; the manoeuvre set of tools/bench_plan.py:
uniform random attitudes, T uniform in 50-400 s, |w(0)| <= 0.05 rad/s).

Figures: success rate where the reference finds a root; energy of the C plan relative to
the reference's least energy; the C plan's attitude error at T re-evaluated by the double
closed form; evaluations per plan; host time per plan of each, measured in the same run,
and their ratio. Prints figures and writes JSON; it is not a test.

    python tools/bench_plan_asym.py [--n 1000] [--starts 32] [--seed 2026] [--out out/bench_plan_asym.json]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

from bench_plan import manoeuvres  # noqa: E402

from pyharness.flight import FLOAT, GeoslewError  # noqa: E402
from pyharness.reference import quat  # noqa: E402
from pyharness.reference.asym import AsymMotion  # noqa: E402
from pyharness.reference.plan_asym import asym_roots_multistart  # noqa: E402

W_MAX = 0.05


def spacecraft_b() -> list[float]:
    """Principal inertias of spacecraft B (nanosat_B_asymmetric, Table 4.1)."""
    data = json.loads((ROOT / "pyharness" / "data" / "thesis_cases.json").read_text())
    return list(data["vehicles"]["nanosat_B_asymmetric"]["J_kgm2"])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--starts", type=int, default=32, help="reference multi-start count per manoeuvre")
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover
        def tqdm(x, **_):
            return x
    J = spacecraft_b()
    cases = manoeuvres(args.n, args.seed)
    rows = []
    t_c = t_ref = 0.0
    for m in tqdm(cases, desc="plans"):
        t0 = time.perf_counter()
        roots = asym_roots_multistart(J, m["q_i"], m["q_f"], m["T"], W_MAX, n_starts=args.starts, seed=args.seed)
        t_ref += time.perf_counter() - t0
        t0 = time.perf_counter()
        try:
            out = FLOAT.plan_asym(J, m["q_i"], m["q_f"], m["T"], W_MAX)
            status = "GS_OK"
        except GeoslewError as exc:
            out, status = None, exc.name
        t_c += time.perf_counter() - t0
        row = {"T_s": m["T"], "ref_roots": len(roots), "status": status,
               "ref_energy_j": roots[0]["energy"] if roots else None}
        if out is not None:
            q, _ = AsymMotion(J, out["w0"], m["q_i"]).eval(m["T"])
            row.update({"energy_j": out["energy"], "evaluations": out["evaluations"],
                        "angle_error_rad": float(quat.angle_between(q[0], m["q_f"]))})
            if roots:
                row["energy_rel"] = (out["energy"] - roots[0]["energy"]) / roots[0]["energy"]
        rows.append(row)
        if args.out is not None and len(rows) % 25 == 0:   # partial results survive a stopped run
            _write(args.out, _summary(args, J, rows, len(rows), t_c, t_ref), rows)
    summary = _summary(args, J, rows, len(cases), t_c, t_ref)
    for k, v in summary.items():
        print(f"{k:28s} {v}")
    if args.out is not None:
        _write(args.out, summary, rows)
    return 0


def _write(path: Path, summary: dict, rows: list) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"summary": summary, "rows": rows}, indent=1))


def _summary(args: argparse.Namespace, J: list, rows: list, n_done: int, t_c: float, t_ref: float) -> dict:
    """Figures over the first n_done manoeuvres (all of them at the end of the run)."""
    with_root = [r for r in rows if r["ref_roots"] > 0]
    ok = [r for r in with_root if r["status"] == "GS_OK"]
    rel = np.array([r["energy_rel"] for r in ok])
    return {
        "command": "bench_plan_asym", "schema_version": 1, "status": "ok" if n_done == args.n else "partial",
        "vehicle_J_kgm2": J, "n": args.n, "n_done": n_done, "reference_starts": args.starts,
        "reference_found_root": len(with_root), "c_success": len(ok),
        "success_rate": len(ok) / max(len(with_root), 1),
        "energy_rel_max": float(np.max(rel)) if rel.size else None,
        "energy_within_1e-4": int(np.sum(np.abs(rel) <= 1e-4)),
        "c_higher_than_reference_by_more_than_1e-4": int(np.sum(rel > 1e-4)),
        "c_lower_than_reference": int(np.sum(rel < -1e-4)),
        "angle_error_rad_max": max((r["angle_error_rad"] for r in rows if "angle_error_rad" in r), default=None),
        "evaluations_mean": float(np.mean([r["evaluations"] for r in rows if "evaluations" in r] or [0])),
        "evaluations_max": max((r["evaluations"] for r in rows if "evaluations" in r), default=0),
        "host_s_per_plan_c": t_c / max(n_done, 1), "host_s_per_plan_reference": t_ref / max(n_done, 1),
        "speedup": t_ref / max(t_c, 1e-12),
        "c_failures": {s: sum(1 for r in with_root if r["status"] == s) for s in {r["status"] for r in with_root} if s != "GS_OK"},
    }


if __name__ == "__main__":
    raise SystemExit(main())

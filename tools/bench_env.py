#!/usr/bin/env python3
"""Benchmark of the harness plant: 120 s at 10 Hz (2 RK4 substeps) with every disturbance on.

Prints wall and CPU times, the real-time factor (simulated seconds per wall second) and a
cProfile breakdown of where the time goes; writes the figures as JSON to --out.
Not a test: run it by hand, e.g. `python3 tools/bench_env.py --out bench_env.json`.
"""

from __future__ import annotations

import argparse
import cProfile
import json
import platform
import pstats
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pyharness.environment import SpaceEnvironment  # noqa: E402
from pyharness.plant import Plant, initial_state, simulate  # noqa: E402
from pyharness.reference.quat import conj, mul  # noqa: E402
from pyharness.vehicles import load_vehicle  # noqa: E402

DURATION_S = 120.0
CONTROL_DT_S = 0.1
SUBSTEPS = 2


def quaternion_feedback(vehicle, q_target):
    """Thesis quaternion feedback (Section 4.4.1 gains for NM-A) in numpy, as a typical controller."""
    j = vehicle.inertia_kgm2
    k_w, k_q = 0.2095, 0.0222

    def controller(t, m):
        qe = mul(conj(q_target), m.q)
        return -k_w * (j @ m.w_B_rad_s) - k_q * (j @ (np.sign(qe[0]) * qe[1:]))

    return controller


def _case(name: str, full: bool, controller: str):
    vehicle = load_vehicle(name)
    env = SpaceEnvironment.for_vehicle(vehicle)
    env = env if full else env.ideal()
    ctrl = quaternion_feedback(vehicle, np.array([0.5, 0.5, 0.5, 0.5])) if controller == "qf" else None
    state = initial_state(vehicle, q=(1.0, 0.0, 0.0, 0.0), w_B_rad_s=(0.0, 0.0, 0.0))
    return vehicle, env, ctrl, state


def time_case(name: str, full: bool, controller: str, repeats: int) -> dict:
    vehicle, env, ctrl, state = _case(name, full, controller)
    walls, cpus = [], []
    for _ in range(repeats):
        plant = Plant(vehicle, state)
        w0, c0 = time.perf_counter(), time.process_time()
        simulate(plant, env, ctrl, DURATION_S, CONTROL_DT_S, SUBSTEPS)
        walls.append(time.perf_counter() - w0)
        cpus.append(time.process_time() - c0)
    best = min(walls)
    return {"vehicle": name, "disturbances": "all" if full else "none", "controller": controller,
            "wall_s_best": best, "wall_s_median": statistics.median(walls), "cpu_s_best": min(cpus),
            "real_time_factor_best": DURATION_S / best,
            "real_time_factor_median": DURATION_S / statistics.median(walls)}


def profile_case(name: str, controller: str) -> dict:
    """Fractions of the profiled time spent in each part of the loop (cProfile inflates
    Python calls, so these are proportions, not absolute costs)."""
    vehicle, env, ctrl, state = _case(name, True, controller)
    prof = cProfile.Profile()
    plant = Plant(vehicle, state)
    prof.enable()
    simulate(plant, env, ctrl, DURATION_S, CONTROL_DT_S, SUBSTEPS)
    prof.disable()
    stats = pstats.Stats(prof).stats
    total = sum(v[2] for v in stats.values())  # tottime sum = profiled time

    def cumulative(func_name: str, file_part: str) -> float:
        return sum(v[3] for k, v in stats.items() if k[2] == func_name and file_part in k[0])

    rk4 = cumulative("_rk4", "plant.py")
    disturbances_in_rhs = sum(v[3] for k, v in stats.items() if k[2] == "_disturbances" and "plant.py" in k[0])
    record_disturbances = 0.0
    for k, v in stats.items():  # _disturbances called by simulate (recording) rather than rhs
        if k[2] == "_disturbances":
            for caller, cv in v[4].items():
                if caller[2] == "simulate":
                    record_disturbances += cv[3]
    env_fields = cumulative("_sample_ahead", "plant.py")
    ctrl_time = cumulative("controller", "bench_env.py")
    parts = {
        "rk4_integration": rk4,
        "  of which disturbance torques in the RHS": disturbances_in_rhs - record_disturbances,
        "environment fields (vectorised, batched)": env_fields,
        "controller (numpy quaternion feedback)": ctrl_time,
        "loop bookkeeping (limits, records, measurement)": total - rk4 - env_fields - ctrl_time,
    }
    return {"profiled_total_s": total, "fractions": {k: v / total for k, v in parts.items()}}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, help="write the figures as JSON here")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    results = [time_case("nanosat_A", True, "none", args.repeats),
               time_case("nanosat_A", True, "qf", args.repeats),
               time_case("nanosat_A", False, "qf", args.repeats),
               time_case("sail_A", True, "qf", args.repeats),
               time_case("sail_B", True, "none", args.repeats)]
    profile = profile_case("nanosat_A", "qf")
    print(f"{DURATION_S:.0f} s simulated at {1 / CONTROL_DT_S:.0f} Hz, {SUBSTEPS} RK4 substeps, best of {args.repeats}:")
    for r in results:
        print(f"  {r['vehicle']:10s} disturbances={r['disturbances']:4s} controller={r['controller']:4s} "
              f"wall {r['wall_s_best'] * 1e3:7.1f} ms (median {r['wall_s_median'] * 1e3:7.1f}), "
              f"cpu {r['cpu_s_best'] * 1e3:7.1f} ms, real-time factor {r['real_time_factor_best']:6.0f}x "
              f"(median {r['real_time_factor_median']:.0f}x)")
    print("where the time goes (cProfile, nanosat_A, all disturbances, QF controller):")
    for k, v in profile["fractions"].items():
        print(f"  {k:50s} {100 * v:5.1f} %")
    payload = {"duration_s": DURATION_S, "control_dt_s": CONTROL_DT_S, "substeps": SUBSTEPS,
               "python": platform.python_version(), "machine": platform.machine(), "results": results,
               "profile": profile}
    if args.out:
        args.out.write_text(json.dumps(payload, indent=2) + "\n")
        print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

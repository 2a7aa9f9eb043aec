#!/usr/bin/env python3
"""Planner benchmark: the C onboard planner against the thesis's global-optimiser method.

A seeded set of random manoeuvres (uniform random attitudes, T uniform in 50-400 s,
nanosat A, |w(0)| <= w_max): success rate wherever the double-precision brute-force
enumeration finds a root within w_max, worst attitude error, agreement of the chosen energy
with the enumeration's least energy, residual evaluations and iterations per plan, and host
time per plan for the C planner and for scipy's differential evolution (the thesis's
method), measured in the same run. Prints figures and writes JSON; it is not a test.

    python tools/bench_plan.py [--n 1000] [--de-n 20] [--seed 2026] [--out out/bench_plan.json]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pyharness.flight import FLOAT, GeoslewError  # noqa: E402
from pyharness.reference import plan as ref_plan  # noqa: E402

J1, JS = 0.0109, 0.05  # nanosat A, Table 4.1
W_MAX = 0.05  # rad/s


def manoeuvres(n: int, seed: int) -> list[dict]:
    """The seeded manoeuvre set (shared with the processor-in-the-loop benchmark)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        q_i = rng.normal(size=4)
        q_f = rng.normal(size=4)
        out.append({"q_i": q_i / np.linalg.norm(q_i), "q_f": q_f / np.linalg.norm(q_f),
                    "T": float(rng.uniform(50.0, 400.0))})
    return out


def _time_raw_c(cases: list[dict]) -> float:
    ffi, lib = FLOAT.ffi, FLOAT.lib
    reqs = []
    for m in cases:
        req = ffi.new("gs_plan_natural_req_t *")
        req.J1, req.Js, req.T, req.w_max = J1, JS, m["T"], W_MAX
        req.q_i, req.q_f = list(m["q_i"]), list(m["q_f"])
        req.cone.kind = lib.GS_CONE_NONE
        reqs.append(req)
    out = ffi.new("gs_plan_natural_out_t *")
    t0 = time.perf_counter()
    for req in reqs:
        lib.gs_plan_natural(req, out)
    return time.perf_counter() - t0


def run(n: int, de_n: int, seed: int, progress: bool = True) -> dict:
    cases = manoeuvres(n, seed)
    try:
        from tqdm import tqdm
        it = tqdm(cases, desc="plans", disable=not progress, file=sys.stderr)
    except ImportError:  # pragma: no cover
        it = cases
    with_root = solved = 0
    worst_err = 0.0
    worst_rel_energy = 0.0
    roots_match = 0
    evals, iters = [], []
    for m in it:
        roots = ref_plan.natural_roots_bruteforce(J1, JS, m["q_i"], m["q_f"], m["T"], W_MAX)
        try:
            r = FLOAT.plan_natural(J1, JS, m["q_i"], m["q_f"], m["T"], W_MAX)
        except GeoslewError as exc:
            r = None
            status = exc.name
        if not roots:
            if r is not None:
                # the C planner found a root the enumeration did not: record as a mismatch
                worst_rel_energy = float("inf")
            continue
        with_root += 1
        if r is None:
            print(f"no plan ({status}) where the reference has {len(roots)} roots: {m}", file=sys.stderr)
            continue
        solved += 1
        worst_err = max(worst_err, r["angle_error_rad"])
        e_ref = roots[0]["energy"]
        worst_rel_energy = max(worst_rel_energy, abs(r["energy_J"] - e_ref) / e_ref)
        roots_match += int(r["roots_found"] == len(roots))
        evals.append(r["evaluations"])
        iters.append(r["iterations"])

    # host time of the C planner itself: raw calls on pre-built requests, best of 3 passes
    c_time = min(_time_raw_c(cases) for _ in range(3))

    # the thesis's method on the first de_n manoeuvres, same run
    de_time, de_err, de_least = 0.0, [], 0
    for m in cases[:de_n]:
        t0 = time.perf_counter()
        g = ref_plan.natural_global(J1, JS, m["q_i"], m["q_f"], m["T"], W_MAX, seed=seed)
        de_time += time.perf_counter() - t0
        de_err.append(g["error"])
        roots = ref_plan.natural_roots_bruteforce(J1, JS, m["q_i"], m["q_f"], m["T"], W_MAX)
        de_least += int(bool(roots) and abs(g["energy"] - roots[0]["energy"]) <= 1e-6 * roots[0]["energy"])
    c_per_plan = c_time / len(cases)
    de_per_plan = de_time / max(de_n, 1)
    return {
        "manoeuvres": n, "seed": seed, "w_max_rad_s": W_MAX, "vehicle": "nanosat_A_axisymmetric",
        "with_root": with_root, "solved": solved,
        "success_rate": solved / with_root if with_root else None,
        "worst_angle_error_rad": worst_err,
        "worst_relative_energy_vs_reference_min": worst_rel_energy,
        "root_count_agreement": roots_match / solved if solved else None,
        "evaluations_per_plan": {"worst": int(max(evals)), "median": float(np.median(evals))},
        "iterations_per_plan": {"worst": int(max(iters)), "median": float(np.median(iters))},
        "host_time_per_plan_s": {"c_float_raw_call": c_per_plan, "scipy_global_de": de_per_plan,
                                 "de_manoeuvres": de_n, "de_worst_error_rad": float(max(de_err)) if de_err else None,
                                 "de_found_least_energy_root": de_least},
        "speedup_c_vs_de": de_per_plan / c_per_plan,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--de-n", type=int, default=20)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--out", default="out/bench_plan.json")
    args = ap.parse_args()
    res = run(args.n, args.de_n, args.seed)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(res, indent=2))
    h = res["host_time_per_plan_s"]
    print(f"manoeuvres {res['manoeuvres']} (seed {res['seed']}, w_max {W_MAX} rad/s), with a root: {res['with_root']}")
    print(f"success rate                 {100 * res['success_rate']:.2f} %")
    print(f"worst attitude error (float) {res['worst_angle_error_rad']:.3e} rad")
    print(f"worst energy vs ref minimum  {res['worst_relative_energy_vs_reference_min']:.3e} (relative)")
    print(f"root count = reference       {100 * res['root_count_agreement']:.2f} % of plans")
    print(f"evaluations per plan         worst {res['evaluations_per_plan']['worst']}, median {res['evaluations_per_plan']['median']:.0f}")
    print(f"iterations per plan          worst {res['iterations_per_plan']['worst']}, median {res['iterations_per_plan']['median']:.0f}")
    print(f"host time per plan           C {1e6 * h['c_float_raw_call']:.1f} us, scipy DE {1e3 * h['scipy_global_de']:.1f} ms "
          f"({h['de_manoeuvres']} manoeuvres)")
    print(f"speed-up C vs DE             {res['speedup_c_vs_de']:.0f}x")
    print(f"DE found the least-energy root in {h['de_found_least_energy_root']} of {h['de_manoeuvres']} "
          f"(worst DE attitude error {h['de_worst_error_rad']:.1e} rad)")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""`geoslew demo`: the thesis manoeuvre data and the references, C flight build beside the
double-precision reference.

One small function per section, so later issues can add theirs (planner, closed loop):

1. :func:`section_case`       the manoeuvre and vehicle of a natural-motion case (NM-A default);
2. :func:`section_natural`    the onboard planner's least-energy natural motion to q_f at
                              T - tau (beside the thesis's global-optimiser method, timed),
                              sampled by the C float build beside pyharness.reference;
3. :func:`section_spin`       the same for the least-F2 spin-repointing plan of a sail case
                              (SR-A), with F2 from the C closed form beside the reference's;
4. :func:`section_closed_loop` quaternion feedback against natural-motion tracking in the
                              full environment, with plots.
"""

from __future__ import annotations

import argparse
import time
from typing import Any

import numpy as np

from pyharness import compare as cmp
from pyharness.cases import load_cases
from pyharness.commands.common import UsageError, check_output_dir, positive_float, print_table
from pyharness.flight import FLOAT
from pyharness.reference import natural as rnat
from pyharness.reference import quat as rq
from pyharness.reference import spin as rspin

FLOAT_BOUND = 1e-5  # tests/test_c_vs_reference.py


def register(sub: Any) -> None:
    p = sub.add_parser("demo", help="show the thesis case data and the references (C float vs double reference)")
    p.add_argument("--case", default="NM-A", help="natural-motion case NM-A..NM-E (default NM-A)")
    p.add_argument("--samples", type=int, default=11, help="samples per reference table (default 11)")
    p.add_argument("--spin-case", default="SR-A", help="geocentric spin-repointing case for the spin rate (default SR-A)")
    p.add_argument("--w-max", type=positive_float, default=0.05, help="natural plan rate bound [rad/s] (default 0.05)")
    p.add_argument("--spin-w-max", type=positive_float, default=1.2,
                   help="spin plan rate bound as a multiple of the case's spin rate (default 1.2)")
    p.add_argument("--plot", "--plot-dir", dest="plot", metavar="DIR",
                   help="closed-loop section: also write its PNG plots to DIR (default: no files)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.plot:
        check_output_dir(args.plot, "--plot")  # before any work
    if args.samples < 2:
        raise UsageError(f"--samples: {args.samples} must be at least 2")
    data = load_cases()
    nm = data["natural_motion"]
    if args.case not in nm["cases"]:
        raise UsageError(f"--case: {args.case!r} is not one of {sorted(nm['cases'])}")
    case = nm["cases"][args.case]
    J = data["vehicles"][case["vehicle"]]["J_kgm2"]
    if not (J[1] == J[2]):
        raise UsageError(f"--case: {args.case} uses the asymmetric vehicle {case['vehicle']}; pick NM-A..NM-E")
    sr = data["solar_sail"]["geocentric_cases"]
    if args.spin_case not in sr:
        raise UsageError(f"--spin-case: {args.spin_case!r} is not one of {sorted(sr)}")

    section_case(args.case, case, J, nm)
    worst = section_natural(args.case, case, J, nm["T_s"] - nm["stabilise_tau_s"], args.samples, args.w_max)
    worst = max(worst, section_spin(args.spin_case, sr[args.spin_case], data["vehicles"], args))
    print(f"\nlargest C float - double reference difference in this demo: {worst:.2e} (bound {FLOAT_BOUND:g})")
    section_closed_loop(args.case, args.plot)
    return 0 if worst <= FLOAT_BOUND else 1


def _title(text: str) -> None:
    print(f"\n== {text} " + "=" * max(0, 72 - len(text)))


def _unit(q) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    return q / np.linalg.norm(q)


def section_case(name: str, case: dict, J: list, nm: dict) -> None:
    _title(f"{name}: manoeuvre and vehicle (thesis_cases.json)")
    print(f"vehicle {case['vehicle']}: J = {J} kg m^2")
    print(f"q_i = {case['q0']}   q_f = {case['qf']}")
    print(f"T = {nm['T_s']} s, stabilise tau = {nm['stabilise_tau_s']} s (arrive at T - tau)")
    reported = {k: v for k, v in case.items() if k.startswith("IN_")}
    print("thesis accumulated torque IN [N m s]: " + ", ".join(f"{k[3:]} {v}" for k, v in reported.items()))


def _side_by_side(t: np.ndarray, qc: np.ndarray, qr: np.ndarray) -> float:
    rows = []
    for k, tk in enumerate(t):
        rows.append([f"{tk:.1f}", *(f"{x:+.7f}" for x in qc[k]), *(f"{x:+.7f}" for x in qr[k]),
                     f"{np.max(np.abs(qc[k] - qr[k])):.1e}"])
    print_table(["t [s]", "q0 C", "q1 C", "q2 C", "q3 C", "q0 ref", "q1 ref", "q2 ref", "q3 ref", "max|d|"], rows)
    return float(np.max(np.abs(qc - qr)))


def section_natural(name: str, case: dict, J: list, t_arrive: float, n: int, w_max: float) -> float:
    q_i, q_f = _unit(case["q0"]), _unit(case["qf"])
    J1, Js = float(cmp.seen(FLOAT, J[0])), float(cmp.seen(FLOAT, J[1]))
    _title(f"{name}: onboard natural-motion plan to q_f at {t_arrive:g} s")
    t0 = time.perf_counter()
    plan = FLOAT.plan_natural(J1, Js, q_i, q_f, t_arrive, w_max)
    t_c = time.perf_counter() - t0
    from pyharness.reference import plan as ref_plan  # scipy.optimize: only when the demo runs

    glob = ref_plan.natural_global(J1, Js, q_i, q_f, t_arrive, w_max, seed=0)
    w0 = plan["w0"]
    print(f"C float32 planner: w(0) = {np.array2string(w0, precision=6)} rad/s, energy {plan['energy_J']:.6g} J, "
          f"{plan['roots_found']} exact roots with |w(0)| <= {w_max:g} rad/s, {plan['evaluations']} evaluations, "
          f"error at {t_arrive:g} s {plan['angle_error_rad']:.1e} rad, {1e6 * t_c:.0f} us")
    print(f"thesis method (scipy differential evolution): energy {glob['energy']:.6g} J, error {glob['error']:.1e} rad, "
          f"{glob['evaluations']} evaluations, {1e3 * glob['wall_time']:.0f} ms")
    _title(f"{name}: natural-motion reference, C float32 vs double reference")
    t = np.linspace(0.0, t_arrive, n)
    ref = FLOAT.natural(J1, Js, w0, cmp.seen(FLOAT, q_i))
    qc, _ = ref.eval(t)
    qr, _ = rnat.natural_motion(J1, Js, w0, t, cmp.seen(FLOAT, q_i))
    worst = _side_by_side(t, qc, qr)
    print(f"max |C - reference| = {worst:.2e}; at {t_arrive:g} s the reference is "
          f"{FLOAT.quat_angle(qc[-1], q_f):.1e} rad from q_f")
    return worst


def section_spin(name: str, case: dict, vehicles: dict, args: argparse.Namespace) -> float:
    res = case["results"][0]
    J = np.asarray(vehicles[case["vehicle"]]["J_kgm2"], dtype=float)
    v, T = res["v"], float(res["T_s"])
    q_i, q_f = cmp.seen(FLOAT, _unit(case["q0"])), _unit(case["qf"])
    _title(f"{name}: onboard spin-repointing plan (least F2), C float32 vs double reference")
    plan = FLOAT.plan_spin(J, v, q_i, T, args.spin_w_max * v, q_f=q_f)
    p = [float(cmp.seen(FLOAT, plan[k])) for k in ("v", "zeta", "psi", "beta")]
    print(f"vehicle {case['vehicle']}: J = {J.tolist()} kg m^2, v = {v} rad/s, T = {T:g} s (thesis); planned "
          f"zeta = {p[1]:.6g} rad/s, psi = {p[2]:.6g} rad/s, beta = {p[3]:.6g} rad, F2 = {plan['F2']:.6g} N^2 m^2 s, "
          f"{plan['roots_found']} exact roots, error at T {plan['angle_error_rad']:.1e} rad")
    ref = FLOAT.spin(*p, q_i=q_i)
    t = np.linspace(0.0, T, args.samples)
    qc, _ = ref.eval(t)
    qr, _ = rspin.spin_repoint(*p, t, rq.normalize(q_i))
    worst = _side_by_side(t, qc, qr)
    f2c, f2r = ref.f2(J, T), rspin.F2(cmp.seen(FLOAT, J), *p, T)
    print(f"max |C - reference| = {worst:.2e}; F2 over [0, {T:g}] s: C {f2c:.6g}, reference {f2r:.6g} "
          f"N^2 m^2 s (relative difference {abs(f2c - f2r) / max(abs(f2r), 1e-300):.1e})")
    return worst


def section_closed_loop(name: str, plot_dir: str | None) -> None:
    """Closed loop in the full 600 km environment: quaternion feedback vs natural-motion
    tracking through the C flight module (issue 5), the comparison and the plots."""
    from pyharness import closed_loop as cl
    from pyharness.report import plot_run

    _title(f"{name}: closed loop, full environment, C flight module in the loop")
    case = load_cases()["natural_motion"]["cases"][name]
    runs = {c: cl.run(cl.scenario(name), c, gains="thesis-tuned") for c in ("qf", "natural")}
    print(f"{'controller':>10s} {'k_w':>7s} {'k_q':>7s} {'IN [N m s]':>11s} {'thesis IN':>10s} "
          f"{'max |dq|':>9s} {'|w(T)|':>9s} {'meets':>6s} {'fallback':>8s}")
    for c, r in runs.items():
        th = case["IN_qf" if c == "qf" else "IN_natural"]
        print(f"{c:>10s} {r.gains[0]:7.4f} {r.gains[1]:7.4f} {r.accumulated_torque_Nms:11.5f} {th:10.4f} "
              f"{r.final_q_error_max:9.1e} {r.final_rate_rad_s:9.1e} {str(r.meets_constraints):>6s} {r.fallback:>8s}")
    q, n = runs["qf"].accumulated_torque_Nms, runs["natural"].accumulated_torque_Nms
    print(f"natural/QF = {n / q:.3f}, saving {100 * (q - n) / q:.0f}% "
          f"(thesis {100 * (case['IN_qf'] - case['IN_natural']) / case['IN_qf']:.0f}%)")
    if plot_dir:
        for r in runs.values():
            for path in plot_run(r, plot_dir):
                print(f"wrote {path}")

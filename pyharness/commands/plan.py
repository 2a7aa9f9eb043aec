"""`geoslew plan natural|spin`: run the onboard (C, float32) planner."""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

import numpy as np

from pyharness.commands.common import (EXIT_NO_PLAN, UsageError, c_status_name, emit_json, finite_float,
                                       positive_float, unit_quaternion)
from pyharness.flight import FLOAT, Cone, GeoslewError
_NO_PLAN = {"GS_ERR_NO_FEASIBLE_PLAN", "GS_ERR_RATE_LIMIT"}


def register(sub: Any) -> None:
    p = sub.add_parser("plan", help="plan a natural-motion or spin-repointing manoeuvre onboard")
    kinds = p.add_subparsers(dest="kind", required=True, parser_class=type(p))

    nat = kinds.add_parser("natural", help="least-energy natural motion to a target attitude")
    nat.add_argument("--J1", type=positive_float, help="inertia about body x [kg m^2]")
    nat.add_argument("--Js", type=positive_float, help="transverse inertia [kg m^2]")
    nat.add_argument("--J", type=positive_float, nargs=3, metavar="J",
                     help="three principal inertias [kg m^2]: any body (plan_asym.h; replaces --J1/--Js)")
    _common(nat)
    nat.add_argument("--qf", type=finite_float, nargs=4, required=True, metavar="Q", help="target attitude")
    nat.set_defaults(func=run_natural)

    spin = kinds.add_parser("spin", help="least-F2 spin repointing")
    spin.add_argument("--J", type=positive_float, nargs=3, required=True, metavar="J", help="principal inertias [kg m^2]")
    spin.add_argument("--v", type=_spin_rate, required=True, help="spin rate about body x [rad/s], or 'free'")
    _common(spin)
    tgt = spin.add_mutually_exclusive_group(required=True)
    tgt.add_argument("--qf", type=finite_float, nargs=4, metavar="Q", help="target attitude")
    tgt.add_argument("--axis", type=finite_float, nargs=3, metavar="X", help="target direction of body x (spin phase free)")
    spin.add_argument("--k", type=finite_float, default=1.0,
                      help="weight of F2 in the thesis objective F1 + k F2 [rad per N^2 m^2 s], F1 the attitude "
                           "error at T [rad] (reported as objective_rad; exact roots have F1 = 0 to rounding)")
    spin.set_defaults(func=run_spin)


def _spin_rate(text: str) -> float | None:
    return None if text == "free" else finite_float(text)


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--q0", type=finite_float, nargs=4, default=[1.0, 0.0, 0.0, 0.0], metavar="Q", help="start attitude")
    p.add_argument("--T", type=finite_float, required=True, help="arrival time [s] (the manoeuvre's T - tau)")
    p.add_argument("--w-max", type=positive_float, default=0.05, help="rate bound [rad/s] (default 0.05)")
    cone = p.add_mutually_exclusive_group()
    cone.add_argument("--keep-out", type=finite_float, nargs=7, metavar=("BX", "BY", "BZ", "CX", "CY", "CZ", "DEG"),
                      help="body boresight B stays outside the cone of half angle DEG about reference axis C")
    cone.add_argument("--keep-in", type=finite_float, nargs=7, metavar=("BX", "BY", "BZ", "CX", "CY", "CZ", "DEG"),
                      help="body boresight B stays inside the cone")
    p.add_argument("--json", action="store_true", help="machine-readable output")


def _cone(args: argparse.Namespace) -> Cone | None:
    for kind, vals in (("keep-out", args.keep_out), ("keep-in", args.keep_in)):
        if vals is None:
            continue
        b, c, deg = vals[0:3], vals[3:6], vals[6]
        flag = f"--{kind}"
        if np.linalg.norm(b) == 0.0 or np.linalg.norm(c) == 0.0:
            raise UsageError(f"{flag}: boresight and cone axis must be non-zero vectors")
        if not 0.0 < deg < 180.0:
            raise UsageError(f"{flag}: half angle {deg} deg must be between 0 and 180")
        return Cone(kind, tuple(b), tuple(c), math.radians(deg))
    return None


def _check_T(T: float) -> None:
    if T <= 0.0:
        raise UsageError(f"--T: arrival time {T} s must be positive")


def _fail(exc: GeoslewError, tried: str, args: argparse.Namespace) -> int:
    if exc.name in _NO_PLAN:
        print(f"geoslew: no feasible plan: {exc} ({tried})", file=sys.stderr)
        if args.json:
            emit_json(f"plan {args.kind}", {"status": "no_feasible_plan", "plan_status": exc.name})
        return EXIT_NO_PLAN
    raise UsageError(str(exc))


def run_natural(args: argparse.Namespace) -> int:
    q0, qf = unit_quaternion(args.q0, "--q0"), unit_quaternion(args.qf, "--qf")
    _check_T(args.T)
    cone = _cone(args)
    if args.J is not None:
        if args.J1 is not None or args.Js is not None:
            raise UsageError("--J: give either --J J1 J2 J3 or --J1 and --Js, not both")
        return _run_asym(args, q0, qf, cone)
    if args.J1 is None or args.Js is None:
        raise UsageError("--J1/--Js: both are required (or --J J1 J2 J3 for any body)")
    try:
        r = FLOAT.plan_natural(args.J1, args.Js, q0, qf, args.T, args.w_max, cone)
    except GeoslewError as exc:
        return _fail(exc, f"every exact root with |w(0)| <= {args.w_max} rad/s"
                          + (f", {cone.kind} cone checked on each" if cone else ""), args)
    out = {"status": "ok", "plan_status": c_status_name(0), "t_s": args.T, "w0_rad_s": r["w0"],
           "q_final": r["q_T"], "angle_error_rad": r["angle_error_rad"], "energy_j": r["energy_J"],
           "roots_found": r["roots_found"], "iterations": r["iterations"], "evaluations": r["evaluations"],
           "branch": r["branch"]}
    if cone:
        out["cone_margin_rad"] = r["cone_margin_rad"]
    _print(out, args, "natural-motion plan")
    return 0


def _run_asym(args: argparse.Namespace, q0: np.ndarray, qf: np.ndarray, cone: Cone | None) -> int:
    J = args.J
    if max(J) > sum(J) - max(J):
        raise UsageError(f"--J: {max(J):g} exceeds the sum of the other two inertias, which no rigid body has")
    try:
        r = FLOAT.plan_asym(J, q0, qf, args.T, args.w_max, cone)
    except GeoslewError as exc:
        return _fail(exc, f"roots of the axisymmetrised body with |w(0)| <= {args.w_max} rad/s continued to J"
                          + (f", {cone.kind} cone checked on each" if cone else ""), args)
    # the keys of the axisymmetric plan (no branch: the roots are continued, not enumerated)
    out = {"status": "ok", "plan_status": c_status_name(0), "t_s": args.T, "w0_rad_s": r["w0"],
           "q_final": r["q_T"], "angle_error_rad": r["angle_error"], "energy_j": r["energy"],
           "roots_found": r["roots_found"], "iterations": r["iterations"], "evaluations": r["evaluations"]}
    if cone:
        out["cone_margin_rad"] = r["cone_margin"]
    _print(out, args, "natural-motion plan (asymmetric body)")
    return 0


def run_spin(args: argparse.Namespace) -> int:
    q0 = unit_quaternion(args.q0, "--q0")
    qf = unit_quaternion(args.qf, "--qf") if args.qf is not None else None
    if args.axis is not None and np.linalg.norm(args.axis) == 0.0:
        raise UsageError("--axis: target direction must be a non-zero vector")
    if args.v is None and args.axis is not None:
        raise UsageError("--v free needs --qf (with --axis the spin rate must be given)")
    _check_T(args.T)
    cone = _cone(args)
    try:
        r = FLOAT.plan_spin(args.J, args.v, q0, args.T, args.w_max, q_f=qf, axis=args.axis, cone=cone)
    except GeoslewError as exc:
        return _fail(exc, f"every exact root with sqrt(v^2 + zeta^2) <= {args.w_max} and |psi| <= {args.w_max} rad/s",
                     args)
    # the thesis objective F1 + k F2 with F1 the attitude error at T [rad] and k in
    # rad / (N^2 m^2 s), so that the sum is an angle
    out = {"status": "ok", "plan_status": c_status_name(0), "t_s": args.T, "v_rad_s": r["v"],
           "zeta_rad_s": r["zeta"], "psi_rad_s": r["psi"], "beta_rad": r["beta"], "q_final": r["q_T"],
           "angle_error_rad": r["angle_error_rad"], "f2_n2m2s": r["F2"], "k_rad_per_n2m2s": args.k,
           "objective_rad": r["angle_error_rad"] + args.k * r["F2"],
           "roots_found": r["roots_found"], "iterations": r["iterations"], "evaluations": r["evaluations"]}
    if cone:
        out["cone_margin_rad"] = r["cone_margin_rad"]
    _print(out, args, "spin-repointing plan")
    return 0


def _print(out: dict[str, Any], args: argparse.Namespace, title: str) -> None:
    if args.json:
        emit_json(f"plan {args.kind}", out, float32=True)  # the float32 onboard planner
        return
    print(title)
    for key, val in out.items():
        if isinstance(val, np.ndarray):
            val = "[" + ", ".join(f"{x: .9g}" for x in val) + "]"
        elif isinstance(val, float):
            val = f"{val:.9g}"
        print(f"  {key:<22} {val}")

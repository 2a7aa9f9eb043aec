"""`geoslew reference natural|spin`: sample a closed-form reference with the C flight library.

    geoslew reference natural --J1 J1 --Js JS --w0 W1 W2 W3 [--q0 Q0 Q1 Q2 Q3] --t T1 [T2 ...]
    geoslew reference natural --J J1 J2 J3 --w0 W1 W2 W3 [--q0 ...] --t T1 [T2 ...]   (any body)
    geoslew reference spin --v V --zeta Z --psi P --beta B [--q0 ...] --t T1 [T2 ...]

both with [--json] [--double]. The samples come from gs_natural_eval / gs_spin_eval of the
float32 flight build, or of the GS_REAL_DOUBLE build with --double. Bad input (NaN, Inf,
malformed numbers, non-positive inertia, a non-unit q0, negative t, values the C library
refuses) exits with status 2 and one line on stderr naming the argument.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from pyharness.commands.common import UsageError, emit_json, finite_float, positive_float, print_table, unit_quaternion
from pyharness.flight import DOUBLE, FLOAT, Binding, GeoslewError, Reference

RATE_MAX = 10.0            # GS_RATE_MAX [rad/s]
BETA_MAX = 64.0 * math.pi  # |beta| accepted by gs_spin_init [rad]


def register(sub: Any) -> None:
    p = sub.add_parser("reference", help="sample a natural-motion or spin-repointing reference (C library)")
    kinds = p.add_subparsers(dest="kind", required=True, parser_class=type(p))

    nat = kinds.add_parser("natural", help="torque-free motion: axisymmetric (docs/derivations.md §2, --J1 --Js) or any body (§9, --J)")
    nat.add_argument("--J1", type=positive_float, help="inertia about the symmetry axis body x [kg m^2]")
    nat.add_argument("--Js", type=positive_float, help="transverse inertia [kg m^2]")
    nat.add_argument("--J", type=positive_float, nargs=3, metavar=("J1", "J2", "J3"),
                     help="three principal inertias [kg m^2] (any body; replaces --J1/--Js)")
    nat.add_argument("--w0", type=finite_float, nargs=3, required=True, metavar=("W1", "W2", "W3"),
                     help="body rate at t = 0 [rad/s]")
    _common(nat)
    nat.set_defaults(func=run_natural)

    spin = kinds.add_parser("spin", help="spin-repointing family member (docs/derivations.md §3)")
    spin.add_argument("--v", type=finite_float, required=True, help="spin rate about body x [rad/s]")
    spin.add_argument("--zeta", type=finite_float, required=True, help="transverse rate amplitude [rad/s]")
    spin.add_argument("--psi", type=finite_float, required=True, help="alpha - v [rad/s]")
    spin.add_argument("--beta", type=finite_float, required=True, help="transverse rate phase at t = 0 [rad]")
    _common(spin)
    spin.set_defaults(func=run_spin)


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--q0", type=finite_float, nargs=4, default=[1.0, 0.0, 0.0, 0.0], metavar=("Q0", "Q1", "Q2", "Q3"),
                   help="start attitude, scalar first (default identity)")
    p.add_argument("--t", type=finite_float, nargs="+", required=True, metavar="T", help="sample times [s], >= 0")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument("--double", action="store_true", help="use the double-precision build (default: float32 flight build)")


def _binding(args: argparse.Namespace) -> Binding:
    return DOUBLE if args.double else FLOAT


def _times(values: list[float]) -> np.ndarray:
    for t in values:
        if t < 0.0:
            raise UsageError(f"--t: time {t:g} s is negative (samples start at t = 0)")
    return np.asarray(values, dtype=float)


def _rate(name: str, value: float) -> None:
    if abs(value) > RATE_MAX:
        raise UsageError(f"{name}: {value:g} rad/s exceeds the library's rate limit {RATE_MAX:g} rad/s")


def _init_error(exc: GeoslewError, by_status: dict[str, str]) -> UsageError:
    arg = by_status.get(exc.name)
    return UsageError(f"{arg}: {exc}" if arg else str(exc))


def run_natural(args: argparse.Namespace) -> int:
    q0 = unit_quaternion(args.q0, "--q0")
    t = _times(args.t)
    if args.J is not None:
        if args.J1 is not None or args.Js is not None:
            raise UsageError("--J: give either --J J1 J2 J3 or --J1 and --Js, not both")
        return _run_asym(args, q0, t)
    if args.J1 is None or args.Js is None:
        raise UsageError("--J1/--Js: both are required (or --J J1 J2 J3 for any body)")
    if args.J1 > 2.0 * args.Js:
        raise UsageError(f"--J1: {args.J1:g} exceeds 2 Js = {2 * args.Js:g} kg m^2, which no rigid body has")
    for k, w in enumerate(args.w0):
        _rate(f"--w0 (component {k + 1})", w)
    b = _binding(args)
    try:
        ref = b.natural(args.J1, args.Js, args.w0, q0)
    except GeoslewError as exc:
        raise _init_error(exc, {"GS_ERR_INERTIA": "--J1/--Js", "GS_ERR_RANGE": "--w0", "GS_ERR_NOT_UNIT": "--q0",
                                "GS_ERR_NONFINITE": "--J1/--Js/--w0"}) from None
    return _emit(args, ref, t)


def _run_asym(args: argparse.Namespace, q0: np.ndarray, t: np.ndarray) -> int:
    J = args.J
    if max(J) > sum(J) - max(J):
        raise UsageError(f"--J: {max(J):g} exceeds the sum of the other two inertias, which no rigid body has")
    for k, w in enumerate(args.w0):
        _rate(f"--w0 (component {k + 1})", w)
    b = _binding(args)
    try:
        ref = b.asym(J, args.w0, q0)
    except GeoslewError as exc:
        raise _init_error(exc, {"GS_ERR_INERTIA": "--J", "GS_ERR_RANGE": "--w0", "GS_ERR_NOT_UNIT": "--q0",
                                "GS_ERR_NONFINITE": "--J/--w0"}) from None
    return _emit(args, ref, t)


def run_spin(args: argparse.Namespace) -> int:
    q0 = unit_quaternion(args.q0, "--q0")
    t = _times(args.t)
    for name in ("v", "zeta", "psi"):
        _rate(f"--{name}", getattr(args, name))
    if abs(args.beta) > BETA_MAX:
        raise UsageError(f"--beta: {args.beta:g} rad is beyond +-64 pi (reduce it modulo 2 pi)")
    b = _binding(args)
    try:
        ref = b.spin(args.v, args.zeta, args.psi, args.beta, q0)
    except GeoslewError as exc:
        raise _init_error(exc, {"GS_ERR_RANGE": "--v/--zeta/--psi/--beta", "GS_ERR_NOT_UNIT": "--q0",
                                "GS_ERR_NONFINITE": "--v/--zeta/--psi/--beta"}) from None
    return _emit(args, ref, t)


def sample(ref: Reference, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Direct C evaluation at each t; a time the reference refuses is reported as --t."""
    for tk in t:
        if tk > ref.t_max:
            raise UsageError(f"--t: time {tk:g} s is beyond this reference's validity "
                             f"t_max = {ref.t_max:.6g} s (phase limit of the {ref.binding.ctype} build)")
    try:
        return ref.eval(t)
    except GeoslewError as exc:
        raise UsageError(f"--t: {exc}") from None


def _emit(args: argparse.Namespace, ref: Reference, t: np.ndarray) -> int:
    q, w = sample(ref, t)
    family = getattr(ref, "family", None)
    if args.json:
        # float32 build: values at float32 precision; --double: full precision
        doc: dict[str, Any] = {"status": "ok", "real_type": "float64" if args.double else "float32",
                               "samples": [{"t_s": float(tk), "q": q[k], "w_rad_s": w[k]} for k, tk in enumerate(t)]}
        if family is not None:
            doc.update({"family": family, "m_complementary": ref.mc, "t_max_s": ref.t_max})
        emit_json(f"reference {args.kind}", doc, float32=not args.double)
    else:
        extra = f", closed form: {family} (m' = {ref.mc:.6g})" if family is not None else ""
        print(f"{args.kind} reference, C {ref.binding.ctype} build{extra}")
        print_table(["t [s]", "q0", "q1", "q2", "q3", "w1 [rad/s]", "w2 [rad/s]", "w3 [rad/s]"],
                    [[float(tk), *q[k], *w[k]] for k, tk in enumerate(t)], fmt="{:.9g}")
    return 0

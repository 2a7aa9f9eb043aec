"""`geoslew simulate`: closed-loop run (C flight module in the loop with the plant).

    geoslew simulate NM-A --controller natural [--T 120] [--json] [--plot DIR]
    geoslew simulate --vehicle nanosat_A --q0 1 0 0 0 --qf .5 .5 .5 .5 --T 120 --controller qf
"""

from __future__ import annotations

from dataclasses import replace

from typing import Any

from pyharness import closed_loop as cl
from pyharness import pil
from pyharness.commands.common import (EXIT_FAILED, UsageError, check_output_dir, emit_json, finite_float,
                                       positive_float, unit_quaternion)

JSON_KEYS = ("status", "accumulated_torque_nms", "accumulated_motor_torque_nms", "final_q", "final_w_rad_s",
             "final_angle_error_rad", "final_rate_rad_s", "max_torque_nm", "peak_rate_rad_s",
             "max_wheel_momentum_nms")


def register(sub: Any) -> None:
    p = sub.add_parser("simulate", help="closed-loop manoeuvre: onboard plan + C flight module + plant")
    p.add_argument("scenario", nargs="?", help=f"case name ({', '.join(cl.scenario_names())})")
    p.add_argument("--controller", choices=("qf", "natural", "spin", "purespin", "spintarget", "eigen"),
                   default="natural",
                   help="purespin: the eigen-axis constant-rate slew; spintarget: the thesis's pure-spin benchmark "
                   "of Section 5.5.1 (the target's pure spin about body x from t = 0, needs --end spin; a sail flies "
                   "it with the P.S. column's design, gain_design.pure_spin_benchmark_gains); eigen: "
                   "rest to rest about the eigen-axis, rate-limited bang-coast-bang arriving at T (issue 12)")
    p.add_argument("--execution", choices=("tau", "optimal"), default=None,
                   help="tau (the thesis's arrival at T - tau and hold) or optimal (natural controller: "
                        "feed-forward burns, natural motion for the full T, issue 12; spin controller with the "
                        "axis target ending in the spin: burns in place of the reference's rate steps, issue 14); "
                        "default: the design's (optimal for the sail family, else tau)")
    p.add_argument("--T", type=positive_float, help="manoeuvre time [s] (default: the case's, 120 s)")
    p.add_argument("--vehicle", help="custom manoeuvre: vehicle (nanosat_A, nanosat_B)")
    p.add_argument("--q0", type=finite_float, nargs=4, metavar="Q", help="custom: start attitude")
    p.add_argument("--qf", type=finite_float, nargs=4, metavar="Q", help="custom: target attitude")
    p.add_argument("--env", choices=("full", "ideal"), default="full", help="disturbances on (full) or off")
    p.add_argument("--gains", type=positive_float, nargs=2, metavar=("KW", "KQ"),
                   help="PD gains (default: the vehicle's design rule, pyharness/gain_design.py)")
    p.add_argument("--coast", type=positive_float, help="coast switch-off threshold on |w - w_d| [rad/s]")
    p.add_argument("--spin-v", type=positive_float,
                   help=f"spin rate [rad/s] (default: the sail case's, else {cl.NANOSAT_SPIN_V})")
    p.add_argument("--end", choices=("rest", "spin"),
                   help="spin/purespin: end at rest or spinning about body x (default: spin for sail cases, else rest); "
                        "qf --end spin: quaternion feedback to the target's spin state (docs/derivations.md §18)")
    p.add_argument("--target", choices=("host", "cortex-m3", "cortex-m4f"), default="host",
                   help="run the flight module on the host or as emulated Cortex-M code (processor in the loop)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--plot", metavar="DIR", help="write PNG plots to DIR")
    p.set_defaults(func=run)


def _scenario(args) -> cl.Scenario:
    if args.scenario is not None:
        if args.vehicle or args.q0 or args.qf:
            raise UsageError("give a case name or --vehicle/--q0/--qf, not both")
        try:
            return cl.scenario(args.scenario, args.T)
        except KeyError as exc:
            raise UsageError(str(exc.args[0])) from None
    if not (args.vehicle and args.q0 and args.qf and args.T):
        raise UsageError("a custom manoeuvre needs --vehicle, --q0, --qf and --T")
    if not args.vehicle.startswith("nanosat"):
        raise UsageError("closed-loop runs support the nanosat vehicles (reaction wheels)")
    try:
        return cl.custom(args.vehicle, unit_quaternion(args.q0, "--q0"), unit_quaternion(args.qf, "--qf"), args.T)
    except KeyError as exc:
        raise UsageError(str(exc.args[0])) from None


def run(args) -> int:
    if args.plot:
        check_output_dir(args.plot, "--plot")  # before the run, not after it
    sc = _scenario(args)
    spinning = args.controller in ("spin", "purespin", "spintarget")
    end = args.end or ("spin" if (sc.spin_v is not None and spinning) or args.controller == "spintarget" else "rest")
    if end == "spin" and not (spinning or args.controller == "qf"):
        raise UsageError("--end spin needs --controller spin, purespin, spintarget or qf")
    if end == "rest" and args.controller == "spintarget":
        raise UsageError("--controller spintarget ends in the pure spin (--end spin)")
    spin_v = args.spin_v or (sc.spin_v if sc.spin_v is not None else cl.NANOSAT_SPIN_V)
    if args.execution == "optimal" and args.controller not in ("natural", "spin"):
        raise UsageError("--execution optimal needs --controller natural or spin")
    sc = replace(sc, execution=args.execution)
    r = cl.run(sc, args.controller, gains=tuple(args.gains) if args.gains else None, environment=args.env,
               coast_rad_s=args.coast or 0.0, spin_v=spin_v, end=end, binding=pil.binding_for(args.target))
    plots = []
    if args.plot:
        from pyharness.report import plot_run
        plots = [str(p) for p in plot_run(r, args.plot)]
    if args.json:
        payload = r.to_json()
        payload["execution"] = r.execution
        payload["plots"] = plots
        emit_json("simulate", payload)
    else:
        print(f"{sc.name}: {args.controller}{' (optimal execution commanded)' if r.execution == 'optimal' else ''}, T = {sc.T_s:g} s, {args.env} environment, "
              f"gains k_w = {r.gains[0]:.4g}, k_q = {r.gains[1]:.4g}")
        print(f"  status                 {r.status} (fallback: {r.fallback})")
        print(f"  accumulated torque IN  {r.accumulated_torque_Nms:.5f} N m s (motors {r.accumulated_motor_torque_Nms:.5f})")
        print(f"  final q                {' '.join(f'{x:.5f}' for x in r.final_q)}  (max error {r.final_q_error_max:.1e})")
        print(f"  final |w|              {r.final_rate_rad_s:.2e} rad/s, angle error {r.final_angle_error_rad:.2e} rad")
        print(f"  peak torque / rate / h {r.max_torque_Nm:.2e} N m, {r.peak_rate_rad_s:.2e} rad/s, "
              f"{r.max_wheel_momentum_Nms:.2e} N m s")
        for p in plots:
            print(f"  wrote {p}")
    return 0 if r.status == "ok" else EXIT_FAILED

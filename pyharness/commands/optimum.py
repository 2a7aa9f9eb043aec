"""`geoslew optimum`: the least accumulated torque of a rest-to-rest manoeuvre, computed with
CasADi + IPOPT and verified by re-integration (pyharness.optimum, docs/derivations.md §11).

    geoslew optimum NM-A [--accounting body|motor] [--no-rate-limit] [--starts 2] [--json] [--plot DIR]
    geoslew optimum --vehicle nanosat_A --q0 1 0 0 0 --qf .5 .5 .5 .5 --T 120 [...]
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pyharness.commands.common import (UsageError, check_output_dir, emit_json, finite_float, positive_float,
                                       unit_quaternion)


def register(sub: Any) -> None:
    p = sub.add_parser("optimum", help="numerical least-accumulated-torque manoeuvre (CasADi/IPOPT), verified")
    p.add_argument("scenario", nargs="?", help="case name (NM-A ... NM-J)")
    p.add_argument("--vehicle", help="custom manoeuvre: vehicle with reaction wheels (nanosat_A, nanosat_B)")
    p.add_argument("--q0", type=finite_float, nargs=4, metavar="Q", help="custom: start attitude")
    p.add_argument("--qf", type=finite_float, nargs=4, metavar="Q", help="custom: target attitude")
    p.add_argument("--T", type=positive_float, help="manoeuvre time [s] (default: the case's, 120 s)")
    p.add_argument("--accounting", choices=("body", "motor"), default="body",
                   help="minimise the body torque (the thesis's IN) or the wheel motor torque")
    p.add_argument("--no-rate-limit", action="store_true", help="drop the torque-rate limit du_max")
    p.add_argument("--starts", type=int, default=2, help="starting guesses tried (natural roots, eigen-axis)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--plot", metavar="DIR", help="write a PNG of the torque and rate histories to DIR")
    p.set_defaults(func=run)


def _manoeuvre(args):
    from pyharness import optimum as opt

    rate = not args.no_rate_limit
    if args.scenario is not None:
        if args.vehicle or args.q0 or args.qf:
            raise UsageError("give a case name or --vehicle/--q0/--qf, not both")
        try:
            return opt.manoeuvre_for_case(args.scenario, rate_limit=rate, T_s=args.T)
        except (KeyError, ValueError) as exc:
            raise UsageError(str(exc.args[0])) from None
    if not (args.vehicle and args.q0 and args.qf and args.T):
        raise UsageError("a custom manoeuvre needs --vehicle, --q0, --qf and --T (or a case name)")
    from pyharness.vehicles import load_vehicle

    try:
        v = load_vehicle(args.vehicle)
        return opt.manoeuvre_for(v, unit_quaternion(args.q0, "--q0"), unit_quaternion(args.qf, "--qf"), args.T,
                                 rate_limit=rate)
    except (KeyError, ValueError) as exc:
        raise UsageError(str(exc.args[0])) from None


def to_json(r) -> dict:
    m = r.manoeuvre
    return {
        "status": r.status,
        "manoeuvre": {"name": m.name, "inertia_kgm2": list(m.inertia_kgm2), "q0": list(m.q_i), "qf": list(m.q_f),
                      "t_s": m.T_s, "u_max_nm": m.u_max_Nm, "du_max_nm_s": m.du_max_Nm_s},
        "accounting": r.accounting,
        "in_nms": r.in_nms, "in_body_nms": r.in_body_nms, "in_motor_nms": r.in_motor_nms,
        "final_angle_error_rad": r.final_angle_error_rad, "final_rate_rad_s": r.final_rate_rad_s,
        "max_torque_nm": r.max_torque_Nm, "max_torque_rate_nm_s": r.max_torque_rate_Nm_s,
        "burn_first_s": r.burn_s[0], "burn_last_s": r.burn_s[1], "coast_fraction": r.coast_fraction,
        "intervals": r.intervals, "start": r.start,
        "ipopt": r.ipopt, "optimality_check": r.primer,
        "local_optimum": True,
    }


def plot(r, d: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    t = r.t_s
    u = r.u_Nm
    tu = t if u.shape[0] == t.size else t[:-1]
    for i, name in enumerate("xyz"):
        ax[0].step(tu, u[:, i] * 1e3, where="post" if u.shape[0] != t.size else "mid", label=f"u_{name}")
        ax[1].plot(t, r.w_rad_s[:, i], label=f"w_{name}")
    ax[0].set_ylabel("torque [mN m]")
    ax[0].legend(loc="upper right")
    ax[1].set_ylabel("body rate [rad/s]")
    ax[1].set_xlabel("t [s]")
    ax[1].legend(loc="upper right")
    m = r.manoeuvre
    fig.suptitle(f"{m.name}: least {r.accounting} torque, IN = {r.in_nms * 1e3:.4f} e-3 N m s "
                 f"(burns {r.burn_s[0]:.2f} s / {r.burn_s[1]:.2f} s)")
    for a in ax:
        a.grid(alpha=0.3)
    path = d / f"optimum_{m.name}_{r.accounting}.png".replace("/", "-")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def run(args) -> int:
    if args.starts < 1 or args.starts > 6:
        raise UsageError("--starts must be 1..6")
    d = check_output_dir(args.plot, "--plot") if args.plot else None
    m = _manoeuvre(args)
    from pyharness import optimum as opt

    r = opt.solve(m, args.accounting, starts=args.starts)
    plots = [str(plot(r, d))] if d is not None else []
    if args.json:
        payload = to_json(r)
        payload["plots"] = plots
        emit_json("optimum", payload)
    else:
        print(f"{m.name}: least {args.accounting}-torque rest-to-rest manoeuvre, T = {m.T_s:g} s, "
              f"|u_i| <= {m.u_max_Nm:g} N m" + (f", |du_i/dt| <= {m.du_max_Nm_s:g} N m/s" if m.du_max_Nm_s else ""))
        print(f"  status {r.status} (IPOPT {r.ipopt['return_status']}, {r.ipopt['iterations']} iterations, "
              f"start: {r.start})")
        print(f"  IN = {r.in_nms:.6g} N m s ({args.accounting}); body {r.in_body_nms:.6g}, motor {r.in_motor_nms:.6g}")
        print(f"  re-integrated (solve_ivp DOP853): attitude error {r.final_angle_error_rad:.2e} rad, "
              f"|w(T)| {r.final_rate_rad_s:.2e} rad/s")
        print(f"  burns {r.burn_s[0]:.3f} s and {r.burn_s[1]:.3f} s, torque-free {100 * r.coast_fraction:.1f}% of T; "
              f"max |u_i| {r.max_torque_Nm:.4g} N m")
        pr = r.primer
        if pr.get("test") == "primer":
            print(f"  optimality: primer test (minimum principle from the shooting multipliers): largest "
                  f"Hamiltonian gap {pr['max_hamiltonian_gap']:.2e}; KKT inf_pr {pr.get('inf_pr', float('nan')):.1e},"
                  f" inf_du {pr.get('inf_du', float('nan')):.1e}. A local optimum.")
        else:
            print(f"  optimality: {pr['note']}: inf_pr {pr.get('inf_pr', float('nan')):.1e}, "
                  f"inf_du {pr.get('inf_du', float('nan')):.1e}. A local optimum.")
        for p in plots:
            print(f"  plot: {p}")
    return 0 if r.status == "ok" else 3

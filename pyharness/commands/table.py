"""`geoslew table 3|4.4|4.6|4.7|4.8|5.4|5.6|5.7|5.8|optimum|actuators`: the thesis's figures beside ours, % saving, CSV.

- 3: Chapter 3, SE(2) robot: printed (H, M, c) of Section 3.4.1 and their miss beside the exact
  parameters of the C planner (double), and the obstacle case (pyharness/commands/se2.py).

Runs are closed-loop in the full environment with the stored tuned gains (thesis gains
where none are stored). What is compared, per table:
- 4.4: NM-A..E, quaternion feedback vs natural-motion tracking (T = 120 s).
- 4.6: NM-F..J on the slightly asymmetric spacecraft B, as the thesis: the flight module
  plans and tracks the asymmetric natural motion (plan_asym.h, asym.h: its planning inertia
  is not axisymmetric, fsw.h GS_FSW_AXI_TOL), beside the axisymmetric reference planned for
  diag(J1, mean(J2, J3)) flown on the same true body, and quaternion feedback. All three fly
  the vehicle's designed default gains (pyharness/gain_design.py, nothing per case).
- 4.7: NM-A references planned for spacecraft A flown on bodies with other inertias.
- 4.8: NM-A with T = 50, 120, 220, 420 s.
- 5.7: NM-A..E, spin-repointing references (v = 5.236e-3 rad/s) against the thesis's
  pure-spin benchmark rebuilt from its text, one row per reading of the text, and our
  eigen-axis constant-rate pure spin as a labelled extra (pyharness/commands/table_spin.py).
- actuators: Section 5.6, sliding masses, control vanes and magnetorquers sized from the
  sail runs' torque histories (pyharness/commands/table_actuators.py).
- 5.8: NM-A..E, QF vs natural vs spin repointing brought to rest.
- 5.4, 5.6: the solar-sail cases SR-A..C and SR-D..H (pyharness/commands/table_sails.py:
  designed gains, not per-case ones; --json, --plot DIR, --controllers).
- optimum: NM-A..E against the numerical least-torque optimum, both accountings
  (pyharness/commands/table_optimum.py; disturbance-free, whatever --env says).
"""

from __future__ import annotations

from typing import Any

from dataclasses import replace

import numpy as np
from tqdm import tqdm

from pyharness import closed_loop as cl
from pyharness.cases import load_cases
from pyharness.commands.common import UsageError, check_output_dir, check_output_file
from pyharness.report import format_table, saving_percent, write_csv
from pyharness.vehicles import load_vehicle

TABLES = ("3", "4.4", "4.6", "4.7", "4.8", "5.4", "5.6", "5.7", "5.8", "optimum", "actuators")
#: tables with a --json payload (command "table", schema pyharness/schemas/table.schema.json)
JSON_TABLES = ("5.4", "5.6", "5.7", "actuators")
AXI = ["NM-A", "NM-B", "NM-C", "NM-D", "NM-E"]
ASY = ["NM-F", "NM-G", "NM-H", "NM-I", "NM-J"]
# Table 4.7 inertias and the thesis's IN for N.M(Axi), N.M(Asy), Q.F.
T47 = [((0.0109, 0.0504, 0.0506), 0.0023, 0.0022, 0.0069),
       ((0.0164, 0.075, 0.025), 0.0033, 0.0018, 0.0106),
       ((0.0218, 0.1, 0.05), 0.0047, 0.003, 0.0123)]
T48 = [(50.0, 0.0148, 0.0083), (120.0, 0.0068, 0.0022), (220.0, 0.0061, 0.0011), (420.0, 0.0043, 0.00057)]


def register(sub: Any) -> None:
    p = sub.add_parser("table", help="reproduce a thesis table (ours beside the thesis's), write CSV")
    p.add_argument("table", choices=TABLES)
    p.add_argument("--csv", metavar="PATH", help="also write the table as CSV to PATH (default: no file)")
    p.add_argument("--env", choices=("full", "ideal"), default="full")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--plot", metavar="DIR", help="tables optimum, 5.7, actuators: also write PNG plots to DIR; "
                   "5.4/5.6: one PNG per case (body x on the sphere, rates, torques, wheel momentum)")
    p.add_argument("--json", action="store_true", help="tables 5.4, 5.6, 5.7 and actuators: one JSON object on stdout")
    p.add_argument("--cases", metavar="LIST", help="comma-separated cases (5.7: NM-A..E; actuators: SR-x/k, "
                   "default all 16)")
    p.add_argument("--controller", choices=("spin", "purespin", "qf"), default="spin",
                   help="table actuators: the controller of the sail runs (default spin)")
    p.add_argument("--actuators", choices=("ideal", "limited"), default="limited",
                   help="table actuators: fly with the vehicle's own actuators (limited, default: the runs of "
                   "tables 5.4/5.6, which meet their constraints) or with its limits lifted (ideal)")
    p.add_argument("--dt", type=float, default=0.1, metavar="S",
                   help="table actuators: control period of the sail runs [s] (default 0.1, as tables 5.4/5.6)")
    p.add_argument("--plan-reserve", type=float, default=0.0, metavar="S",
                   help="table actuators: plan onboard over the first S seconds of each run at 4,096 units a step "
                   "(default 0: the run's own planning configuration, as tables 5.4/5.6)")
    p.add_argument("--controllers", nargs="+", choices=("spin", "spintarget", "purespin", "qf"), default=None,
                   help="5.4/5.6: which controllers to fly (default: spin spintarget purespin qf; spintarget = the "
                   "thesis's pure-spin benchmark (P.S.), purespin = our eigen-axis pure spin (extra), qf = "
                   "quaternion feedback to the spin state; spin is always flown)")
    p.set_defaults(func=run)


def _in(r: cl.Result) -> float:
    return r.accumulated_torque_Nms


def build(table: str, env: str = "full", progress: bool = True) -> tuple[str, list[str], list[list]]:
    if table == "3":
        return _table_3()
    if table == "optimum":
        from pyharness.commands import table_optimum

        title, header, rows, _ = table_optimum.build(progress)
        return title, header, rows
    cases = load_cases()["natural_motion"]["cases"]
    jobs: list = []
    if table in ("4.4", "4.6", "5.8", "5.7"):
        names = ASY if table == "4.6" else AXI
        ctrls = {"4.4": ["qf", "natural"], "4.6": ["qf", "natural", "natural-axi"], "5.8": ["qf", "natural", "spin"],
                 "5.7": ["purespin", "spin"]}[table]
        jobs = [(n, c) for n in names for c in ctrls]
    elif table == "4.7":
        jobs = [(j, c) for j, *_ in T47 for c in ("qf", "natural")]
    elif table == "4.8":
        jobs = [(T, c) for T, *_ in T48 for c in ("qf", "natural")]
    else:
        raise UsageError(f"unknown table {table}")
    res: dict = {}
    for key, c in tqdm(jobs, desc=f"table {table}", disable=not progress, leave=False):
        if table == "4.7":
            sc = cl.Scenario(f"NM-A J={key}", "nanosat_A", cl.scenario("NM-A").q0, cl.scenario("NM-A").qf, 120.0,
                             inertia_kgm2=key, fsw_inertia_kgm2=(0.0109, 0.05, 0.05))
            g = cl.tuned_gains("NM-A", c) or cl.thesis_gains(c)
            res[(key, c)] = cl.run(sc, c, gains=g, environment=env, keep_record=False)
        elif table == "4.8":
            res[(key, c)] = cl.run(cl.scenario("NM-A", key), c, gains="thesis-tuned", environment=env,
                                   keep_record=False)
        elif table == "4.6":
            sc = cl.scenario(key)
            if c == "natural-axi":   # the same true body; the flight module plans its axisymmetrised inertia
                j = np.diag(load_vehicle(sc.vehicle).inertia_kgm2)
                sc = replace(sc, fsw_inertia_kgm2=(float(j[0]), *(2 * [float(0.5 * (j[1] + j[2]))])))
            res[(key, c)] = cl.run(sc, c.split("-")[0], environment=env, keep_record=False)
        else:
            end = "spin" if table == "5.7" else "rest"
            # the thesis tuned per case: its tables are reproduced with the per-case gains
            res[(key, c)] = cl.run(cl.scenario(key), c, gains="thesis-tuned", environment=env, end=end,
                                   keep_record=False)

    def ok(r: cl.Result) -> str:
        return "yes" if r.meets_constraints else "NO"

    if table == "4.6":
        header = ["case", "thesis_QF", "thesis_NM", "thesis_saving_%", "ours_QF", "ours_NM_asym", "ours_saving_%",
                  "ours_NM_axi", "asym/axi", "QF_meets", "NM_asym_meets", "NM_axi_meets", "NM_asym_fallback",
                  "NM_axi_fallback"]
        rows = []
        for n in ASY:
            q, m, a = res[(n, "qf")], res[(n, "natural")], res[(n, "natural-axi")]
            rows.append([n, cases[n]["IN_qf"], cases[n]["IN_natural_asym"],
                         saving_percent(cases[n]["IN_qf"], cases[n]["IN_natural_asym"]),
                         _in(q), _in(m), saving_percent(_in(q), _in(m)), _in(a), _in(m) / _in(a),
                         ok(q), ok(m), ok(a), m.fallback, a.fallback])
        title = f"Table 4.6: spacecraft B, IN [N m s], T = 120 s, designed default gains, {env} environment"
    elif table == "4.4":
        th = "IN_natural"
        header = ["case", "thesis_QF", "thesis_NM", "thesis_saving_%", "ours_QF", "ours_NM", "ours_saving_%",
                  "ours_NM/QF", "QF_meets", "NM_meets"]
        rows = []
        for n in AXI:
            q, m = res[(n, "qf")], res[(n, "natural")]
            rows.append([n, cases[n]["IN_qf"], cases[n][th], saving_percent(cases[n]["IN_qf"], cases[n][th]),
                         _in(q), _in(m), saving_percent(_in(q), _in(m)), _in(m) / _in(q), ok(q), ok(m)])
        title = f"Table {table}: accumulated torque IN [N m s], T = 120 s, {env} environment"
    elif table == "4.7":
        header = ["J1", "J2", "J3", "thesis_NM_axi", "thesis_NM_asy", "thesis_QF", "ours_NM_axi", "ours_QF",
                  "ours_saving_%", "NM_meets", "QF_meets"]
        rows = []
        for j, a, s, qf in T47:
            q, m = res[(j, "qf")], res[(j, "natural")]
            rows.append([*j, a, s, qf, _in(m), _in(q), saving_percent(_in(q), _in(m)), ok(m), ok(q)])
        title = f"Table 4.7: NM-A axisymmetric references on other inertias, IN [N m s], {env} environment"
    elif table == "4.8":
        header = ["T_s", "thesis_QF", "thesis_NM", "thesis_saving_%", "ours_QF", "ours_NM", "ours_saving_%",
                  "QF_meets", "NM_meets"]
        rows = []
        for T, qf, nm in T48:
            q, m = res[(T, "qf")], res[(T, "natural")]
            rows.append([T, qf, nm, saving_percent(qf, nm), _in(q), _in(m), saving_percent(_in(q), _in(m)), ok(q), ok(m)])
        title = f"Table 4.8: NM-A, IN [N m s] against manoeuvre time, {env} environment"
    elif table == "5.7":
        header = ["case", "thesis_PS", "thesis_SR", "thesis_saving_%", "ours_PS", "ours_SR", "ours_saving_%",
                  "PS_meets", "SR_meets", "SR_fallback"]
        rows = []
        for n in AXI:
            p, r = res[(n, "purespin")], res[(n, "spin")]
            rows.append([n, cases[n]["IN_pure_spin"], cases[n]["IN_spin_repoint_rest"],
                         saving_percent(cases[n]["IN_pure_spin"], cases[n]["IN_spin_repoint_rest"]),
                         _in(p), _in(r), saving_percent(_in(p), _in(r)), ok(p), ok(r), r.fallback])
        title = f"Table 5.7: spin repointing (v = 5.236e-3 rad/s), IN [N m s], {env} environment"
    else:
        header = ["case", "thesis_QF", "thesis_NM", "thesis_SR", "ours_QF", "ours_NM", "ours_SR", "SR_fallback",
                  "SR_meets"]
        rows = [[n, cases[n]["IN_qf"], cases[n]["IN_natural"], cases[n]["IN_spin_repoint_rest"],
                 _in(res[(n, "qf")]), _in(res[(n, "natural")]), _in(res[(n, "spin")]), res[(n, "spin")].fallback,
                 ok(res[(n, "spin")])] for n in AXI]
        title = f"Table 5.8: QF, natural motion, spin repointing to rest, IN [N m s], {env} environment"
    return title, header, rows


def _table_3() -> tuple[str, list[str], list[list]]:
    """Chapter 3 (SE(2) robot): the printed examples and the obstacle case beside ours."""
    from pyharness.commands.se2 import table3
    return table3()


def _run_json_table(args, path, plot_dir) -> int:
    """Tables 5.7 and actuators: human table (default), --json, --csv, --plot."""
    from pyharness.commands.common import emit_json

    cases = [c.strip() for c in args.cases.split(",") if c.strip()] if args.cases else None
    progress = not args.no_progress and not args.json
    if args.table == "5.7":
        from pyharness.commands import table_spin as mod

        if cases and any(c not in mod.CASES for c in cases):
            raise UsageError(f"table 5.7 cases are {', '.join(mod.CASES)}")
        doc = mod.compute(cases, args.env, progress)
        header, rows = mod.HEADER, mod.rows_of(doc)
        title = (f"Table 5.7: pure spin (P.S.) vs spin repointing (S.R.), v = {doc['v_rad_s']:g} rad/s, "
                 f"T = {doc['t_s']:g} s, IN [N m s], {args.env} environment")
        extra = mod.verdict_lines(doc)
        if plot_dir is not None:
            doc["plots"] = [str(mod.plot(doc, plot_dir))]
    else:
        from pyharness.commands import table_actuators as mod

        doc = mod.compute(cases, args.controller, args.env, progress, plot_dir=plot_dir, actuators=args.actuators,
                          dt_s=args.dt, plan_reserve_s=args.plan_reserve)
        header, rows = mod.HEADER, mod.rows_of(doc)
        title = (f"Section 5.6 actuator study ({args.controller} runs, {args.actuators} actuators, dt {args.dt:g} s, "
                 f"{args.env} environment): sliding masses "
                 "(eq 5.51/5.52), control vanes (eq 5.53, four vanes), magnetorquer dipole (eq 5.4)")
        extra = ["closed_loop: the control torque the run applied; reference: J dw_d/dt + w_d x J w_d of the "
                 "reference flown (none after a fallback to quaternion feedback)",
                 f"ours rows: sized on {mod.sizing_source(doc)} (limited actuators: the applied torque of the runs "
                 "that met their constraints; ideal: the reference demand)"]
    if path is not None:
        write_csv(path, header, rows)
        doc["csv"] = str(path)
    if args.json:
        emit_json("table", doc)
        return 0
    specs = [(".1f" if h.endswith("_%") else ".3f" if "/" in h else ".4g") for h in header]
    print(format_table(title, header, rows, specs))
    for line in extra:
        print(line)
    if path is not None:
        print(f"wrote {path}")
    for p in doc.get("plots", []):
        print(f"wrote {p}")
    return 0


def run(args) -> int:
    path = check_output_file(args.csv, "--csv") if args.csv else None  # before the runs
    plot_dir = check_output_dir(args.plot, "--plot") if args.plot else None
    if args.table in ("5.4", "5.6"):
        if args.cases:   # every SR case of the table is flown: a list would be silently ignored
            raise UsageError("--cases is for tables 5.7 and actuators")
        return _run_sails(args, path, plot_dir)
    if args.table in JSON_TABLES:
        return _run_json_table(args, path, plot_dir)
    if args.json:
        raise UsageError(f"--json is for tables {', '.join(JSON_TABLES)}")
    if args.cases:
        raise UsageError("--cases is for tables 5.7 and actuators")
    if plot_dir is not None and args.table != "optimum":
        raise UsageError("--plot is for tables optimum, 5.4, 5.6, 5.7 and actuators")
    title, header, rows = build(args.table, args.env, progress=not args.no_progress)
    specs = [".4g" if isinstance(v, float) else "" for v in rows[0]]
    specs = [(".1f" if h.endswith("_%") else ".3f" if "/" in h else s) for h, s in zip(header, specs)]
    print(format_table(title, header, rows, specs))
    if path is not None:
        write_csv(path, header, rows)
        print(f"wrote {path}")
    if plot_dir is not None:
        from pyharness.commands import table_optimum

        print(f"wrote {table_optimum.plot(rows, plot_dir)}")
    return 0


def _run_sails(args, path, plot_dir) -> int:
    """Tables 5.4 / 5.6 (pyharness/commands/table_sails.py)."""
    from pyharness.commands import table_sails
    from pyharness.commands.common import emit_json

    ctrls = tuple(dict.fromkeys(["spin", *(args.controllers or table_sails.CONTROLLERS)]))
    title, header, rows, plots = table_sails.build(args.table, args.env, progress=not args.no_progress,
                                                   plot_dir=plot_dir, controllers=ctrls)
    if path is not None:
        write_csv(path, header, rows)
    if args.json:
        emit_json("table", table_sails.to_json(args.table, args.env, header, rows, plots))
        return 0
    specs = [".4g" if isinstance(v, float) else "" for v in rows[0]]
    print(format_table(title, header, rows, specs))
    if path is not None:
        print(f"wrote {path}")
    for p in plots:
        print(f"wrote {p}")
    return 0

"""`geoslew table 5.4` and `geoslew table 5.6` (issue 14): the solar-sail manoeuvres of the
thesis's Tables 5.3-5.6 flown in closed loop, ours beside the thesis's IN.

Each case (SR-A..C: sail A, geocentric, reaction wheels with eq 5.50 magnetorquer
desaturation; SR-D..H: sail B, heliocentric, the rate-limited continuous torque actuator)
is flown four ways with the designed gains (pyharness/gain_design.py, never keyed on a
case): spin repointing with the onboard plan (the sail family: only the direction of body x
is commanded, Section 5.4); the thesis's pure-spin benchmark (P.S., `spintarget`,
docs/derivations.md §12 and §20: the target's pure spin about body x, q_d(t) = q_f (x)
exp(v t e_x), passing through q_f at t = 0, tracked from t = 0 by the spin end's loop with
`gain_design.pure_spin_benchmark_gains`, ending in that spin); our eigen-axis constant-rate
pure spin (`purespin`, a labelled extra column, `*_ps_eigen_*`); and quaternion feedback to
the target's spin state (`qf` with end "spin", docs/derivations.md §18: a regulator to the
nearest attitude with body x on target, spinning at v, phase free, gains by
`gain_design.qf_spin_gains`), all four ending in the pure spin at v relative to the RTN
frame. Sail A is flown with the
thesis's wheel accounting (torque and rate limits kept, momentum not bounded by the plant:
Section 5.4.1 states that both methods saturate the 12 N m s wheels); the peak wheel
momentum the run needed is reported.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from pyharness import closed_loop as cl
from pyharness.cases import load_cases

TABLE_CASES = {"5.4": ("SR-A", "SR-B", "SR-C"), "5.6": ("SR-D", "SR-E", "SR-F", "SR-G", "SR-H")}
CONTROLLERS = ("spin", "spintarget", "purespin", "qf")
#: When the P.S. benchmark's reference passes through q_f (docs/derivations.md §12: t_a = 0,
#: Lemma 7 started at the target); "T-tau" and "T" are the other readings of the text.
PS_ANCHOR = "0"
#: The thesis's Section 5.4 pure-spin gains (thesis_cases.json gains_SRB.pure_spin), a reading.
THESIS_PS_GAINS = "thesis"
HEADER = ["case", "v_rad_s", "t_s", "thesis_in_ps_nms", "thesis_in_sr_nms", "ours_in_sr_nms", "ours_in_ps_nms",
          "ours_in_qf_nms", "sr_over_thesis", "ps_over_thesis", "sr_over_qf", "sr_meets", "ps_meets", "qf_meets",
          "sr_q_error_max", "sr_rate_error_rad_s", "sr_body_x_error_rad", "sr_fallback", "sr_plan_status",
          "sr_max_wheel_momentum_nms", "sr_peak_torque_nm", "wall_s_per_run",
          # the P.S. column is the thesis's benchmark (spintarget); the eigen-axis pure spin is the extra
          "ps_controller", "ps_k_w_per_s", "ps_k_q_per_s2", "ps_q_error_max", "ps_rate_error_rad_s",
          "ps_body_x_error_rad", "ps_max_wheel_momentum_nms", "ours_in_ps_eigen_nms", "ps_eigen_over_thesis",
          "ps_eigen_meets"]


def case_names(table: str) -> list[str]:
    sails = load_cases()["solar_sail"]
    cases = {**sails["geocentric_cases"], **sails["heliocentric_cases"]}
    return [f"{b}/{k + 1}" for b in TABLE_CASES[table] for k in range(len(cases[b]["results"]))]


def thesis_row(name: str) -> dict[str, Any]:
    sails = load_cases()["solar_sail"]
    cases = {**sails["geocentric_cases"], **sails["heliocentric_cases"]}
    base, _, idx = name.partition("/")
    return cases[base]["results"][int(idx) - 1]


def body_x_error(r: cl.Result) -> float:
    """Angle [rad] between body x at T and at the target attitude (the thesis's check, eq 5.3)."""
    from pyharness.reference.quat import rotate
    ex = np.array([1.0, 0.0, 0.0])
    a = rotate(np.asarray(r.final_q), ex)
    target = r.fsw_log["q_d"][-1] if r.fsw_log is not None else np.asarray(r.scenario.qf)
    b = rotate(np.asarray(target, dtype=float), ex)
    return float(math.atan2(np.linalg.norm(np.cross(a, b)), float(a @ b)))


def flown_scenario(name: str) -> cl.Scenario:
    """The case as the tables fly it: every controller ends in the pure spin (quaternion
    feedback: to the spin state, docs/derivations.md §18); sail A with the thesis's wheel
    accounting (momentum not bounded, torque and torque-rate limits kept). The actuator study
    (pyharness/commands/table_actuators.py) flies the same scenario."""
    sc = cl.scenario(name)
    return replace(sc, end="spin", wheel_momentum="unlimited" if sc.vehicle == "sail_A" else "limited")


def fly(name: str, controller: str, env: str = "full") -> tuple[cl.Result, float]:
    """Fly one case as the tables do (`flown_scenario`; "spintarget": `fly_pure_spin`)."""
    if controller == "spintarget":
        return fly_pure_spin(name, env)
    sc = flown_scenario(name)
    t = time.perf_counter()
    r = cl.run(sc, controller, environment=env)
    return r, time.perf_counter() - t


def pure_spin_run_args(name: str, gains: str = "designed", anchor: str = PS_ANCHOR) -> tuple[cl.Scenario, dict]:
    """The P.S. benchmark of a case (docs/derivations.md §12, §20): the flown scenario with the
    goal q_g whose pure spin q_g (x) exp(v (t - T + tau) e_x) passes through q_f at t_a
    (`anchor`), and the `closed_loop.run` keywords: the spin end's design of the vehicle
    (`gain_design.pure_spin_benchmark_gains`; `gains="thesis"`: the thesis's Section 5.4
    pure-spin k_w 2.1, k_q 0.036 with the same integral action), the sail's spin start."""
    from pyharness import gain_design as gd
    from pyharness.commands.table_spin import anchored_goal
    from pyharness.vehicles import load_vehicle
    sc = flown_scenario(name)
    veh = load_vehicle(sc.vehicle)
    p = gd.params_for(veh.name, "spin")
    tau0 = float(load_cases()["natural_motion"]["stabilise_tau_s"])
    g = gd.pure_spin_benchmark_gains(veh, sc.T_s, tau0, 0.1, p, sc.spin_v)
    tau = g.pop("tau")
    if gains == THESIS_PS_GAINS:
        pg = load_cases()["solar_sail"]["gains_SRB"]["pure_spin"]
        g["k_w_track"], g["k_q_track"] = float(pg["k_w"]), float(pg["k_q"])
    elif gains != "designed":
        raise ValueError(f"gains must be 'designed' or 'thesis', not {gains!r}")
    k = (g.pop("k_w_track"), g.pop("k_q_track"))
    goal = anchored_goal(sc.qf, sc.spin_v, sc.T_s, tau, anchor)
    return replace(sc, qf=tuple(float(x) for x in goal)), dict(gains=k, design=p, tau_s=tau, spin_v=sc.spin_v,
                                                                fsw_overrides=g)


def fly_pure_spin(name: str, env: str = "full", gains: str = "designed", anchor: str = PS_ANCHOR,
                  **kw: Any) -> tuple[cl.Result, float]:
    """Fly the thesis's pure-spin benchmark of a case (`pure_spin_run_args`); `kw` go to
    `closed_loop.run` (e.g. keep_record=False)."""
    sc, args = pure_spin_run_args(name, gains, anchor)
    t = time.perf_counter()
    r = cl.run(sc, "spintarget", environment=env, **{**args, **kw})
    return r, time.perf_counter() - t


def _ratio(a: float | None, b: float | None) -> float | None:
    return None if a is None or b is None or b == 0.0 else a / b


def build(table: str, env: str = "full", progress: bool = True, plot_dir: Path | None = None,
          controllers=CONTROLLERS) -> tuple[str, list[str], list[list], list[str]]:
    from tqdm import tqdm
    rows, plots = [], []
    jobs = [(n, c) for n in case_names(table) for c in controllers]
    res: dict = {}
    for n, c in tqdm(jobs, desc=f"table {table}", disable=not progress, leave=False):
        res[(n, c)] = fly(n, c, env)
    for n in case_names(table):
        th = thesis_row(n)
        sr, wall = res[(n, "spin")]
        ps = res.get((n, "spintarget"), (None, 0.0))[0]
        pe = res.get((n, "purespin"), (None, 0.0))[0]
        qf = res.get((n, "qf"), (None, 0.0))[0]
        walls = [res[(n, c)][1] for c in controllers]
        in_sr = sr.accumulated_torque_Nms
        in_ps = ps.accumulated_torque_Nms if ps else None
        in_pe = pe.accumulated_torque_Nms if pe else None
        in_qf = qf.accumulated_torque_Nms if qf else None
        rows.append([n, th["v"], th["T_s"], th["IN_pure_spin"], th["IN_spin_repoint"], in_sr, in_ps, in_qf,
                     _ratio(in_sr, th["IN_spin_repoint"]), _ratio(in_ps, th["IN_pure_spin"]), _ratio(in_sr, in_qf),
                     "yes" if sr.meets_constraints else "NO",
                     None if ps is None else ("yes" if ps.meets_constraints else "NO"),
                     None if qf is None else ("yes" if qf.meets_constraints else "NO"),
                     sr.final_q_error_max, sr.final_rate_rad_s, body_x_error(sr), sr.fallback,
                     _status_name(sr.plan_status), sr.max_wheel_momentum_Nms, sr.max_torque_Nm,
                     float(np.mean(walls)),
                     None if ps is None else "spintarget", None if ps is None else ps.gains[0],
                     None if ps is None else ps.gains[1], None if ps is None else ps.final_q_error_max,
                     None if ps is None else ps.final_rate_rad_s, None if ps is None else body_x_error(ps),
                     None if ps is None else ps.max_wheel_momentum_Nms, in_pe, _ratio(in_pe, th["IN_pure_spin"]),
                     None if pe is None else ("yes" if pe.meets_constraints else "NO")])
        if plot_dir is not None:
            plots.append(str(plot_case(sr, plot_dir)))
            if ps is not None:
                plots.append(str(plot_case(ps, plot_dir, "pure spin benchmark", "ps")))
    vehicle = "sail A, geocentric 800 km" if table == "5.4" else "sail B, heliocentric 0.24 au"
    title = (f"Table {table}: {vehicle}, spin repointing (SR), the thesis's pure-spin benchmark (PS: the target's "
             f"pure spin from t = 0), our eigen-axis pure spin (PS eigen, extra) and quaternion feedback to the "
             f"spin state (QF), all ending in the pure spin; IN [N m s], {env} environment")
    return title, HEADER, rows, plots


def _status_name(st: int) -> str:
    from pyharness.flight import FLOAT
    return FLOAT.status_name(int(st))


def plot_case(r: cl.Result, out_dir: Path, label: str = "spin repointing", suffix: str = "spin") -> Path:
    """One PNG per case: body x on the unit sphere (orbit frame), body rates, control
    torques, wheel momentum (sail A) or actuator torque history."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from pyharness.reference.quat import rotate

    rec, log = r.record, r.fsw_log
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    x = rotate(rec.q, np.array([1.0, 0.0, 0.0]))
    fig = plt.figure(figsize=(11, 8))
    ax = fig.add_subplot(2, 2, 1, projection="3d")
    u, v = np.mgrid[0:2 * np.pi:30j, 0:np.pi:15j]
    ax.plot_wireframe(np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v), color="0.85", linewidth=0.4)
    ax.plot(x[:, 0], x[:, 1], x[:, 2], "b-", linewidth=1.2, label="body x")
    ax.scatter(*x[0], color="g", label="start")
    tgt = rotate(np.asarray(log["q_d"][-1], dtype=float), np.array([1.0, 0.0, 0.0]))
    ax.scatter(*tgt, color="r", marker="x", s=60, label="target")
    ax.set_xlabel("R"); ax.set_ylabel("T"); ax.set_zlabel("N")
    ax.set_title("body x in the RTN frame", fontsize=9)
    ax.legend(fontsize=7)
    t, tc = rec.t_s, rec.t_s[:-1]
    panels = [(2, "body rate rel. RTN (rad/s)", t, rec.w_B_rad_s, "w"),
              (3, "control torque (N m)", tc, rec.control_torque_Nm, "N"),
              (4, "wheel momentum (N m s)", t, rec.h_w_B_Nms, "h")]
    for k, ylabel, tt, y, sym in panels:
        a = fig.add_subplot(2, 2, k)
        for i in range(3):
            a.plot(tt, y[:, i], label=f"{sym}{i + 1}", linewidth=0.9)
        if r.switch_time_s is not None:
            a.axvline(r.switch_time_s, linestyle=":", color="k")
        a.set_xlabel("time (s)"); a.set_ylabel(ylabel); a.grid(True, alpha=0.3); a.legend(fontsize=7)
    fig.suptitle(f"{r.scenario.name} {label}, v = {r.scenario.spin_v:g} rad/s, T = {r.scenario.T_s:g} s, "
                 f"IN = {r.accumulated_torque_Nms:.4g} N m s, {r.status}", fontsize=10)
    fig.tight_layout()
    p = out / f"{r.scenario.name.replace('/', '_')}_{suffix}.png"
    fig.savefig(p, dpi=100)
    plt.close(fig)
    return p


def to_json(table: str, env: str, header: list[str], rows: list[list], plots: list[str]) -> dict[str, Any]:
    met = sum(1 for r in rows if r[header.index("sr_meets")] == "yes")
    return {"status": "ok" if met == len(rows) else "constraints_not_met", "table": table, "environment": env,
            "cases_meeting_constraints": met, "cases": [dict(zip(header, r)) for r in rows], "plots": plots}

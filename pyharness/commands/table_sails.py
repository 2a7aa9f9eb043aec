"""`geoslew table 5.4` and `geoslew table 5.6` (issue 14): the solar-sail manoeuvres of the
thesis's Tables 5.3-5.6 flown in closed loop, ours beside the thesis's IN.

Each case (SR-A..C: sail A, geocentric, reaction wheels with eq 5.50 magnetorquer
desaturation; SR-D..H: sail B, heliocentric, the rate-limited continuous torque actuator)
is flown three ways with the onboard plan and the designed gains (pyharness/gain_design.py,
never keyed on a case): spin repointing (the sail family: only the direction of body x is
commanded, Section 5.4), the pure-spin benchmark (`purespin`), and quaternion feedback to
the target's spin state (`qf` with end "spin", docs/derivations.md §18: a regulator to the
nearest attitude with body x on target, spinning at v, phase free, gains by
`gain_design.qf_spin_gains`), all three ending in the pure spin at v relative to the RTN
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
CONTROLLERS = ("spin", "purespin", "qf")
HEADER = ["case", "v_rad_s", "t_s", "thesis_in_ps_nms", "thesis_in_sr_nms", "ours_in_sr_nms", "ours_in_ps_nms",
          "ours_in_qf_nms", "sr_over_thesis", "ps_over_thesis", "sr_over_qf", "sr_meets", "ps_meets", "qf_meets",
          "sr_q_error_max", "sr_rate_error_rad_s", "sr_body_x_error_rad", "sr_fallback", "sr_plan_status",
          "sr_max_wheel_momentum_nms", "sr_peak_torque_nm", "wall_s_per_run"]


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
    """Fly one case as the tables do (`flown_scenario`)."""
    sc = flown_scenario(name)
    t = time.perf_counter()
    r = cl.run(sc, controller, environment=env)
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
        ps = res.get((n, "purespin"), (None, 0.0))[0]
        qf = res.get((n, "qf"), (None, 0.0))[0]
        walls = [res[(n, c)][1] for c in controllers]
        in_sr = sr.accumulated_torque_Nms
        in_ps = ps.accumulated_torque_Nms if ps else None
        in_qf = qf.accumulated_torque_Nms if qf else None
        rows.append([n, th["v"], th["T_s"], th["IN_pure_spin"], th["IN_spin_repoint"], in_sr, in_ps, in_qf,
                     _ratio(in_sr, th["IN_spin_repoint"]), _ratio(in_ps, th["IN_pure_spin"]), _ratio(in_sr, in_qf),
                     "yes" if sr.meets_constraints else "NO",
                     None if ps is None else ("yes" if ps.meets_constraints else "NO"),
                     None if qf is None else ("yes" if qf.meets_constraints else "NO"),
                     sr.final_q_error_max, sr.final_rate_rad_s, body_x_error(sr), sr.fallback,
                     _status_name(sr.plan_status), sr.max_wheel_momentum_Nms, sr.max_torque_Nm,
                     float(np.mean(walls))])
        if plot_dir is not None:
            plots.append(str(plot_case(sr, plot_dir)))
    vehicle = "sail A, geocentric 800 km" if table == "5.4" else "sail B, heliocentric 0.24 au"
    title = (f"Table {table}: {vehicle}, spin repointing (SR), pure spin (PS) and quaternion feedback to the "
             f"spin state (QF), all ending in the pure spin; IN [N m s], {env} environment")
    return title, HEADER, rows, plots


def _status_name(st: int) -> str:
    from pyharness.flight import FLOAT
    return FLOAT.status_name(int(st))


def plot_case(r: cl.Result, out_dir: Path) -> Path:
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
    fig.suptitle(f"{r.scenario.name} spin repointing, v = {r.scenario.spin_v:g} rad/s, T = {r.scenario.T_s:g} s, "
                 f"IN = {r.accumulated_torque_Nms:.4g} N m s, {r.status}", fontsize=10)
    fig.tight_layout()
    p = out / f"{r.scenario.name.replace('/', '_')}_spin.png"
    fig.savefig(p, dpi=100)
    plt.close(fig)
    return p


def to_json(table: str, env: str, header: list[str], rows: list[list], plots: list[str]) -> dict[str, Any]:
    met = sum(1 for r in rows if r[header.index("sr_meets")] == "yes")
    return {"status": "ok" if met == len(rows) else "constraints_not_met", "table": table, "environment": env,
            "cases_meeting_constraints": met, "cases": [dict(zip(header, r)) for r in rows], "plots": plots}

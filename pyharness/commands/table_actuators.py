"""`geoslew table actuators`: the Section 5.6 actuator study from our sail runs
(pyharness/actuator_study.py, docs/derivations.md §13), the thesis's figures beside ours.

Each chosen sail case is flown closed loop (spin repointing by default, the module's default
gains, whatever they are on this branch) and its torque histories turned into the sliding-mass
offsets and travel, the control-vane areas and Sun angles and the magnetorquer dipoles that
would produce them. Two torque sources per run: the control torque the closed loop applied
("closed_loop") and the reference's own demand J dw_d/dt + w_d x J w_d ("reference"), which
does not depend on how well the run tracked. By default the runs are those of tables 5.4/5.6
(the vehicle's own actuators, 10 Hz, the run's own planning), which meet their final
constraints; each run's status is reported beside its figures.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from pyharness import actuator_study as act
from pyharness import closed_loop as cl
from pyharness.commands.common import UsageError, c_status_name
from pyharness.commands.table_sails import flown_scenario
from pyharness.environment.constants import ASTRONOMICAL_UNIT_M
from pyharness.vehicles import load_vehicle

SOURCES = ("closed_loop", "reference")


def sail_cases() -> list[str]:
    return [n for n in cl.scenario_names() if n.startswith("SR-")]


#: Defaults of the study (CLI `geoslew table actuators` and `compute`): the runs of tables 5.4/5.6
#: (the vehicle's own actuators, 10 Hz control, closed_loop.run's own planning configuration),
#: in which every spin-repointing plan is GS_OK and every run meets its final constraints, so the
#: torque sized is that of the manoeuvre as flown within the vehicle's limits. The earlier set-up
#: (limits lifted, 1 Hz, planned over the first 100 s) stays available through the options.
DEFAULT_ACTUATORS = "limited"
DEFAULT_DT_S = 0.1
DEFAULT_PLAN_RESERVE_S = 0.0


def compute(cases: list[str] | None = None, controller: str = "spin", env: str = "full", progress: bool = True,
            duration_s: float | None = None, plot_dir: Path | None = None,
            actuators: str = DEFAULT_ACTUATORS, dt_s: float = DEFAULT_DT_S,
            plan_reserve_s: float = DEFAULT_PLAN_RESERVE_S) -> dict[str, Any]:
    """Fly each case and size its actuators. `actuators`: "limited" (default) flies the
    vehicle's own actuators (sail A's torque and torque-rate limits with its wheel momentum
    unbounded, as Table 5.4 flies it; sail B's 10 N m, 1 N m/s actuator; a plan beyond them falls
    back to quaternion feedback, and then there is no reference demand); "ideal" lifts the
    vehicle's torque, rate and momentum limits (closed_loop.run ideal_actuators). `dt_s`: the
    control period of the runs (default 0.1 s, that of tables 5.4/5.6; 1 s samples the slow sail
    references finely enough for the reference demand at a tenth of the cost, but the loop
    then flies another, coarser closed loop). `plan_reserve_s` > 0: the module plans onboard over
    the first plan_reserve_s seconds (PLAN phase, closed_loop.SIL_PLAN_BUDGET work units a
    step); 0 (default) keeps closed_loop.run's own planning configuration (the sail spin plans:
    SAIL_SIL_ATTITUDE_PLAN_RESERVE_S at that budget, as tables 5.4/5.6)."""
    if not (plan_reserve_s >= 0.0):
        raise UsageError(f"--plan-reserve must be >= 0 s, not {plan_reserve_s}")
    if not (dt_s > 0.0 and dt_s <= 10.0):
        raise UsageError(f"--dt must be in (0, 10] s, not {dt_s}")
    if actuators not in ("ideal", "limited"):
        raise UsageError(f"actuators must be ideal or limited, not {actuators!r}")
    names = cases or sail_cases()
    bad = [n for n in names if n not in sail_cases()]
    if bad:
        raise UsageError(f"not a sail case: {', '.join(bad)} (choose from {', '.join(sail_cases())})")
    rows = []
    plots: list[str] = []
    for n in tqdm(names, desc="table actuators", disable=not progress, leave=False):
        sc = flown_scenario(n)   # the run of tables 5.4/5.6 (end in the spin; sail A's wheel accounting)
        if plan_reserve_s >= 0.5 * sc.T_s:
            raise UsageError(f"--plan-reserve {plan_reserve_s:g} s is not below half of {n}'s T = {sc.T_s:g} s")
        plan = ({"plan_reserve_s": plan_reserve_s, "fsw_overrides": {"plan_budget": cl.SIL_PLAN_BUDGET}}
                if plan_reserve_s > 0.0 and controller != "qf" else {})
        r = cl.run(sc, controller, environment=env, keep_record=True, duration_s=duration_s,
                   ideal_actuators=actuators == "ideal", dt_s=dt_s, **plan)
        inp = act.inputs_from_run(r)
        veh = load_vehicle(sc.vehicle)
        rows.append({"case": n, "vehicle": veh.name, "controller": controller,
                     "run": {"status": r.status, "in_nms": r.accumulated_torque_Nms, "fallback": r.fallback,
                             "duration_s": float(inp.t_s[-1] + (inp.t_s[1] - inp.t_s[0] if len(inp.t_s) > 1 else 0.0)),
                             "final_angle_error_rad": r.final_angle_error_rad,
                             "plan_status": c_status_name(r.plan_status),
                             "max_wheel_momentum_nms": r.max_wheel_momentum_Nms},
                     "sources": {s: act.summarise(inp, veh, s) for s in SOURCES}})
        if plot_dir is not None:
            plots.append(str(plot_case(n, inp, veh, plot_dir)))
    # the thesis's figures with snake_case keys (thesis_cases.json spells a few in capitals)
    thesis = {k: {_snake(n): x for n, x in v.items()} for k, v in act.load_cases()["solar_sail"]["actuator_study"].items()}
    out: dict[str, Any] = {"status": "ok", "table": "actuators", "environment": env, "actuators": actuators,
                           "control_dt_s": dt_s, "plan_reserve_s": plan_reserve_s,
                           "controller": controller, "cases": rows,
                           "thesis": {"geocentric": thesis["geocentric"], "heliocentric": thesis["heliocentric"]}}
    out["summary"] = sail_summary(out)
    if plot_dir is not None:
        out["plots"] = plots
    return out


def sizing_source(doc: dict[str, Any]) -> str:
    """The torque the summary sizes on: with the vehicle's own actuators ("limited") the control
    torque the runs applied ("closed_loop"), over the runs that met their final constraints (the
    torque the flown manoeuvre needed, within the vehicle's limits); with the limits lifted
    ("ideal") the reference's demand ("reference"), the closed loop's phase-switch spikes then
    being no sizing figure."""
    return "closed_loop" if doc.get("actuators", DEFAULT_ACTUATORS) == "limited" else "reference"


def _worst(cs: list[dict[str, Any]], source: str) -> dict[str, Any] | None:
    ok = [c for c in cs if c["sources"][source]["peak_torque_nm"] is not None
          and np.isfinite(c["sources"][source]["peak_torque_nm"])]
    return max(ok, key=lambda c: c["sources"][source]["peak_torque_nm"]) if ok else None


def sail_summary(doc: dict[str, Any]) -> dict[str, Any]:
    """Per sail, the thesis's way of sizing (Section 5.6): the largest torque over the sail's
    cases (`sizing_source`: the applied torque of the runs that met their constraints, or the
    reference demand of the runs whose plan was flown, no fallback), and what it needs: the
    offset N_max / F1_max, the mass over the thesis's travel, the vane area per vane (4 vanes)
    and its share of the sail, the largest SRP disturbance and the vane area and offset that
    cancel it. The largest reference demand and applied torque are reported beside it."""
    out: dict[str, Any] = {}
    source = sizing_source(doc)
    for key in ("geocentric", "heliocentric"):
        cs = [c for c in doc["cases"] if (load_vehicle(c["vehicle"]).central_body == "earth") == (key == "geocentric")]
        if not cs:
            continue
        veh = load_vehicle(cs[0]["vehicle"])
        th = doc["thesis"][key]
        travel = float(next(k for k in th if k.startswith("sliding_mass_kg_at_"))[len("sliding_mass_kg_at_"):].rstrip("m"))
        flown = [c for c in cs if c["run"]["fallback"] == "none"]
        met = [c for c in flown if c["run"]["status"] == "ok"]
        f1 = max(c["sources"]["closed_loop"]["sliding_mass"]["max_f1_srp_n"] for c in cs)
        dist = max(c["sources"]["closed_loop"]["max_srp_disturbance_nm"] for c in cs)
        arm = float(th["vane_moment_arm_m"])
        area = float(np.sum(veh.faces.areas_m2) / 2.0)
        d_sun = (ASTRONOMICAL_UNIT_M if key == "geocentric" else ASTRONOMICAL_UNIT_M * 0.24)
        entry: dict[str, Any] = {"cases": len(cs), "cases_flown": len(flown), "cases_meeting_constraints": len(met),
                                 "sizing_source": source, "max_f1_srp_n": f1,
                                 "max_srp_disturbance_nm": dist, "disturbance_offset_m": dist / f1,
                                 "vane_area_to_cancel_disturbance_m2": float(act.vane_area_for_torque(dist, arm, d_sun)),
                                 "sun_distance_au": d_sun / ASTRONOMICAL_UNIT_M}
        ref_w, cl_w = _worst(flown, "reference"), _worst(met, "closed_loop")
        if ref_w is not None:
            entry.update({"reference_worst_case": ref_w["case"],
                          "reference_peak_torque_nm": float(ref_w["sources"]["reference"]["peak_torque_nm"])})
        if cl_w is not None:
            entry.update({"applied_worst_case": cl_w["case"],
                          "applied_peak_torque_nm": float(cl_w["sources"]["closed_loop"]["peak_torque_nm"]),
                          "applied_p99_torque_nm": max(float(c["sources"]["closed_loop"]["p99_torque_nm"]) for c in met)})
        worst = cl_w if source == "closed_loop" else ref_w
        if worst is not None:
            n = float(worst["sources"][source]["peak_torque_nm"])
            a_each = float(act.vane_area_for_torque(n, arm, d_sun))
            entry.update({"worst_case": worst["case"], "required_peak_torque_nm": n, "required_offset_m": n / f1,
                          "mass_at_travel_kg": act.sliding_mass_for_travel(n / f1, travel, veh.mass_kg),
                          "travel_m": travel, "vane_area_each_m2": a_each,
                          "vane_area_fraction_of_sail": act.VANES * a_each / area})
        out[key] = entry
    return out


def _snake(key: str) -> str:
    return key.lower().replace("-", "_")


HEADER = ["case", "source", "run", "peak_N_Nm", "p99_N_Nm", "F1max_N", "offset_m", "mass@travel_kg", "travel_thesis_mass_m",
          "vane_each_m2", "vanes/sail_%", "srp_dist_Nm", "vane_dist_m2", "dipole_max_Am2", "dipole>100_%"]


def _thesis_row(label: str, th: dict[str, Any], area_m2: float) -> list:
    mass = next(v for k, v in th.items() if k.startswith("sliding_mass_kg_at_"))
    return [label, "thesis", "", th["required_peak_torque_nm"], None, th["max_f1_srp_n"], th["required_offset_m"], mass,
            None, th["vane_area_each_m2"], 100.0 * act.VANES * th["vane_area_each_m2"] / area_m2,
            th["max_srp_disturbance_nm"], th["vane_area_to_cancel_disturbance_m2"], None, None]


def _pct(x: float | None) -> float | None:
    """A fraction as a percentage; None (JSON null: NaN) stays None."""
    return None if x is None else 100.0 * x


def rows_of(doc: dict[str, Any]) -> list[list]:
    """Human/CSV rows from the `compute` payload (in memory, or read back from its JSON)."""
    rows: list[list] = []
    seen: set[str] = set()
    summary = doc.get("summary") or sail_summary(doc)
    for c in doc["cases"]:
        geo = load_vehicle(c["vehicle"]).central_body == "earth"
        key = "geocentric" if geo else "heliocentric"
        if key not in seen:
            seen.add(key)
            veh = load_vehicle(c["vehicle"])
            rows.append(_thesis_row(f"thesis ({'sail A' if geo else 'sail B'})", doc["thesis"][key],
                                    float(np.sum(veh.faces.areas_m2) / 2.0)))
            sm = summary.get(key, {})
            if "required_peak_torque_nm" in sm:
                rows.append([f"ours ({'sail A' if geo else 'sail B'}, worst {sm['worst_case']})", sm["sizing_source"], "",
                             sm["required_peak_torque_nm"], None, sm["max_f1_srp_n"], sm["required_offset_m"],
                             sm["mass_at_travel_kg"], None, sm["vane_area_each_m2"],
                             100.0 * sm["vane_area_fraction_of_sail"], sm["max_srp_disturbance_nm"],
                             sm["vane_area_to_cancel_disturbance_m2"], None, None])
        for s in SOURCES:
            f = c["sources"][s]
            sm, cv, mq = f["sliding_mass"], f["control_vane"], f["magnetorquer"]
            run = c["run"]["status"] + ("" if c["run"]["fallback"] == "none" else f" ({c['run']['fallback']})")
            rows.append([c["case"], s, run, f["peak_torque_nm"], f["p99_torque_nm"], sm["max_f1_srp_n"],
                         sm["required_offset_m"], sm["mass_at_travel_kg"], sm["max_displacement_thesis_mass_m"],
                         cv["area_each_m2"], _pct(cv["area_fraction_of_sail"]), f["max_srp_disturbance_nm"],
                         cv["area_to_cancel_disturbance_m2"], mq["max_dipole_am2"] if mq else None,
                         _pct(mq["fraction_over_limit"]) if mq else None])
    return rows


def plot_case(name: str, inp: act.StudyInputs, vehicle, directory: Path) -> Path:
    """One PNG per case: torque, sliding-mass travel (thesis's mass), vane Sun angle, dipole."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = 4 if np.any(np.linalg.norm(inp.field_B_T, axis=1) > 0.0) else 3
    fig, axes = plt.subplots(panels, 1, figsize=(9, 2.4 * panels), sharex=True)
    ylim = 0.0
    for s, style in zip(SOURCES, ("-", ":")):
        h = act.histories(inp, vehicle, s)
        t = h["t_s"]
        if np.isfinite(h["p99_torque_nm"]):
            ylim = max(ylim, 1.5 * h["p99_torque_nm"])
        for i, lab in enumerate("xyz"):
            axes[0].plot(t, h["torque_nm"][:, i], style, lw=0.8, label=f"N_{lab} {s}")
        for i, lab in ((1, "y"), (2, "z")):
            axes[1].plot(t, h["travel_m"][:, i], style, lw=0.8, label=f"{lab} {s}")
        axes[2].plot(t, np.degrees(h["vane_angle_rad"]), style, lw=0.8, label=s)
        if panels == 4:
            axes[3].plot(t, np.max(np.abs(h["dipole_am2"]), axis=1), style, lw=0.8, label=f"max |M_i| {s}")
    lim = act.histories(inp, vehicle, SOURCES[0])["travel_limit_m"]
    axes[1].axhline(lim, color="k", lw=0.5, ls="--")
    axes[1].axhline(-lim, color="k", lw=0.5, ls="--")
    axes[1].set_ylim(-4.0 * lim, 4.0 * lim)   # off scale where the sail is near edge-on (F1 -> 0)
    if ylim > 0.0:
        axes[0].set_ylim(-ylim, ylim)   # the ideal-actuator closed loop's switch spikes go off scale
    axes[0].set_ylabel("torque [N m]")
    axes[1].set_ylabel("mass travel [m]")
    axes[2].set_ylabel("vane Sun angle [deg]\n(vane sized on p99 |N|)")
    if panels == 4:
        axes[3].axhline(100.0, color="k", lw=0.5, ls="--")
        axes[3].set_yscale("log")
        axes[3].set_ylabel("dipole [A m^2]")
    for ax in axes:
        ax.legend(fontsize=6, ncol=3)
    axes[-1].set_xlabel("t [s]")
    axes[0].set_title(f"{name}: actuators that would produce the torque (Section 5.6)")
    fig.tight_layout()
    path = Path(directory) / f"actuators_{name.replace('/', '_')}.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path

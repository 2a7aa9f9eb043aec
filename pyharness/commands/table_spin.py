"""`geoslew table 5.7`: spin repointing against the thesis's pure-spin benchmark rebuilt from
its text (Section 5.5.1, Lemma 7 with w1 = v; docs/derivations.md §12), one row per case and
reading, the eigen-axis constant-rate pure spin as a labelled extra.

The thesis's pure-spin reference is the target's pure spin about body x, tracked by the PD
law of eq 4.80 with k_w = 1.7, k_q = 0.29 (spin repointing k_w = 1.7, k_q = 0.83), ending
in the pure spin at v = 5.236e-3 rad/s. What the text leaves open is run as a reading each:

- the phase of the spin reference (when q_d passes through q_f: t = 0, T - tau or T),
- the start state (at rest, or already spinning at v about body x),
- the frame (inertial, or the RTN orbit frame of the sail runs).

Spin repointing is flown under the same start and frame as each reading (thesis gains), and
with our per-case tuned gains (the README's Table 5.8 / 5.7 column) for the base reading.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from pyharness import closed_loop as cl
from pyharness.cases import load_cases
from pyharness.dispersions import Dispersion
from pyharness.reference.quat import mul as quat_mul

CASES = ["NM-A", "NM-B", "NM-C", "NM-D", "NM-E"]
#: Section 5.5.1 gains (k_w [1/s], k_q [1/s^2])
GAINS_PS = (1.7, 0.29)
GAINS_SR = (1.7, 0.83)


@dataclass(frozen=True)
class Reading:
    name: str
    description: str
    anchor: str          # "0", "T-tau", "T": when q_d(t) = q_f
    start: str           # "rest" or "spin"
    frame: str           # "inertial" or "rtn"


READINGS = [
    Reading("target_spin_t0", "q_d = q_f (x) exp(v t e_x) from t = 0, start at rest, inertial", "0", "rest", "inertial"),
    Reading("target_spin_t_tau", "q_d(T - tau) = q_f (the spin end of eq 5.48 from t = 0)", "T-tau", "rest", "inertial"),
    Reading("target_spin_t_end", "q_d(T) = q_f", "T", "rest", "inertial"),
    Reading("target_spin_t0_spin_start", "as target_spin_t0, starting in the pure spin v e_x at q_i", "0", "spin",
            "inertial"),
    Reading("target_spin_t0_rtn", "as target_spin_t0, relative to the RTN orbit frame (the sail runs' frame)", "0",
            "rest", "rtn"),
]
EXTRA = "eigen_axis"   # our constant body rate log(q_i* (x) q_f)/(T - tau), tuned gains


def anchored_goal(qf, v: float, T: float, tau: float, anchor: str) -> np.ndarray:
    """The commanded goal q_g whose spin phase q_g (x) exp(v (t - T + tau) e_x) passes through
    q_f at the anchor time t_a: q_g = q_f (x) exp(v (T - tau - t_a) e_x)."""
    t_a = {"0": 0.0, "T-tau": T - tau, "T": T}[anchor]
    th = v * (T - tau - t_a)
    return np.asarray(quat_mul(np.asarray(qf, dtype=float), [math.cos(th / 2), math.sin(th / 2), 0.0, 0.0]))


def _run_kwargs(rd: Reading, v: float) -> dict[str, Any]:
    kw: dict[str, Any] = {"end": "spin", "keep_record": False, "spin_v": v}
    if rd.start == "spin":
        kw["dispersion"] = Dispersion(w0_rad_s=(v, 0.0, 0.0))
    if rd.frame == "rtn":
        kw["orbital_frame"] = True
    return kw


def _fig(r: cl.Result) -> dict[str, Any]:
    return {"in_nms": r.accumulated_torque_Nms, "meets_constraints": bool(r.meets_constraints),
            "final_q_error_max": r.final_q_error_max, "final_rate_rad_s": r.final_rate_rad_s,
            "peak_rate_rad_s": r.peak_rate_rad_s, "fallback": r.fallback,
            "gains": {"k_w_per_s": r.gains[0], "k_q_per_s2": r.gains[1]}}


def compute(cases: list[str] | None = None, env: str = "full", progress: bool = True) -> dict[str, Any]:
    """All runs of the table; a JSON-ready dict (the payload of `--json` without its header)."""
    nm = load_cases()["natural_motion"]
    v = float(nm["pure_spin_and_spin_repoint_rate_rad_s"])
    tau = float(nm["stabilise_tau_s"])
    cases = cases or CASES
    sr_conditions = sorted({(rd.start, rd.frame) for rd in READINGS})
    jobs = ([(n, "ps", rd) for n in cases for rd in READINGS] + [(n, "sr", c) for n in cases for c in sr_conditions]
            + [(n, "sr_tuned", None) for n in cases] + [(n, EXTRA, None) for n in cases])
    out: dict[tuple, cl.Result] = {}
    for n, kind, what in tqdm(jobs, desc="table 5.7", disable=not progress, leave=False):
        sc = cl.scenario(n)
        if kind == "ps":
            g = anchored_goal(sc.qf, v, sc.T_s, tau, what.anchor)
            out[(n, kind, what.name)] = cl.run(replace(sc, qf=tuple(g)), "spintarget", gains=GAINS_PS, environment=env,
                                               tau_s=tau, **_run_kwargs(what, v))
        elif kind == "sr":
            rd = Reading("", "", "0", what[0], what[1])
            out[(n, kind, what)] = cl.run(sc, "spin", gains=GAINS_SR, environment=env, tau_s=tau, **_run_kwargs(rd, v))
        elif kind == "sr_tuned":
            out[(n, kind, None)] = cl.run(sc, "spin", gains="thesis-tuned", environment=env, end="spin",
                                          keep_record=False, spin_v=v)
        else:
            out[(n, kind, None)] = cl.run(sc, "purespin", gains="thesis-tuned", environment=env, end="spin",
                                          keep_record=False, spin_v=v)
    rows = []
    for n in cases:
        th_ps, th_sr = float(nm["cases"][n]["IN_pure_spin"]), float(nm["cases"][n]["IN_spin_repoint_rest"])
        row: dict[str, Any] = {"case": n, "thesis_in_pure_spin_nms": th_ps, "thesis_in_spin_repoint_nms": th_sr,
                               "thesis_sr_over_ps": th_sr / th_ps, "spin_repoint_tuned": _fig(out[(n, "sr_tuned", None)]),
                               "eigen_axis_extra": _fig(out[(n, EXTRA, None)]), "readings": {}}
        row["eigen_axis_extra"]["ratio_to_thesis_ps"] = out[(n, EXTRA, None)].accumulated_torque_Nms / th_ps
        for rd in READINGS:
            ps = out[(n, "ps", rd.name)]
            sr = out[(n, "sr", (rd.start, rd.frame))]
            row["readings"][rd.name] = {
                "pure_spin": _fig(ps), "spin_repoint": _fig(sr),
                "ps_ratio_to_thesis": ps.accumulated_torque_Nms / th_ps,
                "sr_ratio_to_thesis": sr.accumulated_torque_Nms / th_sr,
                "sr_over_ps": sr.accumulated_torque_Nms / ps.accumulated_torque_Nms,
                "sr_cheaper": bool(sr.accumulated_torque_Nms < ps.accumulated_torque_Nms)}
        rows.append(row)
    verdict = {}
    for rd in READINGS:
        r = [row["readings"][rd.name] for row in rows]
        k = sum(x["sr_cheaper"] for x in r)
        verdict[rd.name] = {"sr_cheaper_cases": k, "cases": len(r), "trend_reproduced": k == len(r),
                            "mean_ps_ratio_to_thesis": float(np.mean([x["ps_ratio_to_thesis"] for x in r])),
                            "max_abs_log_ps_ratio": float(np.max([abs(math.log(x["ps_ratio_to_thesis"])) for x in r])),
                            "all_meet_constraints": all(x["pure_spin"]["meets_constraints"]
                                                        and x["spin_repoint"]["meets_constraints"] for x in r)}
    k_e = sum(row["spin_repoint_tuned"]["in_nms"] < row["eigen_axis_extra"]["in_nms"] for row in rows)
    verdict[EXTRA] = {"sr_cheaper_cases": int(k_e), "cases": len(rows), "trend_reproduced": k_e == len(rows),
                      "mean_ps_ratio_to_thesis": float(np.mean([row["eigen_axis_extra"]["ratio_to_thesis_ps"]
                                                                for row in rows]))}
    return {"status": "ok", "table": "5.7", "environment": env, "v_rad_s": v, "t_s": float(nm["T_s"]), "tau_s": tau,
            "gains_pure_spin": {"k_w_per_s": GAINS_PS[0], "k_q_per_s2": GAINS_PS[1]},
            "gains_spin_repoint": {"k_w_per_s": GAINS_SR[0], "k_q_per_s2": GAINS_SR[1]},
            "readings": [{"name": rd.name, "description": rd.description, "anchor": rd.anchor, "start": rd.start,
                          "frame": rd.frame} for rd in READINGS]
            + [{"name": EXTRA, "description": "extra: our constant body rate log(q_i* (x) q_f)/(T - tau) "
                "(Lemma 7, eigen axis), per-case tuned gains", "anchor": "", "start": "rest", "frame": "inertial"}],
            "cases": rows, "verdict": verdict}


HEADER = ["case", "reading", "thesis_PS", "ours_PS", "PS/thesis", "thesis_SR", "ours_SR", "SR/thesis",
          "thesis_SR/PS", "ours_SR/PS", "SR<PS", "PS_meets", "SR_meets"]


def rows_of(doc: dict[str, Any]) -> list[list]:
    rows = []
    for row in doc["cases"]:
        n, tps, tsr = row["case"], row["thesis_in_pure_spin_nms"], row["thesis_in_spin_repoint_nms"]
        for name, r in row["readings"].items():
            rows.append([n, name, tps, r["pure_spin"]["in_nms"], r["ps_ratio_to_thesis"], tsr,
                         r["spin_repoint"]["in_nms"], r["sr_ratio_to_thesis"], tsr / tps, r["sr_over_ps"],
                         "yes" if r["sr_cheaper"] else "NO", "yes" if r["pure_spin"]["meets_constraints"] else "NO",
                         "yes" if r["spin_repoint"]["meets_constraints"] else "NO"])
        e, s = row["eigen_axis_extra"], row["spin_repoint_tuned"]
        rows.append([n, EXTRA + " (extra; SR tuned)", tps, e["in_nms"], e["ratio_to_thesis_ps"], tsr, s["in_nms"],
                     s["in_nms"] / tsr, tsr / tps, s["in_nms"] / e["in_nms"],
                     "yes" if s["in_nms"] < e["in_nms"] else "NO", "yes" if e["meets_constraints"] else "NO",
                     "yes" if s["meets_constraints"] else "NO"])
    return rows


def verdict_lines(doc: dict[str, Any]) -> list[str]:
    lines = ["Trend (thesis: spin repointing cheaper than pure spin in 5 of 5):"]
    for name, v in doc["verdict"].items():
        lines.append(f"  {name}: SR < PS in {v['sr_cheaper_cases']} of {v['cases']}"
                     f"{' (reproduced)' if v['trend_reproduced'] else ' (NOT reproduced)'}, "
                     f"mean ours/thesis PS {v['mean_ps_ratio_to_thesis']:.3f}")
    return lines


def plot(doc: dict[str, Any], directory: Path) -> Path:
    """Bar plot: IN per case, the thesis's PS and SR beside each reading's PS, our SR and the extra."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cases = [r["case"] for r in doc["cases"]]
    series = [("thesis PS", [r["thesis_in_pure_spin_nms"] for r in doc["cases"]]),
              ("thesis SR", [r["thesis_in_spin_repoint_nms"] for r in doc["cases"]]),
              ("ours SR (tuned)", [r["spin_repoint_tuned"]["in_nms"] for r in doc["cases"]])]
    series += [(f"PS {rd['name']}", [r["readings"][rd["name"]]["pure_spin"]["in_nms"] for r in doc["cases"]])
               for rd in doc["readings"] if rd["name"] != EXTRA]
    series.append(("eigen-axis PS (extra)", [r["eigen_axis_extra"]["in_nms"] for r in doc["cases"]]))
    fig, ax = plt.subplots(figsize=(12, 4.8))
    w = 0.8 / len(series)
    x = np.arange(len(cases))
    for i, (label, vals) in enumerate(series):
        ax.bar(x + (i - len(series) / 2 + 0.5) * w, vals, w, label=label)
    ax.set_xticks(x, cases)
    ax.set_ylabel("IN [N m s]")
    ax.set_title(f"Table 5.7: pure spin vs spin repointing, v = {doc['v_rad_s']:g} rad/s, T = {doc['t_s']:g} s")
    ax.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    path = Path(directory) / "table_5_7.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path

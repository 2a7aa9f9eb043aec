"""Where the torque goes when nothing is to be repointed (issue 14, docs/derivations.md §19 and
§21): spin repointing (S.R., the sail family) and quaternion feedback to the spin state (QF)
flown as the sail tables fly them, the accumulated torque IN split by flight-module phase
(PLAN / TRACK / SPIN for S.R., QF / SPIN for QF), with its body-x and transverse parts, the
cone of body x about its target, the reference's transverse rate, the peak torque after the
hand-over into the spin end, and the orbit-frame feed-forward's size. `make nil-swing-phases`
(SR-D/1 and SR-D/2, about a minute; out/nil_swing_phases.json); `--json` prints one object
(the CLI's envelope, pyharness.commands.common.json_document: "command" "nil_swing_phases",
"schema_version", "status"; schema tools/schemas/nil_swing_phases.schema.json); phases are keyed
by their gs_fsw_phase_t names (pyharness.flight.PHASES: "plan", "track", "spin", "qf").
An unknown case or a bad argument: one line on stderr, exit 2.

Usage: python tools/nil_swing_phases.py [CASE ...] [--json] [--out FILE]
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pyharness import closed_loop as cl  # noqa: E402
from pyharness.commands.common import (OneLineParser, UsageError, check_output_file, emit_json,  # noqa: E402
                                       run_tool, write_json)
from pyharness.commands.table_sails import case_names, flown_scenario  # noqa: E402
from pyharness.flight import PHASES  # noqa: E402
from pyharness.reference.quat import rotate  # noqa: E402

#: the JSON's "command" (the tool's name)
COMMAND = "nil_swing_phases"
EX = np.array([1.0, 0.0, 0.0])


def sr_cases() -> list[str]:
    """The 16 SR cases of Tables 5.4 and 5.6."""
    return case_names("5.4") + case_names("5.6")


def breakdown(r: cl.Result, dt_s: float = 0.1) -> dict:
    """IN [N m s] per phase of one run, with the integrals of |u_x| and |u_transverse| [N m s],
    the cone [rad] of body x about the target direction, the reference's transverse rate and
    the peak |u| [N m] in the spin end (the hand-over at T - tau)."""
    rec, log = r.record, r.fsw_log
    d_in = np.diff(rec.accumulated_torque_Nms)
    n = min(len(d_in), len(log["phase"]))
    ph, u = log["phase"][:n], rec.control_torque_Nm[:n]
    cone = np.arccos(np.clip(rotate(rec.q[:n], EX) @ rotate(np.asarray(r.scenario.qf), EX), -1.0, 1.0))
    wd_t = np.linalg.norm(log["w_d"][:n, 1:], axis=1)
    out = {"in_nms": r.accumulated_torque_Nms, "meets": bool(r.meets_constraints),
           "final_q_error_max": r.final_q_error_max, "max_torque_nm": r.max_torque_Nm, "phases": {}}
    for p in np.unique(ph):
        m = ph == p
        out["phases"][PHASES.get(int(p), f"phase_{int(p)}")] = {
            "t_s": float(np.sum(m)) * dt_s, "in_nms": float(np.sum(d_in[:n][m])),
            "u_x_nms": float(np.sum(np.abs(u[m, 0]))) * dt_s,
            "u_transverse_nms": float(np.sum(np.linalg.norm(u[m, 1:], axis=1))) * dt_s,
            "cone_max_rad": float(np.max(cone[m])), "cone_mean_rad": float(np.mean(cone[m])),
            "cone_start_rad": float(cone[np.argmax(m)]),
            "w_transverse_start_rad_s": float(np.linalg.norm(rec.w_B_rad_s[int(np.argmax(m)), 1:])),
            "w_d_transverse_max_rad_s": float(np.max(wd_t[m])), "max_torque_nm": float(np.max(np.linalg.norm(u[m], axis=1))),
        }
    return out


def measure(name: str) -> dict:
    sc = flown_scenario(name)
    sr, qf = cl.run(sc, "spin"), cl.run(sc, "qf")
    a, b = breakdown(sr), breakdown(qf)
    return {"case": name, "spin": a, "qf": b, "sr_over_qf": a["in_nms"] / b["in_nms"]}


def document(results: list[dict]) -> dict:
    """The JSON document (status "ok": every case was flown; each run's constraint outcome is
    its "meets")."""
    return {"status": "ok", "cases": results}


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog=COMMAND, description=__doc__.splitlines()[0])
    ap.add_argument("cases", nargs="*", default=["SR-D/1", "SR-D/2"], help="SR cases (default: SR-D/1 SR-D/2)")
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    ap.add_argument("--out", help="also write the JSON object to this file")
    a = ap.parse_args(argv)
    bad = [c for c in a.cases if c not in sr_cases()]
    if bad:
        raise UsageError(f"unknown case{'s' if len(bad) > 1 else ''} {', '.join(bad)} (choose from {', '.join(sr_cases())})")
    out = check_output_file(a.out, "--out") if a.out else None   # before the runs
    res = [measure(c) for c in a.cases]
    doc = document(res)
    if out is not None:
        write_json(out, COMMAND, doc)
    if a.json:
        emit_json(COMMAND, doc)
        return 0
    for m in res:
        print(f"{m['case']}: S.R. {m['spin']['in_nms']:.2f} N m s, QF {m['qf']['in_nms']:.2f} N m s, "
              f"S.R./QF {m['sr_over_qf']:.4f}")
        print("  ctrl  phase   t [s]   IN [N m s]  |u_x| [N m s]  |u_t| [N m s]  cone max [rad]  cone at start [rad]"
              "  peak |u| [N m]")
        for c in ("spin", "qf"):
            for p, v in m[c]["phases"].items():
                print(f"  {c:5s} {p:6s} {v['t_s']:7.1f} {v['in_nms']:11.2f} {v['u_x_nms']:14.3f} "
                      f"{v['u_transverse_nms']:14.2f} {v['cone_max_rad']:15.4f} {v['cone_start_rad']:20.4f} "
                      f"{v['max_torque_nm']:15.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(run_tool(COMMAND, main))

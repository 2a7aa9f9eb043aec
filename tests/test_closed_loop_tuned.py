"""Stored tuned gains (pyharness/data/tuned_gains.json): they meet the final constraints in
the full environment, and tuned natural-motion tracking needs at most 50% of tuned
quaternion feedback's accumulated torque on NM-A..E. Also the CLI's JSON output."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from pyharness import closed_loop as cl

CASES = ["NM-A", "NM-B", "NM-C", "NM-D", "NM-E"]


@pytest.fixture(scope="module")
def tuned_runs():
    stored = cl.stored_gains()["gains"]
    out = {}
    for n in CASES:
        for c in ("qf", "natural"):
            g = stored[n][c]
            r = cl.run(cl.scenario(n), c, gains="thesis-tuned", keep_record=False)
            assert r.gains == pytest.approx((g["k_w"], g["k_q"]))  # the loader picks them up
            out[(n, c)] = r
    return out


def test_stored_gains_meet_constraints(tuned_runs):
    for key, r in tuned_runs.items():
        assert r.meets_constraints, (key, r.final_q_error_max, r.final_rate_rad_s)
        assert r.fallback == "none"
        stored = cl.stored_gains()["gains"][key[0]][key[1]]
        # the same closed loop the tuner ran (float32 flight build: rebuilds may move the last bits)
        assert r.accumulated_torque_Nms == pytest.approx(stored["IN_Nms"], rel=1e-3)


def test_natural_at_most_half_of_qf(tuned_runs):
    for n in CASES:
        ratio = tuned_runs[(n, "natural")].accumulated_torque_Nms / tuned_runs[(n, "qf")].accumulated_torque_Nms
        assert ratio <= 0.5, (n, ratio)


def test_table_4_8_trend_saving_grows_with_T():
    stored = cl.stored_gains()["gains"]
    savings = []
    for T in (50.0, 120.0, 220.0):
        key = "NM-A" if T == 120.0 else f"NM-A@T={T:g}"
        savings.append(1.0 - stored[key]["natural"]["IN_Nms"] / stored[key]["qf"]["IN_Nms"])
    assert savings[0] < savings[1] < savings[2], savings


def test_simulate_cli_json():
    p = subprocess.run([sys.executable, "-m", "pyharness", "simulate", "NM-B", "--controller", "natural", "--json"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    for k in ("status", "accumulated_torque_nms", "final_q", "final_w_rad_s", "final_angle_error_rad", "max_torque_nm",
              "peak_rate_rad_s", "max_wheel_momentum_nms", "accumulated_motor_torque_nms", "final_rate_rad_s"):
        assert k in d
    assert d["status"] == "ok" and len(d["final_q"]) == 4 and len(d["final_w_rad_s"]) == 3
    p = subprocess.run([sys.executable, "-m", "pyharness", "simulate", "--vehicle", "nanosat_A", "--q0", "1", "0", "0",
                        "0", "--qf", "0.5", "0.5", "0.5", "0.5", "--T", "120", "--controller", "qf", "--json"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode in (0, 1), p.stderr
    assert json.loads(p.stdout)["controller"] == "qf"
    p = subprocess.run([sys.executable, "-m", "pyharness", "simulate", "NM-Z"], capture_output=True, text=True)
    assert p.returncode == 2


def test_table_4_7_trend_axisymmetric_references_on_other_inertias():
    """NM-A references planned for spacecraft A, flown on spacecraft B and on bodies with
    larger inertia errors: IN grows with the inertia error, stays below quaternion feedback,
    and spacecraft B still meets the final constraints."""
    from pyharness.commands.table import T47

    base = cl.scenario("NM-A")
    ins = []
    for J, *_ in T47:
        sc = cl.Scenario("NM-A", "nanosat_A", base.q0, base.qf, 120.0, inertia_kgm2=J,
                         fsw_inertia_kgm2=(0.0109, 0.05, 0.05))
        nm = cl.run(sc, "natural", gains="thesis-tuned", keep_record=False)
        qf = cl.run(sc, "qf", gains="thesis-tuned", keep_record=False)
        assert nm.fallback == "none"
        assert nm.accumulated_torque_Nms < qf.accumulated_torque_Nms
        ins.append(nm.accumulated_torque_Nms)
        if J == T47[0][0]:
            assert nm.meets_constraints
    assert ins[0] < ins[1] < ins[2], ins


def test_table_cli_writes_csv(tmp_path):
    import csv

    path = tmp_path / "t44.csv"
    p = subprocess.run([sys.executable, "-m", "pyharness", "table", "4.4", "--csv", str(path), "--no-progress"],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "Table 4.4" in p.stdout and "NM-E" in p.stdout
    rows = list(csv.DictReader(open(path)))
    assert [r["case"] for r in rows] == CASES
    for r in rows:
        assert float(r["thesis_QF"]) > 0 and float(r["ours_NM"]) < 0.5 * float(r["ours_QF"])
        assert r["QF_meets"] == "yes" and r["NM_meets"] == "yes"


@pytest.mark.parametrize("controller,end", [("spin", "rest"), ("spin", "spin"), ("purespin", "spin")])
def test_stored_spin_and_pure_spin_gains_meet_constraints(controller, end):
    """Tables 5.7 / 5.8: the stored gains of the spin-repointing (least-effort plan) and
    pure-spin runs meet the final constraints, and reproduce the tuner's figure."""
    key = controller + ("-spinend" if end == "spin" else "")
    for n in CASES:
        stored = cl.stored_gains()["gains"][n][key]
        r = cl.run(cl.scenario(n), controller, end=end, gains="thesis-tuned", keep_record=False)
        assert r.gains == pytest.approx((stored["k_w"], stored["k_q"]))
        assert r.meets_constraints and r.fallback == "none", (n, key, r.final_q_error_max, r.final_rate_rad_s)
        assert r.accumulated_torque_Nms == pytest.approx(stored["IN_Nms"], rel=1e-3)


def test_table_5_8_ordering_spin_repointing_between_natural_and_qf(tuned_runs):
    """Thesis Table 5.8: rest-to-rest spin repointing costs less than quaternion feedback
    and more than natural motion, case by case."""
    for n in CASES:
        sr = cl.run(cl.scenario(n), "spin", gains="thesis-tuned", keep_record=False).accumulated_torque_Nms
        assert tuned_runs[(n, "natural")].accumulated_torque_Nms < sr < tuned_runs[(n, "qf")].accumulated_torque_Nms, n

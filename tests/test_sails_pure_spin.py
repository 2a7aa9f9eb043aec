"""The P.S. column of Tables 5.4 / 5.6 (issue 14, item 4): the thesis's pure-spin benchmark
rebuilt from its text (docs/derivations.md §12, §20), the target's pure spin about body x
tracked from t = 0 by the flight module's GS_FSW_CTRL_SPINTARGET in the sail runs (RTN frame,
full environment, sail A's wheel accounting, spinning start), with the vehicle's designed
gains (`gain_design.pure_spin_benchmark_gains`); our eigen-axis pure spin is the extra column.
The 16-case table is `make table-sails` (README "Solar sails: the thesis's pure-spin
benchmark in Tables 5.4 and 5.6")."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from pyharness import closed_loop as cl
from pyharness import gain_design as gd
from pyharness.commands import table_sails as ts
from pyharness.reference.quat import mul as quat_mul
from pyharness.vehicles import load_vehicle
from tests._schemas import validate


def _lam(v) -> float:
    inertia = np.diag(v.inertia_kgm2)
    return math.sqrt(gd.actuator_limits(v)[0] / float(inertia[1]))


@pytest.mark.parametrize("name", ["sail_A", "sail_B"])
def test_pure_spin_gains_are_the_spin_end_design_with_the_saturated_slew_damped(name):
    """Stiffness, integral action and hold time are the vehicle's spin-end design; the damping
    is the larger of the hold's and k_q / (2 sqrt(a)) (a saturated swing slides along the
    switching line without overshoot), at most W_DT_MAX / dt."""
    v = load_vehicle(name)
    p = gd.params_for(name, "spin")
    for T, spin_v in ((2000.0, 0.00785), (6100.0, 0.0209)):
        hold = gd.design(v, T, 20.0, 0.1, p, spin_v=spin_v)
        g = gd.pure_spin_benchmark_gains(v, T, 20.0, 0.1, p, spin_v)
        assert g["k_q_track"] == hold["k_q_track"] and g["k_i_hold"] == hold["k_i_hold"]
        assert g["tau"] == hold["tau"]
        assert hold["k_w_track"] <= g["k_w_track"] <= gd.W_DT_MAX / 0.1 + 1e-12
        lam = g["k_q_track"] / (2.0 * g["k_w_track"])   # half the switching line's slope: <= sqrt(a)
        assert lam <= _lam(v) * (1 + 1e-12) or g["k_w_track"] == pytest.approx(gd.W_DT_MAX / 0.1)
        assert g["k_w_track"] == pytest.approx(min(max(hold["k_w_track"], hold["k_q_track"] / (2.0 * _lam(v))),
                                                   gd.W_DT_MAX / 0.1), rel=1e-12)
    # sail A's hold is linear only to 1.5 mrad: its saturated swing needs about 8.5 times the hold's damping
    if name == "sail_A":
        assert g["k_w_track"] > 8.0 * hold["k_w_track"]


def test_sail_a_pure_spin_benchmark_tracks_the_target_spin_from_t0_and_meets():
    """SR-A/2 (sail A, 2,000 s): the P.S. benchmark is the spin-target controller from t = 0
    (phase SPIN on every step, no plan, no fallback: the wheels are not refused the body's
    spin J1 v), its reference passes through q_f at t = 0 and spins at v about body x, and the
    run ends in that spin within the thesis's constraints (each quaternion component within
    1e-4, the rate within 1e-4 rad/s)."""
    r, _ = ts.fly_pure_spin("SR-A/2")
    sc = ts.flown_scenario("SR-A/2")
    log = r.fsw_log
    assert r.controller == "spintarget" and r.fallback == "none"
    assert np.all(log["phase"] == 4)                            # SPIN from the first step
    q0 = np.asarray(log["q_d"][0], dtype=float)
    assert min(np.max(np.abs(q0 - np.asarray(sc.qf))), np.max(np.abs(q0 + np.asarray(sc.qf)))) < 1e-5
    th = sc.spin_v * float(log["t_s"][-1])                      # the clock: q_f (x) exp(v t e_x)
    qT = quat_mul(np.asarray(sc.qf), np.array([math.cos(th / 2), math.sin(th / 2), 0.0, 0.0]))
    qd = np.asarray(log["q_d"][-1], dtype=float)
    assert min(np.max(np.abs(qd - qT)), np.max(np.abs(qd + qT))) < 1e-4
    assert r.meets_constraints, (r.final_q_error_max, r.final_rate_rad_s)
    assert abs(r.final_w[0] - sc.spin_v) < 1e-4 and math.hypot(r.final_w[1], r.final_w[2]) < 1e-4
    assert ts.body_x_error(r) < 3e-4
    assert r.max_wheel_momentum_Nms > 12.0                      # the thesis's accounting: momentum reported
    # the thesis's Section 5.4 pure-spin gains as a reading: same benchmark, other gains
    sc_t, kw = ts.pure_spin_run_args("SR-A/2", gains="thesis")
    assert kw["gains"] == (2.1, 0.036) and sc_t.qf == ts.pure_spin_run_args("SR-A/2")[0].qf


def test_table_row_ps_column_is_spintarget_and_eigen_axis_is_the_extra(monkeypatch, capsys):
    """One case through the table builder: the P.S. keys are the spin-target benchmark, the
    eigen-axis pure spin moves to the *_ps_eigen_* keys, and the payload validates."""
    from pyharness.commands.common import emit_json

    monkeypatch.setattr(ts, "case_names", lambda table: ["SR-F/2"])
    _title, header, rows, _ = ts.build("5.6", progress=False, controllers=("spin", "spintarget", "purespin"))
    row = dict(zip(header, rows[0]))
    assert row["ps_controller"] == "spintarget"
    assert row["ours_in_ps_eigen_nms"] is not None and row["ours_in_ps_eigen_nms"] != row["ours_in_ps_nms"]
    r, _ = ts.fly_pure_spin("SR-F/2", keep_record=False)
    assert row["ours_in_ps_nms"] == pytest.approx(r.accumulated_torque_Nms, rel=1e-12)
    assert row["ps_over_thesis"] == pytest.approx(r.accumulated_torque_Nms / row["thesis_in_ps_nms"], rel=1e-12)
    assert row["ps_meets"] == ("yes" if r.meets_constraints else "NO") == "yes"   # sail B's shortest case meets
    assert (row["ps_k_w_per_s"], row["ps_k_q_per_s2"]) == pytest.approx(r.gains, rel=1e-12)
    emit_json("table", ts.to_json("5.6", "full", header, rows, []))
    validate(json.loads(capsys.readouterr().out))


def _probe_cli(monkeypatch, argv: list[str]):
    """The flight-module configuration and command `geoslew simulate ...` flies (captured at
    the command by plan_bench._ConfigProbe through the CLI's own binding hook; nothing flown)."""
    from pyharness import cli, pil
    from pyharness.plan_bench import _Commanded, _ConfigProbe
    probe = _ConfigProbe(None)
    monkeypatch.setattr(pil, "binding_for", lambda target: probe)
    with pytest.raises(_Commanded):
        cli.main(argv)
    return probe


@pytest.mark.parametrize("case", ["SR-A/2", "SR-C/1", "SR-E/1", "SR-H/2"])
def test_cli_spintarget_flies_the_tables_pure_spin_design(monkeypatch, case):
    """`geoslew simulate SR-x --controller spintarget` configures the flight module exactly as
    the table's P.S. column (`pure_spin_run_args`, `gain_design.pure_spin_benchmark_gains`):
    every gs_fsw_cfg_t field equal (gains, integral action, tau, limits), on both sails. Before,
    the CLI took the default design parameters (no sail entry for spintarget): k_w 2.34, k_q
    1.62 on sail B. The command's goal is the CLI's q_f (q_d(T - tau) = q_f, the module's
    contract), the table's the t_a = 0 goal (docs/derivations.md §12, §20)."""
    from pyharness.plan_bench import _Commanded, _ConfigProbe
    cli_probe = _probe_cli(monkeypatch, ["simulate", case, "--controller", "spintarget"])
    sc, args = ts.pure_spin_run_args(case)
    table = _ConfigProbe(None)
    with pytest.raises(_Commanded):
        cl.run(sc, "spintarget", keep_record=False, binding=table, **args)
    assert cli_probe.cfg == table.cfg
    v = load_vehicle(sc.vehicle)
    tau0 = float(cl.load_cases()["natural_motion"]["stabilise_tau_s"])
    g = gd.pure_spin_benchmark_gains(v, sc.T_s, tau0, 0.1, gd.params_for(v.name, "spin"), sc.spin_v)
    assert (cli_probe.cfg["k_w_track"], cli_probe.cfg["k_q_track"], cli_probe.cfg["tau"]) == (
        g["k_w_track"], g["k_q_track"], g["tau"])
    (ctrl, goal, _T), _kw = cli_probe.cmd
    assert ctrl == "spintarget" and np.allclose(goal, cl.scenario(case).qf)


def test_cli_spintarget_is_the_tables_t_a_t_minus_tau_reading(capsys):
    """Flown (SR-F/2, sail B, whose scenario the CLI and the tables share): the CLI's run is the
    P.S. benchmark with the goal read at t_a = T - tau (the readings tool's `t_a_t_minus_tau`)
    to the bit, meets its constraints, and reports the table's P.S. gains."""
    from pyharness import cli
    assert cli.main(["simulate", "SR-F/2", "--controller", "spintarget", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    validate(doc)
    sc, args = ts.pure_spin_run_args("SR-F/2", anchor="T-tau")
    ref = cl.run(sc, "spintarget", keep_record=False, **args)
    assert doc["status"] == "ok" and ref.meets_constraints
    assert doc["accumulated_torque_nms"] == ref.accumulated_torque_Nms
    assert (doc["gains"]["k_w_per_s"], doc["gains"]["k_q_per_s2"]) == ref.gains == args["gains"]

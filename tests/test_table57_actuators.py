"""Issue 14 items 4 and 5: the thesis's pure-spin benchmark of Table 5.7 (the target's pure
spin from t = 0, GS_FSW_CTRL_SPINTARGET, docs/derivations.md §12) against an independent
numpy reference, a small Table 5.7 run; the Section 5.6 actuator formulas
(pyharness/actuator_study.py, docs/derivations.md §13) against hand-computed values and the
thesis's printed figures, and a short sail run through the study and its JSON schema."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from pyharness import actuator_study as act
from pyharness.environment.constants import ASTRONOMICAL_UNIT_M
from pyharness.flight import DOUBLE, FLOAT, SOFT
from pyharness.reference import spin as rspin
from tests._schemas import validate

J_A = (0.0109, 0.05, 0.05)
SPIN = 4
BINDINGS = pytest.mark.parametrize("b", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])


# -- the spin-target reference in the flight module --------------------------------------

@BINDINGS
@pytest.mark.parametrize("orbital", [0, 1])
def test_spintarget_is_the_target_pure_spin_from_the_start(b, orbital):
    """q_d(t) = q_f (x) exp(v (t - T + tau) e_x), w_d = v e_x (+ the orbit rate in body axes
    in the orbit frame) on every step from t = 0, the SPIN phase, no planning, no fallback."""
    v, T, tau = 5.236e-3, 120.0, 20.0
    qf = np.array([0.5, 0.5, 0.5, 0.5])
    f = b.fsw(J=J_A, tau=tau, orbital_frame=orbital)
    f.command("spintarget", qf, T, spin_v=v, end="spin")
    q_meas = np.array([math.cos(0.3), math.sin(0.3), 0.0, 0.0])
    w_oi = np.array([0.0, 0.0, 1.1e-3])
    tol = 1e-12 if b is DOUBLE else 3e-6
    extra = {"q_oi": (1, 0, 0, 0), "w_oi_I": tuple(w_oi)} if orbital else {}
    for k in range(1300):
        st, o = f.step(100 * k, q_meas, (0.0, 0.0, 0.0), **extra)
        assert st == 0 and o.phase == SPIN and o.fallback == 0
        if k % 97:
            continue
        t = 0.1 * k
        q_ref = rspin.pure_spin(np.array([v, 0.0, 0.0]), np.array(t - (T - tau)), qf)
        qd = np.array(list(o.q_d))
        assert np.max(np.abs(qd - q_ref * np.sign(qd @ q_ref))) <= tol
        w_ref = np.array([v, 0.0, 0.0])
        if orbital:   # the orbit frame's rate in body axes at the measured attitude: R(q)^T w_oi
            w_ref = w_ref + rspin.quat.rotate(rspin.quat.conj(q_meas), w_oi)
        assert np.max(np.abs(np.array(list(o.w_d)) - w_ref)) <= (1e-12 if b is DOUBLE else 1e-8)


@BINDINGS
def test_spintarget_needs_a_spin_end(b):
    f = b.fsw(J=J_A)
    with pytest.raises(Exception, match="GS_ERR_CONFIG"):
        f.command("spintarget", (1, 0, 0, 0), 120.0, spin_v=5e-3, end="rest")


def test_table_5_7_nm_a_rebuilt_benchmark_and_trend(capsys):
    """NM-A: the target's pure spin at the thesis's gains 1.7 / 0.29 costs the thesis's
    0.0119 N m s within 5% in every reading; spin repointing is cheaper in each (the thesis's
    trend); the eigen-axis extra is cheaper than spin repointing (the reversed trend)."""
    from pyharness import cli

    assert cli.main(["table", "5.7", "--cases", "NM-A", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    validate(doc)
    row = doc["cases"][0]
    assert row["case"] == "NM-A" and len(row["readings"]) == 5
    for name, r in row["readings"].items():
        assert abs(r["ps_ratio_to_thesis"] - 1.0) < 0.05, name
        assert r["sr_cheaper"] and r["pure_spin"]["meets_constraints"] and r["spin_repoint"]["meets_constraints"]
    assert row["eigen_axis_extra"]["in_nms"] < row["spin_repoint_tuned"]["in_nms"]
    assert doc["verdict"]["target_spin_t0"]["trend_reproduced"] and not doc["verdict"]["eigen_axis"]["trend_reproduced"]


# -- the actuator formulas -------------------------------------------------------------------

def test_sliding_mass_formulas_reproduce_the_thesis_figures():
    """Eq 5.51/5.52 with the thesis's inputs: 0.1 N m on F1 = 9.351e-3 N needs 10.69 m
    (printed 10.7), i.e. 32.5 kg over 28 m of an 85 kg sail; 7 N m on 2.43 N: 2.881 m
    (2.88), 11.54 kg over 70 m of 280.377 kg; the disturbances 6.64e-4 and 0.61 N m: 1 kg
    at 6.04 m (printed 6 m) and 5 kg at 14.08 m (printed 14 m)."""
    r, n1 = act.sliding_mass_offset(np.array([0.0, 0.1, 0.0]), np.array([9.351e-3, 0.0, 0.0]))
    assert r[0] == 0.0 and r[1] == 0.0 and r[2] == pytest.approx(10.694, abs=1e-3) and n1 == 0.0
    r, _ = act.sliding_mass_offset(np.array([0.0, 0.0, 7.0]), np.array([2.43, 0.0, 0.0]))
    assert r[1] == pytest.approx(-2.8807, abs=1e-4) and r[2] == 0.0
    assert act.sliding_mass_for_travel(0.1 / 9.351e-3, 28.0, 85.0) == pytest.approx(32.46, abs=0.01)
    assert act.sliding_mass_for_travel(7.0 / 2.43, 70.0, 280.377) == pytest.approx(11.538, abs=1e-3)
    y = act.sliding_mass_travel(np.array([0.0, 6.64e-4 / 9.351e-3, 0.0]), 1.0, 85.0)
    assert y[1] == pytest.approx(6.036, abs=1e-3)
    y = act.sliding_mass_travel(np.array([0.0, 0.61 / 2.43, 0.0]), 5.0, 280.377)
    assert y[1] == pytest.approx(14.077, abs=1e-3)
    # off-normal SRP force: the roll torque eq 5.51 then couples in, N1 = r2 F3 - r3 F2
    r, n1 = act.sliding_mass_offset(np.array([0.0, 2.0, 3.0]), np.array([1.0, 0.5, 0.25]))
    assert np.allclose(r, [0.0, -3.0, 2.0]) and n1 == pytest.approx(-3.0 * 0.25 - 2.0 * 0.5)
    assert np.all(np.isnan(act.sliding_mass_offset(np.ones(3), np.zeros(3))[0][1:]))


def test_control_vane_formulas_reproduce_the_thesis_figures():
    """Eq 5.53 with eta = 2, P = 4.563e-6 N/m^2: 7 N m at 70 m and 0.24 au needs 631.2 m^2
    per vane (printed 631.2), 0.61 N m 55 m^2 (printed 55); at 1 au 0.1 N m at 28.3 m needs
    387.2 m^2 (printed 391.35, i.e. a Sun distance of 1.0053 au) and 6.64e-4 N m 2.57 m^2 (2.6);
    half the largest torque is a vane 45 degrees off the Sun line."""
    au = ASTRONOMICAL_UNIT_M
    assert float(act.vane_area_for_torque(7.0, 70.0, 0.24 * au)) == pytest.approx(631.2, abs=0.1)
    assert float(act.vane_area_for_torque(0.61, 70.0, 0.24 * au)) == pytest.approx(55.0, abs=0.1)
    assert float(act.vane_area_for_torque(0.1, 28.3, au)) == pytest.approx(387.2, abs=0.1)
    assert float(act.vane_area_for_torque(0.1, 28.3, 1.0053 * au)) == pytest.approx(391.3, abs=0.2)
    assert float(act.vane_area_for_torque(6.64e-4, 28.3, au)) == pytest.approx(2.571, abs=1e-3)
    a = 100.0
    n_max = 28.3 * 2.0 * 4.563e-6 * a
    assert float(act.vane_angle_rad(0.5 * n_max, a, 28.3, au)) == pytest.approx(math.pi / 4, abs=1e-12)
    assert float(act.vane_angle_rad(n_max, a, 28.3, au)) == pytest.approx(0.0, abs=1e-7)
    assert math.isnan(float(act.vane_angle_rad(1.01 * n_max, a, 28.3, au)))


def test_magnetorquer_dipole_is_the_least_norm_solution_of_m_cross_b():
    """N = [1e-3, 0, 0] N m in B = [0, 0, 1e-5] T needs M = [0, 100, 0] A m^2; in general
    M x B is the part of N normal to B, and the along-field part is reported."""
    M, npar = act.magnetorquer_dipole(np.array([1e-3, 0.0, 0.0]), np.array([0.0, 0.0, 1e-5]))
    assert np.allclose(M, [0.0, 100.0, 0.0], rtol=1e-12) and npar == 0.0
    rng = np.random.default_rng(7)
    N, B = rng.normal(size=(50, 3)) * 1e-3, rng.normal(size=(50, 3)) * 3e-5
    M, npar = act.magnetorquer_dipole(N, B)
    bh = B / np.linalg.norm(B, axis=1, keepdims=True)
    perp = N - np.sum(N * bh, axis=1, keepdims=True) * bh
    assert np.allclose(np.cross(M, B), perp, atol=1e-15) and np.allclose(npar, np.abs(np.sum(N * bh, axis=1)))
    assert np.all(np.sum(M * B, axis=1) == pytest.approx(0.0, abs=1e-12))   # least norm: M normal to B


def test_reference_torque_demand():
    """J dw/dt + w x J w: a constant rate needs only the gyroscopic term, a ramp J times it."""
    J = np.array([4340.0, 2171.0, 2171.0])
    t = np.arange(0.0, 10.0, 0.1)
    w = np.tile([0.02, 1e-3, -2e-3], (len(t), 1))
    assert np.allclose(act.reference_torque_demand(t, w, J), np.cross(w[0], J * w[0]), rtol=1e-12, atol=1e-9)
    w = np.outer(t, [0.0, 1e-4, 0.0])
    assert np.allclose(act.reference_torque_demand(t, w, J), [0.0, 2171.0 * 1e-4, 0.0], rtol=1e-9, atol=1e-12)


def test_actuator_study_short_sail_run_and_schema(capsys):
    """A 60 s piece of SR-C/2 (sail A, limits lifted so its plan is flown): the study's
    figures are finite where they must be, the SRP force at most the sail's m a_c at 1 au,
    and the payload validates against pyharness/schemas/table.schema.json."""
    from pyharness.commands import table_actuators as ta
    from pyharness.commands.common import emit_json

    # 8 steps of planning at 1 Hz: the sail family's optimal execution adds its burn and rescale
    # sub-steps to the tau execution's five (docs/derivations.md §24)
    doc = ta.compute(["SR-C/2"], progress=False, duration_s=60.0, actuators="ideal", dt_s=1.0, plan_reserve_s=8.0)
    emit_json("table", doc)
    out = json.loads(capsys.readouterr().out)
    validate(out)
    c = out["cases"][0]
    assert c["run"]["fallback"] == "none" and c["run"]["duration_s"] == pytest.approx(60.0, abs=0.2)
    ref = c["sources"]["reference"]
    sm = ref["sliding_mass"]
    assert 0.0 < sm["max_f1_srp_n"] <= 1.04 * 85 * 1.1e-4     # at most m a_c (1 au / r)^2, r about 1 au
    assert ref["peak_torque_nm"] > 0 and sm["required_offset_m"] == pytest.approx(
        ref["peak_torque_nm"] / sm["max_f1_srp_n"], rel=1e-12)
    assert ref["magnetorquer"]["max_dipole_am2"] > 0
    assert out["thesis"]["geocentric"]["max_f1_srp_n"] == 0.009351
    rows = ta.rows_of(doc)
    assert rows[0][0] == "thesis (sail A)" and rows[1][0] == "ours (sail A, worst SR-C/2)"
    assert [r[1] for r in rows[2:]] == ["closed_loop", "reference"]
    sm = out["summary"]["geocentric"]
    assert sm["cases_flown"] == 1 and sm["required_peak_torque_nm"] == ref["peak_torque_nm"]
    assert sm["sizing_source"] == "reference"   # limits lifted: the closed loop's spikes are no sizing figure
    assert sm["mass_at_travel_kg"] == pytest.approx(sm["required_offset_m"] * 85.0 / 28.0, rel=1e-12)


def test_actuator_study_defaults_fly_the_table_run_within_the_vehicle_limits(capsys):
    """The study's default set-up (CLI and compute) is the run of Table 5.4: SR-C/2 flown with
    sail A's own actuators at 10 Hz meets its final constraints with the table's IN, and the
    summary sizes on the torque it applied, which stays within the vehicle's torque limit."""
    import argparse

    from pyharness.commands import table as table_cmd
    from pyharness.commands import table_actuators as ta
    from pyharness.commands import table_sails as ts
    from pyharness.vehicles import load_vehicle

    sub = argparse.ArgumentParser().add_subparsers()
    table_cmd.register(sub)
    args = sub.choices["table"].parse_args(["actuators"])
    assert (args.actuators, args.dt, args.plan_reserve) == (ta.DEFAULT_ACTUATORS, ta.DEFAULT_DT_S,
                                                            ta.DEFAULT_PLAN_RESERVE_S) == ("limited", 0.1, 0.0)
    from pyharness.commands.common import emit_json

    doc = ta.compute(["SR-C/2"], progress=False)
    emit_json("table", doc)
    validate(json.loads(capsys.readouterr().out))
    c = doc["cases"][0]
    r, _ = ts.fly("SR-C/2", "spin")
    assert c["run"]["status"] == "ok" and c["run"]["fallback"] == "none" and c["run"]["plan_status"] == "GS_OK"
    assert c["run"]["in_nms"] == pytest.approx(r.accumulated_torque_Nms, rel=1e-9)
    sm = doc["summary"]["geocentric"]
    assert sm["sizing_source"] == "closed_loop" and sm["cases_meeting_constraints"] == 1
    applied = c["sources"]["closed_loop"]["peak_torque_nm"]
    assert sm["required_peak_torque_nm"] == applied == sm["applied_peak_torque_nm"]
    # the wheels' 0.1 N m plus the desaturation dipole's M x B (100 A m^2 x ~30 uT = 3e-3 N m)
    assert applied <= 1.05 * load_vehicle("sail_A").wheels.max_torque_Nm
    assert sm["reference_peak_torque_nm"] == c["sources"]["reference"]["peak_torque_nm"] < applied

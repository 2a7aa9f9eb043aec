"""Solar sails in the loop (issue 14): the flight module does not count a sail's spin as wheel
momentum, the designed gains and desaturation of the sails, and a reduced-horizon sail run.
The full 16-case tables are `make table-sails` (README "Solar sails (issue 14)")."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyharness import closed_loop as cl
from pyharness import gain_design
from pyharness.environment.constants import EARTH_DIPOLE_STRENGTH_WB_M, EARTH_EQUATORIAL_RADIUS_M
from pyharness.flight import DOUBLE, FALLBACKS, FLOAT, SOFT
from pyharness.reference.quat import rotate
from pyharness.vehicles import load_vehicle

SAIL_A = load_vehicle("sail_A")
SAIL_B = load_vehicle("sail_B")


@pytest.mark.parametrize("binding", [FLOAT, SOFT, DOUBLE], ids=["float", "soft", "double"])
def test_spinning_sail_plan_is_not_refused_for_the_momentum_the_body_already_has(binding):
    """SR-A/2 commanded while sail A spins at v about body x: the spin J1 v = 34 N m s stays
    in the body, so the 12 N m s wheels must carry only the repointing. Before the fix the
    module counted J1 v as wheel momentum and fell back to quaternion feedback (`limits`),
    which then despun the sail into the wheels."""
    sc = cl.scenario("SR-A/2")
    J = tuple(np.diag(SAIL_A.inertia_kgm2))
    w = SAIL_A.wheels
    f = binding.fsw(J=J, dt=0.1, k_w_qf=0.02, k_q_qf=2e-4, k_w_track=0.06, k_q_track=0.002, u_max=w.max_torque_Nm,
                    du_max=w.torque_rate_limit_Nm_s, h_max=w.max_momentum_Nms, tau=300.0, w_max=1.5 * sc.spin_v,
                    plan_budget=cl.SIL_PLAN_BUDGET)
    axis = rotate(np.asarray(sc.qf), np.array([1.0, 0.0, 0.0]))
    f.command("spin", sc.qf, sc.T_s, spin_v=sc.spin_v, end="spin", plan_reserve=0.0, axis=axis)
    st, o = f.step(0, sc.q0, (sc.spin_v, 0.0, 0.0))
    assert st == 0
    assert FALLBACKS.get(int(o.fallback)) == "none" and int(o.plan_status) == 0
    assert int(o.phase) == 2   # tracking the planned reference
    assert J[0] * sc.spin_v > w.max_momentum_Nms   # the spin alone exceeds the wheels


def test_sail_gain_design_keeps_the_loops_linear_within_the_actuators():
    for v, name in ((SAIL_A, "sail_A"), (SAIL_B, "sail_B")):
        p = gain_design.params_for(name, "spin")
        assert p.theta_sat_track_rad > 0 and p.tau_frac > 0
        u_max, du_max, _ = gain_design.actuator_limits(v)
        J = float(np.max(np.diag(v.inertia_kgm2)))
        for T in (1000.0, 2500.0, 8000.0):
            d = gain_design.design(v, T, 20.0, 0.1, p, spin_v=0.0209)
            w = math.sqrt(d["k_q_track"] / 2.0)
            assert J * w ** 2 * p.theta_sat_track_rad / 2.0 <= u_max * (1 + 1e-9)   # as the QF rule
            assert J * w ** 3 * p.theta_sat_track_rad <= du_max * (1 + 1e-9)
            assert d["tau"] == pytest.approx(max(20.0, min(max(p.tau_frac * T, p.tau_min_s), 0.5 * T)))
    # the nanosats' rule is unchanged by the sail parameters (all zero by default)
    nano = gain_design.design(load_vehicle("nanosat_A"), 120.0, 20.0, 0.1, gain_design.params_for("nanosat_A", "natural"))
    assert nano["k_q_track"] == pytest.approx(2.0 * (18.0 / 20.0) ** 2) and "tau" not in nano and "k_desat" not in nano


def test_sail_a_desaturation_gain_saturates_the_dipole_at_the_wheel_limit():
    """eq 5.50: K_desat = M_max B_eq / h_max with B_eq = mu_m / r^3 at 800 km (the weakest
    field of the orbit): a wheel momentum of h_max asks the full dipole where the field is
    weakest. Sail B (no field around the Sun, no magnetorquers) gets none."""
    d = gain_design.desat_design(SAIL_A)
    r = EARTH_EQUATORIAL_RADIUS_M + 800e3
    assert d["k_desat"] == pytest.approx(100.0 * EARTH_DIPOLE_STRENGTH_WB_M / r ** 3 / 12.0)
    assert d["dipole_max"] == 100.0
    assert gain_design.desat_design(SAIL_B) == {}


def test_sail_b_reduced_horizon_tracks_the_onboard_plan():
    """The first 400 s of SR-E/2 (T = 2500 s) with the designed gains: the onboard plan is
    flown (no fallback), the joining transient stays small (the reference starts with its
    transverse rate zeta = 6.4e-4 rad/s that the body does not have: an error of about
    zeta / w_n = 0.026 rad), the actuator's rate limit of 1 N m/s holds, the torque stays below
    the thesis's 7 N m (Section 5.6) and the spin is kept."""
    sc = cl.scenario("SR-E/2")
    r = cl.run(sc, "spin", end="spin", duration_s=400.0, execution="tau")   # its joining step
    log = r.fsw_log
    assert r.fallback == "none" and r.plan_status == 0
    plan = log["t_s"] < cl.SAIL_SIL_PLAN_RESERVE_S - 1e-9   # planned over the first steps (host reserve)
    assert np.all(log["phase"][plan] == 5) and np.all(log["phase"][~plan] == 2)
    assert np.max(log["angle_err_rad"]) < 0.05
    u = r.record.control_torque_Nm
    assert np.max(np.abs(np.diff(u, axis=0))) <= 1.0 * 0.1 * (1 + 1e-9)
    assert r.max_torque_Nm < 7.0
    assert abs(r.record.w_B_rad_s[-1][0] - sc.spin_v) < 1e-3
    # the designed execution (session 7, docs/derivations.md §24): burns instead of the joining
    # step and the nil-swing TRACK loop, whose SRP cone stays inside the hold's linear range
    o = cl.run(sc, "spin", end="spin", duration_s=400.0)
    assert o.execution == "optimal" and o.fallback == "none" and o.plan_status == 0
    assert np.max(o.fsw_log["angle_err_rad"]) < 0.17
    assert np.max(np.abs(np.diff(o.record.control_torque_Nm, axis=0))) <= 1.0 * 0.1 * (1 + 1e-9)
    assert o.max_torque_Nm < 10.0
    assert abs(o.record.w_B_rad_s[-1][0] - sc.spin_v) < 1e-3


def test_table_json_is_for_the_json_tables_only(capsys):
    from pyharness import cli
    assert cli.main(["table", "4.4", "--json"]) == 2
    assert "--json is for tables 5.4, 5.6, 5.7, actuators" in capsys.readouterr().err

"""tools/sail_thesis_ratios.py (issue 14, session 7): the pieces of the SR-F/1 / SR-D P.S. study,
without flights except the P.S. harness tracker's error (seconds). The full tool is
`make sail-thesis-ratios` (not in make test)."""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from pyharness import closed_loop as cl
from pyharness.commands import table_sails as ts

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def tr():
    spec = importlib.util.spec_from_file_location("sail_thesis_ratios", ROOT / "tools" / "sail_thesis_ratios.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["sail_thesis_ratios"] = mod
    spec.loader.exec_module(mod)
    yield mod
    sys.modules.pop("sail_thesis_ratios", None)


def test_swing_and_least_impulse(tr):
    # SR-F: body x turned 35 deg about body y; SR-D's printed target leaves body x where it is
    f = ts.flown_scenario("SR-F/1")
    assert tr.swing_rad(f.q0, f.qf) == pytest.approx(math.radians(35.0), abs=1e-9)
    d = ts.flown_scenario("SR-D/1")
    assert tr.swing_rad(d.q0, d.qf) == pytest.approx(0.0, abs=1e-9)
    for q in tr.FLIPS.values():   # the flips send body x to -x
        assert tr.swing_rad(d.q0, q) == pytest.approx(math.pi, abs=1e-9)
        np.testing.assert_allclose(tr.body_x(q), [-1.0, 0.0, 0.0], atol=1e-12)
    # the least impulse is |H_f - H_0| for two momenta of J1 v at theta
    J1, v, th = 188650.0, 0.0209, 0.611
    h0, hf = J1 * v * np.array([1.0, 0.0, 0.0]), J1 * v * np.array([math.cos(th), 0.0, math.sin(th)])
    assert tr.least_impulse_nms(J1, v, th) == pytest.approx(float(np.linalg.norm(hf - h0)), rel=1e-12)
    assert tr.least_impulse_nms(J1, v, math.pi) == pytest.approx(2.0 * J1 * v)


def test_scalar_last_and_y_rotation(tr):
    assert tr.scalar_last((0.0, 1.0, 0.0, 0.0)) == (0.0, 0.0, 1.0, 0.0)   # D's q_f read [q1 q2 q3 q0]
    assert tr.scalar_last((1.0, 2.0, 3.0, 4.0)) == (4.0, 1.0, 2.0, 3.0)
    np.testing.assert_allclose(tr.y_rotation(35.0), ts.flown_scenario("SR-F/1").qf, atol=1e-12)
    assert tr.swing_rad((1.0, 0.0, 0.0, 0.0), tr.y_rotation(60.0)) == pytest.approx(math.radians(60.0))


def test_integrands(tr):
    u = np.array([[3.0, -4.0, 0.0], [0.0, 0.0, 2.0]])
    d = np.array([[0.0, 4.0, 0.0], [0.0, 0.0, -1.0]])
    dt = np.array([0.5, 2.0])
    ig = tr.integrands(u, d, dt)
    assert ig["two"] == pytest.approx(5.0 * 0.5 + 2.0 * 2.0)
    assert ig["one"] == pytest.approx(7.0 * 0.5 + 2.0 * 2.0)
    assert ig["max"] == pytest.approx(4.0 * 0.5 + 2.0 * 2.0)
    assert ig["plus_d"] == pytest.approx(3.0 * 0.5 + 1.0 * 2.0)
    assert ig["minus_d"] == pytest.approx(math.hypot(3.0, 8.0) * 0.5 + 3.0 * 2.0)
    assert ig["sum_d"] == pytest.approx((5.0 + 4.0) * 0.5 + 3.0 * 2.0)
    assert tr.in_band(1.49) and tr.in_band(1 / 1.49) and not tr.in_band(1.51) and not tr.in_band(None)


def test_target_and_bound_patches_apply_and_restore(tr):
    orig = ts.flown_scenario("SR-D/2")
    with tr.targets(q0=tr.scalar_last, qf=lambda _q: tr.FLIPS["y"]):
        sc = ts.flown_scenario("SR-D/2")
        assert sc.qf == tr.FLIPS["y"] and sc.q0 == (0.0, 1.0, 0.0, 0.0)
        assert (sc.T_s, sc.spin_v, sc.end) == (orig.T_s, orig.spin_v, orig.end)
        # the P.S. benchmark's goal follows the new target: its spin passes through it at t = 0
        goal_sc, _ = ts.pure_spin_run_args("SR-D/2")
        assert tr.swing_rad(goal_sc.qf, tr.FLIPS["y"]) == pytest.approx(0.0, abs=1e-9)
        assert tr.swing_rad(goal_sc.qf, orig.qf) == pytest.approx(math.pi, abs=1e-9)
    assert ts.flown_scenario("SR-D/2") == orig
    u0 = cl.load_vehicle("sail_B").torque_actuator
    with tr.torque_bound(25.0):
        a = cl.load_vehicle("sail_B").torque_actuator
        assert a.max_torque_Nm == 25.0 and a.torque_rate_limit_Nm_s == u0.torque_rate_limit_Nm_s
    assert cl.load_vehicle("sail_B").torque_actuator == u0


def test_pure_spin_tracker_error_sign(tr):
    t = tr.PureSpinTracker([1.0, 1.0, 1.0], (0.1, 0.01), 0.1, 10.0, 1.0, [1.0, 0.0, 0.0, 0.0], 0.01, 100.0, "vector")
    s = tr.PureSpinTracker([1.0, 1.0, 1.0], (0.1, 0.01), 0.1, 10.0, 1.0, [1.0, 0.0, 0.0, 0.0], 0.01, 100.0, "short")
    q_d = np.array([1.0, 0.0, 0.0, 0.0])
    far = np.array([-math.cos(0.2), math.sin(0.2), 0.0, 0.0])    # beyond a half turn: scalar < 0
    np.testing.assert_allclose(t.error(far, q_d), [math.sin(0.2), 0.0, 0.0])      # eq 4.81 as printed
    np.testing.assert_allclose(s.error(far, q_d), [-math.sin(0.2), 0.0, 0.0])     # the short way
    near = np.array([math.cos(0.2), math.sin(0.2), 0.0, 0.0])
    t.error(near, q_d)
    assert t.flips == 1
    with pytest.raises(ValueError):
        tr.PureSpinTracker([1.0] * 3, (0.1, 0.01), 0.1, 1.0, 1.0, [1.0, 0, 0, 0], 0.01, 1.0, "long")
